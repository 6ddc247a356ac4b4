// One estimator at many factors, straight from the caller's phase. Methods: allan/multi_factor.hpp.
#include "meridian/allan/multi_factor.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <exception>
#include <thread>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "meridian/allan/total_estimators.hpp"
#include "meridian/core/error.hpp"

#if defined(__GNUC__) && defined(__x86_64__) && !defined(__clang__) && !defined(MERIDIAN_NO_SIMD)
#include <immintrin.h>  // the AVX-512 kernel of TIE rms (its own target attribute)
#endif

namespace meridian::allan {

namespace {

constexpr std::size_t kBlock = 1024;  // terms per block sum (rounding ~ sqrt(n/1024) eps, as variance_at)

// The order-D difference of the phase at spacing m (binomial weights): D = 1 the time-interval
// error x_j - x_{j-m} (TIE rms), 2 the second difference of SP 1065 Eq. (11) (OADEV, the TOTDEV
// interior, ADEV at m = 1), 3 the third difference of Eq. (20) (OHDEV, HDEV at m = 1). t[k] is
// x_{j-km}; evaluated left to right, p - q, p - 2q + r, p - 3q + 3r - u, for scalars and for
// vectors alike, so every kernel rounds as the direct sums of allan.cpp do.
// (The result is written through d: a vector returned by value from a function that is not
// itself compiled for AVX would change the ABI; this one is always inlined into the kernels.)
template <int D, class T>
[[gnu::always_inline]] inline void binomial_difference(const T* t, T& d) {
  static_assert(D >= 1 && D <= 3, "differences of order 1, 2 or 3");
  if constexpr (D == 1)
    d = t[0] - t[1];
  else if constexpr (D == 2)
    d = t[0] - 2.0 * t[1] + t[2];
  else
    d = t[0] - 3.0 * t[1] + 3.0 * t[2] - t[3];
}

template <int D>
[[gnu::always_inline]] inline double difference_at(const double* x, std::size_t j, std::size_t m) {
  double t[D + 1];
#pragma GCC unroll 4
  for (int k = 0; k <= D; ++k) t[k] = x[j - static_cast<std::size_t>(k) * m];
  double d;
  binomial_difference<D>(t, d);
  return d;
}

// Vector kernels: GCC vector extension, compiled for AVX2 and for the baseline and chosen at load
// time (target_clones), as in allan.cpp and oadev_fast.cpp; plain loops elsewhere. Each returns the
// block-accumulated sum over latest-point indices j in [j0, j1) (x[j - k m] are behind j).
#if defined(__GNUC__) && defined(__x86_64__) && !defined(__clang__) && !defined(MERIDIAN_NO_SIMD)
typedef double v4d __attribute__((vector_size(32)));
typedef long long v4i __attribute__((vector_size(32)));
#define MERIDIAN_LOAD4(v, p) __builtin_memcpy(&(v), (p), 32)
#define MERIDIAN_HSUM(v) (((v)[0] + (v)[1]) + ((v)[2] + (v)[3]))

// sum over j in [j0, j1) of the squared order-D difference (binomial_difference), in block sums
// of kBlock terms: two 4-lane accumulators over 8 points per step, the D + 1 streams x[j - k m]
// loaded once each. One template for the three kernels below (TIE rms, Allan, Hadamard).
template <int D>
[[gnu::always_inline]] inline double sum_dk(const double* x, std::size_t j0, std::size_t j1, std::size_t m) {
  const double* row[D + 1];  // row[k][j] = x[j - k m], as the kernels always wrote it (a = x - m, ...)
#pragma GCC unroll 4
  for (int k = 0; k <= D; ++k) row[k] = x - static_cast<std::size_t>(k) * m;
  double total = 0.0;
  std::size_t j = j0;
  while (j + 8 <= j1) {
    const std::size_t end = std::min(j1, j + kBlock);
    v4d s0 = {0, 0, 0, 0}, s1 = s0;
    for (; j + 8 <= end; j += 8) {
      v4d t0[D + 1], t1[D + 1];
#pragma GCC unroll 4
      for (int k = 0; k <= D; ++k) {
        MERIDIAN_LOAD4(t0[k], row[k] + j);
        MERIDIAN_LOAD4(t1[k], row[k] + j + 4);
      }
      v4d d0, d1;
      binomial_difference<D>(t0, d0);
      binomial_difference<D>(t1, d1);
      s0 += d0 * d0;
      s1 += d1 * d1;
    }
    const v4d t = s0 + s1;
    total += MERIDIAN_HSUM(t);
  }
  double tail = 0.0;
  for (; j < j1; ++j) {
    const double d = difference_at<D>(x, j, m);
    tail += d * d;
  }
  return total + tail;
}

// sum (x[j] - x[j-m])^2: TIE rms.
__attribute__((target_clones("avx2", "default"))) double sum_d1(const double* x, std::size_t j0, std::size_t j1,
                                                                std::size_t m) {
  return sum_dk<1>(x, j0, j1, m);
}

// The same for five factors at once, out[g] += sum (x[j] - x[j-m_g])^2 over j in [j0, j1), all
// j >= m_g: x[j] is loaded once for the five (six loads per five terms instead of ten, which is
// what bounds the single-factor loop). Called on short chunks (kTieChunk) ending on 64-byte
// boundaries, so that the six streams stay in L1 although they sit at power-of-two distances (the
// same cache sets), that whole-line loads stay whole, and that each chunk is one block sum. Four lanes here (AVX2 clone); eight with
// AVX-512 below, chosen at run time where the CPU has it.
__attribute__((target_clones("avx2", "default"))) void sum_d1_five(const double* x, std::size_t j0, std::size_t j1,
                                                                   const std::size_t* m, double* out) {
  constexpr std::size_t W = 4;
  using V = v4d;
  const double *p0 = x - m[0], *p1 = x - m[1], *p2 = x - m[2], *p3 = x - m[3], *p4 = x - m[4];
  V s0 = {}, s1 = {}, s2 = {}, s3 = {}, s4 = {};
  std::size_t j = j0;
  for (; j + W <= j1; j += W) {
    V a, b0, b1, b2, b3, b4;
    __builtin_memcpy(&a, x + j, sizeof(V));
    __builtin_memcpy(&b0, p0 + j, sizeof(V));
    __builtin_memcpy(&b1, p1 + j, sizeof(V));
    __builtin_memcpy(&b2, p2 + j, sizeof(V));
    __builtin_memcpy(&b3, p3 + j, sizeof(V));
    __builtin_memcpy(&b4, p4 + j, sizeof(V));
    const V d0 = a - b0, d1 = a - b1, d2 = a - b2, d3 = a - b3, d4 = a - b4;
    s0 += d0 * d0;
    s1 += d1 * d1;
    s2 += d2 * d2;
    s3 += d3 * d3;
    s4 += d4 * d4;
  }
  double t[5] = {0, 0, 0, 0, 0};
  for (std::size_t k = 0; k < W; ++k) {
    t[0] += s0[k];
    t[1] += s1[k];
    t[2] += s2[k];
    t[3] += s3[k];
    t[4] += s4[k];
  }
  for (; j < j1; ++j)
    for (int g = 0; g < 5; ++g) {
      const double d = x[j] - x[j - m[g]];
      t[g] += d * d;
    }
  for (int g = 0; g < 5; ++g) out[g] += t[g];
}

// AVX-512 with fused multiply-adds (intrinsics: the build is ISO C++, which does not contract
// a * b + c): six loads and ten vector operations per forty terms.
__attribute__((target("avx512f"))) void sum_d1_five_avx512(const double* x, std::size_t j0, std::size_t j1,
                                                           const std::size_t* m, double* out) {
  const double *p0 = x - m[0], *p1 = x - m[1], *p2 = x - m[2], *p3 = x - m[3], *p4 = x - m[4];
  __m512d s0 = _mm512_setzero_pd(), s1 = s0, s2 = s0, s3 = s0, s4 = s0;
  std::size_t j = j0;
  for (; j + 8 <= j1; j += 8) {
    const __m512d a = _mm512_loadu_pd(x + j);
    const __m512d d0 = _mm512_sub_pd(a, _mm512_loadu_pd(p0 + j));
    const __m512d d1 = _mm512_sub_pd(a, _mm512_loadu_pd(p1 + j));
    const __m512d d2 = _mm512_sub_pd(a, _mm512_loadu_pd(p2 + j));
    const __m512d d3 = _mm512_sub_pd(a, _mm512_loadu_pd(p3 + j));
    const __m512d d4 = _mm512_sub_pd(a, _mm512_loadu_pd(p4 + j));
    s0 = _mm512_fmadd_pd(d0, d0, s0);
    s1 = _mm512_fmadd_pd(d1, d1, s1);
    s2 = _mm512_fmadd_pd(d2, d2, s2);
    s3 = _mm512_fmadd_pd(d3, d3, s3);
    s4 = _mm512_fmadd_pd(d4, d4, s4);
  }
  // lanes summed through memory (GCC 12's _mm512_reduce_add_pd trips -Wuninitialized)
  double lanes[5][8];
  _mm512_storeu_pd(lanes[0], s0);
  _mm512_storeu_pd(lanes[1], s1);
  _mm512_storeu_pd(lanes[2], s2);
  _mm512_storeu_pd(lanes[3], s3);
  _mm512_storeu_pd(lanes[4], s4);
  double t[5] = {0, 0, 0, 0, 0};
  for (int g = 0; g < 5; ++g)
    for (int k = 0; k < 8; ++k) t[g] += lanes[g][k];
  for (; j < j1; ++j)
    for (int g = 0; g < 5; ++g) {
      const double d = x[j] - x[j - m[g]];
      t[g] += d * d;
    }
  for (int g = 0; g < 5; ++g) out[g] += t[g];
}

bool has_avx512() {
  static const bool yes = __builtin_cpu_supports("avx512f");
  return yes;
}

// sum (x[j] - 2x[j-m] + x[j-2m])^2: OADEV terms (Eq. 11), the interior of TOTDEV, ADEV at m = 1.
__attribute__((target_clones("avx2", "default"))) double sum_d2(const double* x, std::size_t j0, std::size_t j1,
                                                                std::size_t m) {
  return sum_dk<2>(x, j0, j1, m);
}

// sum (x[j] - 3x[j-m] + 3x[j-2m] - x[j-3m])^2: OHDEV terms (Eq. 20), HDEV at m = 1.
__attribute__((target_clones("avx2", "default"))) double sum_d3(const double* x, std::size_t j0, std::size_t j1,
                                                                std::size_t m) {
  return sum_dk<3>(x, j0, j1, m);
}

// sum (not squared) of x[j] - 2x[j-m] + x[j-2m]: an MDEV window computed afresh.
__attribute__((target_clones("avx2", "default"))) double plain_sum_d2(const double* x, std::size_t j0, std::size_t j1,
                                                                      std::size_t m) {
  const double *a = x - m, *b = x - 2 * m;
  v4d s0 = {0, 0, 0, 0}, s1 = s0;
  std::size_t j = j0;
  for (; j + 8 <= j1; j += 8) {
    v4d p0, p1, q0, q1, r0, r1;
    MERIDIAN_LOAD4(p0, x + j);
    MERIDIAN_LOAD4(p1, x + j + 4);
    MERIDIAN_LOAD4(q0, a + j);
    MERIDIAN_LOAD4(q1, a + j + 4);
    MERIDIAN_LOAD4(r0, b + j);
    MERIDIAN_LOAD4(r1, b + j + 4);
    s0 += p0 - 2.0 * q0 + r0;
    s1 += p1 - 2.0 * q1 + r1;
  }
  double tail = 0.0;
  for (; j < j1; ++j) tail += x[j] - 2.0 * a[j] + b[j];
  const v4d t = s0 + s1;
  return MERIDIAN_HSUM(t) + tail;
}

// out[i] = (v[2i] - c) + (v[2i+1] - c) for i < count (out may be v itself: out[i] is written
// after v[2i], v[2i+1] are read, and i <= 2i): one level of the block-sum pyramid.
__attribute__((target_clones("avx2", "default"))) void pair_sums(const double* v, std::size_t count, double c,
                                                                 double* out) {
  const v4d vc = {c, c, c, c};
  std::size_t i = 0;
  for (; i + 4 <= count; i += 4) {
    v4d a, b;
    MERIDIAN_LOAD4(a, v + 2 * i);
    MERIDIAN_LOAD4(b, v + 2 * i + 4);
    const v4d even = __builtin_shuffle(a, b, v4i{0, 2, 4, 6}), odd = __builtin_shuffle(a, b, v4i{1, 3, 5, 7});
    const v4d r = (even - vc) + (odd - vc);
    __builtin_memcpy(out + i, &r, 32);
  }
  for (; i < count; ++i) out[i] = (v[2 * i] - c) + (v[2 * i + 1] - c);
}

// Block sums of 1024 values, four lanes each.
__attribute__((target_clones("avx2", "default"))) double plain_sum(const double* v, std::size_t n) {
  double total = 0.0;
  std::size_t i = 0;
  while (i + 8 <= n) {
    const std::size_t end = std::min(n, i + kBlock);
    v4d s0 = {0, 0, 0, 0}, s1 = s0;
    for (; i + 8 <= end; i += 8) {
      v4d a, b;
      MERIDIAN_LOAD4(a, v + i);
      MERIDIAN_LOAD4(b, v + i + 4);
      s0 += a;
      s1 += b;
    }
    const v4d t = s0 + s1;
    total += MERIDIAN_HSUM(t);
  }
  for (; i < n; ++i) total += v[i];
  return total;
}

// sum of s_j^2 for j in [j0, j1), s_{j0} = s0 and s_j = s_{j-1} + (x[j] - 3x[j-m] + 3x[j-2m] - x[j-3m]):
// the MDEV windows (Eq. 14) slid by their third-difference change. Four lanes: an in-register
// inclusive scan, then the carried window; the carry advances by the scan's last lane, so the
// loop-carried dependency is one vector add per four windows.
__attribute__((target_clones("avx2", "default"))) double sum_scan_d3(const double* x, std::size_t j0, std::size_t j1,
                                                                     std::size_t m, double s0) {
  const double *a = x - m, *b = x - 2 * m, *c = x - 3 * m;
  const v4d zero = {0, 0, 0, 0};
  double total = s0 * s0;
  v4d carry = {s0, s0, s0, s0};
  std::size_t j = j0 + 1;
  while (j + 4 <= j1) {
    const std::size_t end = std::min(j1, j + kBlock);
    v4d acc = zero;
    for (; j + 4 <= end; j += 4) {
      v4d p, q, r, u;
      MERIDIAN_LOAD4(p, x + j);
      MERIDIAN_LOAD4(q, a + j);
      MERIDIAN_LOAD4(r, b + j);
      MERIDIAN_LOAD4(u, c + j);
      v4d e = (p - u) + 3.0 * (r - q);
      e += __builtin_shuffle(zero, e, v4i{0, 4, 5, 6});
      e += __builtin_shuffle(zero, e, v4i{0, 1, 4, 5});
      const v4d s = e + carry;
      carry += __builtin_shuffle(e, v4i{3, 3, 3, 3});
      acc += s * s;
    }
    total += MERIDIAN_HSUM(acc);
  }
  double w = carry[0], tail = 0.0;
  for (; j < j1; ++j) {
    w += (x[j] - c[j]) + 3.0 * (b[j] - a[j]);
    tail += w * w;
  }
  return total + tail;
}

// TOTDEV (Eq. 25) centres i in [i0, i1) where each outer point is either the phase itself or its
// reflection (the same kind over the whole range): a_i = x[i-m] or 2x[0] - x[m-i], c_i = x[i+m] or
// 2x[n-1] - x[2(n-1)-i-m]; sum (a_i - 2x[i] + c_i)^2. A reflected stream runs backwards: four
// points loaded and their lanes reversed.
template <bool LeftReflected, bool RightReflected>
[[gnu::always_inline]] inline double reflected_body(const double* x, std::size_t i0, std::size_t i1, std::size_t m,
                                                    std::size_t n) {
  const double L = 2.0 * x[0], R = 2.0 * x[n - 1];
  const std::size_t K = 2 * (n - 1) - m;
  auto a_at = [&](std::size_t i) { return LeftReflected ? L - x[m - i] : x[i - m]; };
  auto c_at = [&](std::size_t i) { return RightReflected ? R - x[K - i] : x[i + m]; };
  const v4d vL = {L, L, L, L}, vR = {R, R, R, R};
  const v4i reverse = {3, 2, 1, 0};
  double total = 0.0;
  std::size_t i = i0;
  while (i + 4 <= i1) {
    const std::size_t end = std::min(i1, i + kBlock);
    v4d acc = {0, 0, 0, 0};
    for (; i + 4 <= end; i += 4) {
      v4d a, b, c;
      if constexpr (LeftReflected) {
        MERIDIAN_LOAD4(a, x + (m - i - 3));
        a = vL - __builtin_shuffle(a, reverse);
      } else {
        MERIDIAN_LOAD4(a, x + (i - m));
      }
      if constexpr (RightReflected) {
        MERIDIAN_LOAD4(c, x + (K - i - 3));
        c = vR - __builtin_shuffle(c, reverse);
      } else {
        MERIDIAN_LOAD4(c, x + (i + m));
      }
      MERIDIAN_LOAD4(b, x + i);
      const v4d t = a - 2.0 * b + c;
      acc += t * t;
    }
    total += MERIDIAN_HSUM(acc);
  }
  for (; i < i1; ++i) {
    const double t = a_at(i) - 2.0 * x[i] + c_at(i);
    total += t * t;
  }
  return total;
}

__attribute__((target_clones("avx2", "default"))) double reflected_sum(const double* x, std::size_t i0, std::size_t i1,
                                                                       std::size_t m, std::size_t n, bool left,
                                                                       bool right) {
  if (left) return right ? reflected_body<true, true>(x, i0, i1, m, n) : reflected_body<true, false>(x, i0, i1, m, n);
  return right ? reflected_body<false, true>(x, i0, i1, m, n) : reflected_body<false, false>(x, i0, i1, m, n);
}

// Theo1 (Eq. 30) at m = 2h, terms i in [i0, i1) with i1 + m <= n: sum_i sum_{d<h} w_d t_{i,d}^2,
// t = (x[i] - x[i+h-d]) + (x[i+m] - x[i+h+d]), w_d = 1/(h-d). Sixteen i per pass over d.
__attribute__((target_clones("avx2", "default"))) double theo1_sum(const double* x, std::size_t i0, std::size_t i1,
                                                                   std::size_t m, const double* w) {
  const std::size_t h = m / 2;
  double total = 0.0, block = 0.0;
  std::size_t i = i0, in_block = 0;
  for (; i + 16 <= i1; i += 16) {
    v4d a0, a1, a2, a3, b0, b1, b2, b3;
    MERIDIAN_LOAD4(a0, x + i);
    MERIDIAN_LOAD4(a1, x + i + 4);
    MERIDIAN_LOAD4(a2, x + i + 8);
    MERIDIAN_LOAD4(a3, x + i + 12);
    MERIDIAN_LOAD4(b0, x + i + m);
    MERIDIAN_LOAD4(b1, x + i + m + 4);
    MERIDIAN_LOAD4(b2, x + i + m + 8);
    MERIDIAN_LOAD4(b3, x + i + m + 12);
    v4d s0 = {0, 0, 0, 0}, s1 = s0, s2 = s0, s3 = s0;
    for (std::size_t d = 0; d < h; ++d) {
      const double* p = x + i + h - d;
      const double* q = x + i + h + d;
      const v4d wd = {w[d], w[d], w[d], w[d]};
      v4d p0, p1, p2, p3, q0, q1, q2, q3;
      MERIDIAN_LOAD4(p0, p);
      MERIDIAN_LOAD4(p1, p + 4);
      MERIDIAN_LOAD4(p2, p + 8);
      MERIDIAN_LOAD4(p3, p + 12);
      MERIDIAN_LOAD4(q0, q);
      MERIDIAN_LOAD4(q1, q + 4);
      MERIDIAN_LOAD4(q2, q + 8);
      MERIDIAN_LOAD4(q3, q + 12);
      const v4d t0 = (a0 - p0) + (b0 - q0), t1 = (a1 - p1) + (b1 - q1);
      const v4d t2 = (a2 - p2) + (b2 - q2), t3 = (a3 - p3) + (b3 - q3);
      s0 += wd * (t0 * t0);
      s1 += wd * (t1 * t1);
      s2 += wd * (t2 * t2);
      s3 += wd * (t3 * t3);
    }
    const v4d t = (s0 + s1) + (s2 + s3);
    block += MERIDIAN_HSUM(t);
    if ((in_block += 16) >= kBlock) {
      total += block;
      block = 0.0;
      in_block = 0;
    }
  }
  for (; i < i1; ++i) {
    double inner = 0.0;
    for (std::size_t d = 0; d < h; ++d) {
      const double t = (x[i] - x[i + h - d]) + (x[i + m] - x[i + h + d]);
      inner += w[d] * (t * t);
    }
    block += inner;
  }
  return total + block;
}

// MTIE chunk: for window starts k in [0, count), w = m+1 points, lh/ll the running maxima/minima over
// 2^l points (hi[k] = max x[k .. k + 2^l - 1]) with 2^l <= w < 2^(l+1): the window extremes are
// those of two overlapping 2^l spans. Returns the largest max - min (exact: no rounding in max/min).
__attribute__((target_clones("avx2", "default"))) double mtie_windows(const double* hi, const double* lo,
                                                                      std::size_t count, std::size_t off) {
  v4d best = {0, 0, 0, 0};
  std::size_t k = 0;
  for (; k + 4 <= count; k += 4) {
    v4d h0, h1, l0, l1;
    MERIDIAN_LOAD4(h0, hi + k);
    MERIDIAN_LOAD4(h1, hi + k + off);
    MERIDIAN_LOAD4(l0, lo + k);
    MERIDIAN_LOAD4(l1, lo + k + off);
    const v4d mx = h0 > h1 ? h0 : h1, mn = l0 < l1 ? l0 : l1;
    const v4d r = mx - mn;
    best = r > best ? r : best;
  }
  double out = std::max(std::max(best[0], best[1]), std::max(best[2], best[3]));
  for (; k < count; ++k) out = std::max(out, std::max(hi[k], hi[k + off]) - std::min(lo[k], lo[k + off]));
  return out;
}

// One doubling of the running extremes: hi[k] = max(hi[k], hi[k + s]) for k < count (ascending, in
// place: hi[k + s] is read before it is overwritten).
__attribute__((target_clones("avx2", "default"))) void extremes_double(double* hi, double* lo, std::size_t count,
                                                                       std::size_t s) {
  std::size_t k = 0;
  for (; k + 4 <= count; k += 4) {  // both loads precede the store, so s < 4 is safe too
    v4d h0, h1, l0, l1;
    MERIDIAN_LOAD4(h0, hi + k);
    MERIDIAN_LOAD4(h1, hi + k + s);
    MERIDIAN_LOAD4(l0, lo + k);
    MERIDIAN_LOAD4(l1, lo + k + s);
    const v4d mx = h0 > h1 ? h0 : h1, mn = l0 < l1 ? l0 : l1;
    __builtin_memcpy(hi + k, &mx, 32);
    __builtin_memcpy(lo + k, &mn, 32);
  }
  for (; k < count; ++k) {
    hi[k] = std::max(hi[k], hi[k + s]);
    lo[k] = std::min(lo[k], lo[k + s]);
  }
}
#undef MERIDIAN_LOAD4
#undef MERIDIAN_HSUM
#else
double block_sum_of(std::size_t j0, std::size_t j1, auto term) {
  double total = 0.0;
  for (std::size_t j = j0; j < j1;) {
    const std::size_t end = std::min(j1, j + kBlock);
    double block = 0.0;
    for (; j < end; ++j) {
      const double t = term(j);
      block += t * t;
    }
    total += block;
  }
  return total;
}
double sum_d1(const double* x, std::size_t j0, std::size_t j1, std::size_t m) {
  return block_sum_of(j0, j1, [&](std::size_t j) { return difference_at<1>(x, j, m); });
}
void sum_d1_five(const double* x, std::size_t j0, std::size_t j1, const std::size_t* m, double* out) {
  for (int g = 0; g < 5; ++g) out[g] += sum_d1(x, j0, j1, m[g]);
}
double sum_d2(const double* x, std::size_t j0, std::size_t j1, std::size_t m) {
  return block_sum_of(j0, j1, [&](std::size_t j) { return difference_at<2>(x, j, m); });
}
double sum_d3(const double* x, std::size_t j0, std::size_t j1, std::size_t m) {
  return block_sum_of(j0, j1, [&](std::size_t j) { return difference_at<3>(x, j, m); });
}
void pair_sums(const double* v, std::size_t count, double c, double* out) {
  for (std::size_t i = 0; i < count; ++i) out[i] = (v[2 * i] - c) + (v[2 * i + 1] - c);
}
double plain_sum(const double* v, std::size_t n) {
  double total = 0.0;
  for (std::size_t i = 0; i < n;) {
    const std::size_t end = std::min(n, i + kBlock);
    double block = 0.0;
    for (; i < end; ++i) block += v[i];
    total += block;
  }
  return total;
}
double plain_sum_d2(const double* x, std::size_t j0, std::size_t j1, std::size_t m) {
  double s = 0.0;
  for (std::size_t j = j0; j < j1; ++j) s += x[j] - 2.0 * x[j - m] + x[j - 2 * m];
  return s;
}
double sum_scan_d3(const double* x, std::size_t j0, std::size_t j1, std::size_t m, double s0) {
  double w = s0;
  return s0 * s0 + block_sum_of(j0 + 1, j1, [&](std::size_t j) {
           w += (x[j] - x[j - 3 * m]) + 3.0 * (x[j - 2 * m] - x[j - m]);
           return w;
         });
}
double reflected_sum(const double* x, std::size_t i0, std::size_t i1, std::size_t m, std::size_t n, bool left,
                     bool right) {
  const double L = 2.0 * x[0], R = 2.0 * x[n - 1];
  return block_sum_of(i0, i1, [&](std::size_t i) {
    const double a = left ? L - x[m - i] : x[i - m];
    const double c = right ? R - x[2 * (n - 1) - i - m] : x[i + m];
    return a - 2.0 * x[i] + c;
  });
}
double theo1_sum(const double* x, std::size_t i0, std::size_t i1, std::size_t m, const double* w) {
  const std::size_t h = m / 2;
  double total = 0.0, block = 0.0;
  for (std::size_t i = i0; i < i1; ++i) {
    for (std::size_t d = 0; d < h; ++d) {
      const double t = (x[i] - x[i + h - d]) + (x[i + m] - x[i + h + d]);
      block += w[d] * (t * t);
    }
    if ((i - i0) % kBlock == kBlock - 1) {
      total += block;
      block = 0.0;
    }
  }
  return total + block;
}
double mtie_windows(const double* hi, const double* lo, std::size_t count, std::size_t off) {
  double out = 0.0;
  for (std::size_t k = 0; k < count; ++k)
    out = std::max(out, std::max(hi[k], hi[k + off]) - std::min(lo[k], lo[k + off]));
  return out;
}
void extremes_double(double* hi, double* lo, std::size_t count, std::size_t s) {
  for (std::size_t k = 0; k < count; ++k) {
    hi[k] = std::max(hi[k], hi[k + s]);
    lo[k] = std::min(lo[k], lo[k + s]);
  }
}
#endif

// ADEV (Eq. 7) at m >= 2: sum over k < terms of (x[(k+2)m] - 2x[(k+1)m] + x[km])^2, four interleaved
// block sums (the decimated points are far apart: one load per term, kept in registers).
double sampled_sum_d2(const double* x, std::size_t terms, std::size_t m) {
  double total = 0.0;
  double x0 = x[0], x1 = x[m];
  const double* p = x + 2 * m;
  std::size_t k = 0;
  while (k < terms) {
    const std::size_t end = std::min(terms, k + kBlock);
    double s[4] = {0, 0, 0, 0};
    for (; k + 4 <= end; k += 4, p += 4 * m) {
      const double y0 = p[0], y1 = p[m], y2 = p[2 * m], y3 = p[3 * m];
      const double d0 = y0 - 2.0 * x1 + x0, d1 = y1 - 2.0 * y0 + x1;
      const double d2 = y2 - 2.0 * y1 + y0, d3 = y3 - 2.0 * y2 + y1;
      s[0] += d0 * d0;
      s[1] += d1 * d1;
      s[2] += d2 * d2;
      s[3] += d3 * d3;
      x0 = y2;
      x1 = y3;
    }
    for (; k < end; ++k, p += m) {
      const double d = p[0] - 2.0 * x1 + x0;
      s[0] += d * d;
      x0 = x1;
      x1 = p[0];
    }
    total += (s[0] + s[1]) + (s[2] + s[3]);
  }
  return total;
}

// HDEV (Eq. 18) at m >= 2: sum over k < terms of (x[(k+3)m] - 3x[(k+2)m] + 3x[(k+1)m] - x[km])^2.
double sampled_sum_d3(const double* x, std::size_t terms, std::size_t m) {
  double total = 0.0;
  double x0 = x[0], x1 = x[m], x2 = x[2 * m];
  const double* p = x + 3 * m;
  std::size_t k = 0;
  while (k < terms) {
    const std::size_t end = std::min(terms, k + kBlock);
    double s[4] = {0, 0, 0, 0};
    for (; k + 4 <= end; k += 4, p += 4 * m) {
      const double y0 = p[0], y1 = p[m], y2 = p[2 * m], y3 = p[3 * m];
      const double d0 = y0 - 3.0 * x2 + 3.0 * x1 - x0, d1 = y1 - 3.0 * y0 + 3.0 * x2 - x1;
      const double d2 = y2 - 3.0 * y1 + 3.0 * y0 - x2, d3 = y3 - 3.0 * y2 + 3.0 * y1 - y0;
      s[0] += d0 * d0;
      s[1] += d1 * d1;
      s[2] += d2 * d2;
      s[3] += d3 * d3;
      x0 = y1;
      x1 = y2;
      x2 = y3;
    }
    for (; k < end; ++k, p += m) {
      const double d = p[0] - 3.0 * x2 + 3.0 * x1 - x0;
      s[0] += d * d;
      x0 = x1;
      x1 = x2;
      x2 = p[0];
    }
    total += (s[0] + s[1]) + (s[2] + s[3]);
  }
  return total;
}

// MDEV/TDEV sum (Eq. 14 numerator, before the 1/(2 m^2 tau^2 terms)): windows ending at
// j in [3m-1, n), each computed afresh every max(m, 1024) windows and slid in between.
double mdev_sum(const double* x, std::size_t n, std::size_t m) {
  const std::size_t first = 3 * m - 1, refresh = std::max<std::size_t>(m, kBlock);
  double total = 0.0;
  for (std::size_t j0 = first; j0 < n; j0 += refresh) {
    const double s0 = plain_sum_d2(x, j0 + 1 - m, j0 + 1, m);  // the window of d2 at i = j0-m+1 .. j0
    total += sum_scan_d3(x, j0, std::min(n, j0 + refresh), m, s0);
  }
  return total;
}

// TOTDEV sum (Eq. 25) over the centres i = 1 .. n-2 (0-based) on the doubly reflected phase
// x*[-k] = 2x[0] - x[k], x*[n-1+k] = 2x[n-1] - x[n-1-k]: the centres split where i - m and i + m
// leave the record (i = m, i = n-1-m); centres m .. n-1-m, when there are any, need no reflection:
// the OADEV terms j = i + m in [2m, n).
double totdev_sum(const double* x, std::size_t n, std::size_t m) {
  if (2 * m <= n - 1)
    return reflected_sum(x, 1, m, m, n, true, false) + sum_d2(x, 2 * m, n, m) +
           reflected_sum(x, n - m, n - 1, m, n, false, true);
  // m > (n-1)/2: [1, n-m) left reflected, [n-m, m) both, [m, n-1) right reflected
  return reflected_sum(x, 1, n - m, m, n, true, false) + reflected_sum(x, n - m, m, m, n, true, true) +
         reflected_sum(x, m, n - 1, m, n, false, true);
}

// TIE rms sums (numerators) at every factor, in groups of five factors through sum_d1_five over
// chunks of kTieChunk latest points; every group is served chunk by chunk (x[j] comes from L2 once
// for all groups). Below a group's largest m only some of its five have terms: the others run as
// m = 0 (x[j] - x[j] = 0 adds exactly nothing), so that the shared loads serve the whole range.
// Any last one to four factors go through sum_d1.
constexpr std::size_t kTieChunk = 512;

std::vector<double> tie_sums(const double* x, std::size_t n, std::span<const std::size_t> ms) {
  struct Group {
    std::size_t k[5], m[5];  // the factors' places in ms and their m, ascending
    double acc[5] = {0, 0, 0, 0, 0};
  };
  std::vector<double> sums(ms.size(), 0.0);
  std::vector<Group> groups(ms.size() / 5);
  std::size_t first = n;
  for (std::size_t g = 0; g < groups.size(); ++g) {
    Group& G = groups[g];
    for (int q = 0; q < 5; ++q) G.k[q] = 5 * g + static_cast<std::size_t>(q);
    std::sort(G.k, G.k + 5, [&](std::size_t a, std::size_t b) { return ms[a] < ms[b]; });
    for (int q = 0; q < 5; ++q) G.m[q] = ms[G.k[q]];
    first = std::min(first, G.m[0]);
  }
  for (std::size_t a = first, b; a < n; a = b) {  // chunks end on 64-byte boundaries of x
    b = std::min(n, a + kTieChunk - (reinterpret_cast<std::uintptr_t>(x + a) % 64) / sizeof(double));
    for (Group& G : groups)
      for (std::size_t s = std::max(a, G.m[0]), e; s < b; s = e) {
        int r = 0;  // factors with a term at s: the r smallest
        while (r < 5 && G.m[r] <= s) ++r;
        e = r < 5 ? std::min(b, G.m[r]) : b;
        const std::size_t lag[5] = {G.m[0], r > 1 ? G.m[1] : 0, r > 2 ? G.m[2] : 0, r > 3 ? G.m[3] : 0,
                                    r > 4 ? G.m[4] : 0};
#if defined(__GNUC__) && defined(__x86_64__) && !defined(__clang__) && !defined(MERIDIAN_NO_SIMD)
        if (has_avx512()) {
          sum_d1_five_avx512(x, s, e, lag, G.acc);
          continue;
        }
#endif
        sum_d1_five(x, s, e, lag, G.acc);
      }
  }
  for (const Group& G : groups)
    for (int q = 0; q < 5; ++q) sums[G.k[q]] = G.acc[q];
  for (std::size_t g = 5 * groups.size(); g < ms.size(); ++g) sums[g] = sum_d1(x, ms[g], n, ms[g]);
  return sums;
}

// MTIE at the factors of `small` (ascending, m <= kSparseMax): chunks of kChunk window starts, the
// running extremes over 2^l points doubled level by level inside the chunk.
constexpr std::size_t kSparseMax = 256, kChunk = 4096;

void mtie_sparse(const double* x, std::size_t n, const std::vector<std::size_t>& small, std::vector<double>& worst) {
  const std::size_t m_max = small.back();
  std::vector<double> hi(kChunk + m_max + 1), lo(kChunk + m_max + 1);
  for (std::size_t k0 = 0; k0 + small.front() < n; k0 += kChunk) {
    const std::size_t len = std::min(kChunk + m_max, n - k0);  // points x[k0 .. k0 + len)
    std::copy(x + k0, x + k0 + len, hi.begin());
    std::copy(x + k0, x + k0 + len, lo.begin());
    std::size_t level = 0, span = 1;  // hi[k] = max x[k0 + k .. k0 + k + span - 1]
    for (std::size_t q = 0; q < small.size(); ++q) {
      const std::size_t m = small[q], w = m + 1;
      if (k0 + m >= n) break;
      const std::size_t count = std::min(kChunk, n - m - k0);  // window starts k0 .. k0 + count - 1
      while (2 * span <= w) {
        extremes_double(hi.data(), lo.data(), len - 2 * span + 1, span);
        span *= 2;
        ++level;
      }
      worst[q] = std::max(worst[q], mtie_windows(hi.data(), lo.data(), count, w - span));
    }
  }
}

// MTIE at one large factor: windows of w = m+1 points from block extremes (van Herk / Gil-Werman):
// suffix extremes of each block of w points and the running prefix extremes of the next.
double mtie_blocks(const double* x, std::size_t n, std::size_t m) {
  const std::size_t w = m + 1, starts = n - m;
  std::vector<double> sh(w), sl(w);
  double worst = 0.0;
  for (std::size_t b = 0; b < starts; b += w) {
    const std::size_t len = std::min(w, n - b);
    double h = -std::numeric_limits<double>::infinity(), l = std::numeric_limits<double>::infinity();
    for (std::size_t t = len; t-- > 0;) {
      h = std::max(h, x[b + t]);
      l = std::min(l, x[b + t]);
      sh[t] = h;
      sl[t] = l;
    }
    double ph = -std::numeric_limits<double>::infinity(), pl = std::numeric_limits<double>::infinity();
    const std::size_t last = std::min(w, starts - b);  // window starts b .. b + last - 1
    for (std::size_t t = 0; t < last; ++t) {
      if (t > 0) {
        ph = std::max(ph, x[b + w + t - 1]);
        pl = std::min(pl, x[b + w + t - 1]);
      }
      worst = std::max(worst, std::max(sh[t], ph) - std::min(sl[t], pl));
    }
  }
  return worst;
}

[[noreturn]] void out_of_range(Estimator e, std::size_t m, std::size_t n) {
  if (e == Estimator::theo1)
    throw Error(
        fmt::format("theo1: averaging factor {} is out of range for {} phase points: expected an even m "
                    "with 2 <= m <= {}",
                    m, n, multi_factor_max(e, n)));
  throw Error(fmt::format("{}: averaging factor {} is out of range for {} phase points (at most {})", estimator_name(e),
                          m, n, multi_factor_max(e, n)));
}

}  // namespace

std::size_t multi_factor_max(Estimator e, std::size_t n) {
  switch (e) {
    case Estimator::totdev:
      return n >= 3 ? n - 1 : 0;
    case Estimator::theo1: {
      const std::size_t m = n >= 1 ? (n - 1) & ~static_cast<std::size_t>(1) : 0;
      return m >= 2 ? m : 0;
    }
    default:
      return max_factor(e, n);
  }
}

std::vector<double> multi_factor_variances(Estimator e, std::span<const double> phase, double tau0_s,
                                           std::span<const std::size_t> ms) {
  if (!(tau0_s > 0.0) || !std::isfinite(tau0_s))
    throw Error(fmt::format("sample interval must be positive and finite, got {} s", tau0_s));
  const std::size_t n = phase.size(), top = multi_factor_max(e, n);
  for (std::size_t m : ms)
    if (m == 0 || m > top || (e == Estimator::theo1 && m % 2 != 0)) out_of_range(e, m, n);
  std::vector<double> out(ms.size());
  if (ms.empty()) return out;
  const double* x = phase.data();
  auto tau2 = [&](std::size_t m) {
    const double t = static_cast<double>(m) * tau0_s;
    return t * t;
  };
  switch (e) {
    case Estimator::oadev: {
      const auto v = oadev_fused(phase, tau0_s, ms);
      for (std::size_t k = 0; k < ms.size(); ++k) out[k] = v[k].variance;
      return out;
    }
    case Estimator::tierms: {  // SP 1065 Sec. 5.2: (TIE rms)^2 over N - m differences
      const std::vector<double> sums = tie_sums(x, n, ms);
      for (std::size_t k = 0; k < ms.size(); ++k) out[k] = sums[k] / static_cast<double>(n - ms[k]);
      return out;
    }
    case Estimator::mtie: {
      // exact maxima: the order of the factors does not matter; small ones share one sweep
      std::vector<std::size_t> order(ms.size());
      for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
      std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return ms[a] < ms[b]; });
      std::vector<std::size_t> small;
      for (std::size_t k : order)
        if (ms[k] <= kSparseMax) small.push_back(ms[k]);
      std::vector<double> worst(small.size(), 0.0);
      if (!small.empty()) mtie_sparse(x, n, small, worst);
      std::size_t q = 0;
      for (std::size_t k : order) {
        const double v = ms[k] <= kSparseMax ? worst[q++] : mtie_blocks(x, n, ms[k]);
        out[k] = v * v;
      }
      return out;
    }
    default:
      break;
  }
  // Each factor is independent of the others: with many (taus "all") the factors are shared
  // among threads, interleaved so that small and large m balance; every out[k] is computed by the
  // same code whichever thread runs it, so the result does not depend on the thread count.
  auto one = [&](std::size_t k, std::vector<double>& weights) {
    const std::size_t m = ms[k];
    const double md = static_cast<double>(m);
    switch (e) {
      case Estimator::adev: {  // Eq. (7): terms (n-1)/m - 1
        const std::size_t terms = (n - 1) / m - 1;
        const double s = m == 1 ? sum_d2(x, 2, n, 1) : sampled_sum_d2(x, terms, m);
        out[k] = s / (2.0 * static_cast<double>(terms) * tau2(m));
        break;
      }
      case Estimator::hdev: {  // Eq. (18): terms (n-1)/m - 2
        const std::size_t terms = (n - 1) / m - 2;
        const double s = m == 1 ? sum_d3(x, 3, n, 1) : sampled_sum_d3(x, terms, m);
        out[k] = s / (6.0 * static_cast<double>(terms) * tau2(m));
        break;
      }
      case Estimator::ohdev:  // Eq. (20)
        out[k] = sum_d3(x, 3 * m, n, m) / (6.0 * static_cast<double>(n - 3 * m) * tau2(m));
        break;
      case Estimator::mdev:
      case Estimator::tdev: {  // Eq. (14); TDEV Eq. (15): tau^2/3 Mod sigma_y^2
        out[k] = mdev_sum(x, n, m) / (2.0 * md * md * tau2(m) * static_cast<double>(n - 3 * m + 1));
        if (e == Estimator::tdev) out[k] *= tau2(m) / 3.0;
        break;
      }
      case Estimator::totdev:  // Eq. (25), N - 2 terms
        out[k] = totdev_sum(x, n, m) / (2.0 * tau2(m) * static_cast<double>(n - 2));
        break;
      case Estimator::theo1: {  // Eq. (30)
        const std::size_t h = m / 2;
        weights.resize(h);
        for (std::size_t d = 0; d < h; ++d) weights[d] = 1.0 / static_cast<double>(h - d);
        out[k] = theo1_sum(x, 0, n - m, m, weights.data()) / (0.75 * static_cast<double>(n - m) * tau2(m));
        break;
      }
      case Estimator::mtotdev:
        out[k] = mtot_variance(phase, tau0_s, m);
        break;
      case Estimator::ttotdev:
        out[k] = ttot_variance(phase, tau0_s, m);
        break;
      case Estimator::htotdev:
        out[k] = htot_variance(phase, tau0_s, m);
        break;
      case Estimator::pdev:
        out[k] = pdev_variance(phase, tau0_s, m);
        break;
      default:
        break;
    }
  };
  std::size_t work = 0;  // terms summed, about n per factor
  for (std::size_t m : ms) work += n - std::min(n, m);
  const unsigned hw = std::max(1u, std::thread::hardware_concurrency());
  const std::size_t threads = ms.size() >= 64 && work >= (std::size_t(1) << 24) ? std::min<std::size_t>(hw, 8) : 1;
  std::vector<std::exception_ptr> failed(threads);
  auto run = [&](std::size_t t) {
    try {
      std::vector<double> weights;
      for (std::size_t k = t; k < ms.size(); k += threads) one(k, weights);
    } catch (...) {
      failed[t] = std::current_exception();
    }
  };
  std::vector<std::thread> pool;
  for (std::size_t t = 1; t < threads; ++t) pool.emplace_back(run, t);
  run(0);
  for (auto& th : pool) th.join();
  for (const auto& f : failed)
    if (f) std::rethrow_exception(f);
  return out;
}

bool rate_pyramid_applies(Estimator e, std::span<const std::size_t> ms) {
  if (e != Estimator::adev && e != Estimator::hdev) return false;
  for (std::size_t m : ms)
    if (m == 0 || (m & (m - 1)) != 0) return false;
  return true;
}

std::vector<double> rate_pyramid_variances(Estimator e, std::span<const double> rate, double tau0_s,
                                           std::span<const std::size_t> ms, std::span<double> scratch,
                                           double& samples_sum) {
  if (!(tau0_s > 0.0) || !std::isfinite(tau0_s))
    throw Error(fmt::format("sample interval must be positive and finite, got {} s", tau0_s));
  if (!rate_pyramid_applies(e, ms))
    throw Error(fmt::format("{}: the block-sum pyramid takes ADEV or HDEV at powers of two", estimator_name(e)));
  const std::size_t N = rate.size(), n = N + 1, top = max_factor(e, n);
  for (std::size_t m : ms)
    if (m > top) out_of_range(e, m, n);
  const double* y = rate.data();
  samples_sum = plain_sum(y, N);
  const double mean = samples_sum / static_cast<double>(std::max<std::size_t>(N, 1));
  std::vector<double> out(ms.size());
  if (ms.empty()) return out;
  const bool hadamard = e == Estimator::hdev;
  // Level k holds the sums of the 2^k-sample blocks of y - mean, N >> k of them; ADEV at m = 2^k is
  // sum (L[i+1] - L[i])^2 / (2 (len-1) m^2), HDEV sum (L[i+2] - 2L[i+1] + L[i])^2 / (6 (len-2) m^2)
  // (the phase differences are tau0 times these sums, tau = m tau0). Level 0 is y itself (the mean
  // cancels in the differences).
  auto level_variance = [&](const double* L, std::size_t len, std::size_t m) {
    const double md = static_cast<double>(m);
    if (hadamard) return sum_d2(L, 2, len, 1) / (6.0 * static_cast<double>(len - 2) * md * md);
    return sum_d1(L, 1, len, 1) / (2.0 * static_cast<double>(len - 1) * md * md);
  };
  const std::size_t m_max = *std::max_element(ms.begin(), ms.end());
  if (m_max > 1 && scratch.size() < N / 2)
    throw Error(fmt::format("rate_pyramid_variances: scratch holds {} values, {} are needed", scratch.size(), N / 2));
  double* L = scratch.data();
  std::size_t len = N;
  for (std::size_t m = 1; m <= m_max; m *= 2) {
    if (m == 2) {
      len = N / 2;
      pair_sums(y, len, mean, L);
    } else if (m > 2) {
      len /= 2;
      pair_sums(L, len, 0.0, L);
    }
    for (std::size_t k = 0; k < ms.size(); ++k)
      if (ms[k] == m) out[k] = level_variance(m == 1 ? y : L, len, m);
  }
  return out;
}

}  // namespace meridian::allan
