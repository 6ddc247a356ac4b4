#pragma once
/// \file sweep.hpp
/// Parameter sweeps over any numeric scenario key: "latitude_deg=0:85:5" (start:stop:step,
/// inclusive), "schedule.dwell_s=30,60,120" (a list) or "key=value". An unqualified key is looked up
/// in the scenario file and must be unique there; otherwise give the dotted path (table.key).

#include <string>
#include <string_view>
#include <vector>

#include "meridian/design/error_budget.hpp"
#include "meridian/model/scenario.hpp"

namespace meridian::inline design {

struct SweepSpec {
  std::string key;             ///< as the user wrote it
  std::vector<double> values;  ///< in the key's own unit
};

/// Parses "key=a:b:step" | "key=v1,v2,..." | "key=v". Throws meridian::Error on bad syntax.
SweepSpec parse_sweep(std::string_view spec);

/// A scenario text with one numeric key set (dotted path or unique unqualified name), re-parsed
/// strictly. The original text is validated first, so errors name its own lines.
class ScenarioTemplate {
 public:
  ScenarioTemplate(std::string toml_text, std::string file);
  static ScenarioTemplate from_file(const std::string& path);
  /// The dotted path an unqualified key resolves to in this scenario.
  std::string resolve_key(const std::string& key) const;
  Scenario with(const std::string& key, double value) const;
  Scenario base() const;
  const std::string& file() const { return file_; }

 private:
  std::string text_, file_;
};

/// The whole error budget (error_budget.hpp) at each value of one key: `meridian budget --sweep`.
struct BudgetSweep {
  std::string key, resolved_key;  ///< as written; its dotted path in the scenario
  std::vector<double> values;     ///< in the key's own unit
  std::vector<ErrorBudget> budgets;
};

/// Parses `spec` (parse_sweep) and evaluates the budget of `scenario_file` at every value.
BudgetSweep run_budget_sweep(const std::string& scenario_file, const std::string& spec);

}  // namespace meridian::inline design
