#pragma once
// Each subcommand registers itself on the app and returns a function to run when it was chosen.
#include <CLI/CLI.hpp>
#include <functional>

namespace meridian::cli {

using Runner = std::function<int()>;

Runner register_demo(CLI::App& app);
Runner register_simulate(CLI::App& app);
Runner register_reproduce(CLI::App& app);
Runner register_design(CLI::App& app);
Runner register_solve(CLI::App& app);
Runner register_simulate_imu(CLI::App& app);
Runner register_budget(CLI::App& app);
Runner register_montecarlo(CLI::App& app);
Runner register_eop(CLI::App& app);
Runner register_reduce(CLI::App& app);
Runner register_calibrate(CLI::App& app);
Runner register_allan(CLI::App& app);
Runner register_completion(CLI::App& app);

}  // namespace meridian::cli
