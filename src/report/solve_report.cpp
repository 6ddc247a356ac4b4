#include "meridian/report/solve_report.hpp"
#include "meridian/report/output.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <unistd.h>

#include "meridian/core/error.hpp"
#include "meridian/io/atomic_file.hpp"
#include "meridian/core/units.hpp"
#include "meridian/report/plot.hpp"
#include "report/detail/json.hpp"

namespace meridian::inline report {

namespace u = units;
using detail::json;

namespace {
json opt_arcsec(const std::optional<double>& v) { return v ? json(*v / u::arcsec) : json(nullptr); }
json opt_deg(const std::optional<double>& v) { return v ? json(*v / u::deg) : json(nullptr); }
double primary_sigma(const AzimuthSolution& s) { return total_sigma(s); }
// "strapdown" (static) and "strapdown-inertial", "strapdown-kalman" (solve/alignment.hpp).
bool is_strapdown(const AzimuthSolution& s) { return s.method.rfind("strapdown", 0) == 0; }
std::string sigma_basis(const AzimuthSolution& s) {
  return (!s.sigma_basis.empty() ? s.sigma_basis : std::string(s.sigma_model_rad ? "noise model" : "residuals")) +
         (s.sigma_inflation > 1 ? fmt::format(" x {:.3g} ({})", s.sigma_inflation, s.sigma_inflation_basis) : "") +
         (s.sigma_bias_rad ? " + constant biases" : "") + (s.sigma_calibration_rad ? " + instrument calibration" : "");
}
}  // namespace

void detail::add_heading(json& j, const HeadingHistory& h) {
  std::vector<double> deg, sig;
  for (std::size_t k = 0; k < h.t_s.size(); ++k) {
    deg.push_back(h.heading_rad[k] / u::deg);
    sig.push_back(h.heading_sigma_rad[k] / u::deg);
  }
  j["heading_t0_s"] = h.t_s.empty() ? json(nullptr) : json(h.t_s.front());
  j["heading_interval_s"] = h.interval_s > 0 ? json(h.interval_s) : json(nullptr);  // one heading: none
  j["heading_deg"] = deg;
  j["heading_sigma_deg"] = sig;
  // The forward (running) history, on the same times: what the instrument shows while it runs.
  std::vector<double> fdeg, fsig;
  for (std::size_t k = 0; k < h.forward_heading_rad.size(); ++k) {
    fdeg.push_back(h.forward_heading_rad[k] / u::deg);
    fsig.push_back(h.forward_sigma_rad[k] / u::deg);
  }
  j["heading_forward_deg"] = h.forward_heading_rad.empty() ? json(nullptr) : json(fdeg);
  j["heading_forward_sigma_deg"] = h.forward_heading_rad.empty() ? json(nullptr) : json(fsig);
  j["target_sigma_arcsec"] = h.target_sigma_rad > 0 ? json(h.target_sigma_rad / u::arcsec) : json(nullptr);
  j["time_to_target_s"] = h.time_to_target_s ? json(*h.time_to_target_s) : json(nullptr);
}

namespace {
json solve_json_value(const SolveContext& ctx, const AzimuthSolution& s, const HeadingHistory* heading);
}  // namespace

std::string solve_json(const SolveContext& ctx, const AzimuthSolution& s, const HeadingHistory* heading) {
  return detail::document(solve_json_value(ctx, s, heading));
}

std::string solve_json_line(const SolveContext& ctx, const AzimuthSolution& s, const HeadingHistory* heading) {
  return detail::document(solve_json_value(ctx, s, heading), -1);
}

std::string live_update_json(const SolveContext& ctx, const OnlineEstimate& e) {
  json j;
  const json null;
  const bool sig = e.valid && std::isfinite(e.sigma_rad);
  j["log"] = ctx.log;
  j["t_s"] = e.t_s;
  j["state"] = online_state_name(e.state);
  j["method"] = e.method.empty() ? null : json(e.method);
  j["azimuth_deg"] = e.valid ? json(e.azimuth_rad / u::deg) : null;
  j["azimuth_arcsec"] = e.valid ? json(wrap_pi(e.azimuth_rad) / u::arcsec) : null;
  j["sigma_deg"] = sig ? json(e.sigma_rad / u::deg) : null;
  j["sigma_arcsec"] = sig ? json(e.sigma_rad / u::arcsec) : null;
  j["samples"] = e.samples;
  j["current_position"] = e.current_position ? json(*e.current_position) : null;
  j["next_position"] = e.next_position ? json(*e.next_position) : null;
  return detail::document(std::move(j), -1);
}

std::string live_table_head(bool indexed) {
  return fmt::format("{:>10} {:>14} {:>11} {:>10}  {:<11}{}\n", "t_s", "azimuth°", "1σ″", "samples", "state",
                     indexed ? "  pos → next" : "");
}

std::string live_table_row(const OnlineEstimate& e) {
  const bool sig = e.valid && std::isfinite(e.sigma_rad);
  std::string pos;
  if (e.current_position || e.next_position)
    pos = fmt::format("  {:>3} → {}", e.current_position ? std::to_string(*e.current_position) : "—",
                      e.next_position ? std::to_string(*e.next_position) : "—");
  return checked_text(fmt::format("{:>10.2f} {:>14} {:>11} {:>10}  {:<11}{}\n", e.t_s,
                                  e.valid ? fmt::format("{:.7f}", e.azimuth_rad / u::deg) : "—",
                                  sig ? fmt::format("{:.4f}", e.sigma_rad / u::arcsec) : "—", e.samples,
                                  online_state_name(e.state), pos));
}

namespace {
// Every key is present for every method; one that does not apply to the method is null (docs/json.md).
// The reduction chain's azimuths and sigmas (null where an input was not given).
json reductions_json(const AzimuthSolution& s) {
  const json null;
  const bool pm = s.polar_motion_source != "none";
  return {{"azimuth_instantaneous_deg", s.reductions.azimuth_astronomic_instantaneous_rad / u::deg},
          {"azimuth_ctp_deg", opt_deg(s.reductions.azimuth_astronomic_conventional_rad)},
          {"azimuth_geodetic_deg", opt_deg(s.reductions.azimuth_geodetic_rad)},
          {"azimuth_grid_deg", opt_deg(s.reductions.azimuth_grid_rad)},
          {"azimuth_ctp_sigma_arcsec", opt_arcsec(s.reductions.sigma_conventional_rad)},
          {"azimuth_geodetic_sigma_arcsec", opt_arcsec(s.reductions.sigma_geodetic_rad)},
          {"azimuth_grid_sigma_arcsec", opt_arcsec(s.reductions.sigma_grid_rad)},
          {"instrument_constant_arcsec", opt_arcsec(s.reductions.instrument_constant_rad)},
          {"instrument_constant_sigma_arcsec", opt_arcsec(s.sigma_calibration_rad)},
          {"calibration_file", s.reductions.instrument_constant_rad ? json(s.reductions.calibration_source) : null},
          {"polar_motion_source", s.polar_motion_source},
          {"xp_arcsec", pm ? json(s.xp_rad / u::arcsec) : null},
          {"yp_arcsec", pm ? json(s.yp_rad / u::arcsec) : null}};
}

// Single-axis: the fitted parameters beside the azimuth, the white noise, and the positions (or the
// carousel's table-angle bins) with their means, residuals and GLS weights.
void add_single_axis(const AzimuthSolution& s, json& j) {
  const json null;
  json p = {{"bias_dph", null},
            {"drift_dph_per_h", null},
            {"pendulosity_sra_meru_per_g", null},
            {"pendulosity_ira_meru_per_g", null}};
  for (std::size_t k = 0; k < s.parameter_names.size(); ++k) {
    const std::string& n = s.parameter_names[k];
    const double v = s.parameters(static_cast<Eigen::Index>(k));
    const double e = std::sqrt(std::max(0.0, s.covariance(static_cast<Eigen::Index>(k), static_cast<Eigen::Index>(k))));
    if (n == "azimuth_rad") continue;
    if (n == "bias_rad_s")
      p["bias_dph"] = {{"value", v / u::deg_per_h}, {"sigma", e / u::deg_per_h}};
    else if (n == "drift_rad_s2")
      p["drift_dph_per_h"] = {{"value", v / u::deg_per_h * u::hour}, {"sigma", e / u::deg_per_h * u::hour}};
    else if (n == "k_sra_rad_s_per_m_s2")
      p["pendulosity_sra_meru_per_g"] = {{"value", v / u::meru_per_g}, {"sigma", e / u::meru_per_g}};
    else
      p["pendulosity_ira_meru_per_g"] = {{"value", v / u::meru_per_g}, {"sigma", e / u::meru_per_g}};
  }
  j["parameters"] = p;
  j["sample_sigma_dph"] = s.sample_sigma_rad_s / u::deg_per_h;
  j["white_noise_arw_dpsh"] = s.sample_sigma_rad_s * std::sqrt(s.sample_interval_s) / u::deg_per_sqrt_h;
  json pos = json::array();
  for (const auto& d : s.dwells)
    pos.push_back({{"index", d.index},
                   {"table_angle_deg", d.table_angle_rad / u::deg},
                   {"samples", d.n},
                   {"t_first_s", d.t_first_s},
                   {"t_last_s", d.t_last_s},
                   {"line_first", d.line_first},
                   {"line_last", d.line_last},
                   {"mean_rate_dph", d.mean_rate_rad_s / u::deg_per_h},
                   {"predicted_rate_dph", d.predicted_rate_rad_s / u::deg_per_h},
                   {"residual_meru", d.residual_rad_s / u::meru},
                   {"tilt_correction_meru", d.tilt_correction_rad_s / u::meru}});
  // GLS: the azimuth's weight on each dwell mean (arcsec of azimuth per deg/h of that mean).
  const auto& wts = s.azimuth_weights_rad_per_rad_s;
  for (std::size_t k = 0; k < pos.size(); ++k)
    pos[k]["azimuth_weight_arcsec_per_dph"] = k < wts.size() ? json(wts[k] * u::deg_per_h / u::arcsec) : json(nullptr);
  j[s.method == "carousel" ? "angle_bins" : "positions"] = pos;
}

// The full covariance as correlations, in parameter_names order (SI names).
void add_correlation(const AzimuthSolution& s, json& j) {
  const json null;
  const bool have_cov =
      s.covariance.rows() == static_cast<Eigen::Index>(s.parameter_names.size()) && s.covariance.rows() > 0;
  j["parameter_names"] = have_cov ? json(s.parameter_names) : null;
  json corr = json::array();
  const Eigen::Index np = s.covariance.rows();
  for (Eigen::Index a = 0; a < np; ++a) {
    json row = json::array();
    for (Eigen::Index b = 0; b < np; ++b) {
      const double d = std::sqrt(s.covariance(a, a) * s.covariance(b, b));
      row.push_back(d > 0 ? json(s.covariance(a, b) / d) : json(nullptr));
    }
    corr.push_back(row);
  }
  j["correlation"] = have_cov ? corr : null;
}

json disturbances_json(const AzimuthSolution& s) {
  json dist = json::array();
  for (const auto& d : s.disturbances)
    dist.push_back({{"t_start_s", d.t_start_s},
                    {"t_end_s", d.t_end_s},
                    {"line_first", d.line_first},
                    {"line_last", d.line_last},
                    {"deviation_sigma", d.deviation_sigma},
                    {"excluded", d.excluded},
                    {"channel", d.channel}});
  return dist;
}

json solve_json_value(const SolveContext& ctx, const AzimuthSolution& s, const HeadingHistory* heading) {
  json j;
  const json null;
  j["log"] = ctx.log;
  j["method"] = s.method;
  j["method_reason"] = s.method_reason.empty() ? null : json(s.method_reason);
  j["schedule"] = ctx.schedule;
  j["latitude_deg"] = ctx.latitude_rad / u::deg;
  j["longitude_deg"] = opt_deg(ctx.longitude_rad);
  j["azimuth_deg"] = s.azimuth_rad / u::deg;
  j["azimuth_arcsec"] = wrap_pi(s.azimuth_rad) / u::arcsec;
  const double sig = primary_sigma(s);
  j["sigma_deg"] = std::isfinite(sig) ? json(sig / u::deg) : null;
  j["sigma_arcsec"] = std::isfinite(sig) ? json(sig / u::arcsec) : null;
  j["sigma_basis"] = sigma_basis(s);
  j["sigma_inflation"] = s.sigma_inflation;
  j["noise_model"] = ctx.noise_source.empty() ? null : json(ctx.noise_source);
  j["sigma_residual_arcsec"] = std::isfinite(s.sigma_residual_rad) ? json(s.sigma_residual_rad / u::arcsec) : null;
  j["sigma_model_arcsec"] = opt_arcsec(s.sigma_model_rad);
  j["sigma_bias_arcsec"] = opt_arcsec(s.sigma_bias_rad);
  j["crb_sigma_arcsec"] = opt_arcsec(s.crb_rad);
  j["report_difference_azimuth_arcsec"] = opt_arcsec(s.report_difference_azimuth_rad);
  j["report_difference_sigma_arcsec"] = opt_arcsec(s.report_difference_sigma_rad);
  j["epoch_s"] = s.epoch_s;
  j["t_first_s"] = s.t_first_s;
  j["t_last_s"] = s.t_last_s;
  j["samples_used"] = s.samples_used;
  j["rows_read"] = s.rows_read;
  // strapdown and carousel have no chi-square ("n/a (...)" basis, 0 dof): null, not 0.
  const bool chi2 = s.dof > 0 && s.chi2_basis.rfind("n/a", 0) != 0;
  j["chi2"] = chi2 ? json(s.chi2) : null;
  j["dof"] = chi2 ? json(s.dof) : null;
  j["chi2_basis"] = chi2 ? json(s.chi2_basis) : null;
  j["reductions"] = reductions_json(s);
  const bool strapdown = is_strapdown(s);
  j["pitch_deg"] = strapdown ? json(*s.pitch_rad / u::deg) : null;
  j["roll_deg"] = strapdown ? json(*s.roll_rad / u::deg) : null;
  j["implied_latitude_deg"] = strapdown ? opt_deg(s.implied_latitude_rad) : null;
  j["mean_rate_frd_dph"] = null;
  j["mean_force_frd_m_s2"] = null;
  j["tilt_rate_frd_arcsec_per_h"] = null;
  j["parameters"] = null;
  j["sample_sigma_dph"] = null;
  j["white_noise_arw_dpsh"] = null;
  j["positions"] = null;
  j["angle_bins"] = null;
  if (strapdown) {
    j["mean_rate_frd_dph"] = {s.mean_rate_b_rad_s->x() / u::deg_per_h, s.mean_rate_b_rad_s->y() / u::deg_per_h,
                              s.mean_rate_b_rad_s->z() / u::deg_per_h};
    j["mean_force_frd_m_s2"] = {s.mean_force_b_m_s2->x(), s.mean_force_b_m_s2->y(), s.mean_force_b_m_s2->z()};
    if (s.tilt_rate_b_rad_s)
      j["tilt_rate_frd_arcsec_per_h"] = {s.tilt_rate_b_rad_s->x() / u::arcsec_per_h,
                                         s.tilt_rate_b_rad_s->y() / u::arcsec_per_h,
                                         s.tilt_rate_b_rad_s->z() / u::arcsec_per_h};
  } else {
    add_single_axis(s, j);
  }
  add_correlation(s, j);
  j["horizontal_rate_ratio"] = s.horizontal_rate_ratio ? json(*s.horizontal_rate_ratio) : null;
  j["disturbances"] = disturbances_json(s);
  j["warnings"] = s.warnings;
  j["heading_t0_s"] = j["heading_interval_s"] = j["heading_deg"] = j["heading_sigma_deg"] = null;
  j["heading_forward_deg"] = j["heading_forward_sigma_deg"] = j["target_sigma_arcsec"] = j["time_to_target_s"] = null;
  if (heading) detail::add_heading(j, *heading);
  return j;
}
}  // namespace

namespace {

// The table of `meridian solve` by parts, each appending its lines to `o` (solve_table).
void add_line(std::string& o, const std::string& x) { o += x + "\n"; }

// The method (and why it was chosen), the site and schedule, and the samples used.
void add_table_head(std::string& o, const SolveContext& ctx, const AzimuthSolution& s) {
  add_line(o, fmt::format("Meridian solve — {} ({})", ctx.log, s.method));
  if (!s.method_reason.empty()) add_line(o, "method: " + s.method_reason);
  add_line(o, fmt::format("site: latitude {:.6f}°{};  {}", ctx.latitude_rad / u::deg,
                          ctx.longitude_rad ? fmt::format(", longitude {:.6f}°", *ctx.longitude_rad / u::deg) : "",
                          ctx.schedule));
  add_line(o, fmt::format("data: {} samples used of {} rows, t = {:.3f} … {:.3f} s, estimate epoch {:.3f} s",
                          s.samples_used, s.rows_read, s.t_first_s, s.t_last_s, s.epoch_s));
}

// Strapdown: the level (pitch, roll), the latitude the record implies and the tilt rate removed.
void add_strapdown_level(std::string& o, const AzimuthSolution& s) {
  add_line(
      o, fmt::format(
             "level: pitch {:+.6f}°, roll {:+.6f}°;  implied latitude {}", *s.pitch_rad / u::deg, *s.roll_rad / u::deg,
             s.implied_latitude_rad ? fmt::format("{:+.4f}°", *s.implied_latitude_rad / u::deg) : std::string("n/a")));
  if (s.tilt_rate_b_rad_s)
    add_line(o, fmt::format("tilt rate removed (FRD): {:+.4g} {:+.4g} {:+.4g} ″/h",
                            s.tilt_rate_b_rad_s->x() / u::arcsec_per_h, s.tilt_rate_b_rad_s->y() / u::arcsec_per_h,
                            s.tilt_rate_b_rad_s->z() / u::arcsec_per_h));
}

// Single-axis: the fitted parameters after the azimuth (bias, drift, g-sensitivities) with 1 sigma.
void add_single_axis_parameters(std::string& o, const AzimuthSolution& s) {
  for (std::size_t k = 1; k < s.parameter_names.size(); ++k) {
    const double v = s.parameters(static_cast<Eigen::Index>(k));
    const double e = std::sqrt(std::max(0.0, s.covariance(static_cast<Eigen::Index>(k), static_cast<Eigen::Index>(k))));
    const std::string& n = s.parameter_names[k];
    if (n == "bias_rad_s")
      add_line(o, fmt::format("bias        {:+.6f} ± {:.6f} °/h", v / u::deg_per_h, e / u::deg_per_h));
    else if (n == "drift_rad_s2")
      add_line(o, fmt::format("drift       {:+.6g} ± {:.3g} °/h per h", v / u::deg_per_h * u::hour,
                              e / u::deg_per_h * u::hour));
    else
      add_line(o, fmt::format("{:<11} {:+.4f} ± {:.4f} meru/g", n == "k_sra_rad_s_per_m_s2" ? "P_SRA g/H" : "P_IRA g/H",
                              v / u::meru_per_g, e / u::meru_per_g));
  }
}

// Single-axis: one row per dwell (or angle bin), the parameters, the sample noise and the chi-square.
void add_single_axis_fit(std::string& o, const AzimuthSolution& s) {
  add_line(o, "");
  add_line(o, " pos  table°     samples   start_s     end_s    mean rate °/h      predicted °/h   residual meru");
  for (const auto& d : s.dwells)
    add_line(o, fmt::format(" {:>3} {:>8.3f} {:>11} {:>9.2f} {:>9.2f}  {:>+16.10f} {:>+16.10f}  {:>+12.5f}", d.index,
                            d.table_angle_rad / u::deg, d.n, d.t_first_s, d.t_last_s, d.mean_rate_rad_s / u::deg_per_h,
                            d.predicted_rate_rad_s / u::deg_per_h, d.residual_rad_s / u::meru));
  add_single_axis_parameters(o, s);
  add_line(o, fmt::format("sample noise {:.4g} °/h per sample (ARW-equivalent {:.4g} °/√h)",
                          s.sample_sigma_rad_s / u::deg_per_h,
                          s.sample_sigma_rad_s * std::sqrt(s.sample_interval_s) / u::deg_per_sqrt_h));
  if (s.method != "carousel")
    add_line(o, fmt::format("chi-square {:.4g} for {} dof ({})", s.chi2, s.dof, s.chi2_basis));
}

// The forward heading's time to reach the target 1 sigma (or its 1 sigma at the end).
void add_time_to_north(std::string& o, const HeadingHistory& h) {
  if (h.target_sigma_rad > 0)
    add_line(o, h.time_to_target_s
                    ? fmt::format("time to north: the forward 1σ reached {:.4g}″ at t = {:.1f} s from the start",
                                  h.target_sigma_rad / u::arcsec, *h.time_to_target_s)
                    : fmt::format("time to north: the forward 1σ did not reach {:.4g}″ (at the end {:.4g}″)",
                                  h.target_sigma_rad / u::arcsec, h.forward_sigma_rad.back() / u::arcsec));
  else
    add_line(o, fmt::format("time to north: forward 1σ {:.4g}″ at the end of the record (give a target to time it)",
                            h.forward_sigma_rad.back() / u::arcsec));
}

// The azimuth with its 1 sigma, then each sigma beside it and the report's difference estimate.
void add_azimuth(std::string& o, const AzimuthSolution& s, const HeadingHistory* heading) {
  const double sig = primary_sigma(s);
  add_line(o, fmt::format("azimuth {:.9f}°  = {:+.4f}″   1σ {:.4f}″ ({})", s.azimuth_rad / u::deg,
                          wrap_pi(s.azimuth_rad) / u::arcsec, sig / u::arcsec, sigma_basis(s)));
  if (heading && !heading->forward_sigma_rad.empty()) add_time_to_north(o, *heading);
  // The inertial fit and the filter state no residual sigma beside a noise model's (the field stays 0).
  const bool alignment_with_model =
      s.sigma_model_rad && s.sigma_residual_rad == 0.0 && s.method.rfind("strapdown-", 0) == 0;
  if ((!std::isnan(s.sigma_residual_rad) || !s.sigma_model_rad) && !alignment_with_model)
    add_line(o, fmt::format("  1σ from the residuals {:.4f}″", s.sigma_residual_rad / u::arcsec));
  if (s.sigma_model_rad)
    add_line(o, fmt::format("  1σ from the noise model {:.4f}″{}", *s.sigma_model_rad / u::arcsec,
                            s.crb_rad || s.method == "strapdown"
                                ? fmt::format(", Cramér–Rao bound {:.4f}″", s.crb_rad.value_or(NAN) / u::arcsec)
                                : ""));
  if (s.sigma_bias_rad)
    add_line(o, fmt::format("  1σ of the constant gyro and accelerometer biases {:.4f}″ (not in the residuals)",
                            *s.sigma_bias_rad / u::arcsec));
  if (s.report_difference_azimuth_rad) {
    add_line(o, fmt::format("  report's difference asin(−W/(Ω cos L)) {:+.4f}″{}",
                            *s.report_difference_azimuth_rad / u::arcsec,
                            s.report_difference_sigma_rad ? fmt::format(", its 1σ under the noise model {:.4f}″",
                                                                        *s.report_difference_sigma_rad / u::arcsec)
                                                          : ""));
  }
}

// The disturbances found (and whether left out), and the instrument constant subtracted.
void add_disturbances_and_calibration(std::string& o, const AzimuthSolution& s) {
  for (const auto& d : s.disturbances)
    add_line(o, fmt::format("disturbance: {} t = {:.2f} … {:.2f} s (lines {}-{}), {:.1f}σ{}", d.channel, d.t_start_s,
                            d.t_end_s, d.line_first, d.line_last, d.deviation_sigma, d.excluded ? ", excluded" : ""));
  if (s.reductions.instrument_constant_rad)
    add_line(o, fmt::format("instrument constant E {:+.4f}″ ± {:.4f}″ subtracted ({})",
                            *s.reductions.instrument_constant_rad / u::arcsec,
                            s.sigma_calibration_rad.value_or(0.0) / u::arcsec, s.reductions.calibration_source));
}

// The reduction chain (docs/geodesy.md): instantaneous -> conventional pole -> geodetic -> grid.
void add_reductions(std::string& o, const AzimuthSolution& s) {
  if (!s.reductions.azimuth_astronomic_conventional_rad) return;
  auto pm = [](const std::optional<double>& sg) {
    return sg ? fmt::format("  ± {:.4f}″", *sg / u::arcsec) : std::string();
  };
  add_line(o, "");
  add_line(o, fmt::format("azimuth, astronomic (instantaneous pole)  {:14.8f}°",
                          s.reductions.azimuth_astronomic_instantaneous_rad / u::deg));
  add_line(o, fmt::format("azimuth, astronomic (conventional pole)   {:14.8f}°{}   x_p {:+.4f}″, y_p {:+.4f}″ ({})",
                          *s.reductions.azimuth_astronomic_conventional_rad / u::deg,
                          pm(s.reductions.sigma_conventional_rad), s.xp_rad / u::arcsec, s.yp_rad / u::arcsec,
                          s.polar_motion_source));
  if (s.reductions.azimuth_geodetic_rad)
    add_line(o, fmt::format("azimuth, geodetic (Laplace)               {:14.8f}°{}",
                            *s.reductions.azimuth_geodetic_rad / u::deg, pm(s.reductions.sigma_geodetic_rad)));
  if (s.reductions.azimuth_grid_rad)
    add_line(o, fmt::format("azimuth, grid                             {:14.8f}°{}",
                            *s.reductions.azimuth_grid_rad / u::deg, pm(s.reductions.sigma_grid_rad)));
}

}  // namespace

std::string solve_table(const SolveContext& ctx, const AzimuthSolution& s, const HeadingHistory* heading) {
  std::string o;
  add_table_head(o, ctx, s);
  if (is_strapdown(s))
    add_strapdown_level(o, s);
  else
    add_single_axis_fit(o, s);
  add_line(o, "");
  add_azimuth(o, s, heading);
  add_disturbances_and_calibration(o, s);
  add_reductions(o, s);
  return checked_text(o);
}

namespace {

// Three significant digits without an exponent: 0.641, 54.8, 1380.
std::string arcsec_text(double v) { return std::abs(v) >= 100 ? fmt::format("{:.0f}", v) : fmt::format("{:.3g}", v); }

// The multiplot heading: the method, the log and the stated azimuth with its 1 sigma and basis.
std::string plot_heading(const std::string& what, const AzimuthSolution& s) {
  return "set multiplot layout 2,1 title " +
         gp_text(fmt::format("{}: azimuth {:.6f}°, 1σ {}″ (from the {}{}{})", what, s.azimuth_rad / u::deg,
                             arcsec_text(primary_sigma(s) / u::arcsec), s.sigma_model_rad ? "noise model" : "residuals",
                             s.sigma_inflation > 1 ? fmt::format(" × {:.3g}", s.sigma_inflation) : "",
                             s.sigma_bias_rad || s.sigma_calibration_rad ? ", with biases/calibration" : "")) +
         "\n" + aligned_panel_margins() +
         "set grid\nset key at graph 1.03, graph 1 left top Left reverse spacing 1.2\n";
}

// A centred running mean of width 2 half + 1 (fewer at the ends, where the window is cut).
std::vector<double> running_mean(const std::vector<double>& x, std::size_t half) {
  std::vector<double> sum(x.size() + 1, 0.0), out(x.size());
  for (std::size_t k = 0; k < x.size(); ++k) sum[k + 1] = sum[k] + x[k];
  for (std::size_t k = 0; k < x.size(); ++k) {
    const std::size_t a = k > half ? k - half : 0, b = std::min(x.size() - 1, k + half);
    out[k] = (sum[b + 1] - sum[a]) / double(b - a + 1);
  }
  return out;
}

// The ±1σ band of the heading plot, decimated from the history as the epochs are from the samples:
// low-passed (a running mean of width w applied twice, a triangular window: a sway or noise of
// period P < w is attenuated by about (P / (π w))², a 7 s sway by 0.012 at w = 20 s), then one node
// every w/2 (about 60 across the record). Drawn epoch by epoch about the heading, the band's edges
// followed every sway and noise step, a ribbon thinner than the line wherever the heading moves by
// more than 2σ between epochs. The sway is measured motion, known far better than σ: the error σ
// describes is common to the record, so the smoothed heading is known to the same σ.
std::string heading_band(const AzimuthSolution& s, const HeadingHistory& h, double& window_s) {
  constexpr std::size_t kBandNodes = 60;
  const std::size_t n = h.t_s.size(), step = std::max<std::size_t>(1, n / kBandNodes), half = step;
  window_s = double(2 * half + 1) * h.interval_s;
  std::vector<double> deg(n), sig(n);
  for (std::size_t k = 0; k < n; ++k) {
    deg[k] = (s.azimuth_rad + wrap_pi(h.heading_rad[k] - s.azimuth_rad)) / u::deg;
    sig[k] = h.heading_sigma_rad[k] / u::deg;
  }
  if (step > 1) {
    deg = running_mean(running_mean(deg, half), half);
    sig = running_mean(running_mean(sig, half), half);
  }
  std::vector<std::size_t> nodes;
  for (std::size_t k = 0; k < n; k += step) nodes.push_back(k);
  if (nodes.back() != n - 1) nodes.push_back(n - 1);  // the band reaches the record's end, as the line
  std::string dat;
  for (std::size_t k : nodes) dat += fmt::format("{:.6f} {:.12g} {:.12g}\n", h.t_s[k], deg[k], sig[k]);
  return dat;
}

// Strapdown inertial|kalman (solve/alignment.hpp): the heading against time with its ±1σ band,
// unwrapped about the summary azimuth; its 1σ below; the spans the solver flagged (base motion, a
// rejected model, a stuck channel) shaded in both panels.
void heading_plot(const std::string& path, const std::string& log_name, const AzimuthSolution& s,
                  const HeadingHistory& h) {
  std::string dat, g;
  for (std::size_t k = 0; k < h.t_s.size(); ++k) {
    const double deg = (s.azimuth_rad + wrap_pi(h.heading_rad[k] - s.azimuth_rad)) / u::deg;
    dat += fmt::format("{:.6f} {:.12g} {:.12g} {:.12g} {:.12g}\n", h.t_s[k], deg, h.heading_sigma_rad[k] / u::deg,
                       h.heading_sigma_rad[k] / u::arcsec,
                       k < h.forward_sigma_rad.size() ? h.forward_sigma_rad[k] / u::arcsec : NAN);
  }
  const bool forward = !h.forward_sigma_rad.empty();
  double window_s = 0;
  std::string band = heading_band(s, h, window_s);
  const std::string flagged = gp_colour(PlotColour::orange);
  std::string spans;
  for (std::size_t k = 0; k < s.disturbances.size() && k < 200; ++k)
    spans += fmt::format(
        "set object {} rect from {:.6f}, graph 0 to {:.6f}, graph 1 behind fc {} "
        "fs transparent solid 0.3 noborder\n",
        k + 1, s.disturbances[k].t_start_s, std::max(s.disturbances[k].t_end_s, s.disturbances[k].t_start_s + 1e-3),
        flagged);
  const std::string method = s.method.rfind("strapdown-", 0) == 0 ? s.method.substr(10) : s.method;
  g += plot_heading(fmt::format("strapdown {} {}", method, log_name), s) + "set xlabel 'time (s)'\n" + spans;
  g += fmt::format("set xrange [{:.6f}:{:.6f}]\n", h.t_s.front(), h.t_s.back());
  g += "set ylabel 'heading (deg)'\nset format y '%.4f'\n";
  // The band over the line (translucent): a heading that sways by more than 2σ would hide it.
  g += fmt::format(
      "plot 'heading.dat' u 1:2 w l lw 2 lc {} t 'heading', 'band.dat' u 1:($2-$3):($2+$3) w filledcurves fc {} "
      "fs transparent solid 0.55 noborder t {}, {:.12g} w l dt 2 lw 2 lc {} t 'azimuth at epoch'{}\n",
      gp_colour(PlotColour::blue), gp_colour(PlotColour::sky),
      gp_text(window_s > h.interval_s ? fmt::format("±1σ ({:g} s mean)", window_s) : "±1σ"), s.azimuth_rad / u::deg,
      gp_colour(PlotColour::vermillion),
      s.disturbances.empty() ? ""
                             : fmt::format(", keyentry w boxes fc {} fs transparent solid 0.3 t 'flagged'", flagged));
  g += "set ylabel 'heading 1σ (arcsec)'\nset format y '%g'\nset yrange [0:*]\nset offsets 0, 0, graph 0.15, 0\n";
  // Beside the smoothed 1 sigma, the forward (filter-only) one: what the instrument showed while it
  // ran, from the prior down to the end of the record (time to north).
  g += "set logscale y\nset yrange [*:*]\n";
  g += fmt::format("plot 'heading.dat' u 1:4 w l lw 2 lc {} t 'heading 1σ (smoothed)'{}\n", gp_colour(PlotColour::blue),
                   forward ? fmt::format(", '' u 1:5 w l lw 2 dt 2 lc {} t 'forward 1σ (filter only)'",
                                         gp_colour(PlotColour::vermillion))
                           : "");
  g += "unset multiplot\n";
  run_gnuplot(path, {1100, 750}, g, {{"heading.dat", std::move(dat)}, {"band.dat", std::move(band)}});
}

}  // namespace

void solve_plot(const std::string& path, const SolveContext& ctx, const AzimuthSolution& s,
                const HeadingHistory* heading) {
  namespace fs = std::filesystem;
  const std::string log_name = fs::path(ctx.log).filename().string();
  // The static solver (also auto on a still base) keeps its window plot.
  if (heading && heading->t_s.size() > 1 && s.method != "strapdown") return heading_plot(path, log_name, s, *heading);
  const std::string blue = gp_colour(PlotColour::blue), red = gp_colour(PlotColour::vermillion),
                    green = gp_colour(PlotColour::green);
  std::string dat, g;
  if (s.method == "strapdown") {
    for (const auto& w : s.windows)
      dat += fmt::format("{:.6f} {:.12g} {:.12g} {:.12g} {:.12g} {}\n", w.t_mid_s, w.rate_frd_rad_s.x() / u::deg_per_h,
                         w.rate_frd_rad_s.y() / u::deg_per_h, w.rate_frd_rad_s.z() / u::deg_per_h,
                         w.heading_perturbation_rad / u::arcsec, w.disturbed ? 1 : 0);
    g += plot_heading("strapdown " + log_name, s) + "set xlabel 'time (s)'\n";
    g += "set ylabel 'window-mean rate, FRD (deg/h)'\n";
    g += "plot 'solve.dat' u 1:2 w lp lt 1 pt 7 ps 0.5 t 'x forward', '' u 1:3 w lp lt 2 pt 5 ps 0.5 t 'y right', "
         "'' u 1:4 w lp lt 3 pt 9 ps 0.5 t 'z down'\n";
    g += "set ylabel 'heading residual (arcsec)'\n";
    g += fmt::format(
        "plot 'solve.dat' u 1:5 w impulses lw 2 lc {} t 'window heading − record heading', '' u 1:($6 > 0 ? $5 : 1/0) "
        "w p pt 6 ps 1.5 lw 2 lc {} t 'disturbed', 0 w l lc rgb '#000000' lw 1 notitle\n",
        blue, red);
    g += "unset multiplot\n";
  } else if (s.method == "carousel") {
    for (const auto& w : s.dwells)
      dat +=
          fmt::format("{:.6f} {:.17g} {:.17g} {:.17g}\n", w.table_angle_rad / u::deg, w.mean_rate_rad_s / u::deg_per_h,
                      w.predicted_rate_rad_s / u::deg_per_h, w.residual_rad_s / u::deg_per_h);
    g += plot_heading("carousel " + log_name, s);
    g += "set xlabel 'table angle (deg)'\nset xrange [0:360]\nset xtics 45\n";
    g += "set ylabel 'rate, 5° bin mean (deg/h)'\n";
    g += fmt::format(
        "plot 'solve.dat' u ($1-2.5):2:(5):(0) w vectors nohead lw 4 lc {} t 'bin mean', '' u 1:3 w l lw 2 dt 2 "
        "lc {} t 'fitted sinusoid'\n",
        blue, red);
    g += "set ylabel 'residual (deg/h)'\n";
    g += fmt::format(
        "plot 'solve.dat' u 1:4 w impulses lw 2 lc {} t 'bin-mean residual', 0 w l lc rgb '#000000' "
        "lw 1 notitle\n",
        green);
    g += "unset multiplot\n";
  } else {
    // The residual bars are the 1σ of each residual under the noise model when there is one (GLS:
    // the dwell means' covariance, drift and turn-on bias included), else the white-noise 1σ of the
    // mean from the within-dwell scatter.
    bool model = !s.dwells.empty();
    for (const auto& w : s.dwells) model &= w.residual_sigma_model_rad_s.has_value();
    for (const auto& w : s.dwells) {
      const double sigma =
          model ? *w.residual_sigma_model_rad_s : w.sample_sigma_rad_s / std::sqrt(double(std::max(1L, w.n)));
      dat +=
          fmt::format("{:.6f} {:.6f} {:.6f} {:.17g} {:.17g} {:.17g} {:.17g} {}\n", 0.5 * (w.t_first_s + w.t_last_s),
                      w.t_first_s, w.t_last_s, w.mean_rate_rad_s / u::deg_per_h, w.predicted_rate_rad_s / u::deg_per_h,
                      w.residual_rad_s / u::deg_per_h, sigma / u::deg_per_h, w.index);
    }
    g += plot_heading("solve " + log_name, s);
    g += "set xlabel 'time (s)'\nset offsets 0, 0, graph 0.15, graph 0.15\n";
    const double span = std::max(1e-9, s.t_last_s - s.t_first_s);
    g += fmt::format("set xrange [{:.6f}:{:.6f}]\n", s.t_first_s - 0.03 * span, s.t_last_s + 0.03 * span);
    g += "set ylabel 'rate (deg/h)'\n";
    g += fmt::format(
        "plot 'solve.dat' u 2:4:($3-$2):(0) w vectors nohead lw 5 lc {} t 'dwell mean', "
        "'' u 2:5:($3-$2):(0) w vectors nohead dt 2 lw 2 lc {} t 'fitted model', "
        "'' u 1:4:(sprintf('%d', $8)) w labels offset 0,1.2 notitle\n",
        blue, red);
    const bool chi2 = s.dof > 0;
    const std::string bars =
        model ? fmt::format("residual ± 1σ (noise model{})",
                            s.sigma_inflation > 1 ? fmt::format("; azimuth 1σ × {:.3g}", s.sigma_inflation) : "")
              : "residual ± 1σ (white noise)";
    g += "set ylabel 'residual (deg/h)'\nset format y '%.2g'\n";
    if (chi2)
      g += "set key title " +
           gp_text(fmt::format("χ² = {:.3g} for {} dof ({})", s.chi2, s.dof, model ? "noise model" : "white noise")) +
           "\n";
    g += fmt::format(
        "plot 'solve.dat' u 1:6:7 w yerrorbars lw 2 pt 7 ps 1.2 lc {} t {}, 0 w l lc rgb '#000000' lw 1 "
        "notitle\n",
        green, gp_text(bars));
    g += "unset multiplot\n";
  }
  run_gnuplot(path, {1100, 750}, g, {{"solve.dat", std::move(dat)}});
}

}  // namespace meridian::inline report
