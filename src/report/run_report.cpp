#include "meridian/report/run_report.hpp"
#include "meridian/report/output.hpp"

#include <algorithm>
#include <cmath>
#include <span>
#include <fmt/format.h>

#include "meridian/io/text_width.hpp"
#include "meridian/sim/sample_log.hpp"
#include "meridian/core/units.hpp"
#include "report/detail/json.hpp"

namespace meridian::inline report {

namespace u = units;

std::string run_json(const Scenario& sc, const GyrocompassRun& run, std::optional<std::uint64_t> seed) {
  using detail::json;
  json j;
  j["scenario"] = sc.source;
  j["name"] = sc.name.empty() ? json(nullptr) : json(sc.name);
  j["latitude_deg"] = sc.site.latitude_rad / u::deg;
  j["longitude_deg"] = sc.site.longitude_rad / u::deg;
  j["latitude_used_deg"] = sc.site.latitude_used_rad / u::deg;
  j["xp_arcsec"] = sc.earth.xp_rad / u::arcsec;
  j["yp_arcsec"] = sc.earth.yp_rad / u::arcsec;
  j["earth_orientation"] = nullptr;
  if (!sc.earth_orientation.epoch_utc.empty())
    j["earth_orientation"] = {{"epoch_utc", sc.earth_orientation.epoch_utc},
                              {"eop_file", sc.earth_orientation.eop_file},
                              {"eop_kind", sc.earth_orientation.eop_kind},
                              {"ut1_utc_s", sc.earth_orientation.ut1_utc_s},
                              {"predicted", sc.earth_orientation.predicted}};
  j["schedule"] = {{"preset", sc.schedule.preset},
                   {"positions", json::array()},
                   {"dwell_s", sc.schedule.dwell_s},
                   {"slew_s", sc.schedule.slew_s},
                   {"sample_rate_hz", sc.schedule.sample_rate_hz},
                   {"total_s", sc.schedule.total_s()},
                   {"midpoint_s", run.sim.midpoint_s}};
  for (const Triad& t : sc.schedule.positions) j["schedule"]["positions"].push_back(t.label);
  j["position_rates_rad_s"] = run.sim.position_rates_rad_s;
  json dph = json::array();
  for (double r : run.sim.position_rates_rad_s) dph.push_back(r / u::deg_per_h);
  j["position_rates_dph"] = dph;
  j["azimuth_true_arcsec"] = run.azimuth_true_rad / u::arcsec;
  if (run.estimate) {
    j["W_rad_s"] = run.estimate->W_rad_s;
    j["azimuth_estimate_arcsec"] = run.estimate->azimuth_linear_rad / u::arcsec;
    j["azimuth_estimate_exact_arcsec"] = run.estimate->azimuth_exact_rad / u::arcsec;
    j["error_arcsec"] = run.error_linear_rad / u::arcsec;
    j["error_exact_arcsec"] = run.error_exact_rad / u::arcsec;
  } else {
    j["W_rad_s"] = nullptr;
    j["azimuth_estimate_arcsec"] = nullptr;
    j["azimuth_estimate_exact_arcsec"] = nullptr;
    j["error_arcsec"] = nullptr;
    j["error_exact_arcsec"] = nullptr;
  }
  // The report's first-order budget (design/budget.hpp) applies to its four positions only.
  // total_first_order = e1 + e2 + e3 + e4 + e5 with e2 the realised drift term (0 without noise);
  // deterministic_first_order = e1 + e3 + e4 + e5, as in `budget` (docs/json.md).
  const FirstOrderBudget& b = run.budget;
  j["budget"] = nullptr;
  if (run.estimate) {
    j["budget"] = {{"e1_arcsec", b.e1_rad / u::arcsec},
                   {"e2_arcsec", run.e2_realised_rad ? json(*run.e2_realised_rad / u::arcsec) : json(nullptr)},
                   {"e3_arcsec", b.e3_rad / u::arcsec},
                   {"e3_geometric_arcsec", b.e3_geometric_rad / u::arcsec},
                   {"e3_pendulous_arcsec", b.e3_pendulous_rad / u::arcsec},
                   {"e4_arcsec", b.e4_rad / u::arcsec},
                   {"e5_arcsec", b.e5_rad / u::arcsec},
                   {"total_first_order_arcsec", b.total_rad / u::arcsec},
                   {"deterministic_first_order_arcsec", (b.e1_rad + b.e3_rad + b.e4_rad + b.e5_rad) / u::arcsec},
                   {"second_order_residual_arcsec", (run.error_linear_rad - b.total_rad) / u::arcsec},
                   {"e2_sigma_arcsec", run.e2_sigma_rad ? json(*run.e2_sigma_rad / u::arcsec) : json(nullptr)}};
  }
  j["noise_drawn"] = run.e2_realised_rad.has_value();
  j["seed"] = seed ? json(*seed) : json(nullptr);
  j["warnings"] = run.warnings;
  return detail::document(std::move(j));
}

std::string run_table(const Scenario& sc, const GyrocompassRun& run, std::optional<std::uint64_t> seed) {
  std::string o;
  auto line = [&](const std::string& s) { o += s + "\n"; };
  const Site& site = sc.site;
  const Schedule& sch = sc.schedule;
  line(fmt::format("Meridian — {}", sc.name.empty() ? "multiple-position gyrocompass" : sc.name));
  line(fmt::format("scenario: {}", sc.source));
  line(fmt::format(
      "site: latitude {:.6f}°, longitude {:.6f}°, g = {:.5f} m/s²;  latitude given to the estimator {:.6f}°",
      site.latitude_rad / u::deg, site.longitude_rad / u::deg, site.gravity_m_s2, site.latitude_used_rad / u::deg));
  const auto& eo = sc.earth_orientation;
  line(fmt::format("earth: rate {:.7e} rad/s, polar motion x_p {:.4f}″, y_p {:.4f}″{}", sc.earth.rate_rad_s,
                   sc.earth.xp_rad / u::arcsec, sc.earth.yp_rad / u::arcsec,
                   eo.epoch_utc.empty() ? std::string(" (given)")
                                        : fmt::format(" (IERS {} at {}{}, {})", eo.eop_kind, eo.epoch_utc,
                                                      eo.predicted ? ", PREDICTED" : "", eo.eop_file)));
  const auto& a = sc.platform.attitude_mid;
  const auto& r = sc.platform.rate;
  line(fmt::format(
      "platform at midpoint: azimuth {:.4f}″, tilt N {:.4f}″, tilt E {:.4f}″;  rates N {:.4g}, E {:.4g}, D {:.4g} meru",
      a.eps_D / u::arcsec, a.eps_N / u::arcsec, a.eps_E / u::arcsec, r.eps_N / u::meru, r.eps_E / u::meru,
      r.eps_D / u::meru));
  line(fmt::format("gyro: bias {:.4g} °/h, P_SRA g/H {:.4g} meru/g, P_IRA g/H {:.4g} meru/g",
                   sc.gyro.bias_rad_s / u::deg_per_h, sc.gyro.k_sra / u::meru_per_g, sc.gyro.k_ira / u::meru_per_g));
  line(fmt::format("schedule: {}, {} positions, slew {:g} s, {:g} Hz, T = {:g} s (estimate refers to t = {:g} s)",
                   sch.preset, sch.size(), sch.slew_s, sch.sample_rate_hz, sch.total_s(), sch.midpoint_s()));
  line("");
  std::size_t label_width = 12;  // "+E +D +N"; a table position "+N +E +D @ 315 deg" is wider
  for (const Triad& t : sch.positions) label_width = std::max(label_width, display_width(t.label));
  line(" pos  " + pad_right("IRA ORA SRA", label_width) +
       "   start_s    end_s   samples   indicated rate °/h      meru");
  for (std::size_t k = 0; k < sch.size(); ++k) {
    const double w = run.sim.position_rates_rad_s[k];
    line(fmt::format(" {:>3}  {} {:>9.1f} {:>8.1f} {:>9}   {:>+18.12f} {:>+10.4f}", k + 1,
                     pad_right(sch.positions[k].label, label_width), sch.start_s(k), sch.end_s(k), sch.samples_in(k),
                     w / u::deg_per_h, w / u::meru));
  }
  line("");
  if (run.estimate) {
    const auto& e = *run.estimate;
    line(fmt::format("W = (W1 − W2 + W3 − W4)/4 = {:+.9f} meru", e.W_rad_s / u::meru));
    line(fmt::format("azimuth of the SRA (positions 1, 2)     true {:>+14.6f}″", run.azimuth_true_rad / u::arcsec));
    line(fmt::format("  report's estimate −W/(cos L W_z)           {:>+14.6f}″   error {:>+11.6f}″",
                     e.azimuth_linear_rad / u::arcsec, run.error_linear_rad / u::arcsec));
    line(fmt::format("  exact inversion asin(−W/(cos L W_z))       {:>+14.6f}″   error {:>+11.6f}″",
                     e.azimuth_exact_rad / u::arcsec, run.error_exact_rad / u::arcsec));
  }
  line("");
  if (!run.estimate) {
    line("error budget, first order: the report's e1..e5 apply to its four positions only (a budget gives this");
    line("schedule's exact budget, docs/design.md; a solve of the log its least-squares azimuth, docs/solve.md)");
    return o;
  }
  const FirstOrderBudget& b = run.budget;
  line("error budget, first order (Rhoades 1972 Sec. 2, corrected; estimate − truth)   arcsec");
  line(fmt::format("  e1  East tilt rate     −sec L ε̇_E / W_z                      {:>+12.6f}", b.e1_rad / u::arcsec));
  if (run.e2_realised_rad) {
    line(fmt::format(
        "  e2  random drift       −sec L σ / W_z   (realised)           {:>+12.6f}   (1σ exact {:.6f}; seed {})",
        b.e2_rad / u::arcsec, run.e2_sigma_rad.value_or(0.0) / u::arcsec,
        seed ? fmt::format("{}", *seed) : std::string("?")));
  } else if (run.e2_sigma_rad) {
    line(fmt::format("  e2  random drift       −sec L σ / W_z   (no noise drawn)     {:>+12.6f}   (1σ exact {:.6f})",
                     b.e2_rad / u::arcsec, *run.e2_sigma_rad / u::arcsec));
  } else {
    line(
        fmt::format("  e2  random drift       −sec L σ / W_z   (no noise model)     {:>+12.6f}", b.e2_rad / u::arcsec));
  }
  line(
      fmt::format("  e3  North tilt         (tan L + sec L P_SRA g/(H W_z)) ε_N   {:>+12.6f}   (geometric {:+.6f}, "
                  "pendulous {:+.6f})",
                  b.e3_rad / u::arcsec, b.e3_geometric_rad / u::arcsec, b.e3_pendulous_rad / u::arcsec));
  line(fmt::format("  e4  polar motion       sec L (x_p sin l + y_p cos l)         {:>+12.6f}", b.e4_rad / u::arcsec));
  line(fmt::format("  e5  latitude used      ε_D tan L δ                           {:>+12.6f}", b.e5_rad / u::arcsec));
  line(fmt::format("      total, first order                                       {:>+12.6f}",
                   b.total_rad / u::arcsec));
  if (run.estimate) {
    line(fmt::format("      exact error of the report's estimator (simulated)        {:>+12.6f}",
                     run.error_linear_rad / u::arcsec));
    line(fmt::format("      difference (second-order terms)                          {:>+12.6f}",
                     (run.error_linear_rad - b.total_rad) / u::arcsec));
  }
  return checked_text(o);
}

void write_sample_log(const std::string& path, const Scenario& sc, const SimulationResult& sim,
                      std::optional<std::uint64_t> seed) {
  // The kept samples through the streaming writer of `simulate --log`, one block per dwell.
  SampleLogWriter out(path, sc, seed);
  const auto& s = sim.samples;
  const bool tilt = !s.tilt_north_rad.empty();
  for (std::size_t a = 0, b = 0; a < s.t_s.size(); a = b) {
    while (b < s.t_s.size() && s.position[b] == s.position[a]) ++b;
    auto part = [&](const std::vector<double>& v) { return std::span<const double>(v).subspan(a, b - a); };
    SampleBlock block;
    block.position = static_cast<std::size_t>(s.position[a] - 1);
    block.t_s = part(s.t_s);
    block.rate_rad_s = part(s.rate_rad_s);
    block.truth_rate_rad_s = part(s.truth_rate_rad_s);
    block.input_rate_rad_s = part(s.input_rate_rad_s);
    if (tilt) {
      block.tilt_north_rad = part(s.tilt_north_rad);
      block.tilt_east_rad = part(s.tilt_east_rad);
    }
    out.write(block);
  }
  out.commit();
}

std::string run_output(const SimulationOutcome& r, bool json) {
  return json ? run_json(r.scenario, r.run, r.seed) + "\n" : run_table(r.scenario, r.run, r.seed);
}

}  // namespace meridian::inline report
