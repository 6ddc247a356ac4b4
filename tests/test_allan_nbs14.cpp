// NIST SP 1065 (Riley 2008) Section 12 test data: the NBS14 9-point frequency / 10-point phase set
// and the 1000-point set from the published generator, with the published deviations.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <algorithm>
#include <random>

#include "meridian/allan/allan.hpp"
#include "meridian/core/error.hpp"
#include "nbs14.hpp"  // NBS14 data, SP 1065 Sec. 12, p. 107

using namespace meridian::allan;
using namespace meridian::test;

namespace {

struct Published {
  Estimator e;
  double at_m1, at_m2;  // tau = 1, 2
  double unit;          // one unit in the last printed digit
};
// SP 1065 p. 107 (NBS14 9-point set), also tabulated in Riley's "The Calculation of Time Domain
// Frequency Stability". TOTDEV: SP 1065 p. 107 (no bias correction).
const Published kNbs14[] = {
    {Estimator::adev, 91.22945, 115.8082, 1e-4},   {Estimator::oadev, 91.22945, 85.95287, 1e-5},
    {Estimator::mdev, 91.22945, 74.78849, 1e-5},   {Estimator::tdev, 52.67135, 86.35831, 1e-5},
    {Estimator::hdev, 70.80608, 116.7980, 1e-4},   {Estimator::ohdev, 70.80607, 85.61487, 1e-5},
    {Estimator::totdev, 91.22945, 93.90379, 1e-5},
};

double deviation(Estimator e, const PhaseRecord& x, std::size_t m) { return std::sqrt(variance_at(e, x, m).variance); }

}  // namespace

TEST(AllanNbs14, GeneratorMatchesPublishedFirstValues) {
  // SP 1065 (p. 107) prints the first three outputs after the seed.
  // The shared generator (nbs14.hpp) steps through them.
  std::uint64_t n = kNbs14Seed;
  n = nbs14_next(n);
  EXPECT_EQ(n, 395529916u);
  n = nbs14_next(n);
  EXPECT_EQ(n, 1209410747u);
  n = nbs14_next(n);
  EXPECT_EQ(n, 633705974u);
  // nbs14_1000() starts at the seed and follows the same sequence.
  const std::vector<double> y = nbs14_1000();
  ASSERT_EQ(y.size(), 1000u);
  EXPECT_EQ(y[0], 1234567890.0 / 2147483647.0);
  EXPECT_EQ(y[3], 633705974.0 / 2147483647.0);
}

TEST(AllanNbs14, NinePointSetFromFrequencyAndPhase) {
  const PhaseRecord from_rate = phase_from_rate(std::vector<double>(kNbs14Freq), 1.0);
  const PhaseRecord from_phase = phase_from_angle(std::vector<double>(kNbs14Phase), 1.0);
  ASSERT_EQ(from_rate.size(), 10u);
  for (const auto& p : kNbs14) {
    SCOPED_TRACE(std::string(estimator_name(p.e)));
    // Tolerance: one unit in the last published digit (the 9-point values are printed to 7 digits).
    EXPECT_NEAR(deviation(p.e, from_rate, 1), p.at_m1, p.unit);
    EXPECT_NEAR(deviation(p.e, from_rate, 2), p.at_m2, p.unit);
    // The printed phase is rounded to 5e-6: a relative perturbation of ~1e-7, below the unit.
    EXPECT_NEAR(deviation(p.e, from_phase, 1), p.at_m1, p.unit);
    EXPECT_NEAR(deviation(p.e, from_phase, 2), p.at_m2, p.unit);
  }
}

TEST(AllanNbs14, ThousandPointSet) {
  const PhaseRecord x = phase_from_rate(nbs14_1000(), 1.0);
  struct Row {
    Estimator e;
    double v1, v10, v100;
  };
  // SP 1065 p. 108 (1000-point NBS14 set, tau = 1, 10, 100); TOTDEV: the doubly reflected
  // TOTVAR values printed on SP 1065 p. 108 (no bias correction).
  const Row rows[] = {
      {Estimator::adev, 2.922319e-01, 9.965736e-02, 3.897804e-02},
      {Estimator::oadev, 2.922319e-01, 9.159953e-02, 3.241343e-02},
      {Estimator::mdev, 2.922319e-01, 6.172376e-02, 2.170921e-02},
      {Estimator::tdev, 1.687202e-01, 3.563623e-01, 1.253382e+00},
      {Estimator::hdev, 2.943883e-01, 1.052754e-01, 3.910860e-02},
      {Estimator::ohdev, 2.943883e-01, 9.581083e-02, 3.237638e-02},
      {Estimator::totdev, 2.922319e-01, 9.134743e-02, 3.406530e-02},
  };
  for (const auto& r : rows) {
    SCOPED_TRACE(std::string(estimator_name(r.e)));
    // Seven significant digits published: tolerance one unit in the 7th digit (1e-6 relative).
    EXPECT_NEAR(deviation(r.e, x, 1), r.v1, 1e-6 * r.v1);
    EXPECT_NEAR(deviation(r.e, x, 10), r.v10, 1e-6 * r.v10);
    EXPECT_NEAR(deviation(r.e, x, 100), r.v100, 1e-6 * r.v100);
  }
}

TEST(AllanNbs14, TermCounts) {
  // N = 10 phase points: OADEV m=2 uses N-2m = 6 terms, MDEV N-3m+1 = 5, ADEV floor(9/2)+1-2 = 3,
  // HDEV floor(9/2)+1-3 = 2, OHDEV N-3m = 4, TOTDEV N-2 = 8 (SP 1065 Eqs. 7, 11, 14, 18, 20, 25).
  EXPECT_EQ(term_count(Estimator::oadev, 10, 2), 6u);
  EXPECT_EQ(term_count(Estimator::mdev, 10, 2), 5u);
  EXPECT_EQ(term_count(Estimator::adev, 10, 2), 3u);
  EXPECT_EQ(term_count(Estimator::hdev, 10, 2), 2u);
  EXPECT_EQ(term_count(Estimator::ohdev, 10, 2), 4u);
  EXPECT_EQ(term_count(Estimator::totdev, 10, 2), 8u);
  EXPECT_EQ(max_factor(Estimator::oadev, 10), 4u);
  EXPECT_EQ(max_factor(Estimator::mdev, 10), 3u);
  EXPECT_EQ(max_factor(Estimator::hdev, 10), 3u);
}

TEST(AllanFast, FusedEqualsDirect) {
  const PhaseRecord x = phase_from_rate(nbs14_1000(), 0.5);
  const std::vector<std::size_t> ms{1, 2, 4, 8, 16, 32, 64, 128, 256, 499};
  const auto fused = oadev_fused(x, ms);
  for (std::size_t k = 0; k < ms.size(); ++k) {
    const auto d = variance_at(Estimator::oadev, x, ms[k]);
    EXPECT_EQ(fused[k].n_terms, d.n_terms);
    // Same terms, summed in a different order: a few ulps times sqrt(terms).
    EXPECT_NEAR(fused[k].variance, d.variance, 1e-13 * d.variance);
  }
}

TEST(AllanFast, FusedOctaveChainsEqualDirectOnLongRecord) {
  // Long enough (50,000 points, blocks of 4096) for the shared-load octave-chain kernel and the
  // grouped large-factor passes; octave set plus a non-octave factor that breaks a chain.
  std::mt19937_64 rng(5);
  std::normal_distribution<double> g(0.0, 1.0);
  std::vector<double> y(50000);
  for (auto& v : y) v = g(rng);
  const PhaseRecord x = phase_from_rate(std::move(y), 0.1);
  std::vector<std::size_t> ms = averaging_factors(TauSet{}, max_factor(Estimator::oadev, x.size()), 0.1);
  ms.push_back(3000);
  std::sort(ms.begin(), ms.end());
  const auto fused = oadev_fused(x, ms);
  for (std::size_t k = 0; k < ms.size(); ++k) {
    const auto d = variance_at(Estimator::oadev, x, ms[k]);
    EXPECT_NEAR(fused[k].variance, d.variance, 1e-13 * d.variance) << ms[k];
  }
}

TEST(AllanFast, AllTauMatchesDirectSum) {
  // White rate noise (random-walk phase) and random-walk rate noise (the hardest case for the lag
  // product expansion: large phase excursions). Error model (docs/allan.md): the expansion loses
  // about eps * log2(F) * sum x^2 / S(m); with the trend removed this stays below 1e-9 here.
  for (int kind = 0; kind < 2; ++kind) {
    std::mt19937_64 rng(42 + kind);
    std::normal_distribution<double> g(0.0, 1.0);
    std::vector<double> y(6000);
    double w = 0;
    for (auto& v : y) {
      w += g(rng);
      v = kind == 0 ? g(rng) : 0.05 * w + g(rng);
    }
    const PhaseRecord x = phase_from_rate(std::move(y), 0.01);
    const std::size_t max_m = max_factor(Estimator::oadev, x.size());
    const auto all = oadev_all(x, max_m, 16);
    ASSERT_EQ(all.size(), max_m);
    double worst = 0;
    for (std::size_t m = 1; m <= max_m; ++m) {
      const auto d = variance_at(Estimator::oadev, x, m);
      ASSERT_EQ(all[m - 1].n_terms, d.n_terms);
      worst = std::max(worst, std::abs(all[m - 1].variance - d.variance) / d.variance);
    }
    EXPECT_LT(worst, 1e-9) << "kind " << kind;
  }
}

TEST(AllanTauSets, OctaveDecadeAllListAndLog) {
  EXPECT_EQ(averaging_factors(parse_tau_set("octave"), 100, 1.0), (std::vector<std::size_t>{1, 2, 4, 8, 16, 32, 64}));
  EXPECT_EQ(averaging_factors(parse_tau_set("decade"), 500, 1.0),
            (std::vector<std::size_t>{1, 2, 4, 10, 20, 40, 100, 200, 400}));
  EXPECT_EQ(averaging_factors(parse_tau_set("all"), 5, 1.0), (std::vector<std::size_t>{1, 2, 3, 4, 5}));
  EXPECT_EQ(averaging_factors(parse_tau_set("0.5, 2,1"), 10, 0.5), (std::vector<std::size_t>{1, 2, 4}));
  // log:10 -> round(10^(k/10)): 1 1 2 2 3 3 4 5 6 8 10 ... unique.
  EXPECT_EQ(averaging_factors(parse_tau_set("log:10"), 10, 1.0), (std::vector<std::size_t>{1, 2, 3, 4, 5, 6, 8, 10}));
  EXPECT_THROW(averaging_factors(parse_tau_set("0.7"), 10, 0.5), meridian::Error);
  EXPECT_THROW(averaging_factors(parse_tau_set("100"), 10, 1.0), meridian::Error);
  EXPECT_THROW(parse_tau_set("octaves"), meridian::Error);
  EXPECT_THROW(parse_estimator_list("adev,bogus"), meridian::Error);
}

TEST(AllanPhase, InPlaceIntegrationMatchesDirectCumulativeSum) {
  // Every length around the 4-lane scan's edges: x[0] = 0, x[i] = sum_{k<i} (y[k] - mean) tau0.
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 3.0);
  for (std::size_t n : {1, 2, 3, 7, 8, 9, 10, 11, 12, 13, 15, 16, 17, 100, 1001}) {
    std::vector<double> y(n);
    for (auto& v : y) v = u(rng);
    long double mean = 0;
    for (double v : y) mean += v;
    mean /= n;
    const PhaseRecord x = phase_from_rate(std::vector<double>(y), 0.25);
    ASSERT_EQ(x.size(), n + 1);
    long double s = 0;
    EXPECT_EQ(x.x_rad[0], 0.0);
    for (std::size_t i = 1; i <= n; ++i) {
      s += (y[i - 1] - mean) * 0.25L;
      // Rounding of a running double sum of n terms of size ~1: a few n eps.
      EXPECT_NEAR(x.x_rad[i], static_cast<double>(s), 1e-14 * static_cast<double>(n) + 1e-15) << n << " " << i;
    }
  }
}
