// A solve request to a solution (solve_request.hpp; docs/solve.md): settings, site, columns, units,
// then one pass of the log through the single-axis or strapdown solver.
#include "meridian/solve/solve_request.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>

#include "meridian/core/error.hpp"
#include "meridian/core/units.hpp"
#include "meridian/io/text_list.hpp"
#include "meridian/model/earth.hpp"
#include "meridian/solve/strapdown.hpp"
#include "meridian/model/imu_grade.hpp"
#include "solve/detail/request_detail.hpp"

namespace meridian::inline solve {

namespace u = units;

void merge_log_settings(LogSettings& s, const LogSettings& f) {
  auto take = [](auto& dst, const auto& src) {
    if (!dst && src) dst = src;
  };
  auto take_list = [](std::vector<std::string>& dst, const std::vector<std::string>& src) {
    if (dst.empty()) dst = src;
  };
  take(s.time_column, f.time_column);
  take(s.sample_rate_hz, f.sample_rate_hz);
  take_list(s.gyro_columns, f.gyro_columns);
  take_list(s.accel_columns, f.accel_columns);
  take_list(s.comment_prefixes, f.comment_prefixes);
  take_list(s.column_names, f.column_names);
  take_list(s.columns, f.columns);
  take_list(s.units, f.units);
  take(s.format, f.format);
  take(s.binary_layout, f.binary_layout);
  take(s.time_unit, f.time_unit);
  take(s.no_header, f.no_header);
  take(s.window_s, f.window_s);
  take(s.gyro_unit, f.gyro_unit);
  take(s.accel_unit, f.accel_unit);
  take(s.gyro_scale_rad, f.gyro_scale_rad);
  take(s.accel_scale_m_s, f.accel_scale_m_s);
  take(s.position_column, f.position_column);
  take(s.table_angle_column, f.table_angle_column);
  take(s.table_angle_unit, f.table_angle_unit);
  take(s.table_mount, f.table_mount);
  take(s.tilt_north_column, f.tilt_north_column);
  take(s.tilt_east_column, f.tilt_east_column);
  take(s.tilt_unit, f.tilt_unit);
  take(s.tilt_rate, f.tilt_rate);
  take(s.skip_lines, f.skip_lines);
  take(s.delimiter, f.delimiter);
  take(s.from_s, f.from_s);
  take(s.to_s, f.to_s);
  take(s.max_gap_factor, f.max_gap_factor);
  take(s.strapdown, f.strapdown);
  take(s.axes, f.axes);
  take(s.vrw_m_s_sqrt_h, f.vrw_m_s_sqrt_h);
  take(s.gyro_bias_sigma_dph, f.gyro_bias_sigma_dph);
  take(s.accel_bias_sigma_ug, f.accel_bias_sigma_ug);
}

namespace {

// Everything the solvers share, resolved from the request and the scenario.
struct Resolved {
  explicit Resolved(const SolveRequest& q) : req(q), s(q.settings) {}
  const SolveRequest& req;
  bool open_log = true;  // false: the configuration only (online_solver_for); the log is not read
  LogSettings s;
  std::optional<Scenario> scenario;
  LogFormat table;
  LogColumns columns;
  // The log opened once to look at its header (column names), for the strapdown and time-column
  // defaults; the solver's reader opens it again (standard input: the same shared reader).
  std::unique_ptr<ColumnSource> header_peek;
  const ColumnSource& header() {
    if (!header_peek) header_peek = req.source ? req.source() : meridian::open_log(req.log, table);
    return *header_peek;
  }
  double lat = 0, g = 0, earth_rate = u::earth_rate;
  std::optional<double> lon;
  std::vector<Triad> triads;
  std::string schedule_text;
  std::optional<NoiseModel> noise;
  SolveOutcome out;
};

LogFormat table_options(const LogSettings& s) { return log_format(s); }

// `columns` (sensor columns; each a gyro or an accelerometer by its unit) into gyro_columns and
// accel_columns.
void split_sensor_columns(LogSettings& s, const std::string& log) {
  if (s.columns.empty()) return;
  if (!s.gyro_columns.empty() || !s.accel_columns.empty())
    throw Error::about("columns", "give the sensor columns either as columns or as gyro_column/accel_column, not both",
                       {"gyro_column", "accel_column"});
  for (const std::string& c : split_comma_list(s.columns)) {
    const std::string unit = unit_setting(s.units, c).value_or(unit_from_name(c));
    const std::string_view sensor = sensor_of_unit(unit);
    if (sensor.empty())
      throw Error::about(
          "columns",
          fmt::format("{}: columns: cannot tell whether '{}' is a gyro or an accelerometer channel; give its "
                      "unit (unit {}=deg/h, ...) or use gyro_column/accel_column",
                      log, c, c),
          {"gyro_column", "accel_column"});
    (sensor == "gyro" ? s.gyro_columns : s.accel_columns).push_back(c);
  }
}

void resolve_site(Resolved& r) {
  const SolveRequest& q = r.req;
  if (r.scenario) {
    const Scenario& sc = *r.scenario;
    if (sc.earth.xp_rad != 0.0 || sc.earth.yp_rad != 0.0)
      r.out.scenario_polar_motion = PolarMotion{sc.earth.xp_rad, sc.earth.yp_rad};
    if (!sc.noise.empty()) r.noise = sc.noise;
    r.lat = sc.site.latitude_used_rad;
    r.lon = sc.site.longitude_rad;
    r.g = sc.site.gravity_m_s2;
    r.earth_rate = sc.earth.rate_rad_s;
    r.triads = sc.schedule.positions;
    r.schedule_text =
        fmt::format("schedule from {} ({}, {} positions)", sc.source, sc.schedule.preset, r.triads.size());
  }
  if (q.latitude_deg) r.lat = *q.latitude_deg * u::deg;
  if (q.longitude_deg) r.lon = *q.longitude_deg * u::deg;
  if (!r.scenario && !q.latitude_deg)
    throw Error::about("latitude_deg", "give the site latitude (latitude_deg) or a scenario file");
  if (!(std::abs(r.lat) < kMaxLatitudeDeg * u::deg))
    throw Error::about("latitude_deg",
                       fmt::format("latitude_deg {}: |latitude| must be < {}", r.lat / u::deg, kMaxLatitudeDeg));
  if (!r.scenario || q.latitude_deg) r.g = normal_gravity(r.lat, q.height_m);
  r.out.latitude_rad = r.lat;
  r.out.longitude_rad = r.lon;
}

void resolve_noise(Resolved& r) {
  const SolveRequest& q = r.req;
  std::optional<NoiseModel> gyro_noise = q.gyro_noise;  // as given, else from the figures in everyday units
  if (!gyro_noise) {
    const std::pair<const char*, double> figures[] = {{"arw_dpsh", q.arw_dpsh},
                                                      {"gm_sigma_dph", q.gm_sigma_dph},
                                                      {"gm_tau_s", q.gm_tau_s},
                                                      {"rrw_dph_per_sqrt_h", q.rrw_dph_per_sqrt_h}};
    for (const auto& [key, v] : figures)
      if (!(v >= 0.0) || !std::isfinite(v))
        throw Error::about(key, fmt::format("{} {:g}: expected a finite value >= 0", key, v));
    gyro_noise = white_gauss_markov_rrw_model(q.arw_dpsh * u::deg_per_sqrt_h, q.gm_sigma_dph * u::deg_per_h, q.gm_tau_s,
                                              q.rrw_dph_per_sqrt_h * u::deg_per_h_sqrt_h);
  }
  const bool given = gyro_noise && !gyro_noise->empty();
  if (r.noise && given)
    throw Error::about("gyro_noise",
                       fmt::format("{} has a [gyro.noise] model and gyro_noise was given too: use one or the other",
                                   r.scenario->source));
  if (given) r.noise = gyro_noise;
  r.out.noise_source = (r.scenario && !r.scenario->noise.empty())      ? r.scenario->source + " [gyro.noise]"
                       : (given || r.s.vrw_m_s_sqrt_h.value_or(0) > 0) ? q.gyro_noise_source
                                                                       : "";
  // An IMU grade is a noise model like the explicit figures; what is given explicitly wins.
  if (!q.imu_grade.empty()) {
    if (!r.s.strapdown.value_or(false))
      throw Error::about("imu_grade", "imu_grade applies to strapdown only", {"strapdown"});
    const ImuGrade& gr = imu_grade(q.imu_grade);
    if (!r.noise)
      r.noise = white_gauss_markov_rrw_model(gr.arw_dpsh * u::deg_per_sqrt_h, gr.gyro_gm_sigma_dph() * u::deg_per_h,
                                             gr.gm_tau_s, 0.0);
    if (!r.s.vrw_m_s_sqrt_h) r.s.vrw_m_s_sqrt_h = gr.vrw_m_s_sqrt_h;
    if (!r.s.gyro_bias_sigma_dph) r.s.gyro_bias_sigma_dph = gr.gyro_bias_repeatability_dph;
    if (!r.s.accel_bias_sigma_ug) r.s.accel_bias_sigma_ug = gr.accel_bias_repeatability_ug;
    r.out.noise_source = "IMU grade " + gr.name + (given ? " (gyro noise as given)" : "");
  }
  const double sbg = r.s.gyro_bias_sigma_dph.value_or(0), sba = r.s.accel_bias_sigma_ug.value_or(0);
  if (!r.s.strapdown.value_or(false) && r.req.method_given)
    throw Error::about("method", "method applies to strapdown only", {"strapdown"});
  if (!r.s.strapdown.value_or(false) && (sbg != 0 || sba != 0))
    throw Error::about("gyro_bias_sigma_dph",
                       "gyro_bias_sigma_dph and accel_bias_sigma_ug apply to strapdown only (single-axis schedules "
                       "estimate the gyro bias)",
                       {"accel_bias_sigma_ug", "strapdown"});
  // Plausible ranges (docs/reliability.md): the worst MEMS parts are near 1 deg/sqrt(h) and 1 m/s/sqrt(h); far
  // beyond them the Kalman covariances overflow and the result is not a number.
  auto in_range = [](std::string_view key, double v, double hi, std::string_view unit) {
    if (!(v >= 0.0 && v <= hi))
      throw Error::about(std::string(key),
                         fmt::format("{}: expected a 1-sigma value in [0, {:g}] {}, got {:g}", key, hi, unit, v));
  };
  if (given) in_range("arw_dpsh", gyro_noise->arw_rad_sqrt_s / u::deg_per_sqrt_h, 100.0, "deg/sqrt(h)");
  in_range("vrw_m_s_sqrt_h", r.s.vrw_m_s_sqrt_h.value_or(0), 100.0, "m/s/sqrt(h)");
  in_range("gyro_bias_sigma_dph", sbg, 1e4, "deg/h");
  in_range("accel_bias_sigma_ug", sba, 1e5, "micro-g");
}

// The time column: as given ("none" = a fixed rate), else time_s or t_s if the log has one.
// A log with the strapdown record's increment columns (dtheta_{x,y,z}_rad, dv_{x,y,z}_m_s: what
// simulate_imu writes and the strapdown solver reads by default) is solved as strapdown unless
// strapdown was set either way or sensor columns were named.
void detect_strapdown(Resolved& r) {
  if (r.s.strapdown || !r.open_log || !r.s.gyro_columns.empty() || !r.s.accel_columns.empty()) return;
  for (const char* n : {"dtheta_x_rad", "dtheta_y_rad", "dtheta_z_rad", "dv_x_m_s", "dv_y_m_s", "dv_z_m_s"})
    if (!r.header().has_column(n)) return;
  r.s.strapdown = true;
}

void resolve_time(Resolved& r) {
  r.columns.max_gap_factor = r.s.max_gap_factor.value_or(1.5);
  if (r.s.from_s) r.columns.from_s = *r.s.from_s;
  if (r.s.to_s) r.columns.to_s = *r.s.to_s;
  if (r.s.sample_rate_hz) r.columns.sample_rate_hz = *r.s.sample_rate_hz;
  if (r.s.time_column) {
    r.columns.time = *r.s.time_column == "none" ? std::string() : *r.s.time_column;
    if (r.s.time_unit) r.columns.time_unit = *r.s.time_unit;
    return;
  }
  if (r.s.time_unit) r.columns.time_unit = *r.s.time_unit;
  if (!r.open_log) return;
  for (const char* n : {"time_s", "t_s", "time"})
    if (r.header().has_column(n)) {
      r.columns.time = n;
      return;
    }
}

ChannelUnit channel_unit(const Resolved& r, const std::string& column, bool accel) {
  const auto& role = accel ? r.s.accel_unit : r.s.gyro_unit;
  const auto given = role ? role : unit_setting(r.s.units, column);
  const std::string name = given ? *given : unit_from_column_name(column, accel);
  if (name.empty())
    throw Error::about(accel ? "accel_unit" : "gyro_unit",
                       fmt::format("{}: cannot tell the {} unit from column '{}'; give {}", r.req.log,
                                   accel ? "accelerometer" : "gyro", column, accel ? "accel_unit" : "gyro_unit"));
  return accel ? parse_accel_unit(name, r.s.accel_scale_m_s.value_or(0))
               : parse_gyro_unit(name, r.s.gyro_scale_rad.value_or(0));
}

std::unique_ptr<LogReader> open_reader(Resolved& r) {
  if (!r.open_log) return nullptr;
  return r.req.source ? std::make_unique<LogReader>(r.req.source(), r.columns)
                      : std::make_unique<LogReader>(r.req.log, r.table, r.columns);
}

// Strapdown: the columns, the configuration and the method's options.
void setup_strapdown(Resolved& r, detail::PreparedSolve& p) {
  LogColumns& c = r.columns;
  c.gyro = r.s.gyro_columns.empty() ? std::vector<std::string>{"dtheta_x_rad", "dtheta_y_rad", "dtheta_z_rad"}
                                    : split_comma_list(r.s.gyro_columns);
  c.accel = r.s.accel_columns.empty() ? std::vector<std::string>{"dv_x_m_s", "dv_y_m_s", "dv_z_m_s"}
                                      : split_comma_list(r.s.accel_columns);
  c.gyro_unit = channel_unit(r, c.gyro.at(0), false);
  c.accel_unit = channel_unit(r, c.accel.at(0), true);
  if (c.gyro_unit.increment != c.accel_unit.increment)
    throw Error("gyro and accelerometer must both be rates or both increments (their time stamps differ in meaning)");
  c.gaps_allowed_at_position_change = false;
  const SolveRequest& q = r.req;
  StrapdownConfig sc;
  sc.latitude_rad = r.lat;
  sc.earth_rate_rad_s = r.earth_rate;
  sc.gravity_m_s2 = r.g;
  sc.axes = r.s.axes.value_or("RFU");
  sc.compensate_tilt_rate = q.compensate_tilt_rate;
  sc.gyro_noise_model = r.noise;
  sc.vrw_m_s_sqrt_s = r.s.vrw_m_s_sqrt_h.value_or(0) / 60.0;  // sqrt(3600 s) = 60 sqrt(s)
  sc.gyro_bias_sigma_rad_s = r.s.gyro_bias_sigma_dph.value_or(0) * u::deg_per_h;
  sc.accel_bias_sigma_m_s2 = r.s.accel_bias_sigma_ug.value_or(0) * u::micro_g;
  sc.detect_disturbance = q.detect_disturbance;
  sc.window_s = r.s.window_s.value_or(q.window_s);
  sc.threshold_sigma = q.threshold_sigma;
  sc.exclude_disturbed = q.exclude_disturbed;
  frd_R_body(sc.axes);  // validate before reading
  AlignmentOptions ao;
  ao.method = parse_alignment_method(q.method);
  ao.heading_interval_s = q.heading_interval_s;
  if (q.target_sigma_arcsec) {
    if (!(*q.target_sigma_arcsec > 0) || !std::isfinite(*q.target_sigma_arcsec))
      throw Error(fmt::format("target_sigma_arcsec {}: expected a sigma > 0", *q.target_sigma_arcsec));
    ao.target_sigma_rad = *q.target_sigma_arcsec * u::arcsec;
  }
  p.reader = open_reader(r);
  r.out.schedule = fmt::format("strapdown{}, axes {} (azimuth of the forward axis)",
                               q.method == "static" || q.method == "auto" ? "" : " " + q.method, sc.axes);
  p.strapdown = true;
  p.strap = std::move(sc);
  p.alignment = ao;
  p.solver_source = p.reader ? p.reader->path() : q.log;
}

// Single-axis: where the gyro axes come from (a table angle column, or a position index into the
// schedule), and the tiltmeter channels.
void single_axis_geometry(Resolved& r, SingleAxisConfig& sa) {
  LogColumns& c = r.columns;
  const SolveRequest& q = r.req;
  if (r.s.table_angle_column || q.carousel) {
    const std::string mount = r.s.table_mount.value_or("+N +E +D");
    c.table_angle = r.s.table_angle_column.value_or("table_angle_deg");
    c.table_angle_to_rad = parse_angle_unit(r.s.table_angle_unit.value_or("deg"));
    try {
      sa.table_mount = parse_triad(mount);
    } catch (const Error& e) {
      throw Error::about("table_mount", std::string("table_mount ") + e.what());
    }
    sa.carousel = q.carousel;
    c.gaps_allowed_at_position_change = !q.carousel;  // an indexing table slews between angles
    r.out.schedule =
        fmt::format("{} table, gyro mount {} at angle 0", q.carousel ? "continuously rotating" : "indexing", mount);
  } else {
    c.position = r.s.position_column.value_or("position");
    if (!q.schedule.empty()) {
      r.triads = schedule_preset_triads(q.schedule);
      r.schedule_text = fmt::format("schedule preset {}", q.schedule);
    }
    if (!q.triads.empty()) {
      r.triads.clear();
      for (const auto& t : q.triads) r.triads.push_back(parse_triad(t));
      r.schedule_text = fmt::format("custom schedule ({} positions)", r.triads.size());
    }
    if (r.triads.empty())
      throw Error::about(
          "schedule", "give the schedule (a preset four-position, two-position, eight-position, or a scenario file)");
    sa.triads = r.triads;
    r.out.schedule = r.schedule_text;
  }
  if (r.s.tilt_north_column || r.s.tilt_east_column) {
    c.tilt_north = r.s.tilt_north_column.value_or("");
    c.tilt_east = r.s.tilt_east_column.value_or("");
    c.tilt_to_rad = parse_angle_unit(r.s.tilt_unit.value_or("arcsec"));
  }
}

// Single-axis: the gyro column and the configuration.
void setup_single_axis(Resolved& r, detail::PreparedSolve& p) {
  LogColumns& c = r.columns;
  const SolveRequest& q = r.req;
  c.gyro = r.s.gyro_columns.empty() ? std::vector<std::string>{"rate_rad_s"} : split_comma_list(r.s.gyro_columns);
  if (c.gyro.size() != 1)
    throw Error::about("gyro_column", "single-axis solve: give one gyro column in gyro_column (or strapdown for three)",
                       {"strapdown"});
  c.gyro_unit = channel_unit(r, c.gyro[0], false);
  SingleAxisConfig sa;
  sa.latitude_rad = r.lat;
  sa.earth_rate_rad_s = r.earth_rate;
  sa.gravity_m_s2 = r.g;
  sa.fit_drift = q.fit_drift;
  sa.fit_g_sensitivity = q.fit_g_sensitivity;
  sa.noise_model = r.noise;
  sa.detect_disturbance = q.detect_disturbance;
  sa.window_s = r.s.window_s.value_or(q.window_s);
  sa.threshold_sigma = q.threshold_sigma;
  sa.exclude_disturbed = q.exclude_disturbed;
  if (r.s.tilt_rate) {
    if (*r.s.tilt_rate == "integrated")
      sa.tilt_rate = TiltRate::integrated;
    else if (*r.s.tilt_rate != "slope")
      throw Error::about("tilt_rate", "tilt_rate: expected \"slope\" or \"integrated\", got '" + *r.s.tilt_rate + "'");
  }
  single_axis_geometry(r, sa);
  p.reader = open_reader(r);
  p.strapdown = false;
  p.single_axis = std::move(sa);
  p.solver_source = q.log;
}

}  // namespace

namespace detail {

// The detection and history settings: finite and in range (a window of 0 s would hold no sample, a
// NaN would pass every comparison), named by their request fields.
void check_detection_settings(const Resolved& r) {
  const SolveRequest& q = r.req;
  auto in_range = [](const char* field, double v, double lo, double hi, const char* what) {
    if (!(v >= lo && v <= hi))
      throw Error::about(field, fmt::format("{} {}: expected {} in [{:g}, {:g}]", field, v, what, lo, hi));
  };
  in_range("window_s", r.s.window_s.value_or(q.window_s), 1e-3, 1e7, "a detection window (s)");
  in_range("threshold_sigma", q.threshold_sigma, 1e-3, 1e6, "a detection threshold (sigma of a window mean)");
  in_range("heading_interval_s", q.heading_interval_s, 1e-3, 1e7, "a heading-history spacing (s)");
}

PreparedSolve prepare_solve(const SolveRequest& request, const FollowOptions& follow, bool open_log) {
  Resolved r(request);
  r.open_log = open_log;
  if (request.scenario_data)
    r.scenario = request.scenario_data;
  else if (!request.scenario.empty())
    r.scenario = load_scenario(request.scenario);
  if (r.scenario) merge_log_settings(r.s, r.scenario->log);
  split_sensor_columns(r.s, request.log);
  r.table = table_options(r.s);
  r.table.follow = follow;  // resolve_time's look at the header waits for it too (a log just created)
  resolve_site(r);
  detect_strapdown(r);
  resolve_time(r);
  r.header_peek.reset();  // closed before the solver's reader opens the log
  resolve_noise(r);
  check_detection_settings(r);
  PreparedSolve p;
  if (r.s.strapdown.value_or(false))
    setup_strapdown(r, p);
  else
    setup_single_axis(r, p);
  p.out = std::move(r.out);
  return p;
}

}  // namespace detail

// The reduction chain (conventional pole, geodetic, grid) when its inputs are given.
void reduce_solution(const ReductionRequest& opts, SolveOutcome& out) {
  AzimuthSolution& sol = out.solution;
  PreparedReduction prep = prepare_reduction(opts, sol.azimuth_rad, out.latitude_rad, out.longitude_rad.value_or(0.0),
                                             false, out.scenario_polar_motion);
  if (prep.have_polar_motion && !out.longitude_rad)  // the polar-motion correction depends on it
    throw Error::about("longitude_deg",
                       "longitude_deg: the polar-motion reduction needs the site's longitude (longitude_deg)",
                       {"longitude_deg"});
  sol.warnings.insert(sol.warnings.end(), prep.warnings.begin(), prep.warnings.end());
  sol.polar_motion_source = prep.polar_motion_source;
  if (prep.calibration) {  // A = A_gyro - E, its sigma in quadrature (geodesy/calibration.hpp)
    sol.azimuth_rad = wrap_2pi(sol.azimuth_rad - prep.calibration->constant_rad);
    sol.sigma_calibration_rad = prep.calibration->sigma_rad;
    sol.reductions.instrument_constant_rad = prep.calibration->constant_rad;
    sol.reductions.calibration_source = prep.calibration->source;
    sol.reductions.azimuth_astronomic_instantaneous_rad = sol.azimuth_rad;
    prep.in.azimuth_rad = sol.azimuth_rad;
    prep.in.instrument_constant_rad = 0.0;  // applied above
    prep.sigmas.instrument_constant_rad = 0.0;
  }
  if (!prep.have_polar_motion) return;
  const AzimuthReductions r = reduce_azimuth(prep.in);
  prep.sigmas.azimuth_rad = total_sigma(sol);
  const ReductionUncertainty un = std::isfinite(prep.sigmas.azimuth_rad)
                                      ? propagate_reduction_uncertainty(prep.in, prep.sigmas)
                                      : ReductionUncertainty{};
  const bool have_sigma = std::isfinite(prep.sigmas.azimuth_rad);
  sol.xp_rad = prep.in.polar_motion.xp_rad;
  sol.yp_rad = prep.in.polar_motion.yp_rad;
  sol.reductions.azimuth_astronomic_conventional_rad = r.ctp.azimuth_rad;
  if (have_sigma) sol.reductions.sigma_conventional_rad = un.ctp_sigma_rad;
  if (r.geodetic) sol.reductions.azimuth_geodetic_rad = r.geodetic->azimuth_rad;
  if (r.grid) sol.reductions.azimuth_grid_rad = r.grid->azimuth_rad;
  if (have_sigma) {
    sol.reductions.sigma_geodetic_rad = un.geodetic_sigma_rad;
    sol.reductions.sigma_grid_rad = un.grid_sigma_rad;
  }
}

SolveOutcome solve_log(const SolveRequest& request) {
  detail::PreparedSolve p = detail::prepare_solve(request, FollowOptions{});
  LogReader& reader = *p.reader;
  if (p.strapdown) {
    AlignmentSolution al = solve_alignment(reader, p.strap, p.alignment);
    p.out.heading = std::move(al.heading);
    p.out.solution = std::move(al.azimuth);
  } else {
    SingleAxisSolver solver(p.single_axis, p.solver_source);
    LogSample s;
    long k = 0;
    while (reader.next(s)) {
      solver.add(s);
      if (request.progress && (++k % 10000000) == 0) request.progress(k);
    }
    p.out.solution = solver.finish(reader.rows_read(), reader.line());
  }
  reduce_solution(request.reduction, p.out);
  return std::move(p.out);
}

}  // namespace meridian::inline solve
