// meridian.OnlineSolver: the live solver (solve/online.hpp) for samples that arrive in chunks. The
// configuration goes through the library's request (online_solver_for: the same resolution of
// site, noise and method as solve_log), and the samples become LogSamples as the log reader makes
// them from a table of rates (io/log.hpp): stamped at their middle, each interval the spacing to
// the previous sample (the first sample's the spacing to the second, so the first sample waits
// for the second). finish() returns the dict of the batch functions (meridian.solve,
// meridian.solve_strapdown) for the same samples.
#include <fmt/format.h>

#include <cmath>
#include <optional>

#include "bindings.hpp"
#include "meridian/core/error.hpp"
#include "meridian/core/units.hpp"
#include "meridian/solve/solve_request.hpp"
#include "meridian/solve/online.hpp"

namespace meridian::python {

namespace {

namespace u = units;
using Matrix3 = py::array_t<double, py::array::c_style | py::array::forcecast>;

class PyOnline {
 public:
  PyOnline(const SolveRequest& q, bool strapdown)
      : solver_(online_solver_for(q, "<arrays>")),
        strapdown_(strapdown),
        max_gap_(q.settings.max_gap_factor.value_or(1.5)) {}

  void push(const DoubleArray& t_s, const py::array& gyro, const std::optional<Matrix3>& accel,
            const std::optional<DoubleArray>& position, const std::optional<DoubleArray>& table_angle_deg) {
    if (t_s.ndim() != 1) throw Error("t_s: expected a 1-D array (one time per sample)");
    const py::ssize_t n = t_s.shape(0);
    const double* t = t_s.data();
    const DoubleArray g = DoubleArray::ensure(gyro);
    if (!g) throw Error("gyro: expected an array of numbers");
    if (strapdown_) {
      if (g.ndim() != 2 || g.shape(0) != n || g.shape(1) != 3)
        throw Error("gyro must have shape (len(t_s), 3) (rad/s)");
      if (!accel || accel->ndim() != 2 || accel->shape(0) != n || accel->shape(1) != 3)
        throw Error("accel must have shape (len(t_s), 3) (m/s^2)");
    } else if (g.ndim() != 1 || g.shape(0) != n) {
      throw Error("gyro: expected a 1-D array of len(t_s) rates (rad/s)");
    }
    auto check_1d = [n](const std::optional<DoubleArray>& a, const char* name) {
      if (a && (a->ndim() != 1 || a->shape(0) != n))
        throw Error(fmt::format("{}: expected a 1-D array of len(t_s) values", name));
    };
    check_1d(position, "position");
    check_1d(table_angle_deg, "table_angle_deg");
    const double* w = g.data();
    const double* f = accel ? accel->data() : nullptr;
    const double* p = position ? position->data() : nullptr;
    const double* a = table_angle_deg ? table_angle_deg->data() : nullptr;
    py::gil_scoped_release release;
    for (py::ssize_t i = 0; i < n; ++i) {
      LogSample s;
      s.t_s = s.t_mid_s = t[i];
      if (!std::isfinite(t[i])) throw Error(fmt::format("t_s[{}] is not finite", i));
      for (int k = 0; k < 3; ++k) {
        s.gyro_rad_s[k] = strapdown_ ? w[3 * i + k] : (k == 0 ? w[i] : 0.0);
        if (f) s.accel_m_s2[k] = f[3 * i + k];
      }
      if (p) s.position = p[i];
      if (a) s.table_angle_rad = a[i] * u::deg;
      s.line = ++line_;
      add(s);
    }
  }

  py::dict estimate() const {
    const OnlineEstimate e = solver_.estimate();
    py::dict d;
    auto opt_int = [](const std::optional<int>& v) { return v ? py::object(py::int_(*v)) : py::object(py::none()); };
    d["t_s"] = e.t_s;
    d["valid"] = e.valid;
    d["azimuth_deg"] = e.azimuth_rad / u::deg;
    d["sigma_deg"] = e.sigma_rad / u::deg;
    d["sigma_arcsec"] = e.sigma_rad / u::arcsec;
    d["samples"] = e.samples;
    d["state"] = std::string(online_state_name(e.state));
    d["method"] = e.method;
    d["current_position"] = opt_int(e.current_position);
    d["next_position"] = opt_int(e.next_position);
    return d;
  }

  py::dict finish() {
    AzimuthSolution sol;
    {
      py::gil_scoped_release release;
      if (have_first_ && !have_prev_)
        throw Error("a single sample was pushed; at least two are needed to know the sample interval");
      sol = solver_.finish(line_, line_);
    }
    SolveOutcome out;
    out.solution = std::move(sol);
    out.heading = solver_.heading();
    return outcome_dict(out);
  }

 private:
  // The log reader's intervals (io/log.cpp LogReader::next): the first from the first two stamps,
  // then the spacing to the previous; a rate sample after a slew keeps the nominal interval.
  void add(LogSample s) {
    if (!have_first_) {
      have_first_ = true;
      first_ = s;
      return;
    }
    if (!have_prev_) {
      nominal_dt_ = s.t_s - first_.t_s;
      if (!(nominal_dt_ > 0))
        throw Error(fmt::format("t_s must increase strictly (t_s = {} after {})", s.t_s, first_.t_s));
      first_.dt_s = nominal_dt_;
      solver_.push(first_);
      have_prev_ = true;
      prev_ = first_;
    }
    double dt = s.t_s - prev_.t_s;
    if (!(dt > 0)) throw Error(fmt::format("t_s must increase strictly (t_s = {} after {})", s.t_s, prev_.t_s));
    if (dt > max_gap_ * nominal_dt_) {
      const bool moved = s.position != prev_.position || s.table_angle_rad != prev_.table_angle_rad;
      if (strapdown_ || !moved)
        throw Error(
            fmt::format("gap in time: {} s after the previous sample (t = {} s), {:.3g} times the sample "
                        "interval {} s; samples are missing",
                        dt, prev_.t_s, dt / nominal_dt_, nominal_dt_));
      dt = nominal_dt_;
    }
    s.dt_s = dt;
    solver_.push(s);
    prev_ = s;
  }

  OnlineSolver solver_;
  bool strapdown_;
  double max_gap_;
  bool have_first_ = false, have_prev_ = false;
  LogSample first_, prev_;
  double nominal_dt_ = 0;
  long line_ = 0;
};

}  // namespace

void bind_online(py::module_& m) {
  py::class_<PyOnline>(m, "_OnlineSolver",
                       "The live solver of a SolveRequest (python/meridian/_api.py OnlineSolver builds the request "
                       "from keywords, as the batch functions do; docs/live-api.md).")
      .def(py::init([](SolveRequest q, bool strapdown) {
             LogSettings& s = q.settings;
             q.log = "<arrays>";
             s.time_column = "time_s";  // the log is not read: the samples are pushed
             s.gyro_unit = "rad/s";
             if (strapdown) {
               s.strapdown = true;
               s.accel_unit = "m/s^2";
             }
             return PyOnline(q, strapdown);
           }),
           py::arg("request"), py::arg("strapdown"))
      .def("push", &PyOnline::push, py::arg("t_s"), py::arg("gyro"), py::arg("accel") = py::none(),
           py::arg("position") = py::none(), py::arg("table_angle_deg") = py::none(),
           "Samples in time order: t_s (s, stamped at the middle of each sample), gyro (rad/s; strapdown (n, 3), "
           "single-axis (n,)), accel (m/s^2, (n, 3), strapdown), position (1-based index) or table_angle_deg "
           "(single-axis).")
      .def("estimate", &PyOnline::estimate,
           "The live estimate: t_s, valid, azimuth_deg, sigma_deg, sigma_arcsec, samples, state (warming_up, "
           "converging, disturbed, target_met), method, current_position, next_position.")
      .def("finish", &PyOnline::finish,
           "The batch solution of every sample pushed (the dict meridian.solve / meridian.solve_strapdown "
           "return); the solver takes no more samples.");
}

}  // namespace meridian::python
