// The one Eq. 1 model (estimate/single_axis_model.hpp), the one GLS (constrained_azimuth_gls beside
// gls_gain) and the noise model's sampled-mean terms (the carousel's coefficients), each against an
// independent statement of the physics: Eq. 1 through model/gyro.hpp with the Earth rate turned by
// R3(A) (Eq. 4), central differences, quadrature of the sinusoid over a bin, the interval-mean
// covariance of consecutive samples, and the power series of the Gauss–Markov mean variance.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "meridian/core/error.hpp"
#include "meridian/core/frames.hpp"
#include "meridian/core/units.hpp"
#include "meridian/estimate/least_squares.hpp"
#include "meridian/estimate/single_axis_model.hpp"
#include "meridian/model/gyro.hpp"
#include "meridian/model/noise_model.hpp"
#include "meridian/model/schedule.hpp"

using namespace meridian;
namespace u = meridian::units;

namespace {

constexpr double kL = 40.0 * u::deg, kW = u::earth_rate, kG = 9.80;

// Triads with horizontal, vertical and tilted axes (g-sensitivity needs vertical IRA or SRA).
std::vector<Triad> triads() {
  std::vector<Triad> t;
  for (const char* s : {"+N +E +D", "+E +S +D", "+D +N +E", "+E +D +N", "+N +D +W", "+U +E +N", "-E -D +N"})
    t.push_back(parse_triad(s));
  t.push_back(rotate_about_down(parse_triad("+N +E +D"), 33.0 * u::deg));
  return t;
}

// Eq. 1 of the gyro model with the platform Earth rate R3(A) w_ie_n (Eq. 4), level platform.
double eq1(const Triad& tr, double A, double B, double d, double t, double k_sra, double k_ira) {
  GyroModel g;
  g.bias_rad_s = B + d * t;
  g.k_sra = k_sra;
  g.k_ira = k_ira;
  const Vec3 w_n(kW * std::cos(kL), 0.0, -kW * std::sin(kL));
  return indicated_rate(g, tr, R3(A) * w_n, Vec3(0.0, 0.0, -kG));
}

AzimuthModelOptions all_unknowns(double t_ref) {
  AzimuthModelOptions o;
  o.fit_drift = true;
  o.t_ref_s = t_ref;
  o.fit_g_sensitivity = true;
  o.gravity_m_s2 = kG;
  return o;
}

}  // namespace

TEST(SingleAxisModel, LinearRowIsEq1) {
  const double A = 0.7, B = 0.02 * u::deg_per_h, d = 1e-3 * u::deg_per_h / u::hour, t_ref = 500.0;
  const double ks = 10 * u::meru_per_g, ki = -4 * u::meru_per_g;
  const SingleAxisModel m(kL, kW, all_unknowns(t_ref));
  ASSERT_EQ(m.size(), 5);
  ASSERT_EQ(m.linear_size(), 6);
  const double H = kW * std::cos(kL);
  Eigen::VectorXd c(6);
  c << H * std::cos(A), H * std::sin(A), B, d, ks, ki;
  for (const Triad& tr : triads())
    for (double t : {0.0, 300.0, 1234.5}) {
      const double w = m.linear_row(tr, t).dot(c) + m.known_rate_rad_s(tr);
      // Rates ~ W = 7.3e-5 rad/s: 1e-18 is ~1e-14 of it (rounding of the two evaluations).
      EXPECT_NEAR(w, eq1(tr, A, B, d, t - t_ref, ks, ki), 1e-18) << tr.label << " t " << t;
      EXPECT_NEAR(m.mean_rate_rad_s(tr, A), eq1(tr, A, 0, 0, 0, 0, 0), 1e-18) << tr.label;
    }
}

TEST(SingleAxisModel, DesignRowIsTheDerivativeOfEq1) {
  const double A = -1.1, t_ref = 100.0, h = 1e-5;
  const SingleAxisModel m(kL, kW, all_unknowns(t_ref));
  const std::vector<Triad> tr = triads();
  std::vector<double> t;
  for (std::size_t k = 0; k < tr.size(); ++k) t.push_back(60.0 * k);
  const Eigen::MatrixXd D = m.design_matrix(tr, A, t);
  ASSERT_EQ(D.rows(), static_cast<Eigen::Index>(tr.size()));
  for (std::size_t k = 0; k < tr.size(); ++k) {
    const auto r = static_cast<Eigen::Index>(k);
    // Central difference in A: truncation W h^2 / 6 ~ 1e-15, rounding eps W / h ~ 1e-15 (rad/s per rad).
    const double dA = (eq1(tr[k], A + h, 0, 0, 0, 0, 0) - eq1(tr[k], A - h, 0, 0, 0, 0, 0)) / (2 * h);
    EXPECT_NEAR(D(r, 0), dA, 1e-13) << tr[k].label;
    // The linear unknowns: the difference of Eq. 1 for a unit change of each (exact up to rounding).
    const double base = eq1(tr[k], A, 0, 0, t[k] - t_ref, 0, 0);
    EXPECT_NEAR(D(r, 1), (eq1(tr[k], A, 1e-6, 0, t[k] - t_ref, 0, 0) - base) / 1e-6, 1e-9);
    EXPECT_NEAR(D(r, 2), (eq1(tr[k], A, 0, 1e-9, t[k] - t_ref, 0, 0) - base) / 1e-9,
                1e-9 * std::abs(t[k] - t_ref) + 1e-9);
    EXPECT_NEAR(D(r, 3), (eq1(tr[k], A, 0, 0, t[k] - t_ref, 1e-6, 0) - base) / 1e-6, 1e-8);
    EXPECT_NEAR(D(r, 4), (eq1(tr[k], A, 0, 0, t[k] - t_ref, 0, 1e-6) - base) / 1e-6, 1e-8);
  }
  // The wrapper of least_squares.hpp is the same matrix.
  EXPECT_EQ((azimuth_design_matrix(tr, kL, kW, A, all_unknowns(t_ref), t) - D).norm(), 0.0);
}

TEST(SingleAxisModel, BinAttenuationIsTheBinAverageOfTheSinusoid) {
  // A carousel bin of width d centred on theta: the mean over the bin of the reading's mean rate
  // (Simpson's rule, 2000 intervals: error ~ W (d/n)^4 / 180 < 1e-18; the sum's rounding ~1e-17)
  // is the attenuated bin value (the attenuation itself is 3e-4 .. 0.1 of it).
  const Triad mount = default_table_mount();
  const double A = 0.3;
  for (double width_deg : {5.0, 30.0, 90.0}) {
    AzimuthModelOptions o;
    o.bin_width_rad = width_deg * u::deg;
    const SingleAxisModel bin(kL, kW, o), reading(kL, kW);
    for (double centre_deg : {2.5, 47.0, 200.0}) {
      const int n = 2000;
      const double a = (centre_deg - 0.5 * width_deg) * u::deg, hstep = o.bin_width_rad / n;
      double s = 0;
      for (int i = 0; i <= n; ++i) {
        const double wgt = (i == 0 || i == n) ? 1 : (i % 2 ? 4 : 2);
        s += wgt * reading.mean_rate_rad_s(rotate_about_down(mount, a + i * hstep), A);
      }
      const double avg = s * hstep / 3 / o.bin_width_rad;
      EXPECT_NEAR(bin.mean_rate_rad_s(rotate_about_down(mount, centre_deg * u::deg), A), avg, 1e-16)
          << width_deg << " deg bin at " << centre_deg;
      EXPECT_GT(std::abs(reading.mean_rate_rad_s(rotate_about_down(mount, centre_deg * u::deg), A) - avg), 1e-9)
          << "the test must see the attenuation";
    }
  }
}

TEST(SingleAxisModel, OneSetOfParameterNames) {
  AzimuthModelOptions o;
  EXPECT_EQ(SingleAxisModel(kL, kW, o).names(), (std::vector<std::string>{"azimuth_rad", "bias_rad_s"}));
  const SingleAxisModel all(kL, kW, all_unknowns(0));
  EXPECT_EQ(all.names(), (std::vector<std::string>{"azimuth_rad", "bias_rad_s", "drift_rad_s2", "k_sra_rad_s_per_m_s2",
                                                   "k_ira_rad_s_per_m_s2"}));
  EXPECT_EQ(all.drift_column(), 2);
  EXPECT_EQ(all.k_sra_column(), 3);
  EXPECT_EQ(all.k_ira_column(), 4);
  o.fit_g_sensitivity = true;
  const SingleAxisModel g(kL, kW, o);
  EXPECT_EQ(g.drift_column(), -1);
  EXPECT_EQ(g.k_sra_column(), 2);
}

TEST(ConstrainedGls, GainAndCovarianceAreTheLinearGlsAtTheSolution) {
  // Eight dwell means with a correlated covariance (white + Gauss–Markov + rate random walk); the
  // data are Eq. 1 plus a fixed perturbation of a few noise sigmas.
  AzimuthModelOptions o;
  o.fit_drift = true;
  o.t_ref_s = 450.0;
  const SingleAxisModel m(kL, kW, o);
  const std::vector<Triad> tr = table_triads(default_table_mount(), eight_position_table_angles_deg());
  NoiseModel nm =
      white_gauss_markov_rrw_model(0.01 * u::deg_per_sqrt_h, 0.005 * u::deg_per_h, 600.0, 0.002 * u::deg_per_h_sqrt_h);
  std::vector<double> t0, t1, tm;
  for (std::size_t k = 0; k < tr.size(); ++k) {
    t0.push_back(120.0 * k);
    t1.push_back(120.0 * k + 100.0);
    tm.push_back(120.0 * k + 50.0);
  }
  const Eigen::MatrixXd S = interval_mean_covariance(nm, t0, t1);
  const double A = 0.4, B = 0.03 * u::deg_per_h, d = 2e-3 * u::deg_per_h / u::hour;
  const Eigen::Index n = static_cast<Eigen::Index>(tr.size());
  Eigen::MatrixXd Z(n, m.linear_size() + 1);
  const double noise = std::sqrt(S(0, 0));
  for (Eigen::Index k = 0; k < n; ++k) {
    Z.row(k).head(m.linear_size()) = m.linear_row(tr[k], tm[k]).transpose();
    const double perturb = 2.0 * noise * std::sin(1.7 * static_cast<double>(k) + 0.3);
    Z(k, m.linear_size()) = eq1(tr[k], A, B, d, tm[k] - o.t_ref_s, 0, 0) - m.known_rate_rad_s(tr[k]) + perturb;
  }
  const double H = m.horizontal_rate_rad_s();
  const ConstrainedAzimuthGls g = constrained_azimuth_gls(Z, S, H, A, Eigen::Vector2d(B, d));
  const Eigen::MatrixXd G = gls_gain(g.design, S), C = cramer_rao_bound(g.design, S);
  EXPECT_LT((g.gain - G).norm(), 1e-12 * G.norm());
  EXPECT_LT((g.covariance - C).norm(), 1e-12 * C.norm());
  EXPECT_EQ((g.covariance - g.covariance.transpose()).norm(), 0.0);
  // The design at the solution is the model's design matrix (the linear row through the Jacobian).
  EXPECT_LT((g.design - m.design_matrix(tr, g.fit.beta(0), tm)).norm(), 1e-12 * g.design.norm());
  // At the solution the GLS step from the residuals vanishes (first-order optimality): |G r| is
  // far below the azimuth's sigma.
  const Eigen::VectorXd c = earth_rate_coefficients(H, g.fit.beta, 1);
  const Eigen::VectorXd r = Z.col(m.linear_size()) - Z.leftCols(m.linear_size()) * c.head(m.linear_size());
  EXPECT_LT(std::abs((g.gain * r)(0)), 1e-6 * std::sqrt(g.covariance(0, 0)));
  // chi-square r' S^-1 r is the fit's minimum.
  EXPECT_NEAR(g.fit.S, chi_square(r, S), 1e-9 * g.fit.S);
}

TEST(SampledMeanCovariance, LagTermsReproduceTheIntervalMeanCovariance) {
  // Every component: white, a fast and a slow Gauss–Markov term (one with a zero start, taken as
  // stationary), rate random walk, quantisation and turn-on bias; ten consecutive 0.1 s samples.
  // Sizes chosen so that every component is of the order of the white one (~1e-11 rad^2/s^2).
  NoiseModel nm;
  nm.arw_rad_sqrt_s = 0.003 * u::deg_per_sqrt_h;
  for (double k : {0.25, 1e6}) {
    GaussMarkovTerm g;
    g.correlation_time_s = k;
    g.psd_rad2_s3 = 2.0 * std::pow(1.0 * u::deg_per_h, 2) / k;
    g.start = k > 1 ? GaussMarkovStart::zero : GaussMarkovStart::stationary;
    nm.gauss_markov.push_back(g);
  }
  nm.rrw_rad_s32 = 3e-6;
  nm.quantization_rad = 0.1 * u::arcsec;
  nm.turn_on_bias_rad_s = 1.0 * u::deg_per_h;
  const double dt = 0.1;
  const int n = 10;
  std::vector<double> t0, t1;
  for (int i = 0; i < n; ++i) {
    t0.push_back(i * dt);
    t1.push_back((i + 1) * dt);
  }
  NoiseModel stationary = nm;
  stationary.gauss_markov[1].start = GaussMarkovStart::stationary;  // as the terms take it
  const Eigen::MatrixXd S = interval_mean_covariance(stationary, t0, t1, std::vector<int>(n, 0));
  const SampledMeanCovariance c = sampled_mean_covariance_terms(nm, dt);
  ASSERT_EQ(c.gauss_markov.size(), 2u);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const int lag = std::abs(i - j);
      double v = (lag == 0 ? c.lag0_rad2_s2 : 0) + (lag == 1 ? c.lag1_rad2_s2 : 0) + c.turn_on_bias_rad2_s2;
      for (const auto& g : c.gauss_markov) v += lag == 0 ? g.c0_rad2_s2 : g.c1_rad2_s2 * std::pow(g.q, lag - 1);
      const double tau_i = (i + 0.5) * dt, tau_j = (j + 0.5) * dt;
      v += c.rrw_slope_rad2_s3 * std::min(tau_i, tau_j) + (lag == 0 ? c.rrw_lag0_rad2_s2 : 0);
      EXPECT_NEAR(v, S(i, j), 1e-12 * S(0, 0)) << i << ", " << j;
    }
  EXPECT_THROW(sampled_mean_covariance_terms(nm, 0.0), Error);
}

TEST(SampledMeanCovariance, GaussMarkovMeanVarianceKeepsItsDigitsForLongCorrelation) {
  // Var of the mean over T of a stationary GM term: sigma^2 2 (x - 1 + e^-x) / x^2, x = T/k, whose
  // series is sigma^2 (1 - x/3 + x^2/12 - x^3/60 + x^4/360 - ...). For x = 1e-7 the direct form loses ~1e-9
  // to cancellation; the noise model's (noise_math::h1) keeps rounding-level accuracy.
  GaussMarkovTerm g;
  const double k = 1e6, sigma = 0.01 * u::deg_per_h;
  g.correlation_time_s = k;
  g.psd_rad2_s3 = 2.0 * sigma * sigma / k;
  for (double T : {0.1, 10.0, 1000.0}) {
    const double x = T / k;
    const double series = sigma * sigma * (1 - x / 3 + x * x / 12 - x * x * x / 60 + x * x * x * x / 360);
    EXPECT_NEAR(stationary_gauss_markov_mean_covariance(g, 0, T, 0, T), series, 2e-15 * series) << T;
    const SampledMeanCovariance c = sampled_mean_covariance_terms(
        [&] {
          NoiseModel nm;
          nm.gauss_markov.push_back(g);
          return nm;
        }(),
        T);
    EXPECT_NEAR(c.gauss_markov[0].c0_rad2_s2, series, 2e-15 * series) << T;
    // Lag 1: sigma^2 (1 - q)^2 / x^2, no cancellation.
    const double one_q = -std::expm1(-x);
    EXPECT_NEAR(c.gauss_markov[0].c1_rad2_s2, sigma * sigma * one_q * one_q / (x * x), 1e-13 * series) << T;
  }
  // A zero start only lowers the covariance: the stationary value is the conservative side.
  NoiseModel zero;
  g.start = GaussMarkovStart::zero;
  zero.gauss_markov.push_back(g);
  const std::vector<double> a{0.0}, b{100.0};
  EXPECT_LT(interval_mean_covariance(zero, a, b)(0, 0), stationary_gauss_markov_mean_covariance(g, 0, 100, 0, 100));
}
