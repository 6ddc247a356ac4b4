// Solve bindings: azimuth from arrays or from a log file, single-axis (indexed, table, carousel)
// and strapdown. The configuration mirrors `meridian solve`'s flags; a scenario supplies the site,
// the schedule and the [gyro.noise] model as it does for the CLI.
#include <fmt/format.h>

#include <cmath>
#include <optional>

#include "bindings.hpp"
#include "meridian/core/error.hpp"
#include "meridian/core/units.hpp"
#include "meridian/io/log.hpp"
#include "meridian/model/earth.hpp"
#include "meridian/model/scenario.hpp"
#include "meridian/model/schedule.hpp"
#include "meridian/solve/solve.hpp"
#include "meridian/solve/solve_request.hpp"
#include "meridian/sim/imu_sim.hpp"
#include "meridian/solve/strapdown.hpp"
#include "meridian/io/column_source.hpp"
#include "meridian/solve/solve_request.hpp"

namespace meridian::python {

namespace {

namespace u = units;
constexpr double as = units::arcsec;

/// Site, schedule and noise for a solve: from a scenario, overridden by explicit values.
struct Site {
  double lat = 0, g = 0, earth_rate = u::earth_rate;
  std::vector<Triad> triads;
  std::optional<NoiseModel> noise;
};

Site make_site(const std::optional<Scenario>& sc, std::optional<double> latitude_deg, double height_m,
               const std::optional<std::string>& schedule, const std::optional<std::vector<std::string>>& triads) {
  Site s;
  if (sc) {
    s.lat = sc->site.latitude_used_rad;
    s.g = sc->site.gravity_m_s2;
    s.earth_rate = sc->earth.rate_rad_s;
    s.triads = sc->schedule.positions;
    if (!sc->noise.empty()) s.noise = sc->noise;
  }
  if (!sc && !latitude_deg) throw Error("give the site latitude (latitude_deg) or a scenario");
  if (latitude_deg) {
    s.lat = *latitude_deg * u::deg;
    s.g = normal_gravity(s.lat, height_m);
  }
  if (!(std::abs(s.lat) < kMaxLatitudeDeg * u::deg))
    throw Error(fmt::format("latitude_deg {}: |latitude| must be < {}", s.lat / u::deg, kMaxLatitudeDeg));
  if (schedule) s.triads = schedule_preset_triads(*schedule);
  if (triads) {
    s.triads.clear();
    for (const auto& t : *triads) s.triads.push_back(parse_triad(t));
  }
  return s;
}

}  // namespace

py::dict solution_dict(const AzimuthSolution& s) {
  py::dict d;
  auto o = [](const std::optional<double>& v, double scale) {
    return v ? py::object(py::float_(*v / scale)) : py::object(py::none());
  };
  d["method"] = s.method;
  d["azimuth_deg"] = s.azimuth_rad / u::deg;
  d["azimuth_arcsec"] = s.azimuth_rad / as;
  d["sigma_arcsec"] = total_sigma(s) / as;
  d["sigma_residual_arcsec"] = s.sigma_residual_rad / as;
  d["sigma_model_arcsec"] = o(s.sigma_model_rad, as);
  d["sigma_bias_arcsec"] = o(s.sigma_bias_rad, as);
  d["crb_sigma_arcsec"] = o(s.crb_rad, as);
  d["report_difference_azimuth_arcsec"] = o(s.report_difference_azimuth_rad, as);
  d["report_difference_sigma_arcsec"] = o(s.report_difference_sigma_rad, as);
  d["parameter_names"] = s.parameter_names;
  d["parameters"] = to_numpy(std::vector<double>(s.parameters.data(), s.parameters.data() + s.parameters.size()));
  py::array_t<double> cov({s.covariance.rows(), s.covariance.cols()});
  auto c = cov.mutable_unchecked<2>();
  for (Eigen::Index i = 0; i < s.covariance.rows(); ++i)
    for (Eigen::Index j = 0; j < s.covariance.cols(); ++j) c(i, j) = s.covariance(i, j);
  d["covariance"] = cov;
  d["chi2"] = s.chi2;
  d["dof"] = s.dof;
  d["chi2_basis"] = s.chi2_basis;
  d["epoch_s"] = s.epoch_s;
  d["sample_sigma_rad_s"] = s.sample_sigma_rad_s;
  d["sample_interval_s"] = s.sample_interval_s;
  d["horizontal_rate_ratio"] = o(s.horizontal_rate_ratio, 1.0);
  d["pitch_deg"] = o(s.pitch_rad, u::deg);
  d["roll_deg"] = o(s.roll_rad, u::deg);
  d["implied_latitude_deg"] = o(s.implied_latitude_rad, u::deg);
  py::list dwells;
  for (const auto& w : s.dwells) {
    py::dict x;
    x["index"] = w.index;
    x["table_angle_deg"] = w.table_angle_rad / u::deg;
    x["n"] = w.n;
    x["t_mean_s"] = w.t_mean_s;
    x["mean_rate_rad_s"] = w.mean_rate_rad_s;
    x["predicted_rate_rad_s"] = w.predicted_rate_rad_s;
    x["residual_rad_s"] = w.residual_rad_s;
    x["sample_sigma_rad_s"] = w.sample_sigma_rad_s;
    dwells.append(x);
  }
  d["dwells"] = dwells;
  py::list dist;
  for (const auto& w : s.disturbances) {
    py::dict x;
    x["t_start_s"] = w.t_start_s;
    x["t_end_s"] = w.t_end_s;
    x["deviation_sigma"] = w.deviation_sigma;
    x["excluded"] = w.excluded;
    x["channel"] = w.channel;
    dist.append(x);
  }
  d["disturbances"] = dist;
  d["warnings"] = s.warnings;
  d["samples_used"] = s.samples_used;
  d["t_first_s"] = s.t_first_s;
  d["t_last_s"] = s.t_last_s;
  return d;
}

py::dict strapdown_solution_dict(const AzimuthSolution& sol, const std::optional<HeadingHistory>& heading) {
  py::dict d = solution_dict(sol);
  d["method_reason"] = sol.method_reason;
  d["sigma_basis"] = sol.sigma_basis;
  if (heading) {
    const HeadingHistory& h = *heading;
    auto deg = [](const std::vector<double>& v) {
      std::vector<double> x;
      for (double a : v) x.push_back(a / u::deg);
      return to_numpy(std::move(x));
    };
    d["heading_t_s"] = to_numpy(std::vector<double>(h.t_s));
    d["heading_deg"] = deg(h.heading_rad);
    d["heading_sigma_deg"] = deg(h.heading_sigma_rad);
    d["heading_forward_deg"] = deg(h.forward_heading_rad);
    d["heading_forward_sigma_deg"] = deg(h.forward_sigma_rad);
    d["time_to_target_s"] = h.time_to_target_s ? py::object(py::float_(*h.time_to_target_s)) : py::object(py::none());
  }
  return d;
}

namespace {

SingleAxisConfig single_axis_config(const Site& site, bool fit_drift, bool fit_g, bool detect, double window_s,
                                    double threshold, bool exclude) {
  SingleAxisConfig c;
  c.latitude_rad = site.lat;
  c.earth_rate_rad_s = site.earth_rate;
  c.gravity_m_s2 = site.g;
  c.triads = site.triads;
  c.fit_drift = fit_drift;
  c.fit_g_sensitivity = fit_g;
  c.noise_model = site.noise;
  c.detect_disturbance = detect;
  c.window_s = window_s;
  c.threshold_sigma = threshold;
  c.exclude_disturbed = exclude;
  return c;
}

/// Mid-interval times -> each sample's interval (the spacing to its neighbour).
double interval_at(const double* t, py::ssize_t n, py::ssize_t i) {
  if (n < 2) return 1.0;
  return i + 1 < n ? t[i + 1] - t[i] : t[i] - t[i - 1];
}

void check_times(const double* t, py::ssize_t n) {
  for (py::ssize_t i = 0; i < n; ++i) {
    if (!std::isfinite(t[i])) throw Error("t_s[" + std::to_string(i) + "] is not finite");
    if (i > 0 && !(t[i] > t[i - 1]))
      throw Error("t_s must increase strictly (t_s[" + std::to_string(i) + "] = " + std::to_string(t[i]) + ")");
  }
}

py::dict solve_arrays(const DoubleArray& t_s, const DoubleArray& rate_rad_s, std::optional<DoubleArray> position,
                      std::optional<DoubleArray> table_angle_deg, std::optional<Scenario> scenario,
                      std::optional<double> latitude_deg, double height_m, std::optional<std::string> schedule,
                      std::optional<std::vector<std::string>> triads, std::optional<std::string> table_mount,
                      bool carousel, bool fit_drift, bool fit_g, bool detect, double window_s, double threshold,
                      bool exclude) {
  // forcecast views flatten nothing, but a 2-D array's buffer would be read as one long channel.
  auto one_dim = [](const DoubleArray& a, const char* keyword) {
    if (a.ndim() != 1) {
      std::string shape;
      for (py::ssize_t k = 0; k < a.ndim(); ++k) shape += (k ? ", " : "") + std::to_string(a.shape(k));
      throw Error(fmt::format("{}: expected a 1-D array (one value per sample), got shape ({})", keyword, shape));
    }
  };
  one_dim(t_s, "t_s");
  one_dim(rate_rad_s, "rate_rad_s");
  if (position) one_dim(*position, "position");
  if (table_angle_deg) one_dim(*table_angle_deg, "table_angle_deg");
  const py::ssize_t n = t_s.shape(0);
  if (rate_rad_s.shape(0) != n) throw Error("rate_rad_s must have as many samples as t_s");
  if (position && position->shape(0) != n) throw Error("position must have as many samples as t_s");
  if (table_angle_deg && table_angle_deg->shape(0) != n)
    throw Error("table_angle_deg must have as many samples as t_s");
  if (!position && !table_angle_deg) throw Error("give position (1-based index per sample) or table_angle_deg");
  const Site site = make_site(scenario, latitude_deg, height_m, schedule, triads);
  SingleAxisConfig c = single_axis_config(site, fit_drift, fit_g, detect, window_s, threshold, exclude);
  if (table_angle_deg) {
    c.table_mount = parse_triad(table_mount.value_or("+N +E +D"));
    c.carousel = carousel;
  } else if (c.triads.empty()) {
    throw Error(
        "give the schedule: schedule='four-position'|'two-position'|'eight-position', triads=[...] or a scenario");
  }
  const double* t = t_s.data();
  const double* w = rate_rad_s.data();
  const double* p = position ? position->data() : nullptr;
  const double* a = table_angle_deg ? table_angle_deg->data() : nullptr;
  check_times(t, n);
  AzimuthSolution sol;
  {
    py::gil_scoped_release release;
    SingleAxisSolver solver(c, "<arrays>");
    LogSample s;
    for (py::ssize_t i = 0; i < n; ++i) {
      s.t_s = s.t_mid_s = t[i];
      s.dt_s = interval_at(t, n, i);
      s.gyro_rad_s = {w[i], 0, 0};
      if (p) s.position = p[i];
      if (a) s.table_angle_rad = a[i] * u::deg;
      s.line = static_cast<long>(i + 1);
      solver.add(s);
    }
    sol = solver.finish(static_cast<long>(n), static_cast<long>(n));
  }
  return solution_dict(sol);
}

using Matrix3 = py::array_t<double, py::array::c_style | py::array::forcecast>;

// The strapdown noise and detection settings that the file and array paths share (unset at 0, so
// that a scenario's [log] values apply).
void set_noise_and_detection(SolveRequest& q, double vrw, double gbs, double abs_, bool tilt_rate, bool detect,
                             double window_s, double threshold, bool exclude) {
  LogSettings& s = q.settings;
  if (vrw != 0) s.vrw_m_s_sqrt_h = vrw;
  if (gbs != 0) s.gyro_bias_sigma_dph = gbs;
  if (abs_ != 0) s.accel_bias_sigma_ug = abs_;
  q.compensate_tilt_rate = tilt_rate;
  q.detect_disturbance = detect;
  q.window_s = window_s;
  q.threshold_sigma = threshold;
  q.exclude_disturbed = exclude;
}

// Arrays go through the library's one entry point (solve_request.hpp) as a file would: an
// in-memory column source (io/column_source.hpp open_arrays) read by the same LogReader, checks and
// solvers, every strapdown method included.
py::dict solve_strapdown_arrays(const DoubleArray& t_s, const Matrix3& gyro, const Matrix3& accel,
                                std::optional<Scenario> scenario, std::optional<double> latitude_deg, double height_m,
                                const std::string& axes, bool tilt_rate, double vrw, double gbs, double abs_,
                                bool detect, double window_s, double threshold, bool exclude, const std::string& method,
                                double arw_dpsh, const std::string& imu_grade, double heading_interval_s,
                                std::optional<double> target_sigma_arcsec) {
  const py::ssize_t n = t_s.shape(0);
  if (gyro.ndim() != 2 || gyro.shape(0) != n || gyro.shape(1) != 3)
    throw Error("gyro_rad_s must have shape (len(t_s), 3)");
  if (accel.ndim() != 2 || accel.shape(0) != n || accel.shape(1) != 3)
    throw Error("accel_m_s2 must have shape (len(t_s), 3)");
  // Column-major copies for the source: six columns beside the time (the arrays are row-major).
  std::vector<std::vector<double>> cols(6, std::vector<double>(static_cast<std::size_t>(n)));
  const double* g = gyro.data();
  const double* f = accel.data();
  for (py::ssize_t i = 0; i < n; ++i)
    for (int k = 0; k < 3; ++k) {
      cols[k][static_cast<std::size_t>(i)] = g[3 * i + k];
      cols[3 + k][static_cast<std::size_t>(i)] = f[3 * i + k];
    }
  const double* t = t_s.data();
  SolveRequest q;
  q.log = "<arrays>";
  q.source = [&]() {
    std::vector<std::span<const double>> data{std::span<const double>(t, static_cast<std::size_t>(n))};
    for (const auto& c : cols) data.emplace_back(c);
    return open_arrays("<arrays>", {"time_s", "gx", "gy", "gz", "ax", "ay", "az"}, std::move(data));
  };
  q.scenario_data = std::move(scenario);
  q.latitude_deg = latitude_deg;
  q.height_m = height_m;
  LogSettings& s = q.settings;
  s.strapdown = true;
  s.time_column = "time_s";
  s.gyro_columns = {"gx", "gy", "gz"};
  s.accel_columns = {"ax", "ay", "az"};
  s.gyro_unit = "rad/s";
  s.accel_unit = "m/s^2";
  if (axes != "RFU") s.axes = axes;
  set_noise_and_detection(q, vrw, gbs, abs_, tilt_rate, detect, window_s, threshold, exclude);
  if (arw_dpsh != 0) {
    q.gyro_noise = white_gauss_markov_rrw_model(arw_dpsh * u::deg_per_sqrt_h, 0, 0, 0);
    q.gyro_noise_source = "arguments";
  }
  q.method = method;
  q.method_given = true;
  q.imu_grade = imu_grade;
  q.heading_interval_s = heading_interval_s;
  q.target_sigma_arcsec = target_sigma_arcsec;
  SolveOutcome out;
  {
    py::gil_scoped_release release;
    out = solve_log(q);
  }
  return strapdown_solution_dict(out.solution, out.heading);
}

/// A log file through the library's one entry point (solve_request.hpp), as `meridian solve`.
py::dict solve_file(const std::string& path, std::optional<Scenario> scenario, std::optional<double> latitude_deg,
                    double height_m, std::optional<std::string> schedule,
                    std::optional<std::vector<std::string>> triads, bool strapdown,
                    std::optional<std::string> time_column, std::optional<double> sample_rate_hz,
                    std::optional<std::vector<std::string>> gyro_columns, std::optional<std::string> gyro_unit,
                    std::optional<std::vector<std::string>> accel_columns, std::optional<std::string> accel_unit,
                    const std::string& position_column, std::optional<std::string> table_angle_column,
                    const std::string& table_angle_unit, const std::string& table_mount, bool carousel,
                    const std::string& axes, bool fit_drift, bool fit_g, bool tilt_rate, double vrw, double gbs,
                    double abs_, bool detect, double window_s, double threshold, bool exclude, double max_gap_factor) {
  SolveRequest q;
  q.log = path;
  q.scenario_data = std::move(scenario);
  q.latitude_deg = latitude_deg;
  q.height_m = height_m;
  q.schedule = schedule.value_or("");
  if (triads) q.triads = *triads;
  LogSettings& s = q.settings;
  if (strapdown) s.strapdown = true;
  s.time_column = time_column;
  s.sample_rate_hz = sample_rate_hz;
  if (gyro_columns) s.gyro_columns = *gyro_columns;
  s.gyro_unit = gyro_unit;
  if (accel_columns) s.accel_columns = *accel_columns;
  s.accel_unit = accel_unit;
  // Settings at their defaults stay unset, so that a scenario's [log] values apply.
  auto set = [](auto& field, const auto& value, const auto& default_value) {
    if (value != default_value) field = value;
  };
  set(s.position_column, position_column, "position");
  s.table_angle_column = table_angle_column;
  set(s.table_angle_unit, table_angle_unit, "deg");
  set(s.table_mount, table_mount, "+N +E +D");
  set(s.axes, axes, "RFU");
  set(s.max_gap_factor, max_gap_factor, 1.5);
  set_noise_and_detection(q, vrw, gbs, abs_, tilt_rate, detect, window_s, threshold, exclude);
  q.carousel = carousel;
  q.fit_drift = fit_drift;
  q.fit_g_sensitivity = fit_g;
  SolveOutcome out;
  {
    py::gil_scoped_release release;
    out = solve_log(q);
  }
  return solution_dict(out.solution);
}

}  // namespace

void bind_solve(py::module_& m) {
  m.def("_solve_arrays", &solve_arrays, py::arg("t_s"), py::arg("rate_rad_s"), py::arg("position"),
        py::arg("table_angle_deg"), py::arg("scenario"), py::arg("latitude_deg"), py::arg("height_m"),
        py::arg("schedule"), py::arg("triads"), py::arg("table_mount"), py::arg("carousel"), py::arg("fit_drift"),
        py::arg("fit_g_sensitivity"), py::arg("detect_disturbance"), py::arg("window_s"), py::arg("threshold_sigma"),
        py::arg("exclude_disturbed"));
  m.def("_solve_strapdown_arrays", &solve_strapdown_arrays, py::arg("t_s"), py::arg("gyro_rad_s"),
        py::arg("accel_m_s2"), py::arg("scenario"), py::arg("latitude_deg"), py::arg("height_m"), py::arg("axes"),
        py::arg("compensate_tilt_rate"), py::arg("vrw_m_s_sqrt_h"), py::arg("gyro_bias_sigma_dph"),
        py::arg("accel_bias_sigma_ug"), py::arg("detect_disturbance"), py::arg("window_s"), py::arg("threshold_sigma"),
        py::arg("exclude_disturbed"), py::arg("method"), py::arg("arw_dpsh"), py::arg("imu_grade"),
        py::arg("heading_interval_s"), py::arg("target_sigma_arcsec"));
  m.def("_solve_file", &solve_file, py::arg("path"), py::arg("scenario"), py::arg("latitude_deg"), py::arg("height_m"),
        py::arg("schedule"), py::arg("triads"), py::arg("strapdown"), py::arg("time_column"), py::arg("sample_rate_hz"),
        py::arg("gyro_columns"), py::arg("gyro_unit"), py::arg("accel_columns"), py::arg("accel_unit"),
        py::arg("position_column"), py::arg("table_angle_column"), py::arg("table_angle_unit"), py::arg("table_mount"),
        py::arg("carousel"), py::arg("axes"), py::arg("fit_drift"), py::arg("fit_g_sensitivity"),
        py::arg("compensate_tilt_rate"), py::arg("vrw_m_s_sqrt_h"), py::arg("gyro_bias_sigma_dph"),
        py::arg("accel_bias_sigma_ug"), py::arg("detect_disturbance"), py::arg("window_s"), py::arg("threshold_sigma"),
        py::arg("exclude_disturbed"), py::arg("max_gap_factor"));
  m.def(
      "_simulate_imu_log",
      [](const std::string& path, double lat_deg, double heading_deg, double pitch_deg, double roll_deg,
         double duration_s, double rate_hz, double arw_dpsh, const std::string& axes, unsigned long long seed) {
        ImuSimConfig c;
        c.latitude_rad = lat_deg * u::deg;
        c.gravity_m_s2 = normal_gravity(c.latitude_rad, 0.0);
        c.heading_rad = heading_deg * u::deg;
        c.pitch_rad = pitch_deg * u::deg;
        c.roll_rad = roll_deg * u::deg;
        c.duration_s = duration_s;
        c.sample_rate_hz = rate_hz;
        c.arw_rad_sqrt_s = arw_dpsh * u::deg_per_sqrt_h;
        c.axes = axes;
        c.seed = seed;
        py::gil_scoped_release release;
        simulate_imu_log(c, path);
      },
      py::arg("path"), py::arg("latitude_deg"), py::arg("heading_deg"), py::arg("pitch_deg"), py::arg("roll_deg"),
      py::arg("duration_s"), py::arg("sample_rate_hz"), py::arg("arw_dpsh"), py::arg("axes"), py::arg("seed"));
}

}  // namespace meridian::python
