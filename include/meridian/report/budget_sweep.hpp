#pragma once
// `meridian budget --sweep KEY=RANGE` (design/sweep.hpp run_budget_sweep): the whole error budget
// against one scenario key, as a table, JSON text, CSV and a plot.
#include <string>

#include "meridian/design/error_budget.hpp"
#include "meridian/design/requests.hpp"
#include "meridian/design/sweep.hpp"

namespace meridian::inline report {

std::string sweep_table(const BudgetSweep& s);
std::string sweep_json(const BudgetSweep& s);
/// One row per value: the key, the RSS and every term (arcsec), written atomically.
void write_sweep_csv(const std::string& path, const BudgetSweep& s);
/// RSS and terms against the key (gnuplot; SVG or PNG), written atomically.
void write_sweep_plot(const std::string& path, const BudgetSweep& s);
/// The combined budget as lines for a table (dominant term, RSS, per-term causes).
std::string error_budget_lines(const ErrorBudget& b);
/// What `budget --sweep` makes of a sweep: the CSV and the plot written where a path is given
/// ("" = none), then the text, the JSON object and a newline or the table.
std::string sweep_output(const BudgetSweep& s, const std::string& csv, const std::string& plot, bool json);
/// What `budget` prints of a budget: the JSON object and a newline, or the table and the combined budget's lines.
std::string budget_output(const BudgetOutcome& b, bool json);
/// What `budget` prints for a request: with a `sweep` (KEY=RANGE, parse_sweep) the sweep of its
/// scenario file (sweep_output), else its budget (budget_output). A csv or plot path is for a sweep:
/// without one it is an Error about csv (naming plot and sweep too), before anything is computed.
std::string budget_print(const BudgetRequest& request, const std::string& sweep, const std::string& csv,
                         const std::string& plot, bool json);

}  // namespace meridian::inline report
