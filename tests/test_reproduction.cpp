// The reproduction of Rhoades (1972): each value against a closed form derived independently here
// (docs/theory.md), and the printed values as the report has them.
#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "meridian/design/reproduction.hpp"
#include "meridian/core/units.hpp"

using namespace meridian;
namespace u = meridian::units;

namespace {
const std::map<std::string, ReproducedValue>& values() {
  static const auto m = [] {
    std::map<std::string, ReproducedValue> out;
    for (const auto& v : reproduce_report().values) out[v.id] = v;
    return out;
  }();
  return m;
}
const ReproducedValue& get(const std::string& id) {
  auto it = values().find(id);
  EXPECT_NE(it, values().end()) << id;
  return it->second;
}

// Four back-to-back dwells of length tau, stationary GM drift (N, k): Var of (s1 - s2 + s3 - s4)/4
// (docs/theory.md). With k = 24 h and tau = 150 s the combination cancels to ~tau/(6k) of its terms,
// so it is evaluated in long double with expm1 (relative error ~1e-15; plain double loses 8 digits).
double gm_four_position_variance(double N_, double k_, double tau_) {
  const long double N = N_, k = k_, tau = tau_, x = tau / k;
  const long double one_minus_q = -std::expm1(-x), q = 1.0L - one_minus_q;
  const long double C0 = N * k * k * k * (std::expm1(-x) + x) / (tau * tau);  // tau - k(1 - q) = k (e^-x - 1 + x)
  auto C = [&](int m) { return N * k * k * k * std::pow(q, m - 1) * one_minus_q * one_minus_q / (2 * tau * tau); };
  return static_cast<double>((2 * C0 - 3 * C(1) + 2 * C(2) - C(3)) / 8.0L);
}
}  // namespace

TEST(Reproduction, TiltRateTerms) {
  EXPECT_EQ(get("e1_sensitivity").printed, "292");
  EXPECT_NEAR(get("e1_sensitivity").own_formula, std::sqrt(2.0) / 1000.0 / u::arcsec, 1e-9);
  EXPECT_NEAR(get("e1_sensitivity").exact, -std::sqrt(2.0) / 1000.0 / u::arcsec, 1e-6);
  const double haskell = 4.0 / 86400.0 * u::arcsec / (u::earth_rate / 1000.0);
  EXPECT_NEAR(get("haskell_meru").own_formula, haskell, 1e-15);
  EXPECT_NEAR(get("e1_haskell").exact, -std::sqrt(2.0) * haskell / 1000.0 / u::arcsec, 1e-9);
}

TEST(Reproduction, TiltAndMassUnbalance) {
  EXPECT_NEAR(get("e3_tilt").exact, 1.0, 1e-9);
  EXPECT_NEAR(get("e3_prime").exact, 0.01 * std::sqrt(2.0), 1e-8);
  EXPECT_NEAR(std::abs(get("tuning").exact), 1000.0 * std::sin(45 * u::deg), 1e-6);
  EXPECT_NEAR(get("e4_max").exact, std::sqrt(2.0), 1e-6);
}

TEST(Reproduction, DriftVarianceTable) {
  const double arcmin2_h3 = std::pow(u::arcmin, 2) / std::pow(3600.0, 3);
  const double Wz = u::earth_rate, sec2 = 2.0;  // sec^2 45 deg
  const char* ids[3] = {"Ee2_production", "Ee2_state_of_the_art", "Ee2_future"};
  const double N[3] = {0.0735, 0.0368, 0.00735};
  const char* printed[3] = {"9.0", "4.5", "0.9"};
  for (int i = 0; i < 3; ++i) {
    const ReproducedValue& v = get(ids[i]);
    EXPECT_EQ(v.printed, printed[i]);
    const double psd = N[i] * arcmin2_h3;
    EXPECT_NEAR(v.own_formula, sec2 * psd * 600.0 / 16.0 / (Wz * Wz) / (u::arcsec * u::arcsec), 1e-9 * v.own_formula);
    const double exact = sec2 * gm_four_position_variance(psd, 86400.0, 150.0) / (Wz * Wz) / (u::arcsec * u::arcsec);
    EXPECT_NEAR(v.exact, exact, 1e-9 * exact) << ids[i];
    EXPECT_NEAR(v.exact / v.own_formula, 1.0 / 3.0, 0.01);  // k = 24 h >> T: the random-walk limit N T/48
  }
  EXPECT_NEAR(get("Ee2_production").own_formula, 80.0, 0.1);  // docs/theory.md: 80 / 40 / 8
  EXPECT_NEAR(get("future_3sigma").own_formula, 8.485, 0.01);
}

TEST(Reproduction, CurvesShowSecLAndTheLimits) {
  const ReproductionData d = reproduce_report();
  const ReproCurve& e1 = d.error_vs_latitude[0];
  for (std::size_t i = 0; i < e1.x.size(); ++i)
    EXPECT_NEAR(e1.y[i] * std::cos(e1.x[i] * u::deg), e1.y[0], 1e-9 * e1.y[0]);  // |e1| ∝ sec L
  const auto& len = d.drift_vs_length;
  EXPECT_NEAR(len[0].y.front() / len[2].y.front(), 1.0, 1e-3);  // exact -> N T/48 for T << k
}
