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
#include "meridian/model/scenario.hpp"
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
    return strapdown_ ? strapdown_solution_dict(sol, solver_.heading()) : solution_dict(sol);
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

void set_site(SolveRequest& q, std::optional<Scenario> scenario, std::optional<double> latitude_deg, double height_m) {
  q.log = "<arrays>";
  q.scenario_data = std::move(scenario);
  q.latitude_deg = latitude_deg;
  q.height_m = height_m;
}

}  // namespace

void bind_online(py::module_& m) {
  py::class_<PyOnline>(m, "_OnlineSolver",
                       "The live solver: push samples in any chunking, estimate() at any moment, finish() for the "
                       "batch result of every sample pushed (docs/live-api.md). Build it with "
                       "OnlineSolver.strapdown(...) or OnlineSolver.single_axis(...).")
      .def_static(
          "strapdown",
          [](std::optional<double> latitude_deg, std::optional<Scenario> scenario, double height_m,
             const std::string& axes, const std::string& method, const std::string& imu_grade, double arw_dpsh,
             double vrw_m_s_sqrt_h, double gyro_bias_sigma_dph, double accel_bias_sigma_ug, bool compensate_tilt_rate,
             bool detect_disturbance, double window_s, double threshold_sigma, bool exclude_disturbed,
             double heading_interval_s, std::optional<double> target_sigma_arcsec) {
            SolveRequest q;
            set_site(q, std::move(scenario), latitude_deg, height_m);
            LogSettings& s = q.settings;
            s.strapdown = true;
            s.time_column = "time_s";
            s.gyro_unit = "rad/s";
            s.accel_unit = "m/s^2";
            if (axes != "RFU") s.axes = axes;
            if (vrw_m_s_sqrt_h != 0) s.vrw_m_s_sqrt_h = vrw_m_s_sqrt_h;
            if (gyro_bias_sigma_dph != 0) s.gyro_bias_sigma_dph = gyro_bias_sigma_dph;
            if (accel_bias_sigma_ug != 0) s.accel_bias_sigma_ug = accel_bias_sigma_ug;
            q.compensate_tilt_rate = compensate_tilt_rate;
            q.detect_disturbance = detect_disturbance;
            q.window_s = window_s;
            q.threshold_sigma = threshold_sigma;
            q.exclude_disturbed = exclude_disturbed;
            if (arw_dpsh != 0) {
              q.gyro_noise = white_gauss_markov_rrw_model(arw_dpsh * u::deg_per_sqrt_h, 0, 0, 0);
              q.gyro_noise_source = "arguments";
            }
            q.method = method;
            q.method_given = true;
            q.imu_grade = imu_grade;
            q.heading_interval_s = heading_interval_s;
            q.target_sigma_arcsec = target_sigma_arcsec;
            return PyOnline(q, true);
          },
          py::kw_only(), py::arg("latitude_deg") = py::none(), py::arg("scenario") = py::none(),
          py::arg("height_m") = 0.0, py::arg("axes") = "RFU", py::arg("method") = "auto", py::arg("imu_grade") = "",
          py::arg("arw_dpsh") = 0.0, py::arg("vrw_m_s_sqrt_h") = 0.0, py::arg("gyro_bias_sigma_dph") = 0.0,
          py::arg("accel_bias_sigma_ug") = 0.0, py::arg("compensate_tilt_rate") = false,
          py::arg("detect_disturbance") = true, py::arg("window_s") = 10.0, py::arg("threshold_sigma") = 5.0,
          py::arg("exclude_disturbed") = false, py::arg("heading_interval_s") = 1.0,
          py::arg("target_sigma_arcsec") = py::none())
      .def_static(
          "single_axis",
          [](std::optional<double> latitude_deg, std::optional<Scenario> scenario, double height_m,
             std::optional<std::string> schedule, std::optional<std::vector<std::string>> triads,
             std::optional<std::string> table_mount, bool carousel, bool fit_drift, bool fit_g_sensitivity,
             bool detect_disturbance, double window_s, double threshold_sigma, bool exclude_disturbed,
             std::optional<double> target_sigma_arcsec) {
            SolveRequest q;
            set_site(q, std::move(scenario), latitude_deg, height_m);
            LogSettings& s = q.settings;
            s.time_column = "t_s";
            s.gyro_unit = "rad/s";
            if (table_mount || carousel) {  // table mode: the gyro axes from the table angle
              s.table_angle_column = "table_angle_deg";
              s.table_mount = table_mount.value_or("+N +E +D");
            }
            q.schedule = schedule.value_or("");
            if (triads) q.triads = *triads;
            q.carousel = carousel;
            q.fit_drift = fit_drift;
            q.fit_g_sensitivity = fit_g_sensitivity;
            q.detect_disturbance = detect_disturbance;
            q.window_s = window_s;
            q.threshold_sigma = threshold_sigma;
            q.exclude_disturbed = exclude_disturbed;
            q.target_sigma_arcsec = target_sigma_arcsec;
            return PyOnline(q, false);
          },
          py::kw_only(), py::arg("latitude_deg") = py::none(), py::arg("scenario") = py::none(),
          py::arg("height_m") = 0.0, py::arg("schedule") = py::none(), py::arg("triads") = py::none(),
          py::arg("table_mount") = py::none(), py::arg("carousel") = false, py::arg("fit_drift") = false,
          py::arg("fit_g_sensitivity") = false, py::arg("detect_disturbance") = true, py::arg("window_s") = 10.0,
          py::arg("threshold_sigma") = 5.0, py::arg("exclude_disturbed") = false,
          py::arg("target_sigma_arcsec") = py::none())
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
