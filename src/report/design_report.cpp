// meridian design: the shortest schedule meeting a target, as a table, JSON text and a plot.
#include "meridian/report/design_report.hpp"
#include "meridian/report/output.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "meridian/core/units.hpp"
#include "meridian/report/plot.hpp"
#include "report/detail/json.hpp"

namespace meridian::inline report {

namespace u = units;

namespace {
detail::json point_json(const DesignPoint& p) {
  detail::json j = {
      {"family", to_string(p.family)},
      {"positions", p.family == ScheduleFamily::carousel ? detail::json(nullptr) : detail::json(p.positions)},
      {"dwell_s", p.dwell_s},
      {"total_s", p.total_s},
      {"sigma_arcsec", p.sigma_rad / u::arcsec},
      {"crb_sigma_arcsec", p.crb_sigma_rad / u::arcsec}};
  j["revolutions"] = p.family == ScheduleFamily::carousel ? detail::json(p.revolutions) : detail::json(nullptr);
  return j;
}
std::string describe(const DesignPoint& p, double slew) {
  if (p.family == ScheduleFamily::carousel)
    return fmt::format("carousel, {} revolution(s) of {:.1f} s", p.revolutions, p.dwell_s);
  return fmt::format("{}, {} × {:.1f} s dwell{}", to_string(p.family), p.positions, p.dwell_s,
                     slew > 0 ? fmt::format(" + {} × {:g} s slew", p.positions - 1, slew) : "");
}
}  // namespace

namespace {
// The chosen estimator on a schedule: the unknowns' sigma and correlation, and its weights on the
// dwell means (arcsec of azimuth per deg/h of each mean).
detail::json estimator_json(const AzimuthVariance& v) {
  detail::json w = detail::json::array();
  for (double x : v.weights) w.push_back(x * u::deg_per_h / u::arcsec);
  const Eigen::MatrixXd& C = v.covariance;
  const bool ok = C.rows() == 2 && C(0, 0) > 0 && C(1, 1) > 0;
  return {{"parameter_names", {"azimuth_rad", "bias_rad_s"}},
          {"azimuth_sigma_arcsec", std::sqrt(v.variance_rad2) / u::arcsec},
          {"bias_sigma_dph", ok ? detail::json(std::sqrt(C(1, 1)) / u::deg_per_h) : detail::json(nullptr)},
          {"correlation", ok ? detail::json({{1.0, C(0, 1) / std::sqrt(C(0, 0) * C(1, 1))},
                                             {C(0, 1) / std::sqrt(C(0, 0) * C(1, 1)), 1.0}})
                             : detail::json(nullptr)},
          {"weights_arcsec_per_dph", w}};
}
}  // namespace

std::string design_json(const Scenario& sc, const DesignResult& r, const DesignOptions& opt,
                        const std::string& estimator, const OptimizedSchedule* optimized) {
  const double target_arcsec = r.target_rad / u::arcsec;
  detail::json j;
  j["scenario"] = sc.source;
  j["target_arcsec"] = target_arcsec;
  j["estimator"] = estimator;
  j["curves"] = detail::json::object();
  for (const auto& c : r.curves) {
    if (c.empty()) continue;
    detail::json arr = detail::json::array();
    for (const auto& p : c) arr.push_back(point_json(p));
    j["curves"][to_string(c.front().family)] = arr;
  }
  j["best"] = r.best ? point_json(*r.best) : detail::json(nullptr);
  j["best_estimator"] = r.best_estimator ? estimator_json(*r.best_estimator) : detail::json(nullptr);
  j["best_rejected"] = r.best_rejected ? point_json(*r.best_rejected) : detail::json(nullptr);
  j["meets_target"] = r.best.has_value();
  const ScheduleEvaluation& own = r.scenario_schedule;
  j["scenario_schedule"] = {{"schedule", own.description},
                            {"positions", own.positions},
                            {"total_s", own.total_s},
                            {"sigma_arcsec", own.sigma_rad / u::arcsec},
                            {"crb_sigma_arcsec", own.crb_sigma_rad / u::arcsec}};
  j["total_s_fixed"] = opt.total_s ? detail::json(*opt.total_s) : detail::json(nullptr);
  j["optimized"] = nullptr;  // only when the design is optimised
  if (optimized) {
    const OptimizedSchedule& b = *optimized;
    j["optimized"] = {{"sigma_arcsec", b.sigma_rad / u::arcsec},
                      {"crb_sigma_arcsec", b.crb_sigma_rad / u::arcsec},
                      {"positions", b.table_angles_deg.size()},
                      {"table_angles_deg", b.table_angles_deg},
                      {"dwell_s", b.schedule.dwell_s},
                      {"slew_s", b.schedule.slew_s},
                      {"total_s", b.total_s},
                      {"four_position_sigma_arcsec", b.four_position_sigma_rad / u::arcsec},
                      {"gain_vs_four_position", b.gain_vs_four_position},
                      {"steps", b.steps},
                      {"best_family", b.best_family ? point_json(*b.best_family) : detail::json(nullptr)},
                      {"estimator", estimator_json(b.estimator)}};
  }
  j["reason"] = r.reason.empty() ? detail::json(nullptr) : detail::json(r.reason);
  return detail::document(std::move(j));
}

std::string design_table(const Scenario& sc, const DesignResult& r, const DesignOptions& opt,
                         const std::string& estimator, const OptimizedSchedule* optimized) {
  const double target_arcsec = r.target_rad / u::arcsec;
  std::string out;
  out += fmt::format("schedule design for {} — target 1σ {:g}″, estimator {}, latitude {:.3f}°\n\n", sc.source,
                     target_arcsec, estimator, sc.site.latitude_rad / u::deg);
  out += "family            shortest meeting target              total_s   1σ (″)   CRB 1σ (″)\n";
  for (const auto& c : r.curves) {
    if (c.empty()) continue;
    const DesignPoint* hit = nullptr;
    for (const auto& p : c)
      if (p.sigma_rad <= r.target_rad) {
        hit = &p;
        break;
      }
    if (hit)
      out += fmt::format("{:<17} {:<36} {:>8.0f} {:>8.3f} {:>10.3f}\n", to_string(hit->family),
                         describe(*hit, sc.schedule.slew_s), hit->total_s, hit->sigma_rad / u::arcsec,
                         hit->crb_sigma_rad / u::arcsec);
    else {
      double m = INFINITY;
      for (const auto& p : c) m = std::min(m, p.sigma_rad);
      out += fmt::format("{:<17} {:<36} {:>8} {:>8.3f}   (smallest reached)\n", to_string(c.front().family), "none",
                         "-", m / u::arcsec);
    }
  }
  if (r.best && opt.total_s)
    out += fmt::format("\nlowest 1σ at {:.0f} s: {} — {:.0f} s, 1σ {:.3f}″\n", *opt.total_s,
                       describe(*r.best, sc.schedule.slew_s), r.best->total_s, r.best->sigma_rad / u::arcsec);
  else if (r.best && r.best_rejected)
    out += fmt::format("\nshortest: {} — {:.0f} s, 1σ {:.3f}″ (the next shorter grid point, {:.0f} s, gives {:.3f}″)\n",
                       describe(*r.best, sc.schedule.slew_s), r.best->total_s, r.best->sigma_rad / u::arcsec,
                       r.best_rejected->total_s, r.best_rejected->sigma_rad / u::arcsec);
  else if (r.best)
    out += fmt::format("\nshortest: {} — {:.0f} s, 1σ {:.3f}″ (already at the shortest time considered, {:.0f} s)\n",
                       describe(*r.best, sc.schedule.slew_s), r.best->total_s, r.best->sigma_rad / u::arcsec,
                       opt.min_total_s);
  else
    out += "\n" + r.reason + "\n";
  const ScheduleEvaluation& own = r.scenario_schedule;
  out += fmt::format("the scenario's own schedule, {}: {:.0f} s, 1σ {:.3f}″ (CRB {:.3f}″)\n", own.description,
                     own.total_s, own.sigma_rad / u::arcsec, own.crb_sigma_rad / u::arcsec);
  if (optimized) {
    const OptimizedSchedule& b = *optimized;
    // A set visited several times is shown once, with the count; dwells as a range when many.
    const std::size_t np = b.table_angles_deg.size();
    std::size_t period = np;
    for (std::size_t p = 1; p < np; ++p)
      if (np % p == 0 &&
          std::equal(b.table_angles_deg.begin() + p, b.table_angles_deg.end(), b.table_angles_deg.begin())) {
        period = p;
        break;
      }
    std::string angles = "[", dwells;
    for (std::size_t k = 0; k < period; ++k) angles += fmt::format("{}{:g}", k ? " " : "", b.table_angles_deg[k]);
    angles += "] deg";
    if (period < np) angles += fmt::format(" visited {} times", np / period);
    const auto [lo, hi] = std::minmax_element(b.schedule.dwell_s.begin(), b.schedule.dwell_s.end());
    if (np <= 16)
      for (std::size_t k = 0; k < np; ++k) dwells += fmt::format("{}{:g}", k ? " " : "", b.schedule.dwell_s[k]);
    else
      dwells = *lo == *hi ? fmt::format("{:g} each", *lo) : fmt::format("{:g} .. {:g}", *lo, *hi);
    out += fmt::format(
        "\noptimised in {:.0f} s: {} positions at table angles {}, dwells [{}] s, slew {:g} s\n"
        "  1σ {:.3f}″ (CRB {:.3f}″) against {:.3f}″ for the report's four positions in the same time: {:.2f}× better\n",
        b.total_s, b.table_angles_deg.size(), angles, dwells, b.schedule.slew_s, b.sigma_rad / u::arcsec,
        b.crb_sigma_rad / u::arcsec, b.four_position_sigma_rad / u::arcsec, b.gain_vs_four_position);
    for (const auto& s : b.steps) out += "  " + s + "\n";
    if (b.best_family && b.best_family->sigma_rad < b.sigma_rad)
      out += fmt::format("  the {} family reaches {:.3f}″ in this time (a scenario file cannot describe it)\n",
                         to_string(b.best_family->family), b.best_family->sigma_rad / u::arcsec);
  }

  return checked_text(out);
}

namespace {
// A log axis over less than two decades shows one or two labels: add 1, 2 and 5 of each decade.
std::string decade_tics(const char* axis, double lo, double hi) {
  if (!(lo > 0 && hi > lo) || hi / lo >= 100) return "";
  std::string tics;
  for (double d = std::pow(10.0, std::floor(std::log10(lo))); d <= hi; d *= 10)
    for (double m : {1.0, 2.0, 5.0})
      if (m * d >= lo && m * d <= hi) tics += fmt::format("{}{:g}", tics.empty() ? "" : ", ", m * d);
  return tics.empty() ? "" : fmt::format("set {}tics add ({})", axis, tics);
}
}  // namespace

void design_plot(const std::string& path, const Scenario& sc, const DesignResult& r, const DesignOptions& opt,
                 const std::string& estimator, const OptimizedSchedule* optimized) {
  const double target_arcsec = r.target_rad / u::arcsec;
  // With a fixed total time (--total-s, --optimize) r holds one point per family, at that time: the
  // curves are drawn up to it from a second evaluation over the grid, that time is the right end of
  // the graph, and the points at it are marked.
  const std::optional<double> fixed = opt.total_s;
  std::vector<std::vector<DesignPoint>> curves = r.curves;
  double x_lo = opt.min_total_s, x_hi = opt.max_total_s;
  if (fixed) {
    DesignOptions grid = opt;
    grid.total_s.reset();
    grid.max_total_s = *fixed;
    grid.min_total_s = std::min(opt.min_total_s, *fixed / 10);
    curves = design_schedule(sc, r.target_rad, grid).curves;
    for (std::size_t k = 0; k < curves.size() && k < r.curves.size(); ++k) {
      curves[k].insert(curves[k].end(), r.curves[k].begin(), r.curves[k].end());
      std::stable_sort(curves[k].begin(), curves[k].end(),
                       [](const DesignPoint& a, const DesignPoint& b) { return a.total_s < b.total_s; });
    }
    x_lo = grid.min_total_s;
    x_hi = *fixed;
    for (const auto& c : r.curves)
      for (const auto& p : c) x_hi = std::max(x_hi, p.total_s);  // whole samples may end past it
    if (optimized) x_hi = std::max(x_hi, optimized->total_s);
  }
  PlotSpec spec;
  spec.title = fmt::format("Azimuth 1σ against sequence length ({}, latitude {:.1f}°)", estimator,
                           sc.site.latitude_rad / u::deg);
  spec.xlabel = "total time (s)";
  spec.ylabel = "azimuth 1σ (arcsec)";
  spec.logx = spec.logy = true;
  spec.size = {1250, 650};
  // The key outside the graph, where it covers no curve.
  spec.extra = {"set key at screen 0.63, screen 0.9 left top Left reverse spacing 1.25",
                "set lmargin at screen 0.08\nset rmargin at screen 0.6",
                // a little room at both ends, so that a chosen point at an end is not clipped
                fmt::format("set xrange [{:.9g}:{:.9g}]", x_lo / 1.15, x_hi * 1.15)};
  // One colour per family, the same in every design plot.
  auto family_colour = [](ScheduleFamily f) {
    switch (f) {
      case ScheduleFamily::two_position:
        return PlotColour::blue;
      case ScheduleFamily::four_position:
        return PlotColour::vermillion;
      case ScheduleFamily::eight_position:
        return PlotColour::green;
      case ScheduleFamily::carousel:
        break;
    }
    return PlotColour::purple;
  };
  // The y range holds every value drawn, the target included, with room at both ends (gnuplot's
  // autoscale would put a target below the data on the bottom edge).
  double y_lo = target_arcsec, y_hi = target_arcsec;
  auto span_y = [&](double y) {
    if (!(y > 0 && std::isfinite(y))) return;
    y_lo = std::min(y_lo, y);
    y_hi = std::max(y_hi, y);
  };
  for (const auto& c : curves) {
    if (c.empty()) continue;
    PlotSeries s;
    s.title = to_string(c.front().family);
    s.style = "lines";
    s.colour = family_colour(c.front().family);
    for (const auto& p : c) {
      s.x.push_back(p.total_s);
      s.y.push_back(p.sigma_rad / u::arcsec);
      span_y(s.y.back());
    }
    spec.series.push_back(s);
  }
  if (fixed) {
    // Each family at the fixed time, in its colour, without a key entry of its own.
    for (const auto& c : r.curves)
      for (const auto& p : c) {
        PlotSeries s;
        s.style = "points pt 7 ps 1.6";
        s.colour = family_colour(p.family);
        s.x = {p.total_s};
        s.y = {p.sigma_rad / u::arcsec};
        spec.series.push_back(s);
      }
    spec.extra.push_back(decade_tics("x", x_lo / 1.15, x_hi * 1.15));
    spec.extra.push_back(
        fmt::format("set arrow 2 from {:.9g}, graph 0 to {:.9g}, graph 1 nohead back lc rgb "
                    "'#a0a0a0' lw 1.5 dt 3",
                    *fixed, *fixed));
    spec.extra.push_back(
        fmt::format("set label 2 {} at {:.9g}, graph 0.03 right offset -0.5,0 font ',11' tc rgb "
                    "'#606060'",
                    gp_text(fmt::format("total {:g} s", *fixed)), *fixed));
  }
  PlotSeries t;
  t.title = fmt::format("target {:g}″", target_arcsec);
  t.x = {x_lo / 1.15, x_hi * 1.15};
  t.y = {target_arcsec, target_arcsec};
  t.style = "lines";
  t.colour = PlotColour::black;
  t.dash_type = 2;
  spec.series.push_back(t);
  // One schedule as a black mark with its name in the key (x s, y arcsec).
  auto mark = [&](std::string title, double x, double y, const char* style, double line_width = 2.0) {
    PlotSeries m;
    m.title = std::move(title);
    m.x = {x};
    m.y = {y};
    m.style = style;
    m.colour = PlotColour::black;
    m.line_width = line_width;
    spec.series.push_back(std::move(m));
    span_y(y);
  };
  const ScheduleEvaluation& own = r.scenario_schedule;
  if (own.total_s >= x_lo / 1.15 && own.total_s <= x_hi * 1.15 && own.sigma_rad > 0)
    mark(fmt::format("the scenario's own: {}, {:.0f} s, 1σ {:.3g}″", own.description, own.total_s,
                     own.sigma_rad / u::arcsec),
         own.total_s, own.sigma_rad / u::arcsec, "points pt 2 ps 2.5");
  if (optimized) {
    const OptimizedSchedule& b = *optimized;
    mark(fmt::format("optimised: {} positions, {:.0f} s, 1σ {:.3g}″ ({:.2f}× the four positions)",
                     b.table_angles_deg.size(), b.total_s, b.sigma_rad / u::arcsec, b.gain_vs_four_position),
         b.total_s, b.sigma_rad / u::arcsec, "points pt 13 ps 2.5");
  }
  if (r.best) {
    const DesignPoint& b = *r.best;
    mark(fmt::format("{}: {}, {:.0f} s, 1σ {:.3g}″", fixed ? "lowest 1σ at this length" : "chosen", to_string(b.family),
                     b.total_s, b.sigma_rad / u::arcsec),
         b.total_s, b.sigma_rad / u::arcsec, "points pt 6 ps 3", 2.5);
    // Below the marker, towards the middle of the graph (its name would leave it at an end).
    const bool left_half = std::log(b.total_s / x_lo) < 0.5 * std::log(x_hi / x_lo);
    spec.extra.push_back(fmt::format("set label 1 {} at {:.9g}, {:.9g} {} offset {},-1.6 font ',12'",
                                     gp_text(describe(b, sc.schedule.slew_s)), b.total_s, b.sigma_rad / u::arcsec,
                                     left_half ? "left" : "right", left_half ? 1.5 : -1.5));
  } else {
    spec.extra.push_back("set label 1 " + gp_text("no schedule meets the target") +
                         " at graph 0.5, graph 0.9 center font ',13'");
  }
  if (fixed) {
    spec.extra.push_back(fmt::format("set yrange [{:.9g}:{:.9g}]", y_lo / 1.5, y_hi * 1.5));
    spec.extra.push_back(decade_tics("y", y_lo / 1.5, y_hi * 1.5));
  }
  write_plot(path, spec);
}

std::string design_output(const DesignOutcome& d, const std::string& estimator, const std::string& plot, bool json) {
  const OptimizedSchedule* best = d.optimized ? &*d.optimized : nullptr;
  if (!plot.empty()) design_plot(plot, d.scenario, d.result, d.options, estimator, best);
  return json ? design_json(d.scenario, d.result, d.options, estimator, best) + "\n"
              : design_table(d.scenario, d.result, d.options, estimator, best);
}

}  // namespace meridian::inline report
