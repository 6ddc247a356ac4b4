#include "meridian/design/gyrocompass.hpp"

#include "meridian/design/noise_budget.hpp"

namespace meridian::inline design {

GyrocompassRun run_gyrocompass(const Scenario& sc, const SimulationOptions& options) {
  GyrocompassRun run;
  run.sim = simulate(sc, options);
  run.budget = first_order_budget(sc);
  run.azimuth_true_rad = sc.platform.attitude_mid.eps_D;
  if (sc.schedule.is_report_four_position()) {
    run.estimate = estimate_four_position(run.sim.position_rates_rad_s, sc.site.latitude_used_rad, sc.earth.rate_rad_s);
    run.error_linear_rad = run.estimate->azimuth_linear_rad - run.azimuth_true_rad;
    run.error_exact_rad = run.estimate->azimuth_exact_rad - run.azimuth_true_rad;
    run.warnings = run.estimate->warnings;
    if (options.noise) {
      const FourPositionEstimate clean =
          estimate_four_position(run.sim.position_truth_rates_rad_s, sc.site.latitude_used_rad, sc.earth.rate_rad_s);
      run.e2_realised_rad = run.estimate->azimuth_linear_rad - clean.azimuth_linear_rad;
      run.budget.e2_rad = *run.e2_realised_rad;
      run.budget.total_rad += *run.e2_realised_rad;
    }
    if (!sc.noise.empty())
      run.e2_sigma_rad = noise_budget(sc, default_estimator(sc.schedule), &run.sim).random_total_sigma_rad;
  } else {
    run.warnings.push_back(
        "the schedule is not the report's four positions: the report's estimator does not "
        "apply (the solve request gives least squares on any schedule)");
  }
  if (sc.platform.disturbance)
    run.warnings.push_back(
        "[platform.disturbance] is simulated exactly but is not part of the first-order budget e1..e5: the "
        "difference between the error and the budget total is mostly the disturbance (docs/disturbances.md)");
  return run;
}

}  // namespace meridian::inline design
