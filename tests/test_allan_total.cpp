// MTOT, TTOT, HTOT, Theo1, MTIE, TIE rms and PDEV (allan/total_estimators.hpp) against published
// NBS14 values, closed forms derived here, and exact expectations for power-law noise.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "meridian/allan/allan.hpp"
#include "meridian/allan/total_estimators.hpp"
#include "meridian/allan/edf.hpp"
#include "meridian/allan/total_stats.hpp"
#include "meridian/allan/allan_analysis.hpp"
#include "meridian/core/error.hpp"
#include "nbs14.hpp"  // NBS14 data, SP 1065 Sec. 12, p. 107

using namespace meridian::allan;
using namespace meridian::test;

namespace {

double dev(Estimator e, const PhaseRecord& x, std::size_t m) { return std::sqrt(variance_at(e, x, m).variance); }
// The published MTOT/TTOT/HTOT are bias-corrected for white FM (see total_stats.hpp).
double dev_wfm_corrected(Estimator e, const PhaseRecord& x, std::size_t m) {
  return std::sqrt(variance_at(e, x, m).variance / bias_ratio(e, 0, m));
}

}  // namespace

// ------------------------------------------------------------------ published NBS14 values

// SP 1065 Sec. 12, p. 107 (the 9-point NBS14 table; Table 30 of SP 1065, also Table II of Riley,
// "The Calculation of Time Domain Frequency Stability"): MTOT 75.50203, 75.83606; TTOT 43.59112,
// 87.56794; HTOT 70.80607, 91.16396 at tau = 1, 2. MTOT and TTOT are printed with the white-FM bias
// correction (divided by 0.73): 75.50203 * sqrt(0.73) = 64.509 is the uncorrected value that
// Stable32 1.60 prints (quoted in allantools' tests/nbs14 as 6.4509e+01, 6.4794e+01; TTOT
// 3.7244e+01, 7.4818e+01). The numbers are SP 1065's; those test files only quote them. Tolerance:
// one unit in the last printed digit.
TEST(AllanTotalNbs14, NinePointSetPublishedValues) {
  const PhaseRecord from_rate = phase_from_rate(std::vector<double>(kNbs14Freq), 1.0);
  const PhaseRecord from_phase = phase_from_angle(std::vector<double>(kNbs14Phase), 1.0);
  for (const PhaseRecord* x : {&from_rate, &from_phase}) {
    EXPECT_NEAR(dev_wfm_corrected(Estimator::mtotdev, *x, 1), 75.50203, 1e-5);
    EXPECT_NEAR(dev_wfm_corrected(Estimator::mtotdev, *x, 2), 75.83606, 1e-5);
    EXPECT_NEAR(dev_wfm_corrected(Estimator::ttotdev, *x, 1), 43.59112, 1e-5);
    EXPECT_NEAR(dev_wfm_corrected(Estimator::ttotdev, *x, 2), 87.56794, 1e-5);
    // Stable32's uncorrected values, five digits.
    EXPECT_NEAR(dev(Estimator::mtotdev, *x, 1), 64.509, 1e-3);
    EXPECT_NEAR(dev(Estimator::mtotdev, *x, 2), 64.794, 1e-3);
    EXPECT_NEAR(dev(Estimator::ttotdev, *x, 1), 37.244, 1e-3);
    EXPECT_NEAR(dev(Estimator::ttotdev, *x, 2), 74.818, 1e-3);
    // HTOT at m = 1 is the overlapping Hadamard deviation (SP 1065; OHDEV(1) = 70.80607 on p. 107).
    EXPECT_NEAR(dev(Estimator::htotdev, *x, 1), 70.80607, 1e-5);
  }
}

// SP 1065 Sec. 12, p. 108 (the 1000-point NBS14 table; Table 31 of SP 1065, Table III of Riley's
// paper), tau = 1, 10, 100, printed to 7 digits: MTOT 2.418528e-01 6.499161e-02 2.287774e-02, TTOT
// 1.396338e-01 3.752293e-01 1.320847e+00 (white-FM bias-corrected), HTOT 2.943883e-01 9.614787e-02
// 3.058103e-02. Stable32 1.60 uncorrected (allantools tests): MTOT 2.06639e-01 5.55289e-02
// 1.95468e-02, TTOT 1.19303e-01 3.20596e-01 1.12853e+00.
TEST(AllanTotalNbs14, ThousandPointSetPublishedValues) {
  const PhaseRecord x = phase_from_rate(nbs14_1000(), 1.0);
  struct Row {
    Estimator e;
    bool corrected;
    double v[3];
    double rel;  // one unit in the last printed digit
  };
  const Row rows[] = {
      {Estimator::mtotdev, true, {2.418528e-01, 6.499161e-02, 2.287774e-02}, 1e-6},
      {Estimator::ttotdev, true, {1.396338e-01, 3.752293e-01, 1.320847e+00}, 1e-6},
      {Estimator::mtotdev, false, {2.06639e-01, 5.55289e-02, 1.95468e-02}, 1e-5},
      {Estimator::ttotdev, false, {1.19303e-01, 3.20596e-01, 1.12853e+00}, 1e-5},
  };
  const std::size_t ms[3] = {1, 10, 100};
  for (const Row& r : rows)
    for (int k = 0; k < 3; ++k) {
      SCOPED_TRACE(std::string(estimator_name(r.e)) + (r.corrected ? " corrected" : " raw") +
                   " m=" + std::to_string(ms[k]));
      const double got = r.corrected ? dev_wfm_corrected(r.e, x, ms[k]) : dev(r.e, x, ms[k]);
      EXPECT_NEAR(got, r.v[k], r.rel * r.v[k]);
    }
  EXPECT_NEAR(dev(Estimator::htotdev, x, 1), 2.943883e-01, 1e-6 * 2.943883e-01);
}

// HTOT beyond m = 1 on the NBS14 sets: SP 1065 prints 91.16396 (9-point, tau = 2) and 9.614787e-02,
// 3.058103e-02 (1000-point, tau = 10, 100). These carry the white-FM HTOT bias correction of Howe
// et al. (ratio 1 - 0.005): the uncorrected values are 90.93577, 9.590720e-02, 3.050448e-02, which
// miss the printed digits by 0.25 %. Kept separate so that a failure names it.
TEST(AllanTotalNbs14, HadamardTotalPublishedValues) {
  const PhaseRecord nine = phase_from_rate(std::vector<double>(kNbs14Freq), 1.0);
  const PhaseRecord big = phase_from_rate(nbs14_1000(), 1.0);
  EXPECT_NEAR(dev_wfm_corrected(Estimator::htotdev, nine, 2), 91.16396, 1e-5);
  EXPECT_NEAR(dev_wfm_corrected(Estimator::htotdev, big, 10), 9.614787e-02, 1e-6 * 9.614787e-02);
  EXPECT_NEAR(dev_wfm_corrected(Estimator::htotdev, big, 100), 3.058103e-02, 1e-6 * 3.058103e-02);
}

TEST(AllanTotalNbs14, Theo1MatchesStable32) {
  // Stable32's Theo1 of the 1000-point set at m = 10, 100, 1000 (tau = 7.5, 75, 750), no bias
  // correction, as quoted in allantools' tests/nbs14 (1.0757e-01, 3.1789e-02, 5.0524e-03; labelled
  // there by m): five digits.
  const PhaseRecord x = phase_from_rate(nbs14_1000(), 1.0);
  EXPECT_NEAR(dev(Estimator::theo1, x, 10), 1.0757e-01, 1e-4 * 1.0757e-01);
  EXPECT_NEAR(dev(Estimator::theo1, x, 100), 3.1789e-02, 1e-4 * 3.1789e-02);
  EXPECT_NEAR(dev(Estimator::theo1, x, 1000), 5.0524e-03, 1e-4 * 5.0524e-03);
}

TEST(AllanTotalNbs14, PdevAtOneSampleIsTheAllanDeviation) {
  // PDEV(tau0) = ADEV(tau0) (Vernotte et al. 2016); NBS14 9-point OADEV(1) = 91.22945 (SP 1065 p. 107).
  const PhaseRecord x = phase_from_rate(std::vector<double>(kNbs14Freq), 1.0);
  EXPECT_NEAR(dev(Estimator::pdev, x, 1), 91.22945, 1e-5);
}

TEST(AllanTotalNbs14, MtieAndTieRmsOfThePrintedPhase) {
  // By hand from the printed phase: the largest step is 48.55555 -> -96.33333 (144.88888); over
  // the whole record max - min = 166.44444 - (-96.33333) = 262.77777; x_10 - x_1 = 0.
  const std::vector<double>& x = kNbs14Phase;
  EXPECT_NEAR(mtie(x, 1), 144.88888, 1e-9);
  EXPECT_NEAR(mtie(x, 9), 262.77777, 1e-9);
  EXPECT_NEAR(tie_rms(x, 9), 0.0, 1e-12);
  // TIE rms at m = 8: the two differences x_9 - x_1 = 111.88889 and x_10 - x_2 = -103.11111.
  EXPECT_NEAR(tie_rms(x, 8), std::sqrt((111.88889 * 111.88889 + 103.11111 * 103.11111) / 2), 1e-9);
}

// ------------------------------------------------------------------ closed forms

TEST(AllanTotalClosedForm, MtieAndTieRmsOfLinearAndQuadraticPhase) {
  const std::size_t N = 50;
  std::vector<double> lin(N), quad(N);
  const double a = 0.37, b = 0.01;
  for (std::size_t i = 0; i < N; ++i) {
    lin[i] = a * static_cast<double>(i);
    quad[i] = b * static_cast<double>(i * i);
  }
  for (std::size_t m : {1, 2, 7, 20, 49}) {
    SCOPED_TRACE(m);
    const double md = static_cast<double>(m);
    EXPECT_NEAR(mtie(lin, m), a * md, 1e-12);
    EXPECT_NEAR(tie_rms(lin, m), a * md, 1e-12);
    // Quadratic, increasing: the worst window is the last, b ((N-1)^2 - (N-1-m)^2) = b m (2N - 2 - m).
    EXPECT_NEAR(mtie(quad, m), b * md * (2.0 * N - 2.0 - md), 1e-10);
    // x_{i+m} - x_i = b m (2i + m); sum_{i<K} (2i+m)^2 = 4 (K-1)K(2K-1)/6 + 4m K(K-1)/2 + K m^2.
    const double K = static_cast<double>(N - m);
    const double s = 4 * (K - 1) * K * (2 * K - 1) / 6 + 4 * md * K * (K - 1) / 2 + K * md * md;
    EXPECT_NEAR(tie_rms(quad, m), b * md * std::sqrt(s / K), 1e-10);
  }
}

TEST(AllanTotalClosedForm, MtieDequeEqualsWindowScan) {
  // The O(N) deque against the definition scanned window by window, on a random walk.
  std::mt19937_64 rng(11);
  std::normal_distribution<double> g(0.0, 1.0);
  std::vector<double> x(700);
  double w = 0;
  for (auto& v : x) v = (w += g(rng));
  for (std::size_t m : {1, 3, 10, 64, 333, 699}) {
    double worst = 0;
    for (std::size_t k = 0; k + m < x.size(); ++k) {
      double hi = x[k], lo = x[k];
      for (std::size_t i = k; i <= k + m; ++i) {
        hi = std::max(hi, x[i]);
        lo = std::min(lo, x[i]);
      }
      worst = std::max(worst, hi - lo);
    }
    EXPECT_EQ(mtie(x, m), worst) << m;
  }
}

TEST(AllanTotalClosedForm, PdevOfARateRamp) {
  // x = D t^2 / 2: each least-squares slope over a window is D at the window centre, and with the
  // m^4 normalisation PVAR = (D tau)^2 (1 - 1/m^2)^2 / 2 (derived in total_estimators.hpp from
  // sum_k ((m-1)/2 - k) k = -m(m^2-1)/12). m = 1: the Allan variance, (D tau0)^2 / 2.
  const double D = 3e-3, tau0 = 0.5;
  std::vector<double> x(400);
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double t = static_cast<double>(i) * tau0;
    x[i] = 0.5 * D * t * t + 0.2 - 0.01 * t;  // the line changes nothing
  }
  EXPECT_NEAR(std::sqrt(pdev_variance(x, tau0, 1)), D * tau0 / std::sqrt(2.0), 1e-12);
  for (std::size_t m : {2, 3, 16, 100, 199}) {
    const double md = static_cast<double>(m), tau = md * tau0;
    const double expect = D * tau * (1 - 1 / (md * md)) / std::sqrt(2.0);
    EXPECT_NEAR(std::sqrt(pdev_variance(x, tau0, m)), expect, 1e-9 * expect) << m;
  }
}

TEST(AllanTotalClosedForm, Theo1OfARateRamp) {
  // x = D t^2 / 2, h = m/2: (x_i - x_{i+h-d}) + (x_{i+m} - x_{i+h+d}) = D tau0^2 (h^2 - d^2) for every
  // i, so Theo1 = D^2 tau0^2 S / (0.75 m^2), S = sum_{d<h} (h-d)(h+d)^2 = sum_{k=1}^{h} k (2h-k)^2.
  const double D = 2e-4, tau0 = 0.1;
  std::vector<double> x(300);
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double t = static_cast<double>(i) * tau0;
    x[i] = 0.5 * D * t * t - 3.0 * t;
  }
  for (std::size_t m : {10, 12, 64, 298}) {
    const double h = static_cast<double>(m / 2), md = static_cast<double>(m);
    double S = 0;
    for (double k = 1; k <= h; ++k) S += k * (2 * h - k) * (2 * h - k);
    const double expect = D * D * tau0 * tau0 * S / (0.75 * md * md);
    EXPECT_NEAR(theo1_variance(x, tau0, m), expect, 1e-8 * expect) << m;
  }
}

TEST(AllanTotalClosedForm, TotalVariancesIgnoreWhatTheyRemove) {
  // MTOT removes a frequency offset per subsequence: a linear phase gives 0. HTOT removes a rate
  // ramp: a quadratic phase gives 0 (also at m = 1, where OHVAR's third difference kills it).
  std::vector<double> lin(120), quad(120);
  for (std::size_t i = 0; i < lin.size(); ++i) {
    const double t = static_cast<double>(i);
    lin[i] = 4.0 + 0.3 * t;
    quad[i] = 4.0 + 0.3 * t + 0.02 * t * t;
  }
  for (std::size_t m : {1, 2, 5, 13, 39}) {
    EXPECT_NEAR(mtot_variance(lin, 1.0, m), 0.0, 1e-24) << m;
    EXPECT_NEAR(ttot_variance(lin, 1.0, m), 0.0, 1e-20) << m;
    EXPECT_NEAR(htot_variance(quad, 1.0, m), 0.0, 1e-22) << m;
  }
  // But a rate ramp is seen by MTOT: the check above is not vacuous.
  EXPECT_GT(mtot_variance(quad, 1.0, 10), 1e-6);
}

// ------------------------------------------------------------------ expectations for power-law noise

namespace {
// White rate noise (kind 0): phase a random walk with unit steps (tau0 = 1); random-walk rate
// noise (kind 1): the steps themselves a random walk.
std::vector<double> power_law_phase(std::mt19937_64& rng, std::size_t n, int kind) {
  std::normal_distribution<double> g(0.0, 1.0);
  std::vector<double> x(n);
  double w = 0;
  for (std::size_t i = 1; i < n; ++i) {
    w += g(rng);
    x[i] = x[i - 1] + (kind == 0 ? g(rng) : w);
  }
  return x;
}
std::vector<double> random_walk(std::mt19937_64& rng, std::size_t n) { return power_law_phase(rng, n, 0); }
}  // namespace

TEST(AllanTotalNoise, Theo1IsUnbiasedForWhiteRateNoise) {
  // For a random walk x with unit steps, each term (x_i - x_{i+h-d}) + (x_{i+m} - x_{i+h+d}) is a sum
  // of 2(h-d) independent steps, so E[Theo1] = h 2 / (0.75 m^2) = 1/(0.75 m) = AVAR(0.75 m) exactly.
  // 400 records of 1000 points at m = 20: Theo1 EDF ~ 70 each, so the mean is good to ~1 %.
  std::mt19937_64 rng(7);
  const std::size_t m = 20;
  double mean = 0;
  const int runs = 400;
  for (int r = 0; r < runs; ++r) mean += theo1_variance(random_walk(rng, 1000), 1.0, m) / runs;
  EXPECT_NEAR(mean, 1.0 / (0.75 * m), 0.04 / (0.75 * m));
}

TEST(AllanTotalNoise, BiasFactorsAgainstMonteCarlo) {
  // E[HTOT]/E[OHVAR]: 0.995 (white FM), 0.771 (random-walk FM); E[MTOT]/E[MVAR]: 0.69 (random-walk
  // FM) (total_stats.hpp). The reference variances come from the same records through the
  // NBS14-tested OHDEV and MDEV. 200 records of 1000 points at m = 8: Monte Carlo error ~1 %,
  // tolerance 3 %. Riley's white-FM MTOT factor 0.73 is not tested: this Monte Carlo finds 0.77
  // (see the report and total_stats.hpp), while SP 1065's tables use 0.73.
  const std::size_t m = 8;
  const int runs = 200;
  for (int kind = 0; kind < 2; ++kind) {
    std::mt19937_64 rng(3 + kind);
    double mtot = 0, mvar = 0, htot = 0, hvar = 0;
    for (int r = 0; r < runs; ++r) {
      const std::vector<double> x = power_law_phase(rng, 1000, kind);
      const PhaseRecord rec{x, 1.0};
      mtot += mtot_variance(x, 1.0, m);
      htot += htot_variance(x, 1.0, m);
      mvar += variance_at(Estimator::mdev, rec, m).variance;
      hvar += variance_at(Estimator::ohdev, rec, m).variance;
    }
    const int alpha = kind == 0 ? 0 : -2;
    EXPECT_NEAR(htot / hvar / bias_ratio(Estimator::htotdev, alpha, m), 1.0, 0.03) << "kind " << kind;
    if (kind == 1) {
      EXPECT_NEAR(mtot / mvar / bias_ratio(Estimator::mtotdev, alpha, m), 1.0, 0.03);
    }
  }
}

TEST(AllanTotalNoise, PdevOfWhitePhaseNoise) {
  // i.i.d. phase of variance 1: E s_i^2 = 2 sum_k c_k^2 = m(m^2-1)/6, so E PVAR = 12 (m^2-1)/(m^3 tau^2).
  std::mt19937_64 rng(5);
  std::normal_distribution<double> g(0.0, 1.0);
  std::vector<double> x(200000);
  for (auto& v : x) v = g(rng);
  for (std::size_t m : {2, 8, 50}) {
    const double md = static_cast<double>(m);
    const double expect = 12 * (md * md - 1) / (md * md * md * md * md);
    EXPECT_NEAR(pdev_variance(x, 1.0, m) / expect, 1.0, 0.05) << m;
  }
}

// ------------------------------------------------------------------ EDF, domains, analysis

TEST(AllanTotalStats, Theo1EdfTablesAgreeInBothParametrisations) {
  // SP 1065's fits in r = 0.75 m (edf.hpp) against Howe (2006, Metrologia 43 S322) as written
  // in m: the coefficients are rounded differently (e.g. 2.7 N/m against 2/0.75 = 2.667), so 2 %.
  const double N = 1001;
  for (double m : {10.0, 20.0, 100.0, 400.0}) {
    const auto M = static_cast<std::size_t>(m);
    const double wpm = m / (m + 1.52) * (0.86 * (N + 1) * (N - m) / (N - 0.75 * m));
    const double fpm =
        m / (m + 0.4) * (5.54 * N * N - 5.52 * N * m + 10.727 * m) / (std::sqrt(m + 48.8) * (N - 0.75 * m));
    const double wfm = std::pow(m, 1.5) / (std::pow(m, 1.5) + 8) * ((5.5 * N + 1.07) / m - (3.1 * N + 6.5) / N);
    const double ffm = m * m * m / (m * m * m + 5.45) * (2.7 * N * N - 1.3 * N * m - 3.5 * m) / (m * N);
    const double rw = (4.4 * N - 2) / (2.175 * m) *
                      ((4.4 * N - 1) * (4.4 * N - 1) - 6.45 * m * (4.4 * N - 1) + 6.413 * m * m) /
                      ((4.4 * N - 3) * (4.4 * N - 3));
    const double expect[] = {rw, ffm, wfm, fpm, wpm};
    for (int alpha = -2; alpha <= 2; ++alpha)
      EXPECT_NEAR(edf(Estimator::theo1, alpha, M, 1001) / std::max(1.0, expect[alpha + 2]), 1.0, 0.02)
          << "m " << m << " alpha " << alpha;
  }
}

TEST(AllanTotalStats, MtotEdfIsTable8) {
  // SP 1065 Table 8, e.g. white FM: 1.10 T/tau - 1.2 with T/tau = (N-1)/m = 100.
  EXPECT_NEAR(edf(Estimator::mtotdev, 0, 10, 1001), 1.10 * 100 - 1.2, 1e-12);
  EXPECT_NEAR(edf(Estimator::ttotdev, -2, 10, 1001), 0.75 * 100 - 0.31, 1e-12);
  EXPECT_EQ(edf(Estimator::mtie, 0, 10, 1001), 0.0);  // no EDF: no interval
}

TEST(AllanTotalDomain, BadFactorsAreErrorsNamingTheRange) {
  const PhaseRecord x = phase_from_rate(nbs14_1000(), 1.0);
  auto message = [&](Estimator e, std::size_t m) {
    try {
      variance_at(e, x, m);
    } catch (const meridian::Error& err) {
      return std::string(err.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message(Estimator::theo1, 11).find("even"), std::string::npos);
  EXPECT_NE(message(Estimator::theo1, 8).find("10 <= m"), std::string::npos);
  EXPECT_NE(message(Estimator::mtotdev, 334).find("at most 333"), std::string::npos);
  EXPECT_NE(message(Estimator::pdev, 501).find("at most 500"), std::string::npos);
  EXPECT_EQ(message(Estimator::theo1, 1000), "no error");
  EXPECT_EQ(max_factor(Estimator::theo1, 1001), 1000u);
  EXPECT_EQ(max_factor(Estimator::theo1, 10), 0u);
  EXPECT_THROW(mtie(std::vector<double>{1.0}, 1), meridian::Error);
  EXPECT_THROW(mtot_variance(std::vector<double>(30, 0.0), 0.0, 2), meridian::Error);
}

TEST(AllanTotalAnalysis, EveryNewEstimatorFlowsThroughTheAnalysis) {
  const auto est = parse_estimator_list("mtotdev,ttotdev,htotdev,theo1,mtie,tierms,pdev");
  ASSERT_EQ(est.size(), 7u);
  const PhaseRecord x = phase_from_rate(nbs14_1000(), 1.0);
  const AllanAnalysis a = analyse(x, est, parse_tau_set("octave"), 0.683);
  ASSERT_EQ(a.curves.size(), 7u);
  for (const auto& c : a.curves) {
    SCOPED_TRACE(std::string(estimator_name(c.estimator)));
    std::size_t present = 0;
    for (std::size_t k = 0; k < a.m.size(); ++k) {
      if (!c.deviation[k]) continue;
      ++present;
      EXPECT_GT(*c.deviation[k], 0.0);
      const bool has_edf =
          c.estimator != Estimator::mtie && c.estimator != Estimator::tierms && c.estimator != Estimator::pdev;
      EXPECT_EQ(c.edf[k].has_value(), has_edf);
      if (has_edf) {
        EXPECT_LT(*c.lo[k], *c.deviation[k]);
      }
      if (c.estimator == Estimator::theo1) {
        EXPECT_EQ(c.tau_s[k], 0.75 * static_cast<double>(c.factor[k]));
        EXPECT_LE(std::abs(c.tau_s[k] - a.tau_s[k]), 0.75);
      } else {
        EXPECT_EQ(c.tau_s[k], a.tau_s[k]);
      }
    }
    EXPECT_GT(present, 3u);
  }
  // The analysis divides MTOT by the bias factor of the noise it identified (white FM here).
  const auto& mt = a.curves[0];
  ASSERT_EQ(a.m[3], 8u);
  EXPECT_EQ(a.noise[3].alpha, 0);
  EXPECT_NEAR(*mt.deviation[3], std::sqrt(variance_at(Estimator::mtotdev, x, 8).variance / 0.73), 1e-15);
}

TEST(AllanTotalAnalysis, AllTauOfASlowEstimatorIsRefused) {
  std::vector<double> y(200000, 0.0);
  for (std::size_t i = 0; i < y.size(); ++i) y[i] = std::sin(0.001 * static_cast<double>(i * i));
  const PhaseRecord x = phase_from_rate(std::move(y), 1.0);
  try {
    analyse(x, {Estimator::mtotdev}, parse_tau_set("all"), 0.683);
    FAIL() << "expected an error";
  } catch (const meridian::Error& e) {
    EXPECT_NE(std::string(e.what()).find("O(N m) per tau"), std::string::npos) << e.what();
  }
}
