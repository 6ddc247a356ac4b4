// meridian simulate: flags -> SimulationRequest -> run_simulation (design/requests.hpp) -> report:
// exact simulation of a scenario file, the report's estimator and the budget; with a [gyro.noise]
// model the run draws one noise realisation from --seed.
#include "commands.hpp"
#include "meridian/design/requests.hpp"
#include "meridian/report/output.hpp"
#include "meridian/report/run_report.hpp"

namespace meridian::cli {

Runner register_simulate(CLI::App& app, FieldFlags&) {
  auto* cmd = app.add_subcommand(
      "simulate", "Simulate a scenario file exactly, estimate the azimuth, and set the error beside e1..e5");
  struct Opts {
    SimulationRequest req;
    bool json = false;
  };
  auto o = std::make_shared<Opts>();
  cmd->add_option("scenario", o->req.scenario, "scenario file (TOML; see README, 'Scenario file')")->required();
  cmd->add_flag("--json", o->json, "print one JSON object instead of a table");
  cmd->add_option("--log", o->req.log,
                  "also write the sample stream to this CSV file (streamed, written atomically; docs/noise.md)");
  cmd->add_option("--seed", o->req.seed, "64-bit seed of the noise realisation (default 1; same seed, same samples)");
  cmd->add_flag("--no-noise", o->req.no_noise, "ignore [gyro.noise] (noise-free run)");
  return [o]() {
    ProgressLine progress = ProgressLine::on_terminal("simulate");
    SimulationRequest q = o->req;
    q.progress = progress.callback();
    const SimulationOutcome r = run_simulation(q);
    progress.clear();
    std::cerr << warning_lines(r.warnings);
    std::cout << run_output(r, o->json);
    return 0;
  };
}

}  // namespace meridian::cli
