// Fast overlapping Allan variance: a fused blocked pass for a set of factors, and the all-tau
// algorithm by lag products (SP 1065 Eq. (11) rewritten; see docs/allan.md, "Fast all-tau").
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <new>
#include <thread>
#include <vector>

#include <unsupported/Eigen/FFT>

#include "meridian/allan/allan.hpp"
#include "meridian/core/error.hpp"

namespace meridian::allan {

namespace {

// Sum over j in [j0, j1) of (x[j] - 2x[j-m] + x[j-2m])^2 in two 4-lane vectors (GCC vector
// extension), compiled for AVX2 and for the baseline and chosen at load time (target_clones).
// The plain scalar loop with an accumulator array ran 4.7 times slower (not kept in registers).
#if defined(__GNUC__) && defined(__x86_64__) && !defined(__clang__) && !defined(MERIDIAN_NO_SIMD)
typedef double v4d __attribute__((vector_size(32)));
__attribute__((target_clones("avx2", "default"))) double sum_second_differences(const double* x, std::size_t j0,
                                                                                std::size_t j1, std::size_t m) {
  const double* x1 = x - m;
  const double* x2 = x - 2 * m;
  v4d acc0 = {0, 0, 0, 0}, acc1 = {0, 0, 0, 0};
  std::size_t j = j0;
  for (; j + 8 <= j1; j += 8) {
    v4d a0, a1, b0, b1, c0, c1;
    __builtin_memcpy(&a0, x + j, 32);
    __builtin_memcpy(&a1, x + j + 4, 32);
    __builtin_memcpy(&b0, x1 + j, 32);
    __builtin_memcpy(&b1, x1 + j + 4, 32);
    __builtin_memcpy(&c0, x2 + j, 32);
    __builtin_memcpy(&c1, x2 + j + 4, 32);
    const v4d d0 = a0 - 2.0 * b0 + c0, d1 = a1 - 2.0 * b1 + c1;
    acc0 += d0 * d0;
    acc1 += d1 * d1;
  }
  double tail = 0.0;
  for (; j < j1; ++j) {
    const double d = x[j] - 2.0 * x1[j] + x2[j];
    tail += d * d;
  }
  const v4d t = acc0 + acc1;
  return ((t[0] + t[1]) + (t[2] + t[3])) + tail;
}
// The same for an octave chain m_i = m0 2^i, i < g <= 6, over j in [j0, j1) with j0 >= 2 m_{g-1}:
// the chain shares its loads (2 m_i = m_{i+1}), g + 2 loads per vector instead of 3g, which is what
// bounds the single-factor loop when the data are in cache. sums[i] += the factor's sum.
__attribute__((target_clones("avx2", "default"))) void sum_second_differences_chain(const double* x, std::size_t j0,
                                                                                    std::size_t j1, std::size_t m0,
                                                                                    int g, double* sums) {
  // g is always 6 here (see the caller); fixed so that everything stays in registers.
  (void)g;
  const double* p1 = x - m0;
  const double* p2 = x - 2 * m0;
  const double* p3 = x - 4 * m0;
  const double* p4 = x - 8 * m0;
  const double* p5 = x - 16 * m0;
  const double* p6 = x - 32 * m0;
  const double* p7 = x - 64 * m0;
  v4d a0 = {}, a1 = {}, a2 = {}, a3 = {}, a4 = {}, a5 = {};
  std::size_t j = j0;
  for (; j + 4 <= j1; j += 4) {
    v4d v0, v1, v2, v3, v4, v5, v6, v7;
    __builtin_memcpy(&v0, x + j, 32);
    __builtin_memcpy(&v1, p1 + j, 32);
    __builtin_memcpy(&v2, p2 + j, 32);
    __builtin_memcpy(&v3, p3 + j, 32);
    __builtin_memcpy(&v4, p4 + j, 32);
    __builtin_memcpy(&v5, p5 + j, 32);
    __builtin_memcpy(&v6, p6 + j, 32);
    __builtin_memcpy(&v7, p7 + j, 32);
    const v4d d0 = v0 - 2.0 * v1 + v2, d1 = v0 - 2.0 * v2 + v3, d2 = v0 - 2.0 * v3 + v4;
    const v4d d3 = v0 - 2.0 * v4 + v5, d4 = v0 - 2.0 * v5 + v6, d5 = v0 - 2.0 * v6 + v7;
    a0 += d0 * d0;
    a1 += d1 * d1;
    a2 += d2 * d2;
    a3 += d3 * d3;
    a4 += d4 * d4;
    a5 += d5 * d5;
  }
  const v4d acc[6] = {a0, a1, a2, a3, a4, a5};
  for (int i = 0; i < 6; ++i) {
    const std::size_t m = m0 << i;
    double tail = 0.0;
    for (std::size_t t = j; t < j1; ++t) {
      const double d = x[t] - 2.0 * x[t - m] + x[t - 2 * m];
      tail += d * d;
    }
    sums[i] += ((acc[i][0] + acc[i][1]) + (acc[i][2] + acc[i][3])) + tail;
  }
}
#else
void sum_second_differences_chain(const double* x, std::size_t j0, std::size_t j1, std::size_t m0, int g,
                                  double* sums) {
  for (int i = 0; i < g; ++i) {
    const std::size_t m = m0 << i;
    double s = 0.0;
    for (std::size_t j = j0; j < j1; ++j) {
      const double d = x[j] - 2.0 * x[j - m] + x[j - 2 * m];
      s += d * d;
    }
    sums[i] += s;
  }
}
double sum_second_differences(const double* x, std::size_t j0, std::size_t j1, std::size_t m) {
  double s = 0.0;
  for (std::size_t j = j0; j < j1; ++j) {
    const double d = x[j] - 2.0 * x[j - m] + x[j - 2 * m];
    s += d * d;
  }
  return s;
}
#endif

}  // namespace

std::vector<VarianceEstimate> oadev_fused(const PhaseRecord& rec, std::span<const std::size_t> ms) {
  return oadev_fused(std::span<const double>(rec.x_rad), rec.tau0_s, ms);
}

std::vector<VarianceEstimate> oadev_fused(std::span<const double> xv, double tau0_s, std::span<const std::size_t> ms) {
  const double* x = xv.data();
  const std::size_t n = xv.size();
  for (std::size_t m : ms)
    if (term_count(Estimator::oadev, n, m) == 0)
      throw Error(fmt::format("oadev: averaging factor {} is out of range for {} phase points (at most {})", m, n,
                              max_factor(Estimator::oadev, n)));
  // Loop interchange, indexed by the LATEST point j = i + 2m so that x[j - m] and x[j - 2m] lie
  // behind the streaming front, in data loaded a moment ago.
  //  - Small factors (2m <= B): one pass over blocks of B points; each block serves every small
  //    factor from L1/L2 (the block and the one before it).
  //  - Large factors: groups of six, one pass per group over chunks of C points; within a chunk
  //    the group's segments (x[j], x[j - m], x[j - 2m], ...) stay in L1, and octave factors share
  //    them (2m of one is m of the next): 7 streams for 6 factors instead of 18. Chunks are short
  //    because the segments sit at power-of-two distances and compete for the same cache sets.
  constexpr std::size_t B = 4096, C = 2048, G = 6;
  std::vector<std::size_t> small, large;
  for (std::size_t k = 0; k < ms.size(); ++k) (2 * ms[k] <= B ? small : large).push_back(k);
  // Octave chains among the small factors (consecutive entries with m_{k+1} = 2 m_k), in groups of
  // at most six, go through the shared-load kernel once j >= 2 m of the group's largest factor.
  struct Chain {
    std::size_t first_k;
    int g;
  };
  std::vector<Chain> chains;
  for (std::size_t q = 0; q < small.size();) {
    int g = 1;
    while (g < 6 && q + g < small.size() && small[q + g] == small[q] + g &&
           ms[small[q + g]] == 2 * ms[small[q + g - 1]])
      ++g;
    chains.push_back({small[q], g});
    q += g;
  }
  // The terms j in [lo, hi) into sums.
  auto sum_range = [&](std::size_t lo, std::size_t hi, std::vector<double>& sums) {
    std::vector<double> part(6);
    if (!small.empty())
      for (std::size_t a = lo; a < hi; a += B) {
        const std::size_t b = std::min(a + B, hi);
        for (const Chain& c : chains) {
          const std::size_t m_last = ms[c.first_k + c.g - 1];
          if (c.g == 6 && a >= 2 * m_last) {
            std::fill(part.begin(), part.end(), 0.0);
            sum_second_differences_chain(x, a, b, ms[c.first_k], c.g, part.data());
            for (int i = 0; i < c.g; ++i) sums[c.first_k + i] += part[i];
            continue;
          }
          for (int i = 0; i < c.g; ++i) {
            const std::size_t k = c.first_k + i;
            const std::size_t j0 = std::max(a, 2 * ms[k]);  // terms: j in [2m, n)
            if (j0 < b) sums[k] += sum_second_differences(x, j0, b, ms[k]);
          }
        }
      }
    for (std::size_t g = 0; g < large.size(); g += G) {
      const std::size_t g_end = std::min(large.size(), g + G);
      const std::size_t first = 2 * ms[large[g]];
      bool is_chain6 = g_end - g == 6;
      for (std::size_t q = g + 1; is_chain6 && q < g_end; ++q)
        is_chain6 = large[q] == large[q - 1] + 1 && ms[large[q]] == 2 * ms[large[q - 1]];
      for (std::size_t a = std::max(first, lo); a < hi; a += C) {
        const std::size_t b = std::min(a + C, hi);
        if (is_chain6 && a >= 2 * ms[large[g + 5]]) {
          std::fill(part.begin(), part.end(), 0.0);
          sum_second_differences_chain(x, a, b, ms[large[g]], 6, part.data());
          for (int i = 0; i < 6; ++i) sums[large[g + i]] += part[i];
          continue;
        }
        for (std::size_t q = g; q < g_end; ++q) {
          const std::size_t k = large[q];
          const std::size_t j0 = std::max(a, 2 * ms[k]);
          if (j0 < b) sums[k] += sum_second_differences(x, j0, b, ms[k]);
        }
      }
    }
  };
  // Long records in two halves of j on two threads (always two halves there, so that the result
  // does not depend on the machine), summed after.
  std::vector<double> sums(ms.size(), 0.0);
  if (n >= (std::size_t{1} << 20)) {
    std::vector<double> upper(ms.size(), 0.0);
    std::thread t([&] { sum_range(n / 2, n, upper); });
    sum_range(0, n / 2, sums);
    t.join();
    for (std::size_t k = 0; k < ms.size(); ++k) sums[k] += upper[k];
  } else {
    sum_range(0, n, sums);
  }
  std::vector<VarianceEstimate> out(ms.size());
  for (std::size_t k = 0; k < ms.size(); ++k) {
    const std::size_t terms = n - 2 * ms[k];
    const double tau = static_cast<double>(ms[k]) * tau0_s;
    out[k] = {sums[k] / (2.0 * static_cast<double>(terms) * tau * tau), terms};
  }
  return out;
}

namespace {

std::size_t fft_size(std::size_t n) {
  std::size_t f = 1;
  while (f < n) f <<= 1;
  return f;
}

/// FFT workspace: Eigen's FFT module (KissFFT backend, permissive licence), real-to-half-complex
/// transforms of power-of-two sizes; the backend caches one plan (twiddles) per size.
class Correlator {
 public:
  Correlator() {
    fft_.SetFlag(Eigen::FFT<double>::HalfSpectrum);
    fft_.SetFlag(Eigen::FFT<double>::Unscaled);
  }

  /// out[t] += sum_{k<p} u[k] v[k+t] for t in [0, q), v has p+q-1 elements.
  void cross_correlate(const double* u, std::size_t p, const double* v, std::size_t q, long double* out) {
    const std::size_t lv = p + q - 1;
    const std::size_t f = fft_size(lv);
    reserve(f);
    std::fill(re_a_.begin(), re_a_.begin() + static_cast<std::ptrdiff_t>(f), 0.0);
    std::copy(u, u + p, re_a_.begin());
    std::copy(v, v + lv, re_b_.begin());
    std::fill(re_b_.begin() + static_cast<std::ptrdiff_t>(lv), re_b_.begin() + static_cast<std::ptrdiff_t>(f), 0.0);
    const auto fi = static_cast<Eigen::Index>(f);
    fft_.fwd(c_a_.data(), re_a_.data(), fi);
    fft_.fwd(c_b_.data(), re_b_.data(), fi);
    for (std::size_t k = 0; k <= f / 2; ++k) c_b_[k] = std::conj(c_a_[k]) * c_b_[k];  // conj(U) V
    fft_.inv(re_b_.data(), c_b_.data(), fi);
    const double scale = 1.0 / static_cast<double>(f);
    for (std::size_t t = 0; t < q; ++t) out[t] += static_cast<long double>(re_b_[t] * scale);
  }

  /// r[L] = sum_{i<n-L} x_i x_{i+L} for L = 0..max_lag (autocorrelation by one zero-padded FFT).
  void autocorrelate(const std::vector<double>& x, std::size_t max_lag, std::vector<long double>& r) {
    const std::size_t n = x.size(), f = fft_size(2 * n);
    reserve(f);
    std::copy(x.begin(), x.end(), re_a_.begin());
    std::fill(re_a_.begin() + static_cast<std::ptrdiff_t>(n), re_a_.begin() + static_cast<std::ptrdiff_t>(f), 0.0);
    const auto fi = static_cast<Eigen::Index>(f);
    fft_.fwd(c_a_.data(), re_a_.data(), fi);
    for (std::size_t k = 0; k <= f / 2; ++k) c_a_[k] = std::norm(c_a_[k]);
    fft_.inv(re_a_.data(), c_a_.data(), fi);
    for (std::size_t lag = 0; lag <= max_lag; ++lag) r[lag] = static_cast<long double>(re_a_[lag]) / f;
  }

 private:
  void reserve(std::size_t f) {
    if (f <= re_a_.size()) return;
    try {
      re_a_.resize(f);
      re_b_.resize(f);
      c_a_.resize(f / 2 + 1);
      c_b_.resize(f / 2 + 1);
    } catch (const std::bad_alloc&) {
      throw Error(fmt::format("oadev: cannot allocate FFT buffers of {} points", f));
    }
  }
  Eigen::FFT<double> fft_;
  std::vector<double> re_a_, re_b_;
  std::vector<std::complex<double>> c_a_, c_b_;
};

/// Adds to h[m] the products x[a] x[a+m] for all L <= a < m < U (a triangle of the (a, m) plane),
/// by splitting it into a rectangle (one FFT cross-correlation) and two half-size triangles.
void head_triangle(const double* x, std::size_t lo, std::size_t hi, long double* h, Correlator& corr) {
  const std::size_t w = hi - lo;
  if (w <= 96) {
    for (std::size_t a = lo; a < hi; ++a)
      for (std::size_t m = a + 1; m < hi; ++m) h[m] += static_cast<long double>(x[a] * x[a + m]);
    return;
  }
  const std::size_t mid = lo + w / 2;
  // Rectangle a in [lo, mid), m in [mid, hi): h[mid + t] += sum_{k} x[lo+k] x[lo+k+mid+t].
  const std::size_t p = mid - lo, q = hi - mid;
  if (p * q <= 32768) {
    for (std::size_t m = mid; m < hi; ++m) {
      double s = 0.0;
      for (std::size_t a = lo; a < mid; ++a) s += x[a] * x[a + m];
      h[m] += s;
    }
  } else {
    corr.cross_correlate(x + lo, p, x + lo + mid, q, h + mid);
  }
  head_triangle(x, lo, mid, h, corr);
  head_triangle(x, mid, hi, h, corr);
}

/// h[m] = sum_{a<m} x[a] x[a+m] for m = 0..max_m (needs 2 max_m <= n).
std::vector<long double> head_sums(const std::vector<double>& x, std::size_t max_m, Correlator& corr) {
  std::vector<long double> h(max_m + 1, 0.0L);
  head_triangle(x.data(), 0, max_m + 1, h.data(), corr);
  return h;
}

}  // namespace

std::vector<VarianceEstimate> oadev_all(const PhaseRecord& rec, std::size_t max_m, std::size_t switch_m) {
  const std::vector<double>& x = rec.x_rad;
  const std::size_t n = x.size();
  if (max_m == 0 || max_m > max_factor(Estimator::oadev, n))
    throw Error(fmt::format("oadev: averaging factor {} is out of range for {} phase points (at most {})", max_m, n,
                            max_factor(Estimator::oadev, n)));
  std::vector<VarianceEstimate> out(max_m);
  const std::size_t direct_to = std::min(max_m, std::max<std::size_t>(switch_m, 1) - 1);
  if (direct_to > 0) {
    std::vector<std::size_t> ms(direct_to);
    for (std::size_t m = 1; m <= direct_to; ++m) ms[m - 1] = m;
    auto d = oadev_fused(rec, ms);
    std::copy(d.begin(), d.end(), out.begin());
  }
  if (direct_to == max_m) return out;

  // Sum_{i<n-2m} (x[i+2m] - 2x[i+m] + x[i])^2 expands into squares and lag products:
  //   = Q(2m,n) + 4Q(m,n-m) + Q(0,n-2m) - 4[R(m) - H(m)] - 4[R(m) - T(m)] + 2R(2m)
  // with Q(a,b) = sum_{a<=i<b} x_i^2, R(L) = sum_{i<n-L} x_i x_{i+L} (full-length lag sums, one FFT),
  // H(m) = sum_{i<m} x_i x_{i+m} (head edge) and T(m) = sum_{n-2m<=i<n-m} x_i x_{i+m} (tail edge,
  // the head sum of the reversed record). x has its least-squares line removed (PhaseRecord), which
  // keeps the cancellation between these terms small.
  std::vector<long double> q(n + 1, 0.0L);
  for (std::size_t i = 0; i < n; ++i) q[i + 1] = q[i] + static_cast<long double>(x[i]) * x[i];
  auto Q = [&](std::size_t a, std::size_t b) { return q[b] - q[a]; };

  std::vector<long double> r(2 * max_m + 1, 0.0L);
  Correlator corr;
  corr.autocorrelate(x, 2 * max_m, r);
  const std::vector<long double> h = head_sums(x, max_m, corr);
  std::vector<double> xr(x.rbegin(), x.rend());
  const std::vector<long double> t = head_sums(xr, max_m, corr);
  xr = {};

  for (std::size_t m = direct_to + 1; m <= max_m; ++m) {
    const long double s = Q(2 * m, n) + 4.0L * Q(m, n - m) + Q(0, n - 2 * m) - 4.0L * (r[m] - h[m]) -
                          4.0L * (r[m] - t[m]) + 2.0L * r[2 * m];
    const std::size_t terms = n - 2 * m;
    const double tau = static_cast<double>(m) * rec.tau0_s;
    out[m - 1] = {std::max(0.0, static_cast<double>(s)) / (2.0 * static_cast<double>(terms) * tau * tau), terms};
  }
  return out;
}

}  // namespace meridian::allan
