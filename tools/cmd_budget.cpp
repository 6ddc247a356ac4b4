// meridian budget: flags -> BudgetRequest -> budget_print (report/budget_sweep.hpp: run_budget, or
// the sweep) -> print. The random-error budget of the schedule's estimator (exact, per noise component,
// beside the report's formula and table) and the deterministic e1..e5 (report's four positions) or
// the noise-free error (other schedules).
#include "commands.hpp"
#include "meridian/design/requests.hpp"
#include "meridian/report/budget_sweep.hpp"

namespace meridian::cli {

Runner register_budget(CLI::App& app, FieldFlags& f) {
  auto* cmd = app.add_subcommand(
      "budget", "Error budget of a scenario: exact 1σ of each gyro-noise term, the report's N T/16 and table, e1..e5");
  struct Opts {
    BudgetRequest req;
    std::string sweep, csv, plot;
    bool json = false;
  };
  auto o = std::make_shared<Opts>();
  cmd->add_option("scenario", o->req.scenario, "scenario file (TOML; noise in [gyro.noise], docs/noise.md)")
      ->required();
  cmd->add_flag("--json", o->json, "print one JSON object instead of a table");
  cmd->add_option("--estimator", o->req.estimator,
                  "report (the four positions only; their default), ols (default otherwise) or gls")
      ->check(CLI::IsMember({"report", "ols", "gls"}));
  cmd->add_option(f("--sweep"), o->sweep,
                  "sweep one numeric key: KEY=start:stop:step or KEY=v1,v2,... (e.g. latitude_deg=0:85:5, "
                  "schedule.dwell_s=30:600:30)");
  cmd->add_option(f("--csv"), o->csv, "with --sweep: also write the table as CSV (atomically)");
  cmd->add_option(f("--plot"), o->plot, "with --sweep: plot the terms against the key (SVG or PNG, gnuplot)");
  return [o]() {
    std::cout << budget_print(o->req, o->sweep, o->csv, o->plot, o->json);
    return 0;
  };
}

}  // namespace meridian::cli
