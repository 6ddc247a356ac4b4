// Synthetic noise with known Allan variance, gyro parameters recovered from Meridian's own noise
// generator (noise_model.hpp), and the [gyro.noise] block read back by the scenario loader.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>

#include "meridian/sim/stochastic_noise.hpp"
#include "meridian/allan/allan.hpp"
#include "meridian/allan/allan_stats.hpp"
#include "meridian/allan/gyro_allan.hpp"
#include "meridian/model/noise_model.hpp"
#include "meridian/model/scenario.hpp"
#include "meridian/core/units.hpp"

using namespace meridian;
using namespace meridian::allan;

namespace {

// Checks each OADEV estimate against the true Allan variance within 5 sigma, sigma from the EDF
// (relative std of a variance estimate with nu degrees of freedom: sqrt(2/nu)); returns the
// number of points tested.
template <class Truth>
int check_against_truth(const PhaseRecord& x, int alpha, Truth truth) {
  const auto ms = averaging_factors(parse_tau_set("octave"), max_factor(Estimator::oadev, x.size()), x.tau0_s);
  const auto v = oadev_fused(x, ms);
  int n = 0;
  for (std::size_t k = 0; k < ms.size(); ++k) {
    const double nu = edf(Estimator::oadev, alpha, ms[k], x.size());
    const double t = truth(ms[k]);
    EXPECT_NEAR(v[k].variance, t, 5.0 * std::sqrt(2.0 / nu) * t) << "m = " << ms[k] << " edf " << nu;
    ++n;
  }
  return n;
}

std::vector<double> simulate_gyro(const NoiseModel& model, std::size_t n, double dt, std::uint64_t seed) {
  auto noise = make_gyro_noise(model, seed);
  noise->begin_sequence(1);
  std::vector<double> t(n), out(n, 0.0);
  for (std::size_t i = 0; i < n; ++i) t[i] = (static_cast<double>(i) + 0.5) * dt;
  noise->add(0, t, dt, out);
  return out;
}

}  // namespace

TEST(AllanSynthetic, WhiteRateNoiseGivesNsquaredOverTau) {
  // White rate samples of std s at tau0: sigma^2(tau) = s^2 tau0 / tau (SP 1065 Table 4, WFM).
  std::mt19937_64 rng(11);
  std::normal_distribution<double> g(0.0, 2e-5);
  std::vector<double> y(1 << 16);
  for (auto& v : y) v = g(rng);
  const PhaseRecord x = phase_from_rate(std::move(y), 0.01);
  const double s2 = 4e-10, tau0 = 0.01;
  EXPECT_GE(check_against_truth(x, 0, [&](std::size_t m) { return s2 / m; }), 14);
  // Slope: least squares of log sigma on log tau over m = 1..1024 is -1/2 within its uncertainty
  // (the per-point relative std of sigma is 1/sqrt(2 edf); over 11 octaves this is below 0.01).
  const auto ms = averaging_factors(parse_tau_set("octave"), 1024, tau0);
  const auto v = oadev_fused(x, ms);
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (std::size_t k = 0; k < ms.size(); ++k) {
    const double lx = std::log(static_cast<double>(ms[k])), ly = 0.5 * std::log(v[k].variance);
    sx += lx;
    sy += ly;
    sxx += lx * lx;
    sxy += lx * ly;
  }
  const double nk = static_cast<double>(ms.size());
  EXPECT_NEAR((nk * sxy - sx * sy) / (nk * sxx - sx * sx), -0.5, 0.03);
}

TEST(AllanSynthetic, RandomWalkRateNoiseGivesDiscreteClosedForm) {
  // Rate y[k] = sum of white steps of std s: the difference of adjacent m-averages weights step j
  // by min(j, 2m-j)/m, so sigma^2(m) = s^2 (2m^2 + 1) / (6m) (-> K^2 tau/3, K^2 = s^2/tau0).
  std::mt19937_64 rng(12);
  std::normal_distribution<double> g(0.0, 1e-7);
  std::vector<double> y(1 << 16);
  double w = 0;
  for (auto& v : y) v = (w += g(rng));
  const PhaseRecord x = phase_from_rate(std::move(y), 1.0);
  const double s2 = 1e-14;
  EXPECT_GE(check_against_truth(x, -2, [&](std::size_t m) { return s2 * (2.0 * m * m + 1) / (6.0 * m); }), 14);
}

TEST(AllanGyro, GaussMarkovAllanVarianceLimitsAndClosedForm) {
  const double q = 3e-12, k = 50.0;
  // tau << k: rate random walk K^2 tau/3 with K^2 = q; tau >> k: white, N^2/tau with N^2 = q k^2.
  EXPECT_NEAR(gauss_markov_avar(1e-3, q, k), q * 1e-3 / 3, 1e-4 * q * 1e-3 / 3);
  EXPECT_NEAR(gauss_markov_avar(1e6, q, k), q * k * k / 1e6 * (1 - k / 2e6 * 3), 1e-9 * q * k * k / 1e6);
  // docs/theory.md: dwell means of length tau, C0 = q k^2 [tau - k(1-e)]/tau^2,
  // C1 = q k^3 (1-e)^2 / (2 tau^2); the Allan variance is C0 - C1.
  for (double tau : {0.3, 10.0, 49.0, 51.0, 400.0}) {
    const double e = std::exp(-tau / k);
    const double c0 = q * k * k * (tau - k * (1 - e)) / (tau * tau),
                 c1 = q * k * k * k * (1 - e) * (1 - e) / (2 * tau * tau);
    EXPECT_NEAR(gauss_markov_avar(tau, q, k), c0 - c1, 1e-9 * (c0 - c1)) << tau;
  }
}

TEST(AllanGyro, RecoversArwBiasInstabilityAndRrwFromMeridianNoise) {
  // A gyro through Meridian's exact generator: N = 0.001 deg/sqrt(h), B = 0.02 deg/h (1/f band
  // 0.1 s .. 1e6 s), K = 0.05 deg/h/sqrt(h); 20 Hz for 2^21 samples (29 h). The -1/2 line meets
  // the floor 0.664 B near 20 s and the +1/2 line near 770 s, which leaves 1.8 decades of RRW.
  NoiseModel model;
  model.arw_rad_sqrt_s = 0.001 * units::deg_per_sqrt_h;
  model.rrw_rad_s32 = 0.05 * units::deg_per_h_sqrt_h;
  BiasInstability b{0.02 * units::deg_per_h, 0.1, 1e6, 2};
  model.gauss_markov = bias_instability_terms(b);
  model.bias_instability.push_back(b);
  const double dt = 0.05;
  PhaseRecord x = phase_from_rate(simulate_gyro(model, 1 << 21, dt, 2036), dt);
  const auto ms = averaging_factors(parse_tau_set("log:8"), max_factor(Estimator::oadev, x.size()), dt);
  const auto v = oadev_fused(x, ms);
  std::vector<AllanVariancePoint> pts;
  for (std::size_t k = 0; k < ms.size(); ++k) {
    const int alpha = identify_noise(x, ms[k]).alpha;
    pts.push_back({static_cast<double>(ms[k]) * dt, v[k].variance, edf(Estimator::oadev, alpha, ms[k], x.size())});
  }
  GyroFitOptions opt;
  opt.fit_quantization = false;
  opt.fit_rate_ramp = false;
  const GyroNoiseFit fit = fit_gyro_noise(pts, opt);
  // Tolerances from the scatter of the estimates (six seeds gave N within 0.1 %, B within 3 %,
  // K within 15 %; the standard deviations are about 0.05 %, 1.5 % and 8 %): about 5 sigma each.
  // B's band also carries the 1/f expansion's ripple and the flat-floor approximation.
  EXPECT_NEAR(fit.arw_rad_sqrt_s / model.arw_rad_sqrt_s, 1.0, 0.01);
  EXPECT_NEAR(fit.bias_instability_rad_s / b.b_rad_s, 1.0, 0.10);
  EXPECT_NEAR(fit.rrw_rad_s32 / model.rrw_rad_s32, 1.0, 0.40);
  EXPECT_LT(fit.chi2_per_dof, 4.0);
}

TEST(AllanGyro, QuantizationOfMeridianNoiseReadsAsIeeeQ) {
  // Angle quantum q = 1 arcsec, dithered by white rate noise of 5 arcsec/sqrt(s) (0.5 q per 10 ms
  // sample: the residual mod q is uniform to 1e-2 and nearly independent between read-outs). The
  // read-out errors then have variance q^2/12 and give sigma^2(tau) = 3 Q^2/tau^2 with
  // Q = q/sqrt(12) (IEEE Std 952 Annex C), on top of the known white part N^2/tau.
  NoiseModel model;
  model.quantization_rad = 1.0 * units::arcsec;
  model.arw_rad_sqrt_s = 5.0 * units::arcsec;  // rad/sqrt(s)
  const double dt = 0.01;
  PhaseRecord x = phase_from_rate(simulate_gyro(model, 1 << 18, dt, 5), dt);
  const double Q = model.quantization_rad / std::sqrt(12.0);
  for (std::size_t m : {1, 2}) {
    const double tau = m * dt;
    const double white = model.arw_rad_sqrt_s * model.arw_rad_sqrt_s / tau, quant = 3 * Q * Q / (tau * tau);
    const auto v = variance_at(Estimator::oadev, x, m);
    // edf ~ 1e5: relative std of the total 0.5 %, i.e. 1-2 % of the quantisation part; allow 8 %.
    EXPECT_NEAR(v.variance - white, quant, 0.08 * quant) << m;
  }
}

TEST(AllanGyro, NoiseBlockReadsBackThroughTheScenarioLoader) {
  GyroNoiseFit fit;
  fit.arw_rad_sqrt_s = 0.0123 * units::deg_per_sqrt_h;
  fit.bias_instability_rad_s = 0.0045 * units::deg_per_h;
  fit.rrw_rad_s32 = 0.031 * units::deg_per_h_sqrt_h;
  fit.quantization_rad = 0.2 * units::arcsec;
  fit.gauss_markov.push_back({0.0735 * units::arcmin2_per_h3, 86400.0});
  fit.tau_min_s = 0.01;
  fit.tau_max_s = 4000.0;
  const std::string block = noise_block_toml(fit, "test block\nsecond line");
  std::string toml(default_scenario_toml());
  const std::string preset = "[gyro.noise.gauss_markov]\npreset = \"production\"\n";
  const auto at = toml.find(preset);
  ASSERT_NE(at, std::string::npos);
  toml.erase(at, preset.size());
  toml += "\n" + block;
  const Scenario sc = parse_scenario(toml, "<round trip>");
  // Printed to 6 significant digits: relative 1e-6.
  EXPECT_NEAR(sc.noise.arw_rad_sqrt_s / fit.arw_rad_sqrt_s, 1.0, 1e-6);
  EXPECT_NEAR(sc.noise.rrw_rad_s32 / fit.rrw_rad_s32, 1.0, 1e-6);
  EXPECT_NEAR(sc.noise.quantization_rad / (std::sqrt(12.0) * fit.quantization_rad), 1.0, 1e-6);
  ASSERT_EQ(sc.noise.bias_instability.size(), 1u);
  EXPECT_NEAR(sc.noise.bias_instability[0].b_rad_s / fit.bias_instability_rad_s, 1.0, 1e-6);
  EXPECT_NEAR(sc.noise.bias_instability[0].tau_max_s, 4000.0, 1e-9);
  // The explicit GM term comes first, then the bias-instability expansion.
  ASSERT_GE(sc.noise.gauss_markov.size(), 2u);
  EXPECT_NEAR(sc.noise.gauss_markov[0].psd_rad2_s3 / fit.gauss_markov[0].psd_rad2_s3, 1.0, 1e-6);
  EXPECT_NEAR(sc.noise.gauss_markov[0].correlation_time_s, 86400.0, 1e-6);
}
