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
#include "meridian/model/scenario.hpp"
#include "meridian/model/schedule.hpp"
#include "meridian/solve/solve.hpp"
#include "meridian/solve/solve_request.hpp"
#include "meridian/solve/strapdown.hpp"
#include "meridian/io/column_source.hpp"
#include "meridian/solve/solve_request.hpp"

namespace meridian::python {

namespace {

namespace u = units;

// A DeprecationWarning for an attribute that was renamed (an error, should warnings be errors).
void warn_renamed(const char* old_name, const char* new_name) {
  const std::string text = fmt::format("SolveRequest.{} is now {}", old_name, new_name);
  if (PyErr_WarnEx(PyExc_DeprecationWarning, text.c_str(), 1) != 0) throw py::error_already_set();
}

constexpr double kArcsec = units::arcsec;

py::dict solution_dict(const AzimuthSolution& s) {
  py::dict d;
  auto o = [](const std::optional<double>& v, double scale) {
    return v ? py::object(py::float_(*v / scale)) : py::object(py::none());
  };
  d["method"] = s.method;
  d["azimuth_deg"] = s.azimuth_rad / u::deg;
  d["azimuth_arcsec"] = s.azimuth_rad / kArcsec;
  d["sigma_arcsec"] = total_sigma(s) / kArcsec;
  d["sigma_residual_arcsec"] = s.sigma_residual_rad / kArcsec;
  d["sigma_model_arcsec"] = o(s.sigma_model_rad, kArcsec);
  d["sigma_bias_arcsec"] = o(s.sigma_bias_rad, kArcsec);
  d["crb_sigma_arcsec"] = o(s.crb_rad, kArcsec);
  d["report_difference_azimuth_arcsec"] = o(s.report_difference_azimuth_rad, kArcsec);
  d["report_difference_sigma_arcsec"] = o(s.report_difference_sigma_rad, kArcsec);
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

}  // namespace

// The solution and, for strapdown, the heading history.
py::dict outcome_dict(const SolveOutcome& out) {
  py::dict d = solution_dict(out.solution);
  if (!out.solution.method_reason.empty() || out.heading) d["method_reason"] = out.solution.method_reason;
  if (!out.solution.sigma_basis.empty() || out.heading) d["sigma_basis"] = out.solution.sigma_basis;
  if (out.heading) {
    const HeadingHistory& h = *out.heading;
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

SolveOutcome solve_released(const SolveRequest& q) {
  py::gil_scoped_release release;
  return solve_log(q);
}

using Matrix = py::array_t<double, py::array::c_style | py::array::forcecast>;

std::string shape_of(const Matrix& a) {
  std::string shape;
  for (py::ssize_t k = 0; k < a.ndim(); ++k) shape += (k ? ", " : "") + std::to_string(a.shape(k));
  return "(" + shape + (a.ndim() == 1 ? ",)" : ")");
}

// Arrays go through the library's one entry point (solve_request.hpp) as a file would: an
// in-memory column source (io/column_source.hpp open_arrays) read by the same LogReader, checks and
// solvers. `channels` are (keyword, array, width): a width-1 array is one column, a width-3 array
// (N, 3) three; the request's settings name the columns.
struct Channel {
  const char* keyword;
  std::optional<Matrix> data;
  int width;
  std::vector<std::string> names;
};

py::dict solve_columns(const Matrix& t_s, std::vector<Channel> channels, SolveRequest q) {
  if (t_s.ndim() != 1)
    throw Error::about("t_s", "t_s: expected a 1-D array of sample times, got shape " + shape_of(t_s));
  const auto n = static_cast<std::size_t>(t_s.shape(0));
  std::vector<std::string> names{"time_s"};
  std::vector<std::vector<double>> cols;
  for (const Channel& c : channels) {
    if (!c.data) continue;
    const Matrix& a = *c.data;
    std::string wrong;
    if (c.width == 1 && a.ndim() != 1)
      wrong = fmt::format("expected a 1-D array (one value per sample), got shape {}", shape_of(a));
    else if (c.width == 1 && std::size_t(a.shape(0)) != n)
      wrong = fmt::format("expected as many values as t_s ({}), got {}", n, a.shape(0));
    else if (c.width > 1 && (a.ndim() != 2 || std::size_t(a.shape(0)) != n || a.shape(1) != c.width))
      wrong = fmt::format("expected shape ({}, {}): one row per sample of t_s, got {}", n, c.width, shape_of(a));
    if (!wrong.empty()) throw Error::about(c.keyword, std::string(c.keyword) + ": " + wrong);
    const double* v = a.data();
    for (int k = 0; k < c.width; ++k) {  // column-major copies (the arrays are row-major)
      std::vector<double> col(n);
      for (std::size_t i = 0; i < n; ++i) col[i] = v[c.width * i + k];
      cols.push_back(std::move(col));
      names.push_back(c.names[k]);
    }
  }
  const double* t = t_s.data();
  q.log = "<arrays>";
  q.source = [&]() {
    std::vector<std::span<const double>> data{std::span<const double>(t, n)};
    for (const auto& c : cols) data.emplace_back(c);
    return open_arrays("<arrays>", names, std::move(data));
  };
  q.settings.time_column = "time_s";
  return outcome_dict(solve_released(q));
}

}  // namespace

void bind_solve(py::module_& m) {
  // The library's request (solve_request.hpp), field for field: python/meridian/_api.py maps the
  // keyword arguments onto it, so that Python and `meridian solve` read a log the same way.
  py::class_<LogSettings>(m, "LogSettings")
      .def(py::init<>())
      .def_readwrite("time_column", &LogSettings::time_column)
      .def_readwrite("time_unit", &LogSettings::time_unit)
      .def_readwrite("sample_rate_hz", &LogSettings::sample_rate_hz)
      .def_readwrite("format", &LogSettings::format)
      .def_readwrite("from_s", &LogSettings::from_s)
      .def_readwrite("to_s", &LogSettings::to_s)
      .def_readwrite("gyro_columns", &LogSettings::gyro_columns)
      .def_readwrite("accel_columns", &LogSettings::accel_columns)
      .def_readwrite("gyro_unit", &LogSettings::gyro_unit)
      .def_readwrite("accel_unit", &LogSettings::accel_unit)
      .def_readwrite("position_column", &LogSettings::position_column)
      .def_readwrite("table_angle_column", &LogSettings::table_angle_column)
      .def_readwrite("table_angle_unit", &LogSettings::table_angle_unit)
      .def_readwrite("table_mount", &LogSettings::table_mount)
      .def_readwrite("max_gap_factor", &LogSettings::max_gap_factor)
      .def_readwrite("window_s", &LogSettings::window_s)
      .def_readwrite("strapdown", &LogSettings::strapdown)
      .def_readwrite("axes", &LogSettings::axes)
      .def_readwrite("vrw_m_s_sqrt_h", &LogSettings::vrw_m_s_sqrt_h)
      .def_readwrite("gyro_bias_sigma_dph", &LogSettings::gyro_bias_sigma_dph)
      .def_readwrite("accel_bias_sigma_ug", &LogSettings::accel_bias_sigma_ug);
  py::class_<SolveRequest>(m, "SolveRequest")
      .def(py::init<>())
      .def_readwrite("log", &SolveRequest::log)
      .def_readwrite("scenario", &SolveRequest::scenario_data)
      .def_readwrite("schedule", &SolveRequest::schedule)
      .def_readwrite("triads", &SolveRequest::triads)
      .def_readwrite("latitude_deg", &SolveRequest::latitude_deg)
      .def_readwrite("longitude_deg", &SolveRequest::longitude_deg)
      .def_readwrite("height_m", &SolveRequest::height_m)
      .def_readwrite("settings", &SolveRequest::settings)
      .def_readwrite("carousel", &SolveRequest::carousel)
      .def_readwrite("fit_drift", &SolveRequest::fit_drift)
      .def_readwrite("fit_g_sensitivity", &SolveRequest::fit_g_sensitivity)
      .def_readwrite("compensate_tilt_rate", &SolveRequest::compensate_tilt_rate)
      .def_readwrite("detect_disturbance", &SolveRequest::detect_disturbance)
      .def_readwrite("window_s", &SolveRequest::window_s)
      .def_readwrite("threshold_sigma", &SolveRequest::threshold_sigma)
      .def_readwrite("exclude_disturbed", &SolveRequest::exclude_disturbed)
      .def_readwrite("method", &SolveRequest::method)
      .def_readwrite("method_given", &SolveRequest::method_given)
      .def_readwrite("imu_grade", &SolveRequest::imu_grade)
      .def_readwrite("target_sigma_arcsec", &SolveRequest::target_sigma_arcsec)
      .def_readwrite("heading_interval_s", &SolveRequest::heading_interval_s)
      .def_readwrite("arw_dpsh", &SolveRequest::arw_dpsh)
      .def_readwrite("gm_sigma_dph", &SolveRequest::gm_sigma_dph)
      .def_readwrite("gm_tau_s", &SolveRequest::gm_tau_s)
      .def_readwrite("rrw_dph_per_sqrt_h", &SolveRequest::rrw_dph_per_sqrt_h)
      // The earlier name, forwarding to rrw_dph_per_sqrt_h (the name of the noise files, allan's fit
      // and simulate_imu), so that scripts written for it keep working.
      .def_property(
          "rrw_dph_sqrt_h",
          [](const SolveRequest& q) {
            warn_renamed("rrw_dph_sqrt_h", "rrw_dph_per_sqrt_h");
            return q.rrw_dph_per_sqrt_h;
          },
          [](SolveRequest& q, double v) {
            warn_renamed("rrw_dph_sqrt_h", "rrw_dph_per_sqrt_h");
            q.rrw_dph_per_sqrt_h = v;
          })
      .def_readwrite("gyro_noise_source", &SolveRequest::gyro_noise_source);
  m.def(
      "_solve_request", [](const SolveRequest& q) { return outcome_dict(solve_released(q)); }, py::arg("request"));
  m.def(
      "_solve_single_axis_arrays",
      [](const Matrix& t_s, const Matrix& rate, std::optional<Matrix> position, std::optional<Matrix> table_angle_deg,
         SolveRequest q) {
        if (!position && !table_angle_deg)
          throw Error::about("position", "give position (1-based index per sample) or table_angle_deg");
        LogSettings& s = q.settings;
        s.gyro_columns = {"rate_rad_s"};
        s.gyro_unit = "rad/s";
        if (table_angle_deg) {
          s.table_angle_column = "table_angle_deg";
          s.table_angle_unit = "deg";
        } else {
          s.position_column = "position";
        }
        return solve_columns(t_s,
                             {{"rate_rad_s", rate, 1, {"rate_rad_s"}},
                              {"position", std::move(position), 1, {"position"}},
                              {"table_angle_deg", std::move(table_angle_deg), 1, {"table_angle_deg"}}},
                             std::move(q));
      },
      py::arg("t_s"), py::arg("rate_rad_s"), py::arg("position"), py::arg("table_angle_deg"), py::arg("request"));
  m.def(
      "_solve_strapdown_arrays",
      [](const Matrix& t_s, const Matrix& gyro, const Matrix& accel, SolveRequest q) {
        LogSettings& s = q.settings;
        s.strapdown = true;
        s.gyro_columns = {"gx", "gy", "gz"};
        s.accel_columns = {"ax", "ay", "az"};
        s.gyro_unit = "rad/s";
        s.accel_unit = "m/s^2";
        return solve_columns(
            t_s, {{"gyro_rad_s", gyro, 3, {"gx", "gy", "gz"}}, {"accel_m_s2", accel, 3, {"ax", "ay", "az"}}},
            std::move(q));
      },
      py::arg("t_s"), py::arg("gyro_rad_s"), py::arg("accel_m_s2"), py::arg("request"));
}

}  // namespace meridian::python
