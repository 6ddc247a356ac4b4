// Per-channel presentation of `meridian allan` (allan_channels.hpp).
#include "meridian/report/allan_channels.hpp"
#include "meridian/report/output.hpp"

#include <fmt/format.h>

#include <cmath>

#include "meridian/core/units.hpp"
#include "meridian/io/atomic_file.hpp"
#include "meridian/report/allan_report.hpp"
#include "report/detail/json.hpp"

namespace meridian::inline report {

namespace {

namespace un = units;

struct ParamUnit {
  const char* label;
  const char* symbol;
  const char* unit;
  const char* key;  // JSON key, unit in the name
  double factor;    // SI per unit
};

// Index by parameter name, for a gyro or an accelerometer.
ParamUnit param_unit(const std::string& name, bool accel) {
  const double ug = un::micro_g;
  if (name == "quantization")
    return accel ? ParamUnit{"velocity quantization", "Q", "m/s", "quantization_q_m_s", 1.0}
                 : ParamUnit{"quantization", "Q", "arcsec", "quantization_q_arcsec", un::arcsec};
  if (name == "angle_random_walk")
    return accel ? ParamUnit{"velocity random walk", "N", "m/s/sqrt(h)", "vrw_m_s_sqrt_h", 1.0 / 60.0}
                 : ParamUnit{"angle random walk", "N", "deg/sqrt(h)", "arw_dpsh", un::deg_per_sqrt_h};
  if (name == "bias_instability")
    return accel ? ParamUnit{"bias instability", "B", "ug", "bias_instability_ug", ug}
                 : ParamUnit{"bias instability", "B", "deg/h", "bias_instability_dph", un::deg_per_h};
  if (name == "rate_random_walk")
    return accel ? ParamUnit{"acceleration random walk", "K", "ug/sqrt(h)", "random_walk_ug_per_sqrt_h", ug / 60.0}
                 : ParamUnit{"rate random walk", "K", "deg/h/sqrt(h)", "rrw_dph_per_sqrt_h", un::deg_per_h_sqrt_h};
  return accel ? ParamUnit{"acceleration ramp", "R", "ug/h", "ramp_ug_per_h", ug / un::hour}
               : ParamUnit{"rate ramp", "R", "deg/h^2", "rate_ramp_dph_per_h", un::deg_per_h / un::hour};
}

nlohmann::json parameters_json(const allan::AllanChannel& c) {
  nlohmann::json out = nlohmann::json::object();
  if (!c.fit) return out;
  const bool accel = c.sensor == "accel";
  for (const auto& p : c.fit->parameters) {
    const ParamUnit pu = param_unit(p.name, accel);
    nlohmann::json j;
    j["fitted"] = p.fitted;
    j["value"] = p.fitted ? nlohmann::json(p.value / pu.factor) : nlohmann::json(nullptr);
    j["sigma"] = p.fitted ? nlohmann::json(p.sigma / pu.factor) : nlohmann::json(nullptr);
    j["low"] = p.fitted ? nlohmann::json(p.low / pu.factor) : nlohmann::json(nullptr);
    j["high"] = p.fitted ? nlohmann::json(p.high / pu.factor) : nlohmann::json(nullptr);
    j["upper_bound"] = p.fitted ? nlohmann::json(nullptr) : nlohmann::json(p.upper_bound / pu.factor);
    j["significance_sigma"] = p.z;
    j["unit"] = pu.unit;
    out[pu.key] = j;
  }
  return out;
}

}  // namespace

std::string allan_fit_table(const allan::AllanChannel& c, double confidence) {
  if (!c.fit) return "  no noise fit (fewer than 2 OADEV points with an EDF)\n";
  const bool accel = c.sensor == "accel";
  const auto& f = *c.fit;
  std::string out = fmt::format(
      "IEEE Std 952 Annex C fit to OADEV ({} points, {:.3g} s .. {:.3g} s, chi2/dof {:.3g}); {:.3g} % intervals:\n",
      f.n_points, f.tau_min_s, f.tau_max_s, f.chi2_per_dof, 100 * confidence);
  for (const auto& p : f.parameters) {
    const ParamUnit pu = param_unit(p.name, accel);
    if (p.fitted)
      out += fmt::format("  {:<25} {} = {:<12.5g} [{:.5g}, {:.5g}] {}  ({:.1f} sigma)\n", pu.label, pu.symbol,
                         p.value / pu.factor, p.low / pu.factor, p.high / pu.factor, pu.unit, p.z);
    else
      out += fmt::format("  {:<25} {} < {:<12.5g} {}  (left out: not significant, {:+.1f} sigma)\n", pu.label,
                         pu.symbol, p.upper_bound / pu.factor, pu.unit, p.z);
  }
  for (const auto& g : f.gauss_markov)
    out +=
        fmt::format("  Gauss-Markov              q = {:.6g} (SI), k = {:.6g} s\n", g.psd_rad2_s3, g.correlation_time_s);
  return checked_text(out);
}

std::string allan_result_table(const allan::AllanResult& r, const std::string& file) {
  std::string out = fmt::format("{}: {} samples per channel read as {}, time from {}, tau0 = {:.6g} s\n", file,
                                r.samples, r.format, r.time, r.tau0_s);
  for (const auto& n : r.notes) out += "note: " + n + "\n";
  for (const auto& c : r.channels) {
    out += fmt::format("\n=== {} ({}, read in {}{}) ===\n", c.column, c.sensor, c.unit,
                       c.increments ? ", increments per sample" : "");
    out += allan_table(c.analysis, c.units, nullptr);
    out += '\n';  // appended apart: "\n" + string trips a false -Wrestrict of g++ 12
    out += allan_fit_table(c, c.analysis.confidence);
  }
  return checked_text(out);
}

std::string allan_result_json(const allan::AllanResult& r, const std::string& file) {
  auto channel_json = [&](const allan::AllanChannel& c) {
    nlohmann::json j = detail::allan_json_value(c.analysis, c.units, c.fit ? &*c.fit : nullptr);
    j["channel"] = {{"column", c.column},
                    {"sensor", c.sensor},
                    {"unit", c.unit},
                    {"unit_from", c.unit_from},
                    {"increments", c.increments}};
    if (c.sensor == "accel") j["gyro"] = nullptr;  // its parameters (accelerometer units) are in "parameters"
    j["parameters"] = parameters_json(c);
    nlohmann::json omitted = nlohmann::json::array();
    if (c.fit)
      for (const auto& o : c.fit->omitted) omitted.push_back(o);
    j["omitted_terms"] = omitted;
    return j;
  };
  nlohmann::json j;
  j["channels"] = nlohmann::json::array();
  for (const auto& c : r.channels) j["channels"].push_back(channel_json(c));
  j["file"] = file;
  j["format"] = r.format;
  j["time"] = r.time;
  j["samples"] = r.samples;
  j["tau0_s"] = r.tau0_s;
  j["notes"] = r.notes;
  return detail::document(j, 1);
}

namespace {
// One plot per sensor triad: `path` for the gyros, with "-accel" before its extension for the
// accelerometers (when the log has both).
std::string triad_plot_path(const std::string& path, const std::string& sensor, bool both) {
  if (!both || sensor == "gyro") return path;
  const auto dot = path.rfind('.');
  return dot == std::string::npos ? path + "-accel" : path.substr(0, dot) + "-accel" + path.substr(dot);
}
}  // namespace

void allan_plots(const std::string& path, const allan::AllanResult& r, const std::string& file,
                 const std::string& estimators) {
  bool gyro = false, accel = false;
  for (const auto& c : r.channels) (c.sensor == "accel" ? accel : gyro) = true;
  for (const std::string sensor : {"gyro", "accel"}) {
    std::vector<AllanPlotChannel> channels;
    for (const auto& c : r.channels)
      if (c.sensor == sensor)
        channels.push_back({r.channels.size() > 1 ? c.column : "", c.analysis,
                            sensor == "gyro" && r.plot_units ? *r.plot_units : c.units, c.fit ? &*c.fit : nullptr});
    if (channels.empty()) continue;
    AllanPlotOptions po;
    po.fit_lines = channels.size() == 1 ? AllanPlotOptions::FitLines::terms : AllanPlotOptions::FitLines::total;
    const std::string what = channels.size() == 1 ? r.channels.size() > 1 ? channels[0].label : "" : sensor;
    allan_plot_channels(triad_plot_path(path, sensor, gyro && accel), channels,
                        fmt::format("{}{}{}  ({})", file, what.empty() ? "" : "  ", what, estimators), po);
  }
}

std::string allan_output(const allan::AllanResult& r, const allan::AllanRequest& q, const AllanOutputs& o) {
  const std::string block = o.noise_block.empty() ? "" : allan::allan_noise_block(r, q.file);
  const std::string yaml = o.yaml.empty() ? "" : allan::allan_kalibr_yaml(r, q.file);
  if (!o.noise_block.empty()) write_file_atomic(o.noise_block, block);
  if (!o.yaml.empty()) write_file_atomic(o.yaml, yaml);
  if (!o.plot.empty()) allan_plots(o.plot, r, q.file, q.estimators);
  return o.json ? allan_result_json(r, q.file) + "\n" : allan_result_table(r, q.file);
}

}  // namespace meridian::inline report
