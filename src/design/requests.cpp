// The scenario jobs' requests (design/requests.hpp): a request to one result.
#include "meridian/design/requests.hpp"

#include <fmt/format.h>
#include <memory>

#include "meridian/core/error.hpp"
#include "meridian/core/units.hpp"
#include "meridian/estimate/least_squares.hpp"
#include "meridian/io/atomic_file.hpp"
#include "meridian/io/input_file.hpp"
#include "meridian/sim/sample_log.hpp"
#include "meridian/sim/stochastic_noise.hpp"

namespace meridian::inline design {

namespace {

Scenario scenario_of(const std::optional<Scenario>& data, const std::string& file) {
  return data ? *data : load_scenario(file);
}

std::optional<AzimuthEstimator> estimator_of(const std::string& name) {
  if (name.empty()) return std::nullopt;
  return parse_azimuth_estimator(name);
}

}  // namespace

SimulationOutcome run_simulation(const SimulationRequest& r) {
  SimulationOutcome out;
  out.scenario = scenario_of(r.scenario_data, r.scenario);
  const Scenario& sc = out.scenario;
  if (sc.earth_orientation.predicted)  // [earth] epoch_utc + eop_file used an IERS prediction
    out.warnings.push_back(fmt::format("{}: predicted (P) polar motion used at {}", sc.earth_orientation.eop_file,
                                       sc.earth_orientation.epoch_utc));
  SimulationOptions opt;
  opt.keep_samples = r.keep_samples;
  std::unique_ptr<GyroNoise> noise;
  if (!sc.noise.empty() && !r.no_noise) {
    noise = make_gyro_noise(sc.noise, r.seed);
    opt.noise = noise.get();
    out.seed = r.seed;
  }
  std::unique_ptr<SampleLogWriter> log;
  if (!r.log.empty()) {
    log = std::make_unique<SampleLogWriter>(r.log, sc, out.seed);
    opt.sink = log.get();
    opt.progress = r.progress;
  }
  out.run = run_gyrocompass(sc, opt);
  if (log) log->commit();
  out.warnings.insert(out.warnings.end(), out.run.warnings.begin(), out.run.warnings.end());
  return out;
}

SimulationRequest demo_request() {
  SimulationRequest r;
  r.scenario_data = default_scenario();
  r.seed = kDemoSeed;
  return r;
}

BudgetOutcome run_budget(const BudgetRequest& r) {
  BudgetOutcome out;
  out.scenario = scenario_of(r.scenario_data, r.scenario);
  const std::optional<AzimuthEstimator> est = estimator_of(r.estimator);
  out.noise = est ? noise_budget(out.scenario, *est) : noise_budget(out.scenario);
  out.first_order = first_order_budget(out.scenario);
  out.error = error_budget(out.scenario, est);
  return out;
}

MonteCarloOutcome run_montecarlo(const MonteCarloRequest& r) {
  if (!(r.confidence > 0 && r.confidence < 1))
    throw Error::about("confidence", fmt::format("confidence {:g}: expected a level in (0, 1)", r.confidence));
  MonteCarloOutcome out;
  out.scenario = scenario_of(r.scenario_data, r.scenario);
  MonteCarloOptions opt;
  opt.trials = r.trials;
  opt.seed = r.seed;
  opt.threads = r.threads;
  opt.estimator = estimator_of(r.estimator);
  opt.confidence = r.confidence;
  opt.progress = r.progress;
  opt.method = parse_mc_method(r.method);
  out.result = run_montecarlo(out.scenario, opt);
  return out;
}

DesignOutcome run_design(const DesignRequest& r) {
  if (!(r.target_arcsec > 0))
    throw Error::about("target_arcsec",
                       fmt::format("target_arcsec {:g}: expected an azimuth 1 sigma > 0 arcsec", r.target_arcsec));
  if (r.estimator != "ols" && r.estimator != "gls")
    throw Error::about("estimator", fmt::format("estimator '{}': expected ols or gls", r.estimator));
  if (!r.write_scenario.empty() && (!r.optimize || r.scenario_data))
    throw Error::about("write_scenario", "write_scenario needs optimize and a scenario file", {"optimize"});
  DesignOutcome out;
  out.scenario = scenario_of(r.scenario_data, r.scenario);
  const Scenario& sc = out.scenario;
  DesignOptions& opt = out.options;
  opt.estimator = r.estimator == "gls" ? DesignEstimator::gls : DesignEstimator::ols;
  opt.min_total_s = r.min_total_s;
  opt.max_total_s = r.max_total_s;
  opt.carousel_period_s = r.carousel_period_s;
  opt.total_s = r.total_s;
  if (!r.families.empty()) {
    opt.families.clear();
    for (const auto& f : r.families) opt.families.push_back(parse_schedule_family(f));
  }
  if (r.optimize) {
    opt.total_s = r.total_s.value_or(sc.schedule.total_s());
    out.optimized = optimize_schedule(sc, *opt.total_s, opt.estimator);
    if (!r.write_scenario.empty())
      write_file_atomic(r.write_scenario,
                        scenario_with_schedule(read_text_file(r.scenario, "scenario file"), *out.optimized));
  }
  out.result = design_schedule(sc, r.target_arcsec * units::arcsec, opt);
  return out;
}

}  // namespace meridian::inline design
