#pragma once
/// \file requests.hpp
/// One call per scenario job, from what a user asks to its result: what `meridian simulate`,
/// `demo`, `budget`, `montecarlo` and `design` (and any other front end) ask for, in the units of
/// the field names, turned into SI here and handed to the library's functions (gyrocompass.hpp,
/// noise_budget.hpp, error_budget.hpp, montecarlo.hpp, design.hpp, optimize.hpp). A front end
/// then only prints the outcome (report/).
///
/// Every request names a scenario file (model/scenario.hpp) or, in `scenario_data`, a scenario
/// already parsed (e.g. the embedded default scenario), which wins.
///
/// Errors: meridian::Error; a message about a field names the field (Error::about: target_arcsec,
/// write_scenario, method, trials, threads, confidence, estimator, ...) so that a front end can
/// name its own spelling of it; the scenario's own errors name its file, line and key.

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "meridian/design/budget.hpp"
#include "meridian/design/design.hpp"
#include "meridian/design/error_budget.hpp"
#include "meridian/design/gyrocompass.hpp"
#include "meridian/design/montecarlo.hpp"
#include "meridian/design/noise_budget.hpp"
#include "meridian/design/optimize.hpp"
#include "meridian/model/scenario.hpp"
#include "meridian/sim/progress.hpp"

namespace meridian::inline design {

/// The seed of the demo's noise: fixed, so that the demo prints the same numbers every time.
inline constexpr std::uint64_t kDemoSeed = 1972;

/// Simulate a scenario exactly, with one realisation of its [gyro.noise] drawn from `seed`.
struct SimulationRequest {
  std::string scenario;                   ///< scenario file (TOML)
  std::optional<Scenario> scenario_data;  ///< a scenario already parsed; wins over `scenario`
  std::uint64_t seed = 1;                 ///< of the noise realisation (same seed, same samples)
  bool no_noise = false;                  ///< ignore [gyro.noise]
  std::string log;                        ///< also stream the samples to this CSV (atomically); "" = none
  bool keep_samples = false;              ///< keep every sample in the outcome (run.sim.samples), as well
  SampleProgress progress;                ///< with a log: called as samples are simulated
};

struct SimulationOutcome {
  Scenario scenario;
  GyrocompassRun run;
  std::optional<std::uint64_t> seed;  ///< the noise seed, when noise was drawn
  /// The scenario's warnings (an IERS prediction used for [earth] polar motion), then the run's.
  std::vector<std::string> warnings;
};

/// Loads the scenario, draws the noise, runs the gyrocompass (run_gyrocompass), streaming the
/// samples to `log` (sim/sample_log.hpp: memory does not grow with the sequence; the file appears
/// only when complete).
SimulationOutcome run_simulation(const SimulationRequest& request);
/// The demo: the embedded default scenario with the noise of kDemoSeed.
SimulationRequest demo_request();

/// The error budget of a scenario's schedule: exact noise terms, the report's first-order
/// budget and the whole error budget.
struct BudgetRequest {
  std::string scenario;
  std::optional<Scenario> scenario_data;
  std::string estimator;  ///< report, ols, gls; "" = the schedule's default (noise_budget.hpp)
};

struct BudgetOutcome {
  Scenario scenario;
  NoiseBudget noise;
  FirstOrderBudget first_order;
  ErrorBudget error;
};

BudgetOutcome run_budget(const BudgetRequest& request);

/// Monte Carlo of the azimuth error (montecarlo.hpp).
struct MonteCarloRequest {
  std::string scenario;
  std::optional<Scenario> scenario_data;
  std::uint64_t trials = 1000, seed = 1;
  unsigned threads = 1;
  std::string method = "samples";                              ///< samples or dwell-means
  std::string estimator;                                       ///< report, ols, gls; "" = the schedule's default
  double confidence = 0.95;                                    ///< of both intervals, in (0, 1)
  std::function<void(std::uint64_t, std::uint64_t)> progress;  ///< (trials done, total)
};

struct MonteCarloOutcome {
  Scenario scenario;
  MonteCarloResult result;
};

MonteCarloOutcome run_montecarlo(const MonteCarloRequest& request);

/// The shortest schedule meeting an azimuth target (design.hpp), optionally after searching the
/// best schedule of a fixed length (optimize.hpp).
struct DesignRequest {
  std::string scenario;
  std::optional<Scenario> scenario_data;
  double target_arcsec = 0;           ///< azimuth 1 sigma to reach, > 0
  std::string estimator = "ols";      ///< ols or gls
  std::vector<std::string> families;  ///< two-position, four-position, eight-position, carousel; {} = all
  double min_total_s = 40.0;          ///< shortest sequence considered
  double max_total_s = 4 * 3600.0;    ///< longest sequence considered
  std::optional<double> total_s;      ///< fix the total time
  double carousel_period_s = 60.0;    ///< nominal carousel revolution time
  bool optimize = false;       ///< search positions, order, angles, dwells in total_s (default: the scenario's length)
  std::string write_scenario;  ///< with optimize: write the scenario file with the winner (atomically)
};

struct DesignOutcome {
  Scenario scenario;
  DesignOptions options;  ///< as used (SI)
  DesignResult result;
  std::optional<OptimizedSchedule> optimized;
};

DesignOutcome run_design(const DesignRequest& request);

}  // namespace meridian::inline design
