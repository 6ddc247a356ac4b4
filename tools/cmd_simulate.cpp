// meridian simulate: exact simulation of a scenario file, the report's estimator and the budget.
// With a [gyro.noise] model the run draws one noise realisation from --seed.

#include <iostream>

#include "commands.hpp"
#include "meridian/sim/sample_log.hpp"
#include "meridian/sim/stochastic_noise.hpp"
#include "progress.hpp"
#include "meridian/model/noise_model.hpp"
#include "meridian/core/error.hpp"
#include "meridian/report/output.hpp"
#include "meridian/report/run_report.hpp"

namespace meridian::cli {

Runner register_simulate(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "simulate", "Simulate a scenario file exactly, estimate the azimuth, and set the error beside e1..e5");
  struct Opts {
    std::string file, log;
    std::uint64_t seed = 1;
    bool json = false, no_noise = false;
  };
  auto o = std::make_shared<Opts>();
  cmd->add_option("scenario", o->file, "scenario file (TOML; see README, 'Scenario file')")->required();
  cmd->add_flag("--json", o->json, "print one JSON object instead of a table");
  cmd->add_option("--log", o->log,
                  "also write the sample stream to this CSV file (streamed, written atomically; docs/noise.md)");
  cmd->add_option("--seed", o->seed, "64-bit seed of the noise realisation (default 1; same seed, same samples)");
  cmd->add_flag("--no-noise", o->no_noise, "ignore [gyro.noise] (noise-free run)");
  return [o]() {
    const Scenario sc = load_scenario(o->file);
    if (sc.earth_orientation.predicted)  // [earth] epoch_utc + eop_file used an IERS prediction
      std::cerr << "meridian: warning: " << sc.earth_orientation.eop_file << ": predicted (P) polar motion used at "
                << sc.earth_orientation.epoch_utc << "\n";
    SimulationOptions opt;
    std::unique_ptr<GyroNoise> noise;
    std::optional<std::uint64_t> seed;
    if (!sc.noise.empty() && !o->no_noise) {
      noise = make_gyro_noise(sc.noise, o->seed);
      opt.noise = noise.get();
      seed = o->seed;
    }
    // --log streams the samples as they are simulated (sim/sample_log.hpp): memory does not grow
    // with the sequence, and the log appears only when complete.
    std::unique_ptr<SampleLogWriter> log;
    TerminalProgress progress("simulate");
    if (!o->log.empty()) {
      log = std::make_unique<SampleLogWriter>(o->log, sc, seed);
      opt.sink = log.get();
      opt.progress = progress.callback();
    }
    const GyrocompassRun run = run_gyrocompass(sc, opt);
    progress.clear();
    if (log) log->commit();
    std::cerr << warning_lines(run.warnings);
    if (o->json)
      std::cout << run_json(sc, run, seed) << "\n";
    else
      std::cout << run_table(sc, run, seed);
    return 0;
  };
}

}  // namespace meridian::cli
