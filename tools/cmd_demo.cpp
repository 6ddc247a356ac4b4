// meridian demo: the embedded default scenario (the report's four positions at 45 deg, production
// gyro), with one noise realisation from a fixed seed.
#include <iostream>

#include "commands.hpp"
#include "meridian/sim/stochastic_noise.hpp"
#include "meridian/model/noise_model.hpp"
#include "meridian/report/output.hpp"
#include "meridian/report/run_report.hpp"

namespace meridian::cli {

namespace {
constexpr std::uint64_t kDemoSeed = 1972;  // fixed: the demo prints the same numbers every time
}

Runner register_demo(CLI::App& app) {
  auto* cmd =
      app.add_subcommand("demo", "Run the embedded default scenario: Rhoades (1972) four-position gyrocompass at 45°");
  auto json = std::make_shared<bool>(false);
  auto print = std::make_shared<bool>(false);
  cmd->add_flag("--json", *json, "print one JSON object instead of a table");
  cmd->add_flag("--print-scenario", *print, "print the embedded scenario as TOML (a starting point for your own)");
  return [json, print]() {
    if (*print) {
      std::cout << default_scenario_toml();
      return 0;
    }
    const Scenario sc = default_scenario();
    SimulationOptions opt;
    std::unique_ptr<GyroNoise> noise;
    if (!sc.noise.empty()) {
      noise = make_gyro_noise(sc.noise, kDemoSeed);
      opt.noise = noise.get();
    }
    const GyrocompassRun run = run_gyrocompass(sc, opt);
    std::cerr << warning_lines(run.warnings);
    if (*json) {
      std::cout << run_json(sc, run, kDemoSeed) << "\n";
    } else {
      std::cout << run_table(sc, run, kDemoSeed);
      std::cout << "note: the demo draws its gyro noise with the fixed seed " << kDemoSeed
                << " (`meridian simulate FILE --seed S` for others; `meridian montecarlo` for statistics)\n";
    }
    return 0;
  };
}

}  // namespace meridian::cli
