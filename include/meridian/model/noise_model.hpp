#pragma once
/// \file noise_model.hpp
/// Stochastic gyro error models (the random term sigma of Rhoades 1972 Eq. 1), their exact
/// interval-mean covariance, and an exact sample-level generator.
///
/// Components (each independent of the others; they add), in SI:
///  - white rate noise = angle random walk (IEEE Std 952 "N"): two-sided PSD arw^2 (rad^2/s);
///    a mean over T seconds has variance arw^2 / T. Allan variance arw^2/tau (NIST SP 1065, Table 4).
///  - first-order Gauss-Markov drift, the report's d sigma'/dt = -sigma'/k + n(t), n white with
///    two-sided PSD N (rad^2/s^3): stationary autocovariance R(u) = (N k/2) e^{-|u|/k}
///    (Rhoades 1972 p. 8). Start "stationary" (sigma'(0) ~ N(0, N k/2)) or "zero" (sigma'(0) = 0 at the
///    start of the sequence, the report's assumption). Several terms may be given.
///  - rate random walk (IEEE Std 952 "K"): rate = K W(t), W a Wiener process started at zero at the
///    start of the sequence; Cov = K^2 min(u, v); Allan variance K^2 tau / 3.
///  - bias instability (IEEE Std 952 "B", flicker rate noise, one-sided PSD B^2/(pi f)) is not a
///    separate process: the loader expands it into a sum of stationary Gauss-Markov terms with
///    correlation times spaced by a ratio rho over [tau_min, tau_max], each of variance
///    B^2 ln(rho) / pi, which reproduces the 1/f PSD between 1/(2 pi tau_max) and 1/(2 pi tau_min)
///    (a log-uniform mixture of Lorentzians integrates to exactly B^2/(pi f); by Poisson summation
///    the ripple of the discrete sum is about 2 sech(pi^2 / ln rho):
///    < 0.1 % for 2 terms per decade) and the Allan floor sqrt(2 ln 2 / pi) B = 0.664 B (docs/noise.md).
///  - angle quantisation q (rad): the output is the difference of quantised accumulated angle;
///    the error of a mean over [t0, t1] is (e(t0) - e(t1)) / (t1 - t0) with e uniform on q, variance
///    q^2/12 at each read-out. Assumption: the angle moves by many quanta between read-outs (other
///    noise dithers it), so the read-out errors are independent (Allan variance 3 Q^2 / tau^2 with
///    Q = q / sqrt(12), i.e. q^2 / (4 tau^2);
///    IEEE Std 952 Annex C). Read-outs at the same instant (contiguous intervals) share the error.
///  - turn-on bias repeatability: a constant N(0, sigma_b^2) per position (per dwell), independent.
///  - scale-factor error repeatability: a constant s ~ N(0, sigma_s^2) per sequence multiplying the
///    deterministic output. It is multiplicative, so it is not in the interval-mean covariance
///    below; the noise budget adds its variance from the noise-free rates (noise_budget.hpp).
///
/// Accuracy: the covariances are closed forms (no quadrature), accurate to rounding (relative
/// ~1e-12 for correlation times up to 1e6 times the interval, series used where e^{-x} cancels).
/// References: IEEE Std 952-1997 Annex B/C; NIST SP 1065 (Riley 2008) Sec. 5; docs/noise.md; Rhoades 1972 p. 8.

#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "meridian/model/noise.hpp"
#include "meridian/model/schedule.hpp"

namespace meridian::inline model {

enum class GaussMarkovStart { stationary, zero };

struct GaussMarkovTerm {
  double psd_rad2_s3 = 0.0;         ///< N: two-sided PSD of the driving white noise, rad^2/s^3
  double correlation_time_s = 0.0;  ///< k, s (> 0)
  GaussMarkovStart start = GaussMarkovStart::stationary;
  std::string label;   ///< "gauss_markov", "gauss_markov[1]", "bias_instability[0]", ...
  std::string preset;  ///< "production" etc. when given by preset, else empty
  /// Stationary variance N k / 2, rad^2/s^2.
  double stationary_variance() const { return 0.5 * psd_rad2_s3 * correlation_time_s; }
};

/// Bias instability as given (kept for reporting; its GM terms are in NoiseModel::gauss_markov).
struct BiasInstability {
  double b_rad_s = 0.0;    ///< B, rad/s (Allan floor = 0.664 B)
  double tau_min_s = 0.0;  ///< shortest correlation time
  double tau_max_s = 0.0;  ///< longest correlation time
  int terms_per_decade = 0;
};

struct NoiseModel {
  double arw_rad_sqrt_s = 0.0;                    ///< angle random walk N, rad/sqrt(s)
  std::vector<GaussMarkovTerm> gauss_markov;      ///< includes the terms expanded from bias instability
  double rrw_rad_s32 = 0.0;                       ///< rate random walk K, rad/s^(3/2)
  double quantization_rad = 0.0;                  ///< angle quantum q, rad
  double turn_on_bias_rad_s = 0.0;                ///< 1 sigma of the per-position constant bias, rad/s
  double scale_factor_sigma = 0.0;                ///< 1 sigma of the per-sequence scale-factor error (1e-6 = 1 ppm)
  std::vector<BiasInstability> bias_instability;  ///< as configured (documentation only)

  bool empty() const;
};

/// The model of three parameters that instrument data sheets give (and `meridian solve`'s noise
/// flags): white rate noise arw (rad/sqrt(s)), one stationary first-order Gauss-Markov drift of
/// std gm_sigma (rad/s) and correlation time gm_tau (s), stored as its driving PSD
/// N = 2 gm_sigma^2 / gm_tau (Rhoades 1972 p. 8), and rate random walk rrw (rad/s^(3/2)) from the
/// start of the record. Throws meridian::Error for negative or non-finite values, or gm_sigma > 0
/// with gm_tau <= 0. All zero gives an empty model.
NoiseModel white_gauss_markov_rrw_model(double arw_rad_sqrt_s, double gm_sigma_rad_s, double gm_tau_s,
                                        double rrw_rad_s32);

/// The report's three gyro classes (Rhoades 1972 p. 8): N = 0.0735, 0.0368, 0.00735 arcmin^2/h^3,
/// k = 24 h. name: "production", "state_of_the_art", "future"; throws meridian::Error otherwise.
GaussMarkovTerm gauss_markov_preset(const std::string& name);

/// Expands bias instability B into stationary Gauss-Markov terms (see the file comment).
std::vector<GaussMarkovTerm> bias_instability_terms(const BiasInstability& b);

/// One additive component of a NoiseModel, for per-term budgets: the model with only that
/// component. Names: "white", each GM label, "rate_random_walk", "quantization", "turn_on_bias".
struct NoiseComponent {
  std::string name;
  NoiseModel model;
};
std::vector<NoiseComponent> additive_components(const NoiseModel& m);

/// Covariance (rad^2/s^2) of the continuous-time means of the gyro noise over [t0_s[i], t1_s[i]]
/// (times from the start of the sequence, t0 >= 0, t1 > t0; any schedule: unequal, overlapping,
/// gaps). Each interval counts as its own position for the turn-on bias.
Eigen::MatrixXd interval_mean_covariance(const NoiseModel&, std::span<const double> t0_s, std::span<const double> t1_s);
/// The same, with a position id per interval: intervals with the same id share the turn-on bias.
Eigen::MatrixXd interval_mean_covariance(const NoiseModel&, std::span<const double> t0_s, std::span<const double> t1_s,
                                         std::span<const int> position);
/// Covariance (rad^2/s^2) of the means of one Gauss-Markov term over [a0, a1] and [b0, b1] (s) taken
/// as stationary, whatever its start: (N k/2) / (Ta Tb) times the integral of e^{-|u-v|/k}, with
/// noise_math's series where e^{-x} cancels (the stationary part of interval_mean_covariance; a
/// zero start only subtracts a positive semi-definite term, so this is the conservative side).
/// 0 for a term without power.
double stationary_gauss_markov_mean_covariance(const GaussMarkovTerm& g, double a0_s, double a1_s, double b0_s,
                                               double b1_s);

/// The covariance of the means over consecutive sample intervals of one length dt (a gyro read at
/// a fixed rate, each sample the mean rate over its interval), in the terms that a one-pass sum
/// over all sample pairs needs (the carousel solve, docs/solve.md "Carouseling"). For samples i, j,
/// m = |i - j|, with mid-times tau_i, tau_j from the start of the sequence:
///   Cov_ij = lag0 [m = 0] + lag1 [m = 1]                              (white, quantisation)
///          + sum_g (c0_g [m = 0] + c1_g q_g^(m-1) [m >= 1])           (Gauss-Markov, as stationary)
///          + rrw_slope min(tau_i, tau_j) + rrw_lag0 [m = 0]            (rate random walk)
///          + turn_on_bias                                              (one position)
/// Every coefficient is interval_mean_covariance's of its component for the intervals [0, dt] and
/// [dt, 2 dt]: white arw^2/dt at lag 0; quantisation q^2/12 (2, -1)/dt^2; per GM term the lag-0 and
/// lag-1 covariances (the lag-m one is the lag-1 one times q^(m-1), q = e^{-dt/k}); the rate random
/// walk K^2 tau_i for i < j, less K^2 dt/6 on the diagonal.
struct SampledMeanCovariance {
  struct GaussMarkovLags {
    double c0_rad2_s2 = 0, c1_rad2_s2 = 0, q = 0;
  };
  double lag0_rad2_s2 = 0, lag1_rad2_s2 = 0;
  std::vector<GaussMarkovLags> gauss_markov;  ///< one per NoiseModel::gauss_markov term, same order
  double rrw_slope_rad2_s3 = 0, rrw_lag0_rad2_s2 = 0;
  double turn_on_bias_rad2_s2 = 0;
};
SampledMeanCovariance sampled_mean_covariance_terms(const NoiseModel&, double dt_s);

/// Covariance of the dwell means of n_k samples at rate f, each sample the mean rate over its
/// sample interval (a rate-integrating gyro outputs angle increments). The sample intervals tile
/// each dwell, so this equals the continuous dwell-mean covariance exactly (tests check it against
/// a brute-force double sum over samples); each dwell is its own position for the turn-on bias.
Eigen::MatrixXd sampled_mean_covariance(const NoiseModel&, const Schedule&);

}  // namespace meridian::inline model
