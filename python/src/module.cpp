// meridian._meridian: the pybind11 extension over meridian::meridian (python/meridian wraps it).
#include "bindings.hpp"

#include "meridian/core/error.hpp"

PYBIND11_MODULE(_meridian, m) {
  namespace py = pybind11;
  m.doc() = "Meridian C++ library bindings (use the 'meridian' package, not this module directly).";
  // Every library error is a ValueError with the library's own message (file, line, key).
  // MeridianError subclasses ValueError, so `except ValueError` catches it. Its attributes carry the
  // parts (core/error.hpp): `field` (the key or request field, which the Python functions take as
  // keyword of the same name), `fields` (every field the message names), `file`, `line`.
  static py::exception<meridian::Error> error_type(m, "MeridianError", PyExc_ValueError);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const meridian::Error& e) {
      py::object err = py::handle(error_type.ptr())(e.what());  // an instance (operator() would raise)
      err.attr("field") = e.field();
      err.attr("fields") = py::cast(e.fields());
      err.attr("file") = e.where().file;
      err.attr("line") = e.where().line;
      PyErr_SetObject(error_type.ptr(), err.ptr());
    } catch (const std::bad_alloc&) {
      PyErr_SetString(PyExc_MemoryError, "out of memory");
    } catch (const std::invalid_argument& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    } catch (const std::out_of_range& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    }
  });
  meridian::python::bind_allan(m);
  meridian::python::bind_gyrocompass(m);
  meridian::python::bind_solve(m);
  meridian::python::bind_simulate_imu(m);
  meridian::python::bind_online(m);
  meridian::python::bind_geodesy(m);
}
