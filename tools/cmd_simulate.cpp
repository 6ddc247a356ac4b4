// meridian simulate: exact simulation of a scenario file, the report's estimator and the budget.
// With a [gyro.noise] model the run draws one noise realisation from --seed.
#include <fmt/format.h>

#include <iostream>

#include "commands.hpp"
#include "meridian/sim/stochastic_noise.hpp"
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
  cmd->add_option("--log", o->log, "also write the sample stream to this CSV file (written atomically; docs/noise.md)");
  cmd->add_option("--seed", o->seed, "64-bit seed of the noise realisation (default 1; same seed, same samples)");
  cmd->add_flag("--no-noise", o->no_noise, "ignore [gyro.noise] (noise-free run)");
  return [o]() {
    const Scenario sc = load_scenario(o->file);
    if (sc.earth_orientation.predicted)  // [earth] epoch_utc + eop_file used an IERS prediction
      std::cerr << "meridian: warning: " << sc.earth_orientation.eop_file << ": predicted (P) polar motion used at "
                << sc.earth_orientation.epoch_utc << "\n";
    SimulationOptions opt;
    opt.keep_samples = !o->log.empty();
    // --log keeps every sample in memory (~40 B each) before writing ~100 B of text per sample.
    constexpr double kMaxLogSamples = 1e7;
    double samples = 0;
    for (std::size_t k = 0; k < sc.schedule.size(); ++k) samples += static_cast<double>(sc.schedule.samples_in(k));
    if (opt.keep_samples && samples > kMaxLogSamples)
      throw Error(fmt::format(
          "{}: --log: schedule.dwell_s x schedule.sample_rate_hz gives {:g} samples; a log holds at most {:g}", o->file,
          samples, kMaxLogSamples));
    std::unique_ptr<GyroNoise> noise;
    std::optional<std::uint64_t> seed;
    if (!sc.noise.empty() && !o->no_noise) {
      noise = make_gyro_noise(sc.noise, o->seed);
      opt.noise = noise.get();
      seed = o->seed;
    }
    const GyrocompassRun run = run_gyrocompass(sc, opt);
    if (!o->log.empty()) write_sample_log(o->log, sc, run.sim, seed);
    std::cerr << warning_lines(run.warnings);
    if (o->json)
      std::cout << run_json(sc, run, seed) << "\n";
    else
      std::cout << run_table(sc, run, seed);
    return 0;
  };
}

}  // namespace meridian::cli
