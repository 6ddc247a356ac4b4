// Sweeps over scenario keys: syntax, key resolution, and that the swept scenario really changes.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <utility>
#include <vector>

#include "meridian/design/budget.hpp"
#include "meridian/design/error_budget.hpp"
#include "meridian/core/error.hpp"
#include "meridian/design/sweep.hpp"
#include "meridian/core/units.hpp"
#include "meridian/report/budget_sweep.hpp"

using namespace meridian;
namespace u = meridian::units;

TEST(Sweep, ParsesRangesAndLists) {
  const SweepSpec a = parse_sweep("latitude_deg=0:85:5");
  EXPECT_EQ(a.key, "latitude_deg");
  ASSERT_EQ(a.values.size(), 18u);
  EXPECT_DOUBLE_EQ(a.values.back(), 85.0);
  const SweepSpec b = parse_sweep("schedule.dwell_s=30,60,120");
  ASSERT_EQ(b.values.size(), 3u);
  EXPECT_DOUBLE_EQ(b.values[2], 120.0);
  EXPECT_EQ(parse_sweep("x=0.1:0.3:0.1").values.size(), 3u);  // inclusive despite rounding
  EXPECT_THROW(parse_sweep("latitude_deg"), Error);
  EXPECT_THROW(parse_sweep("a=1:2"), Error);
  EXPECT_THROW(parse_sweep("a=1:5:-1"), Error);
  EXPECT_THROW(parse_sweep("a=1,x"), Error);
}

TEST(Sweep, TanLAndSecLBehaviourAcrossLatitude) {
  const ScenarioTemplate t(std::string(default_scenario_toml()), "<embedded default>");
  EXPECT_EQ(t.resolve_key("latitude_deg"), "site.latitude_deg");
  for (double lat : {0.0, 30.0, 60.0, 80.0}) {
    const Scenario sc = t.with("latitude_deg", lat);
    const FirstOrderBudget b = first_order_budget(sc);
    const double L = lat * u::deg;
    EXPECT_NEAR(b.e3_geometric_rad, std::tan(L) * 2.0 * u::arcsec, 1e-18);
    EXPECT_NEAR(b.e1_rad, -sc.platform.rate.eps_E / (std::cos(L) * u::earth_rate), 1e-18);
  }
  const Scenario d = t.with("schedule.dwell_s", 60.0);
  EXPECT_DOUBLE_EQ(d.schedule.total_s(), 240.0);
  const Scenario n = t.with("platform.tilt_rate_north_arcsec_per_h", 1.0);  // a key absent from the file
  EXPECT_DOUBLE_EQ(n.platform.rate.eps_N, u::arcsec_per_h);
  EXPECT_THROW(t.resolve_key("nonexistent_key"), Error);
  EXPECT_THROW(t.with("site.latitude_deg", 95.0), Error);  // validated like any scenario
}

TEST(Sweep, BudgetAcrossLatitudeFollowsTanLAndSecL) {
  // A scenario with North tilt, East tilt rate and production drift: e3 ∝ tan L, e1 and the random
  // 1 sigma ∝ sec L (Var e2 = sec^2 L w'Sw / W_z^2 with w'Sw independent of latitude).
  const std::string text(default_scenario_toml());  // has the production-class Gauss-Markov drift
  std::string t = text;
  t.replace(t.find("pendulosity_sra_meru_per_g = 10.0"), 33, "pendulosity_sra_meru_per_g = 0.0");
  const ScenarioTemplate tmpl(t, "sweep.toml");
  const ErrorBudget b0 = error_budget(tmpl.with("latitude_deg", 0.0));
  for (double lat : {20.0, 45.0, 70.0}) {
    const ErrorBudget b = error_budget(tmpl.with("latitude_deg", lat));
    const double L = lat * u::deg;
    auto term = [](const ErrorBudget& e, const std::string& n) {
      for (const auto& x : e.terms)
        if (x.name == n) return x.value_rad;
      ADD_FAILURE() << n;
      return 0.0;
    };
    EXPECT_NEAR(term(b, "e3"), std::tan(L) * 2.0 * u::arcsec, 1e-15);
    EXPECT_NEAR(term(b, "e1") * std::cos(L), term(b0, "e1"), 1e-15);
    EXPECT_NEAR(b.random_sigma_rad * std::cos(L), b0.random_sigma_rad, 1e-12 * b0.random_sigma_rad);
    EXPECT_EQ(b.dominant, "gauss_markov");
  }
}

// budget's one call (report/budget_sweep.hpp budget_print): a CSV or plot path needs a sweep, and
// is refused before any work, naming the fields a front end spells as its own; without a sweep the
// budget is printed, with one the sweep of the scenario file.
TEST(Sweep, BudgetPrintIsTheBudgetOrTheSweep) {
  BudgetRequest r;
  r.scenario = "no-such-scenario.toml";  // not read: the refusal comes first
  for (const auto& [csv, plot] : {std::pair<std::string, std::string>{"t.csv", ""}, {"", "t.svg"}}) {
    try {
      budget_print(r, "", csv, plot, false);
      ADD_FAILURE() << "csv '" << csv << "', plot '" << plot << "' without a sweep";
    } catch (const Error& e) {
      EXPECT_EQ(e.fields(), (std::vector<std::string>{"csv", "plot", "sweep"})) << e.what();
    }
  }
  const std::filesystem::path file = std::filesystem::temp_directory_path() / "meridian_budget_print.toml";
  std::ofstream(file) << default_scenario_toml();
  r.scenario = file.string();
  EXPECT_EQ(budget_print(r, "", "", "", false), budget_output(run_budget(r), false));
  EXPECT_EQ(budget_print(r, "", "", "", true), budget_output(run_budget(r), true));
  const std::string swept = budget_print(r, "latitude_deg=0:40:20", "", "", false);
  EXPECT_EQ(swept, sweep_table(run_budget_sweep(r.scenario, "latitude_deg=0:40:20")));
  EXPECT_NE(swept, budget_print(r, "", "", "", false));
  std::filesystem::remove(file);
}
