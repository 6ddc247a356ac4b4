#include "meridian/report/budget_sweep.hpp"

#include <cmath>
#include <fmt/format.h>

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
  for (const auto& t : s.budgets.front().terms) o += " " + pad_left(t.name, 13);
  o += fmt::format(" {:>13} {:>13}  dominant\n", "random RSS", "total RSS");
  for (std::size_t i = 0; i < s.values.size(); ++i) {
    const ErrorBudget& b = s.budgets[i];
    o += fmt::format("{:>14.6g}", s.values[i]);
    for (const auto& t : b.terms) o += fmt::format(" {:>+13.5f}", t.value_rad / u::arcsec);
    o += fmt::format(" {:>13.5f} {:>13.5f}  {}\n", b.random_sigma_rad / u::arcsec, b.total_rss_rad / u::arcsec,
                     b.dominant);
  }
  return o;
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
  return o;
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

void write_sweep_plot(const std::string& path, const BudgetSweep& s) {
  PlotSpec spec{fmt::format("Error budget against {}", s.resolved_key),
                s.resolved_key,
                "|error| or 1σ (arcsec)",
                "",
                false,
                true,
                {},
                {"set key outside right top"}};
  spec.width = 1100;
  if (s.budgets.empty()) return;
  const std::size_t n = s.budgets.front().terms.size();
  for (std::size_t k = 0; k < n; ++k) {
    PlotSeries ps{s.budgets.front().terms[k].name + (s.budgets.front().terms[k].random ? " (1σ)" : ""),
                  {},
                  {},
                  {},
                  {},
                  "linespoints",
                  1};
    for (std::size_t i = 0; i < s.values.size(); ++i) {
      const double v = std::abs(s.budgets[i].terms[k].value_rad) / u::arcsec;
      if (v > 0) {  // log axis: zero terms are left out
        ps.x.push_back(s.values[i]);
        ps.y.push_back(v);
      }
    }
    if (!ps.x.empty()) spec.series.push_back(ps);
  }
  PlotSeries total{"total RSS", {}, {}, {}, {}, "lines", 1};
  for (std::size_t i = 0; i < s.values.size(); ++i) {
    total.x.push_back(s.values[i]);
    total.y.push_back(s.budgets[i].total_rss_rad / u::arcsec);
  }
  spec.series.push_back(total);
  write_plot(path, spec);
}

}  // namespace meridian::inline report
