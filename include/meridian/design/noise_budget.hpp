#pragma once
/// \file noise_budget.hpp
/// Exact azimuth-error variance of a linear azimuth estimator from the gyro noise, per component
/// and in total, beside the report's own formula and printed table. Any schedule: the report's
/// difference for its four positions, OLS or GLS on the dwell means for every schedule
/// (least_squares.hpp).
///
/// Model: the estimator is linear in the dwell means, A_hat = offset + c w^T m. For the report's
/// estimator w = (1, -1, 1, -1)/4 (any dwell lengths, any slews), c = -1/(cos L W_z), and the azimuth
/// error from noise is e2 = -sec L sigma / W_z with sigma = w^T (noise part of m) (docs/theory.md §4),
/// so Var e2 = sec^2 L  w^T Sigma w / W_z^2; for ols/gls, w is the azimuth row of the gain and c = 1.
/// Sigma = schedule_mean_covariance(model, schedule) (exact, noise_model.hpp). L is the latitude
/// given to the estimator and W_z its Earth rate. The scale-factor component adds
/// sigma_s^2 (c w^T d)^2, d = noise-free dwell means (it multiplies the output).
/// Exact for the linear estimators; the asin inversion (or the nonlinear least squares of
/// `meridian solve`) differs by O(e2 * eps_D^2) (resp. O(e2^2)).
///
/// The report's own formula (Rhoades 1972 p. 8) for a Gauss-Markov term is
/// E[e2^2] = sec^2 L N T / (16 W_z^2) with T the sequence length; its printed table (45 deg,
/// T = 10 min) reads 9.0 / 4.5 / 0.9 arcsec^2 for production / state of the art / future. Both are
/// reported beside the exact value, labelled; they are not used in any total.

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "meridian/estimate/least_squares.hpp"
#include "meridian/model/scenario.hpp"

namespace meridian::inline sim {
struct SimulationResult;
}

namespace meridian::inline design {

struct NoiseBudgetTerm {
  std::string name;            ///< component ("white", "gauss_markov", "bias_instability[2]", ...)
  std::string preset;          ///< Gauss-Markov preset name, if any
  double variance_rad2 = 0.0;  ///< exact Var e2 from this component, rad^2
  double sigma_rad = 0.0;      ///< its square root
  std::optional<double> report_formula_variance_rad2;     ///< sec^2 L N T/(16 W_z^2) (GM terms only)
  std::optional<double> report_printed_variance_arcsec2;  ///< the report's table value (presets only)
};

struct NoiseBudget {
  AzimuthEstimator estimator = AzimuthEstimator::report;
  std::vector<double> weights;      ///< estimator weights on the dwell means (W = w^T m)
  double azimuth_per_rate_s = 0.0;  ///< d(azimuth)/dW: report -1/(cos L W_z) (s); ols/gls 1
  double offset_rad = 0.0;          ///< A_hat = offset + azimuth_per_rate_s * w^T m (ols/gls: A0 - w h(A0))
  double crb_variance_rad2 = 0.0;   ///< Cramér–Rao bound of the schedule (additive components), rad^2
  /// ols/gls: the estimator's exact noise-free error (simulated dwell means), rad. The report's
  /// estimator has the first-order terms e1..e5 instead (design/budget.hpp).
  std::optional<double> noise_free_error_rad;
  Eigen::MatrixXd dwell_mean_covariance;             ///< Sigma of the additive components, rad^2/s^2
  std::vector<double> noise_free_dwell_means_rad_s;  ///< d (for the scale-factor term)
  std::vector<NoiseBudgetTerm> terms;
  double random_total_variance_rad2 = 0.0;
  double random_total_sigma_rad = 0.0;
};

/// The report's estimator weights for a schedule: (1, -1, 1, -1)/4 for the report's four positions;
/// throws meridian::Error for other schedules.
std::vector<double> four_position_weights(const Schedule& schedule);

/// The estimator a budget uses when none is named: the report's for its four positions (Eq. 2),
/// OLS otherwise (for the four positions the two are the same weights, docs/theory.md §3).
AzimuthEstimator default_estimator(const Schedule& schedule);

/// The noise budget of a scenario (its [gyro.noise]) for default_estimator(schedule); an empty
/// model gives no terms and zero totals.
NoiseBudget noise_budget(const Scenario& sc);
/// The same for a named estimator; `report` throws meridian::Error unless the schedule is the
/// report's four positions; every schedule must observe azimuth and bias (>= 2 input axes).
/// `noise_free`: the scenario's simulation when the caller has run it already (its noise-free
/// dwell means are used; without it the budget simulates when it needs them).
NoiseBudget noise_budget(const Scenario& sc, AzimuthEstimator estimator, const SimulationResult* noise_free = nullptr);

/// Var e2 (rad^2) of the default estimator for a model (all components, scale factor too).
double azimuth_noise_variance(const Scenario& sc, const NoiseModel& model);

}  // namespace meridian::inline design
