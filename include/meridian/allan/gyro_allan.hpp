#pragma once
/// \file gyro_allan.hpp
/// Reading a gyro's noise off its Allan variance, as IEEE Std 952-1997 Annex C does, and writing
/// it as the scenario noise block that `budget` and `montecarlo` read ([gyro.noise], noise_model.hpp).
///
/// Model. The Allan variance of the rate (rad^2/s^2) is the sum of independent terms
/// (IEEE Std 952 Annex C, Table C.2; NIST SP 1065 Table 4):
///   quantisation    3 Q^2 / tau^2          (Q: angle, rad; the -1 slope line meets Q at tau = sqrt 3 s)
///   angle random walk  N^2 / tau           (N: rad/sqrt(s); the -1/2 line has the value N at tau = 1 s)
///   bias instability (2 ln 2 / pi) B^2     (flat floor 0.664 B; B: rad/s)
///   rate random walk   K^2 tau / 3         (K: rad/s^(3/2); the +1/2 line has the value K at tau = 3 s)
///   rate ramp          R^2 tau^2 / 2       (R: rad/s^2; fitted so that it does not bias K, not emitted)
///   Gauss-Markov (PSD q of the driving noise, correlation time k; docs/theory.md, C0 - C1):
///                      (q k^2 / tau) [1 - (k / 2 tau)(3 - 4 e^{-tau/k} + e^{-2 tau/k})]
/// The coefficients are found by non-negative weighted least squares on the variances: each
/// estimate has the relative standard deviation sqrt(2/edf) (chi-square), so the residuals are
/// (model - estimate) / (model sqrt(2/edf)), iterated twice on the model.
/// Significance and intervals: the coefficients' covariance is (A^T W A)^-1 on the terms kept,
/// scaled by the Birge ratio chi2/dof when above 1, by the density of the points (their number
/// over the octaves they span, when above 1: estimates closer than an octave share most of their
/// data, NIST SP 1065 Sec. 5.3, so they are not independent) and by 2 for the correlation that
/// remains between estimates an octave apart (about 1/3). A power-law term whose coefficient
/// is below significance_sigma standard errors is dropped (the least significant first) and the
/// fit repeated; it is reported with the upper bound sqrt(c + z sigma_c). A kept term's interval
/// is sqrt(max(0, c -/+ z sigma_c)) with z the normal quantile of the confidence. Non-negativity is exact:
/// every subset of terms is solved and the best admissible one kept (2^(5+G) small problems).
/// Gauss-Markov correlation times come from a log grid (10 per decade over the fitted tau range,
/// widened by 3 on each side).
///
/// Valid domain: rate data (a gyro), tau where the estimates have edf >= 1. Accuracy: as good as
/// the Allan variance estimates; each parameter's standard error follows from the fit.

#include <optional>
#include <span>
#include <string>
#include <vector>

#include "meridian/allan/allan_analysis.hpp"

namespace meridian::allan {

struct AllanVariancePoint {
  double tau_s = 0;
  double avar = 0;  ///< rad^2/s^2
  double edf = 0;   ///< equivalent degrees of freedom of the estimate
};

struct GyroFitOptions {
  int gauss_markov_terms = 0;  ///< 0, 1 or 2
  bool fit_rate_ramp = true;
  bool fit_quantization = true;
  bool fit_bias_instability = true;
  /// A power-law term stays only if its variance coefficient is at least significance_sigma
  /// standard errors above zero (see the file comment); 0 keeps every admissible term.
  double significance_sigma = 2.0;
  double confidence = 0.683;  ///< of the parameters' intervals
};

/// One IEEE 952 parameter of a fit: its value, standard error and interval (same unit), or, for a
/// term the data do not support, its upper bound.
struct FitParameter {
  std::string name;  ///< "quantization", "angle_random_walk", "bias_instability", "rate_random_walk", "rate_ramp"
  bool fitted = false;
  double value = 0, sigma = 0, low = 0, high = 0;  ///< SI (Q rad, N rad/sqrt(s), B rad/s, K rad/s^1.5, R rad/s^2)
  double upper_bound = 0;                          ///< omitted terms: the value at the interval's upper end
  double z = 0;                                    ///< coefficient / its standard error (significance)
};

struct GaussMarkovFit {
  double psd_rad2_s3 = 0;
  double correlation_time_s = 0;
};

struct GyroNoiseFit {
  double quantization_rad = 0;        ///< IEEE 952 Q (the angle-quantisation coefficient), rad
  double arw_rad_sqrt_s = 0;          ///< N
  double bias_instability_rad_s = 0;  ///< B
  double rrw_rad_s32 = 0;             ///< K
  double rate_ramp_rad_s2 = 0;        ///< R
  std::vector<GaussMarkovFit> gauss_markov;
  double tau_min_s = 0, tau_max_s = 0;
  std::size_t n_points = 0;
  double chi2_per_dof = 0;  ///< weighted residual sum / (points - parameters)
  /// Every power-law term (Q, N, B, K, R): fitted with its interval, or omitted with its bound.
  std::vector<FitParameter> parameters;
  /// Names of the terms left out as not significant (a subset of parameters' names).
  std::vector<std::string> omitted;
  /// Allan variance of the fitted model, rad^2/s^2.
  double avar(double tau_s) const;
};

/// Allan variance of one first-order Gauss-Markov term (PSD q of the driving noise, rad^2/s^3).
double gauss_markov_avar(double tau_s, double psd_rad2_s3, double correlation_time_s);

/// Fits the IEEE Std 952 terms to Allan variance estimates (at least 2 points with edf > 0).
GyroFitOptions default_gyro_fit_options();
GyroNoiseFit fit_gyro_noise(std::span<const AllanVariancePoint> points, const GyroFitOptions& options);

/// The points of an analysis that the gyro fit uses: its OADEV curve (rad/s) where it has a value
/// and an EDF, thinned to factors at least 0.01 decade apart (at most ~200 per fit range), so that
/// "all" tau does not over-weight long tau. Empty when the analysis has no OADEV curve.
std::vector<AllanVariancePoint> gyro_fit_points(const AllanAnalysis& analysis);
/// The fit of an analysis: on its OADEV points, or, when it has no OADEV curve, on an OADEV
/// computed at 10 tau per decade (log:10) from the record x; nullopt with fewer than 2 points.
std::optional<GyroNoiseFit> fit_gyro_noise(const PhaseRecord& x, const AllanAnalysis& analysis,
                                           const GyroFitOptions& options);

/// The [gyro.noise] block (TOML) for a fit: [gyro.noise.white] arw_dpsh,
/// [gyro.noise.bias_instability] bias_instability_dph with tau_min_s/tau_max_s = the fitted tau range,
/// [gyro.noise.rate_random_walk] rrw_dph_per_sqrt_h, [gyro.noise.quantization] quantum_arcsec
/// (q = sqrt(12) Q: a uniform read-out error of one quantum has Allan variance 3 q^2/(12 tau^2)),
/// [[gyro.noise.gauss_markov]] psd_arcmin2_per_h3, correlation_time_s, start = "stationary".
/// Terms whose coefficient is zero are left out (those dropped as not significant are named in a
/// comment). header is written as '#' comment lines. table is the TOML table ("gyro.noise",
/// "gyro.noise.x"); accel = true writes the accelerometer keys of [accel.noise] instead:
/// [..white] vrw_m_s_sqrt_h, [..bias_instability] bias_instability_ug, tau_min_s, tau_max_s,
/// [..acceleration_random_walk] random_walk_ug_per_sqrt_h, [..quantization] quantum_m_s.
std::string noise_block_toml(const GyroNoiseFit& fit, const std::string& header,
                             const std::string& table = "gyro.noise", bool accel = false);

}  // namespace meridian::allan
