#pragma once
// Shared helpers of the Python extension meridian._meridian (pybind11).
//
// Conventions: every library error (meridian::Error) becomes ValueError with the same message
// (registered once in module.cpp); long computations release the GIL; vectors handed back to Python
// are moved into NumPy arrays that own them (no copy).
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <memory>
#include <string>
#include <vector>

namespace meridian::python {

namespace py = pybind11;

/// A read-only 1-D float64 view of any array-like (a copy only when the layout or dtype needs one).
using DoubleArray = py::array_t<double, py::array::c_style | py::array::forcecast>;

/// Moves a vector into a NumPy array that owns it (the capsule frees it with the array).
template <class T>
py::array_t<T> to_numpy(std::vector<T>&& v) {
  auto* heap = new std::vector<T>(std::move(v));
  py::capsule owner(heap, [](void* p) { delete static_cast<std::vector<T>*>(p); });
  return py::array_t<T>({static_cast<py::ssize_t>(heap->size())}, {static_cast<py::ssize_t>(sizeof(T))}, heap->data(),
                        owner);
}

/// Copies of a span-like range into a vector.
inline std::vector<double> to_vector(const DoubleArray& a) {
  const auto r = a.unchecked<1>();
  std::vector<double> v(static_cast<std::size_t>(r.shape(0)));
  for (py::ssize_t i = 0; i < r.shape(0); ++i) v[static_cast<std::size_t>(i)] = r(i);
  return v;
}

}  // namespace meridian::python

namespace meridian::inline solve {
struct SolveOutcome;
}  // namespace meridian::inline solve

namespace meridian::python {

/// A solve's outcome as the Python solve functions return it (solve.cpp): the solution and, for
/// strapdown, the method's reason, the sigma basis and the heading history.
py::dict outcome_dict(const SolveOutcome& out);

void bind_allan(py::module_& m);
void bind_online(py::module_& m);
void bind_gyrocompass(py::module_& m);
void bind_solve(py::module_& m);
void bind_simulate_imu(py::module_& m);
void bind_geodesy(py::module_& m);

}  // namespace meridian::python
