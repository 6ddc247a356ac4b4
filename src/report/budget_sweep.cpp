#include "meridian/report/budget_sweep.hpp"
#include "meridian/report/noise_report.hpp"
#include "meridian/report/output.hpp"

#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>
#include <fmt/format.h>

#include "meridian/core/error.hpp"
#include "meridian/io/atomic_file.hpp"
#include "meridian/io/text_width.hpp"
#include "meridian/core/units.hpp"
#include "meridian/report/plot.hpp"
#include "report/detail/json.hpp"

namespace meridian::inline report {

namespace u = units;

std::string sweep_table(const BudgetSweep& s) {
  std::string o =
      fmt::format("error budget against {} (arcsec; deterministic terms signed, random terms 1σ)\n\n", s.resolved_key);
  if (s.budgets.empty()) return o;
  o += fmt::format("{:>14}", s.key);
  for (const auto& t : s.budgets.front().terms) {
    o += ' ';  // appended apart: `" " + pad_left(...)` trips a GCC 12 -Wrestrict false positive
    o += pad_left(t.name, 13);
  }
  o += fmt::format(" {:>13} {:>13}  dominant\n", "random RSS", "total RSS");
  for (std::size_t i = 0; i < s.values.size(); ++i) {
    const ErrorBudget& b = s.budgets[i];
    o += fmt::format("{:>14.6g}", s.values[i]);
    for (const auto& t : b.terms) o += fmt::format(" {:>+13.5f}", t.value_rad / u::arcsec);
    o += fmt::format(" {:>13.5f} {:>13.5f}  {}\n", b.random_sigma_rad / u::arcsec, b.total_rss_rad / u::arcsec,
                     b.dominant);
  }
  return checked_text(o);
}

void detail::add_error_budget(json& j, const ErrorBudget& b) {
  detail::json terms = detail::json::array();
  for (const auto& t : b.terms)
    terms.push_back({{"name", t.name},
                     {"cause", t.cause},
                     {"kind", t.random ? "random_1sigma" : "deterministic"},
                     {"value_arcsec", t.value_rad / u::arcsec}});
  j["terms"] = terms;
  j["deterministic_sum_arcsec"] = b.deterministic_sum_rad / u::arcsec;
  j["total_rss_arcsec"] = b.total_rss_rad / u::arcsec;
  j["dominant_term"] = b.dominant;
}

std::string error_budget_lines(const ErrorBudget& b) {
  std::string o = "\ncombined budget (deterministic signed, random 1σ)                             arcsec\n";
  for (const auto& t : b.terms)
    o += fmt::format("  {} {} {:>+12.6f}\n", pad_right(t.name + (t.random ? " (1σ)" : ""), 22), pad_right(t.cause, 50),
                     t.value_rad / u::arcsec);
  o += fmt::format("  total RSS {:>74.6f}\n  dominant term: {}\n", b.total_rss_rad / u::arcsec, b.dominant);
  return checked_text(o);
}

std::string sweep_json(const BudgetSweep& s) {
  detail::json j;
  j["sweep_key"] = s.resolved_key;
  j["values"] = s.values;
  detail::json rows = detail::json::array();
  for (std::size_t i = 0; i < s.values.size(); ++i) {
    detail::json r;
    r["value"] = s.values[i];
    detail::add_error_budget(r, s.budgets[i]);
    r["random_total_sigma_arcsec"] = s.budgets[i].random_sigma_rad / u::arcsec;
    rows.push_back(r);
  }
  j["budgets"] = rows;
  return detail::document(std::move(j));
}

void write_sweep_csv(const std::string& path, const BudgetSweep& s) {
  AtomicFile f(path);
  auto& out = f.stream();
  out << s.resolved_key;
  if (!s.budgets.empty())
    for (const auto& t : s.budgets.front().terms) out << "," << t.name << (t.random ? "_sigma_arcsec" : "_arcsec");
  out << ",random_sigma_arcsec,total_rss_arcsec,dominant\n";
  for (std::size_t i = 0; i < s.values.size(); ++i) {
    out << fmt::format("{:.17g}", s.values[i]);
    for (const auto& t : s.budgets[i].terms) out << fmt::format(",{:.10g}", t.value_rad / u::arcsec);
    out << fmt::format(",{:.10g},{:.10g},{}\n", s.budgets[i].random_sigma_rad / u::arcsec,
                       s.budgets[i].total_rss_rad / u::arcsec, s.budgets[i].dominant);
  }
  f.commit();
}

namespace {

// A scenario key as an axis label: its last part in words, its unit suffix as "(unit)":
// site.latitude_deg → "latitude (deg)", schedule.dwell_s → "dwell (s)",
// gyro.noise.white.arw_dpsh → "white: arw (deg/√h)". Longest suffix first.
std::string key_axis_label(const std::string& key) {
  static const std::pair<const char*, const char*> suffixes[] = {
      {"_arcmin2_per_h3", "arcmin²/h³"},
      {"_dph_per_sqrt_h", "deg/h/√h"},
      {"_meru_per_g", "meru/g"},
      {"_arcsec_per_h", "″/h"},
      {"_m_s_sqrt_h", "m/s/√h"},
      {"_dph_per_h", "deg/h²"},
      {"_per_sqrt_h", "/√h"},
      {"_arcsec", "arcsec"},
      {"_hours", "h"},
      {"_m_s2", "m/s²"},
      {"_meru", "meru"},
      {"_dpsh", "deg/√h"},
      {"_ppm", "ppm"},
      {"_deg", "deg"},
      {"_dph", "deg/h"},
      {"_hz", "Hz"},
      {"_ug", "µg"},
      {"_s", "s"},
      {"_m", "m"},
      {"_h", "h"},
  };
  const auto dot = key.rfind('.');
  std::string leaf = dot == std::string::npos ? key : key.substr(dot + 1);
  std::string unit;
  for (const auto& [suffix, name] : suffixes) {
    const std::string sfx(suffix);
    if (leaf.size() > sfx.size() && leaf.compare(leaf.size() - sfx.size(), sfx.size(), sfx) == 0) {
      leaf.resize(leaf.size() - sfx.size());
      unit = name;
      break;
    }
  }
  std::replace(leaf.begin(), leaf.end(), '_', ' ');
  // A noise key names its component: gyro.noise.white.arw_dpsh → "white: arw".
  std::string table = dot == std::string::npos ? "" : key.substr(0, dot);
  if (table.rfind("gyro.noise.", 0) == 0) {
    table = table.substr(table.rfind('.') + 1);
    std::replace(table.begin(), table.end(), '_', ' ');
    leaf = table + ": " + leaf;
  }
  return unit.empty() ? leaf : leaf + " (" + unit + ")";
}

// A budget term as people name it (design/error_budget.hpp names: e1..e5 and the noise components).
std::string term_label(const BudgetTerm& t) {
  static const std::pair<const char*, const char*> names[] = {{"e1", "e1 East tilt rate"},
                                                              {"e3", "e3 North tilt"},
                                                              {"e4", "e4 polar motion"},
                                                              {"e5", "e5 latitude used"},
                                                              {"deterministic", "deterministic (noise-free)"},
                                                              {"white", "white noise (ARW)"},
                                                              {"gauss_markov", "Gauss–Markov drift"},
                                                              {"rate_random_walk", "rate random walk"},
                                                              {"bias_instability", "bias instability"},
                                                              {"quantization", "quantisation"},
                                                              {"turn_on_bias", "turn-on bias"},
                                                              {"scale_factor", "scale factor"}};
  const std::string base = t.name.substr(0, t.name.find('['));
  std::string label = t.name;
  for (const auto& [n, l] : names)
    if (base == n) label = l + t.name.substr(base.size());
  std::replace(label.begin(), label.end(), '_', ' ');
  return label + (t.random ? " (1σ)" : "");
}

}  // namespace

void write_sweep_plot(const std::string& path, const BudgetSweep& s) {
  if (s.budgets.empty()) return;
  const std::string xlabel = key_axis_label(s.resolved_key);
  PlotSpec spec;
  spec.title = fmt::format("Azimuth error budget against {}", xlabel.substr(0, xlabel.find(" (")));
  spec.xlabel = xlabel;
  spec.ylabel = "|error| or 1σ (arcsec)";
  spec.logy = true;
  spec.size = {1100, 650};
  spec.extra = {"set key at screen 0.69, screen 0.9 left top Left reverse spacing 1.25",
                "set lmargin at screen 0.08\nset rmargin at screen 0.66"};
  const std::size_t n = s.budgets.front().terms.size();
  // Below 1e-9 of the largest total a term is rounding (the noise-free error of an exact
  // estimator, ~1e-12″): counted as zero, so that it does not stretch the log axis by 10 decades.
  double biggest = 0;
  for (const auto& b : s.budgets) biggest = std::max(biggest, b.total_rss_rad / u::arcsec);
  const double floor = 1e-9 * biggest;
  std::vector<std::string> zero, gaps;
  for (std::size_t k = 0; k < n; ++k) {
    const BudgetTerm& term = s.budgets.front().terms[k];
    PlotSeries ps;
    ps.title = term_label(term);
    ps.dash_type = term.random ? 2 : 1;  // random terms (1σ) dashed, deterministic ones solid
    for (std::size_t i = 0; i < s.values.size(); ++i) {
      const double v = std::abs(s.budgets[i].terms[k].value_rad) / u::arcsec;
      if (v > floor) {  // log axis: zero terms are left out
        ps.x.push_back(s.values[i]);
        ps.y.push_back(v);
      }
    }
    if (ps.x.empty())
      zero.push_back(term_label(term));
    else {
      if (ps.x.size() < s.values.size()) gaps.push_back(term_label(term));
      ps.colour = series_colour(spec.series.size() % 6);  // black is the total's
      spec.series.push_back(ps);
    }
  }
  PlotSeries total;
  total.title = "total RSS";
  total.style = "lines";
  total.colour = PlotColour::black;
  total.line_width = 4;
  for (std::size_t i = 0; i < s.values.size(); ++i) {
    total.x.push_back(s.values[i]);
    total.y.push_back(s.budgets[i].total_rss_rad / u::arcsec);
  }
  // The total first: drawn under the terms, so a term that makes up the whole of it still shows.
  spec.series.insert(spec.series.begin(), total);
  std::string note;
  auto list = [](const std::vector<std::string>& v) {
    std::string o;
    for (const auto& x : v) o += (o.empty() ? "" : ", ") + x;
    return o;
  };
  if (!zero.empty()) note = "zero over the sweep (not drawn on the log axis): " + list(zero);
  if (!gaps.empty()) note += (note.empty() ? "" : "; ") + std::string("zero at some values (gaps): ") + list(gaps);
  if (!note.empty()) note += " (zero: below 1e-9 of the largest total)";
  if (!note.empty())
    spec.extra.insert(spec.extra.end(),
                      {"set bmargin 6", "set label 100 " + gp_text(note) + " at screen 0.01, screen 0.03 font ',11'"});
  write_plot(path, spec);
}

std::string sweep_output(const BudgetSweep& s, const std::string& csv, const std::string& plot, bool json) {
  if (!csv.empty()) write_sweep_csv(csv, s);
  if (!plot.empty()) write_sweep_plot(plot, s);
  return json ? sweep_json(s) + "\n" : sweep_table(s);
}

std::string budget_output(const BudgetOutcome& b, bool json) {
  return json ? budget_json(b.scenario, b.noise, b.first_order, &b.error) + "\n"
              : budget_table(b.scenario, b.noise, b.first_order) + error_budget_lines(b.error);
}

std::string budget_print(const BudgetRequest& request, const std::string& sweep, const std::string& csv,
                         const std::string& plot, bool json) {
  if (!sweep.empty()) return sweep_output(run_budget_sweep(request.scenario, sweep), csv, plot, json);
  if (!csv.empty() || !plot.empty()) throw Error::about("csv", "csv and plot need sweep", {"plot", "sweep"});
  return budget_output(run_budget(request), json);
}

}  // namespace meridian::inline report
