// Chi-square quantiles, Greenhall-Riley EDF, noise identification. See allan_stats.hpp.
#include "meridian/allan/allan_stats.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "meridian/allan/total_stats.hpp"
#include "meridian/core/error.hpp"

namespace meridian::allan {

// ---------------------------------------------------------------- chi-square

Interval deviation_interval(double variance, double nu, double confidence) {
  if (!(confidence > 0 && confidence < 1)) throw Error(fmt::format("confidence must be in (0, 1), got {}", confidence));
  if (!(nu > 0)) return {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::quiet_NaN()};
  const double hi_q = chi2_quantile(0.5 * (1 + confidence), nu), lo_q = chi2_quantile(0.5 * (1 - confidence), nu);
  return {std::sqrt(variance * nu / hi_q), std::sqrt(variance * nu / lo_q)};
}

// ---------------------------------------------------------------- EDF (Greenhall & Riley 2003)

namespace {

/// Generalised autocovariance of the integrated phase for S_y ~ f^alpha (Greenhall & Riley, sw);
/// any polynomial the differencing annihilates may be added, so only shapes matter.
long double sw(long double t, int alpha) {
  t = std::fabs(t);
  auto tlog = [&](int p) { return t == 0 ? 0.0L : std::pow(t, static_cast<long double>(p)) * std::log(t); };
  switch (alpha) {
    case 2:
      return -t;
    case 1:
      return tlog(2);
    case 0:
      return t * t * t;
    case -1:
      return -tlog(4);
    case -2:
      return -std::pow(t, 5.0L);
    case -3:
      return tlog(6);
    default:
      return std::pow(t, 7.0L);
  }
}

long double binom(int n, int k) {
  long double r = 1;
  for (int i = 1; i <= k; ++i) r = r * (n - k + i) / i;
  return r;
}

/// Covariance (up to a constant) of the estimator's terms at lag `lag`, which is given in units of
/// tau0 for the discrete form (unmodified estimators; exact: phase samples) and in units of tau for
/// the continuum form (modified estimators, or unmodified at large m where F -> infinity).
struct TermCovariance {
  int alpha, d;
  std::size_t m;
  bool modified;
  bool discrete;

  long double sx_discrete(long double k) const {  // F = m, lags in tau0 units
    return 2 * sw(k, alpha) - sw(k - 1, alpha) - sw(k + 1, alpha);
  }
  long double sx_cont(long double t) const {
    if (modified) return 2 * sw(t, alpha) - sw(t - 1, alpha) - sw(t + 1, alpha);  // F = 1
    // F -> infinity: minus the second derivative of sw (a constant factor dropped).
    if (alpha <= 0) return sw(t, alpha + 2);
    // alpha = 1: -(d2/dt2) t^2 ln t = -(2 ln t + 3); the sampled variance at t = 0 is 2 ln m.
    if (t == 0) return 2.0L * std::log(static_cast<long double>(m));
    return -(2.0L * std::log(std::fabs(t)) + 3.0L);
  }
  long double operator()(long double lag) const {
    long double s = 0;
    for (int l = -d; l <= d; ++l) {
      const long double c = ((l & 1) ? -1.0L : 1.0L) * binom(2 * d, d + l);
      if (discrete)
        s += c * sx_discrete(lag + l * static_cast<long double>(m));
      else
        s += c * sx_cont(lag + l);
    }
    return s;
  }
};

/// nu = M / (1 + 2 sum_{j=1}^{J-1} (1 - j/M) rho_j^2), rho_j = R(j step)/R(0)  (quadratic form).
double edf_quadratic(const TermCovariance& cov, std::size_t M, std::size_t J, long double lag_step) {
  const long double r0 = cov(0);
  if (!(std::fabs(r0) > 0)) return static_cast<double>(M);
  constexpr std::size_t kDense = 200, kExactLags = kDense / 4;  // lags summed one by one
  long double acc = 0;
  auto add = [&](long double j, long double weight) {
    const long double rho = cov(j * lag_step) / r0;
    acc += weight * (1.0L - j / static_cast<long double>(M)) * rho * rho;
  };
  if (J <= kDense + 1) {
    for (std::size_t j = 1; j < J; ++j) add(static_cast<long double>(j), 1.0L);
  } else {
    for (std::size_t j = 1; j <= kExactLags; ++j) add(static_cast<long double>(j), 1.0L);
    // Beyond the first lags the correlation is smooth in j: midpoint rule with kDense cells.
    const long double first = static_cast<long double>(kExactLags) + 0.5L,
                      width = (static_cast<long double>(J) - first) / kDense;
    for (std::size_t k = 0; k < kDense; ++k) {
      long double j = first + (k + 0.5L) * width;
      if (cov.discrete) j = std::round(j);
      add(j, width);
    }
  }
  return static_cast<double>(static_cast<long double>(M) / (1.0L + 2.0L * acc));
}

}  // namespace

double edf(Estimator e, int alpha, std::size_t m, std::size_t n) {
  alpha = std::clamp(alpha, -2, 2);
  const std::size_t M = term_count(e, n, m);
  if (M == 0) return 0.0;
  switch (e) {  // allan/total_stats.hpp: the published fits (or none)
    case Estimator::mtotdev:
    case Estimator::ttotdev:
    case Estimator::htotdev:
    case Estimator::theo1:
    case Estimator::mtie:
    case Estimator::tierms:
    case Estimator::pdev:
      return total_edf(e, alpha, m, n);
    default:
      break;
  }
  if (e == Estimator::totdev && alpha <= 0) {
    // SP 1065 Section 5.2.11 (Howe): edf = b T/tau - c; WFM (1.50, 0), FFM (1.17, 0.22), RWFM (0.93, 0.36).
    const double b = alpha == 0 ? 1.50 : alpha == -1 ? 1.17 : 0.93;
    const double c = alpha == 0 ? 0.0 : alpha == -1 ? 0.22 : 0.36;
    const double T_over_tau = static_cast<double>(n - 1) / static_cast<double>(m);
    return std::max(1.0, b * T_over_tau - c);
  }
  if (e == Estimator::totdev) e = Estimator::oadev;
  const bool modified = e == Estimator::mdev || e == Estimator::tdev;
  const bool overlapping = e == Estimator::oadev || e == Estimator::ohdev || modified;
  const int d = (e == Estimator::hdev || e == Estimator::ohdev) ? 3 : 2;
  TermCovariance cov{alpha, d, m, modified, false};
  // Unmodified estimators use the phase samples themselves. For alpha <= 0 the sampled phase has
  // the generalised autocovariance sw(t, alpha + 2) exactly (F = infinity, continuum form in tau
  // units). White and flicker PM need the discrete form F = m in tau0 units: always for WPM, and
  // for FPM while m <= 4096 (long double keeps the differencing error below 1e-11 there).
  cov.discrete = !modified && (alpha == 2 || (alpha == 1 && m <= 4096));
  const std::size_t stride = overlapping ? 1 : m;  // tau0 between successive terms
  // Terms further apart than (d+1) tau do not overlap (non-flicker: no correlation at all).
  const std::size_t reach = (static_cast<std::size_t>(d) + 1) * m;
  const std::size_t J = std::min(M, reach / stride + 1);
  if (!modified && alpha == 2) {
    // WPM: terms correlate only at lags that are whole multiples of m (phase samples shared).
    const long double r0 = cov(0);
    long double acc = 0;
    for (std::size_t j = 1; j < J; ++j) {
      const std::size_t lag = j * stride;
      if (lag % m) continue;
      const long double rho = cov(static_cast<long double>(lag)) / r0;
      acc += (1.0L - static_cast<long double>(j) / M) * rho * rho;
    }
    return static_cast<double>(static_cast<long double>(M) / (1.0L + 2.0L * acc));
  }
  const long double step =
      cov.discrete ? static_cast<long double>(stride) : static_cast<long double>(stride) / static_cast<long double>(m);
  return edf_quadratic(cov, M, J, step);
}

// ---------------------------------------------------------------- noise identification

const char* noise_name(int alpha) {
  switch (alpha) {
    case 2:
      return "WPM";
    case 1:
      return "FPM";
    case 0:
      return "WFM";
    case -1:
      return "FFM";
    case -2:
      return "RWFM";
  }
  return "?";
}

namespace {
// Lag-1 autocorrelation of z(0..n-1) about the mean (two passes). Sums in double over four
// interleaved accumulators (the relative rounding, ~1e-16 sqrt(n), is far below what the noise
// identification resolves: delta against 0.25).
template <class Z>
double lag1_acf_of(std::size_t n, Z z) {
  double m4[4] = {0, 0, 0, 0};
  std::size_t i = 0;
  for (; i + 4 <= n; i += 4)
    for (int k = 0; k < 4; ++k) m4[k] += z(i + k);
  for (; i < n; ++i) m4[0] += z(i);
  const double mean = ((m4[0] + m4[1]) + (m4[2] + m4[3])) / static_cast<double>(n);
  double num[4] = {0, 0, 0, 0}, den[4] = {0, 0, 0, 0};
  i = 0;
  for (; i + 5 <= n; i += 4)
    for (int k = 0; k < 4; ++k) {
      const double a = z(i + k) - mean;
      den[k] += a * a;
      num[k] += a * (z(i + k + 1) - mean);
    }
  double d = (den[0] + den[1]) + (den[2] + den[3]), u = (num[0] + num[1]) + (num[2] + num[3]);
  for (; i < n; ++i) {
    const double a = z(i) - mean;
    d += a * a;
    if (i + 1 < n) u += a * (z(i + 1) - mean);
  }
  return d > 0 ? u / d : 0.0;
}

double b1_expected(double N, int alpha) {
  const double mu = -alpha - 1.0;  // Barnes: mu = -alpha - 1 for the power-law types
  if (mu == 0) return N * std::log(N) / (2.0 * (N - 1.0) * std::log(2.0));
  return N * (1.0 - std::pow(N, mu)) / (2.0 * (N - 1.0) * (1.0 - std::pow(2.0, mu)));
}
}  // namespace

NoiseId identify_noise(const PhaseRecord& rec, std::size_t m, int fallback_alpha) {
  const std::vector<double>& x = rec.x_rad;
  const std::size_t L = x.empty() ? 0 : (x.size() - 1) / m + 1;  // decimated length
  NoiseId id;
  if (L >= 32) {
    // Riley & Greenhall (2004): difference until delta = r1/(1+r1) < 0.25 (dmax = 2); the phase
    // PSD exponent is beta = -2 (delta + d), alpha = beta + 2. The decimated, differenced series
    // is formed on the fly (no copy of the record), with the same double differences as a copy.
    constexpr int dmax = 2;
    double p = 0;
    for (int dd = 0; dd <= dmax; ++dd) {
      const double r1 = dd == 0   ? lag1_acf_of(L, [&](std::size_t i) { return x[i * m]; })
                        : dd == 1 ? lag1_acf_of(L - 1, [&](std::size_t i) { return x[(i + 1) * m] - x[i * m]; })
                                  : lag1_acf_of(L - 2, [&](std::size_t i) {
                                      return (x[(i + 2) * m] - x[(i + 1) * m]) - (x[(i + 1) * m] - x[i * m]);
                                    });
      const double delta = r1 / (1.0 + r1);
      if (delta < 0.25 || dd == dmax) {
        p = -2.0 * (delta + dd);
        break;
      }
    }
    id.alpha_raw = p + 2.0;
    id.alpha = std::clamp(static_cast<int>(std::lround(id.alpha_raw)), -2, 2);
    id.method = NoiseId::Method::lag1_acf;
    return id;
  }
  std::vector<double> z;  // few points: the B1 ratio
  for (std::size_t i = 0; i < x.size(); i += m) z.push_back(x[i]);
  if (z.size() >= 5) {
    // B1 = (sample variance of the tau averages) / (Allan variance), compared with Barnes'
    // B1(N, mu) for each type; the nearest in log decides.
    std::vector<double> y(z.size() - 1);
    for (std::size_t i = 0; i + 1 < z.size(); ++i) y[i] = z[i + 1] - z[i];
    const double N = static_cast<double>(y.size());
    double mean = 0;
    for (double v : y) mean += v;
    mean /= N;
    double sv = 0, av = 0;
    for (std::size_t i = 0; i < y.size(); ++i) {
      sv += (y[i] - mean) * (y[i] - mean);
      if (i + 1 < y.size()) av += (y[i + 1] - y[i]) * (y[i + 1] - y[i]);
    }
    sv /= (N - 1);
    av /= 2.0 * (N - 1);
    if (av > 0 && sv > 0) {
      const double b1 = std::log(sv / av);
      int best = 0;
      double err = 1e300;
      for (int a = -2; a <= 1; ++a) {
        const double e = std::abs(b1 - std::log(b1_expected(N, a)));
        if (e < err) {
          err = e;
          best = a;
        }
      }
      id.alpha = best;
      id.alpha_raw = best;
      id.method = NoiseId::Method::b1_ratio;
      return id;
    }
  }
  id.alpha = fallback_alpha;
  id.alpha_raw = fallback_alpha;
  id.method = NoiseId::Method::inherited;
  return id;
}

}  // namespace meridian::allan
