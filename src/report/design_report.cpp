// meridian design: the shortest schedule meeting a target, as a table, JSON text and a plot.
#include "meridian/report/design_report.hpp"

#include <fmt/format.h>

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

std::string design_json(const Scenario& sc, const DesignResult& r, const std::string& estimator) {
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
  j["best_rejected"] = r.best_rejected ? point_json(*r.best_rejected) : detail::json(nullptr);
  j["meets_target"] = r.best.has_value();
  j["reason"] = r.reason.empty() ? detail::json(nullptr) : detail::json(r.reason);
  return detail::document(std::move(j));
}

std::string design_table(const Scenario& sc, const DesignResult& r, const DesignOptions& opt,
                         const std::string& estimator) {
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
  if (r.best && r.best_rejected)
    out += fmt::format("\nshortest: {} — {:.0f} s, 1σ {:.3f}″ (the next shorter grid point, {:.0f} s, gives {:.3f}″)\n",
                       describe(*r.best, sc.schedule.slew_s), r.best->total_s, r.best->sigma_rad / u::arcsec,
                       r.best_rejected->total_s, r.best_rejected->sigma_rad / u::arcsec);
  else if (r.best)
    out += fmt::format("\nshortest: {} — {:.0f} s, 1σ {:.3f}″ (already at the shortest time considered, {:.0f} s)\n",
                       describe(*r.best, sc.schedule.slew_s), r.best->total_s, r.best->sigma_rad / u::arcsec,
                       opt.min_total_s);
  else
    out += "\n" + r.reason + "\n";

  return out;
}

void design_plot(const std::string& path, const Scenario& sc, const DesignResult& r, const DesignOptions& opt,
                 const std::string& estimator) {
  const double target_arcsec = r.target_rad / u::arcsec;
  PlotSpec spec{fmt::format("Azimuth 1σ against sequence length ({}, latitude {:.1f}°)", estimator,
                            sc.site.latitude_rad / u::deg),
                "total time (s)",
                "azimuth 1σ (arcsec)",
                "",
                true,
                true,
                {},
                {"set key top right", fmt::format("set xrange [{}:{}]", opt.min_total_s, opt.max_total_s)}};
  for (const auto& c : r.curves) {
    PlotSeries s{c.empty() ? "" : to_string(c.front().family), {}, {}, {}, {}, "lines", 1};
    for (const auto& p : c) {
      s.x.push_back(p.total_s);
      s.y.push_back(p.sigma_rad / u::arcsec);
    }
    spec.series.push_back(s);
  }
  PlotSeries t{fmt::format("target {:g}″", target_arcsec),
               {opt.min_total_s, opt.max_total_s},
               {target_arcsec, target_arcsec},
               {},
               {},
               "lines",
               1};
  spec.series.push_back(t);
  write_plot(path, spec);
}

}  // namespace meridian::inline report
