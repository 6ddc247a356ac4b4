// meridian demo: demo_request -> run_simulation (design/requests.hpp) -> report: the embedded
// default scenario (the report's four positions at 45 deg, production gyro), noise from a fixed seed.
#include "commands.hpp"
#include "meridian/design/requests.hpp"
#include "meridian/report/output.hpp"
#include "meridian/report/run_report.hpp"

namespace meridian::cli {

Runner register_demo(CLI::App& app, FieldFlags&) {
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
    const SimulationOutcome r = run_simulation(demo_request());
    std::cerr << warning_lines(r.warnings);
    std::cout << run_output(r, *json);
    if (!*json)
      std::cout << "note: the demo draws its gyro noise with the fixed seed " << kDemoSeed
                << " (`meridian simulate FILE --seed S` for others; `meridian montecarlo` for statistics)\n";
    return 0;
  };
}

}  // namespace meridian::cli
