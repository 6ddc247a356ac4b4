#pragma once
// Internal to the solve module: what the indexed and the carousel single-axis solvers share — the
// configuration resolved to unknowns and regressors (Eq. 1 and 4 of the report, from the one
// SingleAxisModel of estimate/single_axis_model.hpp), the condensed
// quadratic form and the ordinary (Earth-rate-constrained) fit, the model vector and the
// diagnostics (solve.hpp; docs/solve.md).
#include <Eigen/Core>
#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "meridian/estimate/least_squares.hpp"
#include "meridian/estimate/single_axis_model.hpp"
#include "meridian/solve/solve.hpp"

namespace meridian::inline solve::detail {

using LMat = Eigen::Matrix<long double, Eigen::Dynamic, Eigen::Dynamic>;
using LVec = Eigen::Matrix<long double, Eigen::Dynamic, 1>;

/// The unknowns and regressors of a single-axis solve, and the log's time origin. The regressor z
/// is the model's linear row (drift time from the log origin) with the data appended: nz =
/// model.linear_size() + 1 entries, the data at iy = nz - 1, the drift and g-sensitivity entries at
/// i_d, i_ks, i_ki (-1 when not fitted).
struct SingleAxisCore {
  SingleAxisConfig cfg;
  std::string source;
  SingleAxisModel model;
  bool started = false;
  double t_origin = 0, dt = 0;
  int nz = 0, i_d = -1, i_ks = -1, i_ki = -1, iy = 0;
  double Omega_s = 0, H = 0;
  long last_line = 0;
  double gyro_quantum = INFINITY;  ///< smallest non-zero step between consecutive readings (rad/s)
  double gyro_prev = NAN;

  SingleAxisCore(SingleAxisConfig c, std::string s);
  /// Time of a sample from the log origin (set by the first sample).
  double begin(const LogSample& s);
  bool has_model() const { return cfg.noise_model && !cfg.noise_model->empty(); }
  /// Covariance of interval means under the configured model (times from the log origin, >= 0).
  Eigen::MatrixXd cov_means(const std::vector<double>& t0, const std::vector<double>& t1,
                            const std::vector<int>& pos) const {
    return interval_mean_covariance(*cfg.noise_model, t0, t1, pos);
  }
  /// Regressor z (without the data) at t (relative to the origin) and the offset added to the rate.
  Eigen::VectorXd regressor(const Triad& tr, double t, double& offset) const;
};

// Step 1, assemble: the quadratic-form matrix M = sum z z' (origin-relative time) over the
// carousel's samples, or over the dwells from their moments (exact), and the data span.
struct Assembled {
  LMat M;
  long n = 0;
  double t_first = 0, t_last = 0;
  std::vector<double> tilt_corr;  // per dwell
};

// Step 2, observability: the linear parameters present (X, Y only if some input axis has them),
// each with a regressor, and separable by the positions; errors name them.
struct Observable {
  bool hasX = false, hasY = false;
  std::vector<int> cols;  // columns of M of the linear parameters
};

/// Steps 1–3 shared by both solvers: the data span, the ordinary fit and its residual covariance.
struct OrdinaryFit {
  double t_ref = 0;  ///< mid-span (origin-relative): the drift's time origin
  Observable o;
  ConstrainedAzimuthFit ols;
};
/// positions: the number of dwells (0 for a carousel), for the separability message.
OrdinaryFit fit_ordinary(const SingleAxisCore& I, const Assembled& a, long rows_read, long last_line,
                         std::size_t positions, AzimuthSolution& sol);
/// Shift the time origin of the drift column to t_ref: z_d' = z_d - t_ref z_B.
Eigen::MatrixXd shift_time(const LMat& M, int i_d, double t_ref);
/// The fitted model's coefficient vector c (data entry 0): predicted rate = z' c - offset.
inline Eigen::VectorXd model_vector(double H, const Eigen::VectorXd& beta) {
  return earth_rate_coefficients(H, beta, 1);
}
/// Step 6, diagnostics: disturbances, the pole, short dwells (per-dwell sigma of the mean; empty
/// for a carousel), the +-E ambiguity, chi-square, and the unconstrained horizontal rate.
void add_diagnostics(const SingleAxisCore& I, const Observable& o, const std::vector<DisturbedSegment>& disturbances,
                     int dropped_dwells, const std::vector<double>& dwell_mean_sigma, bool model_covariance,
                     AzimuthSolution& sol);

/// Never a sigma the data reject (after the chi-square is set): with a residual sigma, scale by the
/// Birge ratio R = sqrt(chi2/dof) when R > 1 (Birge 1932); with a noise-model sigma, by R when chi2
/// exceeds its 99 % quantile. Says so in a warning and in sigma_inflation_basis.
void inflate_rejected_sigma(AzimuthSolution& sol);

}  // namespace meridian::inline solve::detail
