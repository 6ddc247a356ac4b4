#pragma once
/// \file allan/multi_factor.hpp
/// One estimator at many averaging factors in one call, on the phase exactly as the caller holds it:
/// no copy, no trend removed (the computation behind meridian.allantools, which passes NumPy
/// buffers straight in).
///
/// Model and formulas: allan.hpp (NIST SP 1065 Eqs. 7, 11, 14, 15, 18, 20, 25) and
/// total_estimators.hpp (TIE rms, MTIE, Theo1 Eq. 30, PDEV, MTOT, TTOT, HTOT): x is the phase (rad,
/// or s), N points at interval tau0, factor m, tau = m tau0. The sums are those of variance_at; only
/// their evaluation differs, so that each is O(N) per factor with few loads per term:
///  ADEV, HDEV   the decimated phase x[k m] is read where it lies (N/m loads per factor); from
///               rate data at powers of two, block sums of the rate (rate_pyramid_variances);
///  OADEV        oadev_fused (blocked; octave chains share their loads);
///  OHDEV        one vectorised pass per factor over the third differences;
///  TIE rms      five factors per pass (x[j] loaded once for the five), over chunks of 512 points
///               that keep the six streams in L1; AVX-512 where the CPU has it;
///  MDEV, TDEV   Eq. (14)'s window of m second differences moves by one sample at a time, and its
///               change is the third difference x[j] - 3x[j-m] + 3x[j-2m] - x[j-3m]: the windows are
///               a prefix scan of third differences (four lanes), recomputed exactly every
///               max(m, 1024) windows so that rounding cannot accumulate (as variance_at does);
///  TOTDEV       Eq. (25): the centres m <= i <= N-1-m need no reflection and give the OADEV sum;
///               the 2(m-1) centres near the ends use the reflected points. Any 1 <= m <= N-1
///               (allantools' range, N-2 terms each; SP 1065 tabulates m <= (N-1)/2);
///  MTIE         window extremes over m+1 points from running extremes over 2^k points (a sparse
///               table built chunk by chunk) up to m = 256, van Herk / Gil-Werman block extremes
///               beyond: exact (max and min do not round), O(N log m) and O(N);
///  Theo1        Eq. (30) vectorised over i, the weights 1/(m/2 - d) precomputed; any even m with
///               2 <= m <= N-1 (SP 1065 states m >= 10, the range of its bias and EDF fits; the sum
///               itself is defined from m = 2, and allantools returns it there);
///  PDEV, MTOT, TTOT, HTOT  the functions of total_estimators.hpp, factor by factor.
/// Conditioning: the sums are invariant to a linear phase term a + b i, which only enters through
/// rounding (about eps |x| per difference). PhaseRecord removes it; here it is kept, as allantools
/// does; for records whose trend dwarfs the fluctuations use the PhaseRecord path of allan.hpp.
/// Accuracy: the same sums in another order, block accumulation (1024 terms): agreement with
/// variance_at to ~1e-13 relative on 1e6-point records (MTIE exactly).
///
/// Returned values: the variance of the estimator's kind (allan.hpp VarianceEstimate): rate^2,
/// angle^2 for TDEV/TTOT, the squared statistic for MTIE and TIE rms. Errors: meridian::Error naming
/// the estimator, the factor and the allowed range.

#include <cstddef>
#include <span>
#include <vector>

#include "meridian/allan/allan.hpp"

namespace meridian::allan {

/// Largest factor multi_factor_variances accepts on n phase points (0 if none): max_factor(e, n),
/// except TOTDEV n-1 (n >= 3) and Theo1 the largest even m <= n-1 (from m = 2).
std::size_t multi_factor_max(Estimator e, std::size_t n_phase);

/// Variances of estimator e at each factor of ms (any order, 1 <= m <= multi_factor_max; Theo1 m
/// even), from the phase as given.
std::vector<double> multi_factor_variances(Estimator e, std::span<const double> phase, double tau0_s,
                                           std::span<const std::size_t> ms);

/// True if rate_pyramid_variances applies: ADEV or HDEV, every factor a power of two.
bool rate_pyramid_applies(Estimator e, std::span<const std::size_t> ms);

/// ADEV (Eq. 7) or HDEV (Eq. 18) at power-of-two factors straight from rate samples y (N of them;
/// the phase would have N+1 points), without the phase: a non-overlapping phase difference
/// x[(k+1)m] - x[km] is tau0 times the sum of block k of m samples of y - mean, and the block sums
/// at 2m are sums of pairs at m (a pyramid, built level by level in `scratch`, N/2 doubles). One read
/// of y for the mean and one per level above 2, halving; no buffer of N+1 points. The same sums as
/// multi_factor_variances on the integrated phase, to rounding (the block sums are the better
/// conditioned of the two). `samples_sum` receives the sum of y: not finite if a sample is NaN or
/// infinite (the results are then meaningless).
std::vector<double> rate_pyramid_variances(Estimator e, std::span<const double> rate_rad_s, double tau0_s,
                                           std::span<const std::size_t> ms, std::span<double> scratch,
                                           double& samples_sum);

}  // namespace meridian::allan
