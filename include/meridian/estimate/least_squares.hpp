#pragma once
/// \file least_squares.hpp
/// Linear estimation of the azimuth from dwell (or window) means: one measurement model, one set of
/// estimators, one variance formula. Used by design, the noise budget, the Monte Carlo and solve.
///
/// Measurement model: Rhoades 1972 Eqs. 1 and 4, written once in single_axis_model.hpp
/// (SingleAxisModel: the regressor row, the parameter names, the design matrix). Linearised at A0
/// the dwell means are m = h(A0) + H (theta - theta0) + noise with the rows of H its design rows
/// (exact derivatives; the model is linear in every parameter but A).
///
/// Estimators (a gain row g on the dwell means: A_hat = A0 + g (m - h(A0)), or, for the report's
/// difference, A_hat = scale * w^T m):
///  - report: w = (1, -1, 1, -1)/4, scale = -1/(cos L W): Rhoades (1972) Sec. 2, only for the report's
///    four positions (Eq. 2); for them it equals the OLS row exactly (docs/theory.md §3);
///  - ols: G = (H^T H)^-1 H^T;
///  - gls: G = (H^T S^-1 H)^-1 H^T S^-1 for the dwell-mean covariance S (noise_model.hpp).
/// Variance of any linear estimator under S (the sandwich): Var = g^T S g (exact for the linearised
/// estimator; the exact nonlinear estimators differ by O(noise^2)). Cramér–Rao bound on the
/// dwell means (Gaussian noise): (H^T S^-1 H)^-1, reached by GLS. chi^2 = r^T S^-1 r of residuals r.
///
/// Accuracy: the linear algebra is done with Eigen's LDLT / LLT; for the well-conditioned problems
/// here (condition of H^T S^-1 H below ~1e10) results agree with the closed forms of the tests to
/// ~1e-12 relative.

#include <span>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "meridian/core/frames.hpp"
#include "meridian/core/units.hpp"
#include "meridian/estimate/single_axis_model.hpp"
#include "meridian/model/scenario.hpp"

namespace meridian::inline estimate {

/// H (n x SingleAxisModel::size()) of the measurement model at azimuth A0 (rad), latitude L (rad,
/// |L| < kMaxLatitudeDeg), Earth rate W (rad/s): SingleAxisModel(L, W, options).design_matrix. Row k
/// uses triads[k] and, with a drift, the dwell's mean time t_mid_s[k] (s; may be empty otherwise).
/// Column 0 is dm/dA (rad/s per rad); exact.
Eigen::MatrixXd azimuth_design_matrix(std::span<const Triad> triads, double latitude_rad, double earth_rate_rad_s,
                                      double azimuth_rad, const AzimuthModelOptions& options = {},
                                      std::span<const double> t_mid_s = {});

/// h(A0): the model's noise-free dwell means at azimuth A0 with B = d = k = 0 (rad/s); Eqs. 1, 4
/// (SingleAxisModel::mean_rate_rad_s).
Eigen::VectorXd azimuth_model_means(std::span<const Triad> triads, double latitude_rad, double earth_rate_rad_s,
                                    double azimuth_rad, double bin_width_rad = 0.0);

/// True when H^T H is non-singular (|det| >= 1e-30 |H^T H|^p): the schedule separates the unknowns.
bool observable(const Eigen::MatrixXd& H);
/// The OLS gain (H^T H)^-1 H^T (p x n). Throws meridian::Error when H^T H is singular (the schedule
/// cannot separate the unknowns, e.g. all input axes parallel).
Eigen::MatrixXd ols_gain(const Eigen::MatrixXd& H);
/// The GLS gain (H^T S^-1 H)^-1 H^T S^-1 (p x n) for a positive-definite covariance S (n x n).
Eigen::MatrixXd gls_gain(const Eigen::MatrixXd& H, const Eigen::MatrixXd& S);
/// The Cramér–Rao bound (H^T S^-1 H)^-1 (p x p) on the unknowns from the dwell means.
Eigen::MatrixXd cramer_rao_bound(const Eigen::MatrixXd& H, const Eigen::MatrixXd& S);
/// Covariance G S G^T of the linear estimator theta_hat = G m (the sandwich).
Eigen::MatrixXd sandwich_covariance(const Eigen::MatrixXd& G, const Eigen::MatrixXd& S);
/// Variance w^T S w of the scalar linear estimator w^T m.
double sandwich_variance(std::span<const double> w, const Eigen::MatrixXd& S);
/// chi^2 = r^T S^-1 r of residuals r under the covariance S.
double chi_square(const Eigen::VectorXd& r, const Eigen::MatrixXd& S);

/// The report's difference W = (W1 - W2 + W3 - W4)/4 as weights on the four dwell means.
std::vector<double> report_difference_weights();
/// d(azimuth)/dW of the report's estimator eps_D = -W/(cos L W): -1/(cos L W), s. Throws when
/// cos L W <= 0.
double report_difference_scale(double latitude_rad, double earth_rate_rad_s);

enum class AzimuthEstimator { report, ols, gls };
/// "report", "ols", "gls"; throws meridian::Error otherwise.
AzimuthEstimator parse_azimuth_estimator(const std::string& name);
std::string to_string(AzimuthEstimator e);

/// A scalar linear azimuth estimator on the dwell means: A_hat = offset + scale * w^T m, its exact
/// variance under the covariance it was built with, and the Cramér–Rao bound of the schedule.
struct AzimuthWeights {
  AzimuthEstimator estimator = AzimuthEstimator::ols;
  std::vector<double> weights;     ///< w (report: (1,-1,1,-1)/4; ols/gls: the azimuth row of G)
  double scale = 1.0;              ///< report: -1/(cos L W); ols/gls: 1
  double offset_rad = 0.0;         ///< report: 0; ols/gls: A0 - g h(A0)
  double variance_rad2 = 0.0;      ///< scale^2 w^T S w
  double crb_variance_rad2 = 0.0;  ///< [(H^T S^-1 H)^-1]_AA (0 when S is singular)
  /// ols/gls: G S G^T of all the unknowns (A rad, B rad/s, ...), the estimator's full covariance
  /// under S (the sandwich); empty for the report's estimator.
  Eigen::MatrixXd covariance;
};

/// The dwell-mean covariance S of a scenario's schedule under a noise model (rad^2/s^2): the exact
/// interval-mean covariance (noise_model.hpp); carousel bins share one turn-on bias. Without the
/// scale-factor term (multiplicative: it is added by the noise budget).
Eigen::MatrixXd schedule_mean_covariance(const NoiseModel& model, const Schedule& schedule);

/// Table-angle width of one carousel bin of a schedule (rad), 0 for indexed schedules.
double carousel_bin_width(const Schedule& schedule);

/// The estimator of a scenario's schedule, linearised at the scenario's azimuth (eps_D) and latitude
/// used, Earth rate sc.earth.rate_rad_s; unknowns (A, B). S: the dwell-mean covariance (for gls and
/// for the variance; schedule_mean_covariance of the scenario's noise if empty). Throws
/// meridian::Error for `report` on any schedule but the report's four positions.
AzimuthWeights azimuth_weights(const Scenario& sc, AzimuthEstimator estimator, const Eigen::MatrixXd& S);

/// The exact (nonlinear) least-squares fit of the measurement model above with the Earth-rate
/// constraint X^2 + Y^2 = H^2, on data condensed to a quadratic form: z = (x, -y, 1, lin..., m) per
/// row (regressors of X = H cos A, Y = H sin A, the bias, the other linear unknowns, and the
/// reading m), M = sum z z' (weighted: Z' S^-1 Z). Minimises S(beta) = c' M c with c = (H cos A,
/// H sin A, lin..., -1), beta = (A, lin...), by Gauss–Newton with step halving from (A0, lin0); H =
/// W cos L (rad/s). Converges in a few iterations from the unconstrained solution; S never grows.
struct ConstrainedAzimuthFit {
  Eigen::VectorXd beta;    ///< (A rad, lin...)
  Eigen::MatrixXd normal;  ///< D' M D at the solution, D = dc/dbeta (the information up to a scale)
  double S = 0;            ///< c' M c at the solution (>= 0): the weighted residual sum of squares
  int iterations = 0;
};
ConstrainedAzimuthFit constrained_azimuth_fit(const Eigen::MatrixXd& M, double H, double A0,
                                              const Eigen::VectorXd& lin0);

/// Generalised least squares of the same constrained model on n rows of means: Z (n x nz) holds
/// each mean's linear regressor and, in its last column, the mean (the data, known rate removed);
/// S (n x n) is the means' covariance. The fit is constrained_azimuth_fit on M = Z' S^-1 Z (so fit.S
/// is the chi-square r' S^-1 r); at its solution J = Z D (D = earth_rate_jacobian, data row zero) is
/// the linearised design and the linear GLS of gls_gain and cramer_rao_bound applies: covariance
/// (J' S^-1 J)^-1 and gain G = (J' S^-1 J)^-1 J' S^-1 (a step G r from the solution is zero). S is
/// factored once.
struct ConstrainedAzimuthGls {
  ConstrainedAzimuthFit fit;
  Eigen::MatrixXd design;      ///< J (n x nb)
  Eigen::MatrixXd covariance;  ///< (J' S^-1 J)^-1 (nb x nb)
  Eigen::MatrixXd gain;        ///< G (nb x n); row 0 the azimuth's weight on each mean
};
ConstrainedAzimuthGls constrained_azimuth_gls(const Eigen::MatrixXd& Z, const Eigen::MatrixXd& S, double H, double A0,
                                              const Eigen::VectorXd& lin0);

}  // namespace meridian::inline estimate
