// Exact azimuth-error variance of a linear azimuth estimator from the gyro noise (noise_budget.hpp).
#include "meridian/design/noise_budget.hpp"

#include <cmath>

#include "meridian/core/error.hpp"
#include "meridian/sim/simulate.hpp"
#include "meridian/core/units.hpp"

namespace meridian::inline design {

namespace u = units;

std::vector<double> four_position_weights(const Schedule& schedule) {
  if (!schedule.is_report_four_position())
    throw Error(
        "the report's estimator W = (W1 - W2 + W3 - W4)/4 needs the report's four positions "
        "(schedule.positions = \"four-position\"); use the ols or gls estimator for this schedule");
  return report_difference_weights();
}

AzimuthEstimator default_estimator(const Schedule& schedule) {
  return schedule.is_report_four_position() ? AzimuthEstimator::report : AzimuthEstimator::ols;
}

namespace {

// Rhoades (1972) p. 8 table at 45 deg, T = 10 min: printed "variances" of e2 (arcsec^2).
std::optional<double> printed_table_value(const std::string& preset) {
  if (preset == "production") return 9.0;
  if (preset == "state_of_the_art") return 4.5;
  if (preset == "future") return 0.9;
  return std::nullopt;
}

// One additive component's term: Var = scale^2 w^T Sigma_comp w, and the report's N T/16 beside it.
NoiseBudgetTerm component_term(const Scenario& sc, const NoiseComponent& comp, const NoiseBudget& b) {
  NoiseBudgetTerm t;
  t.name = comp.name;
  const double c = b.azimuth_per_rate_s;
  t.variance_rad2 = c * c * sandwich_variance(b.weights, schedule_mean_covariance(comp.model, sc.schedule));
  t.sigma_rad = std::sqrt(t.variance_rad2);
  if (comp.model.gauss_markov.size() == 1) {
    const GaussMarkovTerm& g = comp.model.gauss_markov[0];
    t.preset = g.preset;
    // The report's E e2^2 = sec^2 L N T / (16 W_z^2) (p. 8), always with the report's sensitivity.
    const double r = report_difference_scale(sc.site.latitude_used_rad, sc.earth.rate_rad_s);
    t.report_formula_variance_rad2 = r * r * g.psd_rad2_s3 * sc.schedule.total_s() / 16.0;
    t.report_printed_variance_arcsec2 = printed_table_value(g.preset);
  }
  return t;
}

}  // namespace

NoiseBudget noise_budget(const Scenario& sc) { return noise_budget(sc, default_estimator(sc.schedule)); }

NoiseBudget noise_budget(const Scenario& sc, AzimuthEstimator estimator, const SimulationResult* noise_free) {
  NoiseBudget b;
  b.estimator = estimator;
  b.dwell_mean_covariance = schedule_mean_covariance(sc.noise, sc.schedule);
  const AzimuthWeights aw = azimuth_weights(sc, estimator, b.dwell_mean_covariance);
  b.weights = aw.weights;
  b.azimuth_per_rate_s = aw.scale;
  b.offset_rad = aw.offset_rad;
  b.crb_variance_rad2 = aw.crb_variance_rad2;
  for (const NoiseComponent& comp : additive_components(sc.noise)) b.terms.push_back(component_term(sc, comp, b));
  std::optional<SimulationResult> own;  // the exact noise-free dwell means d, when needed
  const SimulationResult* sim = noise_free;
  if (!sim && (estimator != AzimuthEstimator::report || sc.noise.scale_factor_sigma > 0))
    sim = &own.emplace(simulate(sc));
  if (estimator != AzimuthEstimator::report) {
    double wd = 0;
    for (std::size_t k = 0; k < b.weights.size(); ++k) wd += b.weights[k] * sim->position_truth_rates_rad_s[k];
    b.noise_free_error_rad = b.offset_rad + b.azimuth_per_rate_s * wd - sc.platform.attitude_mid.eps_D;
  }
  if (sc.noise.scale_factor_sigma > 0) {
    b.noise_free_dwell_means_rad_s = sim->position_truth_rates_rad_s;
    double wd = 0;
    for (std::size_t k = 0; k < b.weights.size(); ++k) wd += b.weights[k] * sim->position_truth_rates_rad_s[k];
    NoiseBudgetTerm t;
    t.name = "scale_factor";
    const double s = sc.noise.scale_factor_sigma, c = b.azimuth_per_rate_s;
    t.variance_rad2 = c * c * s * s * wd * wd;  // the error s (w^T d) scale of m = (1 + s) d
    t.sigma_rad = std::sqrt(t.variance_rad2);
    b.terms.push_back(t);
  }
  // Components are independent: variances add (the cross-covariances are zero).
  for (const auto& t : b.terms) b.random_total_variance_rad2 += t.variance_rad2;
  b.random_total_sigma_rad = std::sqrt(b.random_total_variance_rad2);
  return b;
}

double azimuth_noise_variance(const Scenario& sc, const NoiseModel& model) {
  Scenario s = sc;
  s.noise = model;
  return noise_budget(s).random_total_variance_rad2;
}

}  // namespace meridian::inline design
