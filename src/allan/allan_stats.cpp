// Chi-square quantiles, Greenhall-Riley EDF, noise identification. See allan_stats.hpp.
#include "meridian/allan/allan_stats.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "meridian/core/enum_names.hpp"
#include "meridian/core/error.hpp"

namespace meridian::allan {

// ---------------------------------------------------------------- chi-square

Interval deviation_interval(double variance, double nu, double confidence) {
  if (!(confidence > 0 && confidence < 1))
    throw Error::about("confidence", fmt::format("confidence must be in (0, 1), got {}", confidence));
  if (!(nu > 0)) return {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::quiet_NaN()};
  const double hi_q = chi2_quantile(0.5 * (1 + confidence), nu), lo_q = chi2_quantile(0.5 * (1 - confidence), nu);
  return {std::sqrt(variance * nu / hi_q), std::sqrt(variance * nu / lo_q)};
}

// ---------------------------------------------------------------- lag-1 noise identification

std::vector<double> remove_polynomial(std::span<const double> x, int deg) {
  if (deg < 0 || deg > 8) throw Error(fmt::format("polynomial degree must be in 0..8, got {}", deg));
  const std::size_t n = x.size();
  std::vector<double> out(x.begin(), x.end());
  if (n == 0) return out;
  const long double c = 0.5L * static_cast<long double>(n - 1), h = std::max(c, 1.0L);
  std::vector<long double> res(x.begin(), x.end());
  std::vector<std::vector<long double>> q;  // orthonormal basis so far
  for (int k = 0; k <= deg && static_cast<std::size_t>(k) < n; ++k) {
    std::vector<long double> v(n);
    for (std::size_t i = 0; i < n; ++i) v[i] = std::pow((static_cast<long double>(i) - c) / h, k);
    for (int pass = 0; pass < 2; ++pass)  // Gram-Schmidt twice: orthogonal to rounding
      for (const auto& u : q) {
        long double dot = 0;
        for (std::size_t i = 0; i < n; ++i) dot += u[i] * v[i];
        for (std::size_t i = 0; i < n; ++i) v[i] -= dot * u[i];
      }
    long double nn = 0;
    for (long double e : v) nn += e * e;
    if (!(nn > 0)) continue;
    const long double s = 1 / std::sqrt(nn);
    for (long double& e : v) e *= s;
    for (int pass = 0; pass < 2; ++pass) {
      long double dot = 0;
      for (std::size_t i = 0; i < n; ++i) dot += v[i] * res[i];
      for (std::size_t i = 0; i < n; ++i) res[i] -= dot * v[i];
    }
    q.push_back(std::move(v));
  }
  for (std::size_t i = 0; i < n; ++i) out[i] = static_cast<double>(res[i]);
  return out;
}

double lag1_autocorrelation(std::span<const double> x) {
  const std::size_t n = x.size();
  if (n < 2) return 0.0;
  long double mu = 0;
  for (double v : x) mu += v;
  mu /= static_cast<long double>(n);
  long double a = 0, b = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const long double e = x[i] - mu;
    b += e * e;
    if (i + 1 < n) a += e * (x[i + 1] - mu);
  }
  return b > 0 ? static_cast<double>(a / b) : 0.0;
}

Lag1NoiseId lag1_noise_id(std::span<const double> data, std::size_t af, bool frequency, int dmin, int dmax) {
  if (af < 1) throw Error("noise identification: the averaging factor must be >= 1");
  if (dmin < 0 || dmax < dmin)
    throw Error(fmt::format("noise identification: need 0 <= dmin <= dmax, got {}, {}", dmin, dmax));
  std::vector<double> z;
  if (frequency) {  // averages over af, the last len mod af dropped
    const std::size_t k = data.size() / af;
    z.resize(k);
    for (std::size_t i = 0; i < k; ++i) {
      long double s = 0;
      for (std::size_t j = 0; j < af; ++j) s += data[i * af + j];
      z[i] = static_cast<double>(s / static_cast<long double>(af));
    }
    z = remove_polynomial(z, 1);
  } else {
    for (std::size_t i = 0; i < data.size(); i += af) z.push_back(data[i]);
    z = remove_polynomial(z, 2);
  }
  if (z.size() < 30)
    throw Error(fmt::format("not implemented: noise identification of a series of {} points (at least 30 are needed)",
                            z.size()));
  Lag1NoiseId id;
  for (int d = 0;; ++d) {
    const double r1 = lag1_autocorrelation(z);
    const double rho = r1 / (1.0 + r1);
    if (d >= dmin && (rho < 0.25 || d >= dmax)) {
      const int add = frequency ? 0 : 2;
      id.d = d;
      id.rho = rho;
      id.alpha = -2.0 * (rho + d) + add;
      id.alpha_int = static_cast<int>(-std::nearbyint(2.0 * rho) - 2.0 * d) + add;  // half to even, as np.round
      return id;
    }
    for (std::size_t i = 0; i + 1 < z.size(); ++i) z[i] = z[i + 1] - z[i];
    if (!z.empty()) z.pop_back();
  }
}

// ---------------------------------------------------------------- noise identification

std::string_view noise_id_method_name(NoiseId::Method method) {
  static constexpr EnumName<NoiseId::Method> kMethods[] = {{NoiseId::Method::lag1_acf, "lag1_acf"},
                                                           {NoiseId::Method::b1_ratio, "b1_ratio"},
                                                           {NoiseId::Method::inherited, "inherited"}};
  return enum_name(kMethods, method);
}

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
// The sums behind the lag-1 autocorrelations of the decimated phase z_i = x[i m] (i < L) and of
// its first and second differences (levels 0, 1, 2), in one pass over the record: Riley &
// Greenhall (2004) need them in turn, and reading the record once costs a third of three passes.
// Level 0 is summed about a pilot value (the mean of evenly spaced points, near the true mean, so
// that the one-pass sums do not cancel); the differences' means telescope exactly. Over four
// lanes (GCC vector extension, AVX2 where the CPU has it): the relative rounding, ~1e-16 sqrt(L),
// is far below what the identification resolves (delta against 0.25).
struct Lag1Sums {
  double s0 = 0, q0 = 0, p0 = 0;  // level 0: sum a, sum a^2 (i < L), sum a_i a_{i+1} (i < L-1)
  double q1 = 0, p1 = 0;          // level 1: sum b^2 (i < L-1), sum b_i b_{i+1} (i < L-2)
  double q2 = 0, p2 = 0;          // level 2: sum c^2 (i < L-2), sum c_i c_{i+1} (i < L-3)
};

// Adds the terms of i in [i0, i1) (i1 <= L - 3, so that z(i + 3) exists) to every sum.
void lag1_scalar(const double* x, std::size_t m, std::size_t i0, std::size_t i1, double pilot, double mu1, double mu2,
                 Lag1Sums& out) {
  for (std::size_t i = i0; i < i1; ++i) {
    const double z0 = x[i * m], z1 = x[(i + 1) * m], z2 = x[(i + 2) * m], z3 = x[(i + 3) * m];
    const double a0 = z0 - pilot, a1 = z1 - pilot, d0 = z1 - z0, d1 = z2 - z1, d2 = z3 - z2;
    const double b0 = d0 - mu1, b1 = d1 - mu1, c0 = (d1 - d0) - mu2, c1 = (d2 - d1) - mu2;
    out.s0 += a0;
    out.q0 += a0 * a0;
    out.p0 += a0 * a1;
    out.q1 += b0 * b0;
    out.p1 += b0 * b1;
    out.q2 += c0 * c0;
    out.p2 += c0 * c1;
  }
}
// The same, four i at a time.
#if defined(__GNUC__) && defined(__x86_64__) && !defined(__clang__) && !defined(MERIDIAN_NO_SIMD)
typedef double v4d __attribute__((vector_size(32)));
__attribute__((target_clones("avx2", "default"))) void lag1_body(const double* x, std::size_t m, std::size_t i0,
                                                                 std::size_t i1, double pilot, double mu1, double mu2,
                                                                 Lag1Sums& out) {
  v4d s0 = {}, q0 = {}, p0 = {}, q1 = {}, p1 = {}, q2 = {}, p2 = {};
  const v4d k = {pilot, pilot, pilot, pilot}, u1 = {mu1, mu1, mu1, mu1}, u2 = {mu2, mu2, mu2, mu2};
  // Written into v, not returned: a vector return value would change the ABI without AVX (-Wpsabi).
  auto load = [&](std::size_t i, v4d& v) {
    if (m == 1)
      __builtin_memcpy(&v, x + i, 32);
    else
      v = v4d{x[i * m], x[(i + 1) * m], x[(i + 2) * m], x[(i + 3) * m]};
  };
  std::size_t i = i0;
  for (; i + 4 <= i1; i += 4) {
    v4d z0, z1, z2, z3;
    load(i, z0);
    load(i + 1, z1);
    load(i + 2, z2);
    load(i + 3, z3);
    const v4d a0 = z0 - k, a1 = z1 - k;
    const v4d d0 = z1 - z0, d1 = z2 - z1, d2 = z3 - z2;
    const v4d b0 = d0 - u1, b1 = d1 - u1;
    const v4d c0 = (d1 - d0) - u2, c1 = (d2 - d1) - u2;
    s0 += a0;
    q0 += a0 * a0;
    p0 += a0 * a1;
    q1 += b0 * b0;
    p1 += b0 * b1;
    q2 += c0 * c0;
    p2 += c0 * c1;
  }
  // By reference: a vector argument by value changes the ABI without AVX (-Wpsabi, at -O0 where
  // the lambda is not inlined).
  auto sum = [](const v4d& v) { return (v[0] + v[1]) + (v[2] + v[3]); };
  out.s0 += sum(s0);
  out.q0 += sum(q0);
  out.p0 += sum(p0);
  out.q1 += sum(q1);
  out.p1 += sum(p1);
  out.q2 += sum(q2);
  out.p2 += sum(p2);
  lag1_scalar(x, m, i, i1, pilot, mu1, mu2, out);  // the last i1 - i0 mod 4
}
#else
void lag1_body(const double* x, std::size_t m, std::size_t i0, std::size_t i1, double pilot, double mu1, double mu2,
               Lag1Sums& out) {
  lag1_scalar(x, m, i0, i1, pilot, mu1, mu2, out);
}
#endif

// r1 of levels 0, 1 and 2 of the decimated series (L >= 32).
std::array<double, 3> lag1_acfs(const std::vector<double>& xv, std::size_t m, std::size_t L) {
  const double* x = xv.data();
  auto z = [&](std::size_t i) { return x[i * m]; };
  constexpr std::size_t kPilot = 64;
  double pilot = 0;
  for (std::size_t j = 0; j < kPilot; ++j) pilot += z(j * (L - 1) / (kPilot - 1));
  pilot /= static_cast<double>(kPilot);
  const double Ld = static_cast<double>(L);
  const double mu1 = (z(L - 1) - z(0)) / (Ld - 1);
  const double mu2 = ((z(L - 1) - z(L - 2)) - (z(1) - z(0))) / (Ld - 2);
  Lag1Sums s;
  lag1_body(x, m, 0, L - 3, pilot, mu1, mu2, s);
  // The last terms of each level: level 0 at i = L-3, L-2 (with a lag product) and L-1; level 1
  // at L-3 (with one) and L-2; level 2 at L-3.
  for (std::size_t i = L - 3; i < L; ++i) {
    const double a = z(i) - pilot;
    s.s0 += a;
    s.q0 += a * a;
    if (i + 1 < L) s.p0 += a * (z(i + 1) - pilot);
  }
  const double b3 = (z(L - 2) - z(L - 3)) - mu1, b2 = (z(L - 1) - z(L - 2)) - mu1;
  s.q1 += b3 * b3 + b2 * b2;
  s.p1 += b3 * b2;
  const double c3 = ((z(L - 1) - z(L - 2)) - (z(L - 2) - z(L - 3))) - mu2;
  s.q2 += c3 * c3;
  // Level 0 about its own mean: abar = mean of a; the sums re-centred.
  const double abar = s.s0 / Ld, a_first = z(0) - pilot, a_last = z(L - 1) - pilot;
  const double den0 = s.q0 - s.s0 * abar;
  const double num0 = s.p0 - abar * ((s.s0 - a_last) + (s.s0 - a_first)) + (Ld - 1) * abar * abar;
  auto ratio = [](double num, double den) { return den > 0 ? num / den : 0.0; };
  return {ratio(num0, den0), ratio(s.p1, s.q1), ratio(s.p2, s.q2)};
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
    const std::array<double, 3> r = lag1_acfs(x, m, L);
    double p = 0;
    for (int dd = 0; dd <= dmax; ++dd) {
      const double delta = r[dd] / (1.0 + r[dd]);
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
