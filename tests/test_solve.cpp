// meridian solve: the single-axis and strapdown estimators against closed forms, the report's
// estimator, and Monte Carlo coverage of their stated 1 sigma.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <random>

#include "meridian/sim/stochastic_noise.hpp"
#include "meridian/sim/carousel.hpp"
#include "meridian/core/error.hpp"
#include "meridian/design/gyrocompass.hpp"
#include "meridian/model/noise_model.hpp"
#include "meridian/model/scenario.hpp"
#include "meridian/sim/simulate.hpp"
#include "meridian/solve/solve.hpp"
#include "meridian/sim/imu_sim.hpp"
#include "meridian/solve/strapdown.hpp"
#include "meridian/solve/solve_request.hpp"
#include "meridian/io/text_list.hpp"
#include "meridian/core/statistics.hpp"
#include "meridian/estimate/least_squares.hpp"
#include "meridian/core/units.hpp"
#include "temp_dir.hpp"

using namespace meridian;
namespace u = meridian::units;

namespace {

// Files in a directory of this process, removed when the tests end.
using meridian::test::tmp;

// The columns simulate_carousel_log writes.
LogColumns carousel_columns() {
  LogColumns col;
  col.time = "t_s";
  col.gyro = {"rate_rad_s"};
  col.table_angle = "table_angle_deg";
  col.table_angle_to_rad = u::deg;
  col.gaps_allowed_at_position_change = false;
  return col;
}

// The columns simulate_imu_log writes (increments per sample).
LogColumns imu_columns() {
  LogColumns col;
  col.time = "time_s";
  col.gyro = {"dtheta_x_rad", "dtheta_y_rad", "dtheta_z_rad"};
  col.accel = {"dv_x_m_s", "dv_y_m_s", "dv_z_m_s"};
  col.gyro_unit = parse_gyro_unit("rad");
  col.accel_unit = parse_accel_unit("m/s");
  return col;
}

// White rate noise (per-sample std N/sqrt(dt)) plus first-order Gauss–Markov drift, exact
// discretisation of the GM process at the sample times (a test generator, independent of solve).
class TestNoise : public GyroNoise {
 public:
  TestNoise(double arw, double gm_sigma, double gm_tau, unsigned seed)
      : arw_(arw), s_(gm_sigma), tau_(gm_tau), rng_(seed) {}
  void begin_sequence(std::size_t) override {
    gm_ = s_ > 0 ? s_ * n_(rng_) : 0.0;
    t_prev_ = -1;
  }
  void add(std::size_t, std::span<const double> t, double dt, std::span<double> out) override {
    for (std::size_t i = 0; i < out.size(); ++i) {
      if (s_ > 0) {
        if (t_prev_ >= 0) {
          const double phi = std::exp(-(t[i] - t_prev_) / tau_);
          gm_ = phi * gm_ + s_ * std::sqrt(1 - phi * phi) * n_(rng_);
        }
        t_prev_ = t[i];
        out[i] += gm_;
      }
      out[i] += arw_ / std::sqrt(dt) * n_(rng_);
    }
  }

 private:
  double arw_, s_, tau_;
  std::mt19937 rng_;
  std::normal_distribution<double> n_{0.0, 1.0};
  double gm_ = 0, t_prev_ = -1;
};

void write_log(const std::string& path, const SimulationResult& sim) {
  std::ofstream f(path);
  f << "# test log\nt_s,position,rate_rad_s\n";
  const auto& s = sim.samples;
  for (std::size_t i = 0; i < s.t_s.size(); ++i)
    f << fmt::format("{:.6f},{},{:.17g}\n", s.t_s[i], s.position[i], s.rate_rad_s[i]);
}

AzimuthSolution solve_file(const std::string& path, SingleAxisConfig cfg) {
  LogColumns c;
  c.time = "t_s";
  c.gyro = {"rate_rad_s"};
  c.gyro_unit = parse_gyro_unit("rad/s");
  c.position = "position";
  LogReader r(path, {}, c);
  return solve_single_axis(r, cfg);
}

Scenario scenario_with(const std::string& positions, double dwell, double rate_hz, double azimuth_deg) {
  const std::string toml = fmt::format(R"(
[site]
latitude_deg = 45.0
longitude_deg = 10.0
[platform]
azimuth_deg = {}
[gyro]
bias_dph = 0.05
[schedule]
positions = "{}"
dwell_s = {}
sample_rate_hz = {}
)",
                                       azimuth_deg, positions, dwell, rate_hz);
  return parse_scenario(toml, "<test>");
}

SingleAxisConfig config_for(const Scenario& sc) {
  SingleAxisConfig cfg;
  cfg.latitude_rad = sc.site.latitude_rad;
  cfg.earth_rate_rad_s = sc.earth.rate_rad_s;
  cfg.gravity_m_s2 = sc.site.gravity_m_s2;
  cfg.triads = sc.schedule.positions;
  return cfg;
}

}  // namespace

// The data-sheet model of the solve's noise flags (white, one stationary GM by its std, RRW).
NoiseModel drift_model(double arw, double gm_sigma = 0, double gm_tau = 0, double rrw = 0) {
  return white_gauss_markov_rrw_model(arw, gm_sigma, gm_tau, rrw);
}

// The Gauss–Markov dwell-mean covariance against the closed forms for equal adjacent dwells (Rhoades 1972 p. 8, random
// drift): C0 = N k^2 [tau - k(1-q)] / tau^2, C_m = N k^3 q^(m-1) (1-q)^2 / (2 tau^2), with
// sigma^2 = N k / 2. Deterministic: tolerance 1e-12 relative (rounding of exp/expm1).
TEST(DriftNoise, GaussMarkovDwellMeansMatchClosedForm) {
  const double k = 600.0, tau = 150.0, N = 1e-14;
  const NoiseModel n = drift_model(0, std::sqrt(N * k / 2), k);
  const std::vector<double> t0{0, 150, 300, 450}, t1{150, 300, 450, 600};
  const Eigen::MatrixXd C = interval_mean_covariance(n, t0, t1);
  const double q = std::exp(-tau / k);
  const double C0 = N * k * k * (tau - k * (1 - q)) / (tau * tau);
  EXPECT_NEAR(C(0, 0), C0, 1e-12 * C0);
  for (int m = 1; m <= 3; ++m) {
    const double Cm = N * k * k * k * std::pow(q, m - 1) * (1 - q) * (1 - q) / (2 * tau * tau);
    EXPECT_NEAR(C(0, m), Cm, 1e-12 * Cm) << m;
  }
  // White part: var of a mean over tau is N^2 / tau; disjoint means are uncorrelated.
  const Eigen::MatrixXd Cw = interval_mean_covariance(drift_model(1e-6), t0, t1);
  EXPECT_NEAR(Cw(1, 1), 1e-12 / 150.0, 1e-26);
  EXPECT_EQ(Cw(0, 1), 0.0);
  // Random walk K from t = 0: var of the mean over [0, T] is K^2 T / 3.
  const std::vector<double> a{0}, b{600};
  EXPECT_NEAR(interval_mean_covariance(drift_model(0, 0, 0, 1e-8), a, b)(0, 0), 1e-16 * 600 / 3, 1e-28);
}

// Without drift terms, the least-squares solve of the four-position preset is the report's exact
// inversion asin(-W / (Omega cos L)) of the same dwell means (docs/solve.md): equal to rounding.
TEST(SingleAxis, FourPositionLeastSquaresEqualsReportDifference) {
  const Scenario sc = default_scenario();  // with tilt, tilt rate, pendulosity: deterministic
  SimulationOptions opt;
  opt.keep_samples = true;
  const GyrocompassRun run = run_gyrocompass(sc, opt);
  const std::string path = tmp("four.csv");
  write_log(path, run.sim);
  SingleAxisConfig cfg = config_for(sc);
  cfg.latitude_rad = sc.site.latitude_used_rad;
  const AzimuthSolution s = solve_file(path, cfg);
  ASSERT_TRUE(run.estimate);
  ASSERT_TRUE(s.report_difference_azimuth_rad);
  // 1e-12 rad = 2e-7 arcsec: the sums of 15000 samples in long double vs Neumaier in double.
  EXPECT_NEAR(wrap_pi(s.azimuth_rad), run.estimate->azimuth_exact_rad, 1e-12);
  EXPECT_NEAR(wrap_pi(s.azimuth_rad), *s.report_difference_azimuth_rad, 1e-12);
  EXPECT_EQ(s.dwells.size(), 4u);
  std::filesystem::remove(path);
}

// Noise-free, any azimuth: the eight-position table schedule recovers azimuths all round the
// circle exactly (atan2 branch), and the two-position schedule within (-90, 90).
TEST(SingleAxis, ExactForAnyAzimuth) {
  auto check = [](const char* preset, double az) {
    const Scenario sc = scenario_with(preset, 10, 10, az);
    SimulationOptions opt;
    opt.keep_samples = true;
    const SimulationResult sim = simulate(sc, opt);
    const std::string path = tmp(std::string(preset) + ".csv");
    write_log(path, sim);
    const AzimuthSolution s = solve_file(path, config_for(sc));
    EXPECT_NEAR(wrap_pi(s.azimuth_rad - az * u::deg), 0.0, 1e-11) << preset << " " << az;
    std::filesystem::remove(path);
  };
  for (double az : {0.0, 37.0, 95.0, 181.0, 270.5, 359.9}) check("eight-position", az);
  for (double az : {-80.0, -10.0, 0.5, 60.0}) check("two-position", az);
}

// Round trip with white noise over many seeds: the stated 1 sigma (from the residuals, and from
// the noise model) covers the truth in about 68.27 % of runs. With n runs the coverage fraction
// has binomial std sqrt(p (1 - p) / n); a 4-sigma band is used.
TEST(SingleAxis, RoundTripCoverageTwoFourEight) {
  const int n_seeds = 150;
  for (const char* preset : {"two-position", "four-position", "eight-position"}) {
    const Scenario sc = scenario_with(preset, 30, 10, 20.0);
    int cover_res = 0, cover_model = 0;
    for (int seed = 0; seed < n_seeds; ++seed) {
      TestNoise noise(0.05 * u::deg_per_sqrt_h, 0, 0, 1000u + seed);
      SimulationOptions opt;
      opt.keep_samples = true;
      opt.noise = &noise;
      const SimulationResult sim = simulate(sc, opt);
      const std::string path = tmp("rt.csv");
      write_log(path, sim);
      SingleAxisConfig cfg = config_for(sc);
      AzimuthSolution s = solve_file(path, cfg);
      const double err = wrap_pi(s.azimuth_rad - 20.0 * u::deg);
      cover_res += std::abs(err) <= s.sigma_residual_rad;
      cfg.noise_model = drift_model(0.05 * u::deg_per_sqrt_h);
      s = solve_file(path, cfg);
      ASSERT_TRUE(s.sigma_model_rad);
      cover_model += std::abs(wrap_pi(s.azimuth_rad - 20.0 * u::deg)) <= *s.sigma_model_rad;
    }
    const double p = 0.6827, band = 4 * std::sqrt(p * (1 - p) / n_seeds);
    EXPECT_NEAR(double(cover_res) / n_seeds, p, band) << preset;
    EXPECT_NEAR(double(cover_model) / n_seeds, p, band) << preset;
  }
}

// Correlated drift (Gauss–Markov, k = 10 dwells, little white noise): the noise-weighted GLS reaches the Cramér–Rao
// bound, and the report's difference formula has the larger sigma its weights predict. The
// Monte Carlo std from n runs has relative std 1/sqrt(2 (n - 1)); 4 of those are allowed.
TEST(SingleAxis, GeneralisedLeastSquaresReachesCramerRaoBound) {
  const Scenario sc = scenario_with("four-position", 60, 5, 10.0);
  const double arw = 0.00005 * u::deg_per_sqrt_h, gm_sigma = 0.005 * u::deg_per_h, gm_tau = 600.0;
  const NoiseModel model = drift_model(arw, gm_sigma, gm_tau);
  const int n = 300;
  std::vector<double> e_gls, e_rep;
  double crb = 0, rep_sigma = 0;
  for (int seed = 0; seed < n; ++seed) {
    TestNoise noise(arw, gm_sigma, gm_tau, 77u + seed);
    SimulationOptions opt;
    opt.keep_samples = true;
    opt.noise = &noise;
    const SimulationResult sim = simulate(sc, opt);
    const std::string path = tmp("crb.csv");
    write_log(path, sim);
    SingleAxisConfig cfg = config_for(sc);
    cfg.noise_model = model;
    cfg.detect_disturbance = false;
    const AzimuthSolution s = solve_file(path, cfg);
    e_gls.push_back(wrap_pi(s.azimuth_rad - 10 * u::deg));
    e_rep.push_back(*s.report_difference_azimuth_rad - 10 * u::deg);
    crb = *s.crb_rad;
    rep_sigma = *s.report_difference_sigma_rad;
  }
  auto rms = [](const std::vector<double>& v) {
    double s = 0;
    for (double x : v) s += x * x;
    return std::sqrt(s / v.size());
  };
  const double tol = 4 / std::sqrt(2.0 * (n - 1));
  EXPECT_NEAR(rms(e_gls) / crb, 1.0, tol);
  EXPECT_NEAR(rms(e_rep) / rep_sigma, 1.0, tol);
  // How far the report's formula falls short here (predicted, exact): printed for docs/solve.md.
  std::printf("GM k = 600 s, dwell 60 s: CRB %.4f arcsec, report difference %.4f arcsec (ratio %.3f); MC %.4f / %.4f\n",
              crb / u::arcsec, rep_sigma / u::arcsec, rep_sigma / crb, rms(e_gls) / u::arcsec, rms(e_rep) / u::arcsec);
  // Closed form for this case (quadratic forms of docs/solve.md): ratio 1.32.
  EXPECT_GT(rep_sigma / crb, 1.2);
}

// Bad logs: errors name the file and line.
TEST(SingleAxis, ShortLogAndBadTimeAreLocatedErrors) {
  auto err = [](const std::string& text) {
    const std::string p = tmp("bad.csv");
    std::ofstream(p) << text;
    try {
      solve_file(p, config_for(scenario_with("four-position", 10, 10, 0)));
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(err("t_s,position,rate_rad_s\n0.05,1,1e-5\n0.15,1,1e-5\n0.25,1,1e-5\n")
                .find("bad.csv:4: the log ends within its first position"),
            std::string::npos);
  EXPECT_NE(
      err("t_s,position,rate_rad_s\n0.05,1,1e-5\n0.15,1,1e-5\n0.15,1,1e-5\n").find("bad.csv:4: time 0.15 s repeats"),
      std::string::npos);
  EXPECT_NE(
      err("t_s,position,rate_rad_s\n0.05,1,1e-5\n0.15,1,1e-5\n0.10,1,1e-5\n").find("bad.csv:4: time 0.1 s steps back"),
      std::string::npos);
  EXPECT_NE(err("t_s,position,rate_rad_s\n0.05,1,1e-5\n0.15,1,1e-5\n0.55,1,1e-5\n").find("bad.csv:4: gap in time"),
            std::string::npos);
  EXPECT_NE(err("t_s,position,rate_rad_s\n0.05,1,1e-5\n0.15,1,nan\n").find("bad.csv:3: column 'rate_rad_s'"),
            std::string::npos);
  EXPECT_NE(err("t_s,position\n0.05,1\n").find("no column 'rate_rad_s'"), std::string::npos);
}

// Strapdown round trip: headings 0, 90, 200, 359.9 deg at latitudes -60 ... 75 deg; noise-free
// the heading, pitch, roll and implied latitude are exact (to 1e-9 rad: increments written with
// 17 digits and summed in long double), and with noise the model 1 sigma covers ~68 %.
TEST(Strapdown, ExactNoiseFreeAndCoverageWithNoise) {
  const std::vector<double> headings{0.0, 90.0, 200.0, 359.9}, lats{-60.0, -20.0, 0.0, 34.2, 75.0};
  int runs = 0, cover = 0, cover_res = 0;
  for (double lat : lats) {
    for (double hd : headings) {
      for (int seed = 0; seed < 12; ++seed) {
        ImuSimConfig c;
        c.latitude_rad = lat * u::deg;
        c.heading_rad = hd * u::deg;
        c.pitch_rad = 1.2 * u::deg;
        c.roll_rad = -0.7 * u::deg;
        c.axes = seed % 2 ? "RFU" : "FRD";
        c.duration_s = 120;
        c.sample_rate_hz = 20;
        c.seed = 500 + seed + 100 * static_cast<unsigned>(runs);
        const bool noisy = seed > 0;
        if (noisy) {
          c.arw_rad_sqrt_s = 0.01 * u::deg_per_sqrt_h;
          c.vrw_m_s_sqrt_s = 0.02 / 60.0;
        }
        const std::string path = tmp("imu.csv");
        simulate_imu_log(c, path);
        LogColumns col = imu_columns();
        col.gaps_allowed_at_position_change = false;
        LogReader r(path, {}, col);
        StrapdownConfig sc;
        sc.latitude_rad = c.latitude_rad;
        sc.axes = c.axes;
        if (noisy) {
          sc.gyro_noise_model = drift_model(c.arw_rad_sqrt_s);
          sc.vrw_m_s_sqrt_s = c.vrw_m_s_sqrt_s;
        }
        const AzimuthSolution s = solve_strapdown(r, sc);
        const double err = wrap_pi(s.azimuth_rad - hd * u::deg);
        if (!noisy) {
          EXPECT_NEAR(err, 0.0, 1e-9) << lat << " " << hd;
          EXPECT_NEAR(*s.pitch_rad, c.pitch_rad, 1e-9);
          EXPECT_NEAR(*s.roll_rad, c.roll_rad, 1e-9);
          EXPECT_NEAR(*s.implied_latitude_rad, c.latitude_rad, 1e-9);
        } else {
          ++runs;
          cover += std::abs(err) <= *s.sigma_model_rad;
          cover_res += std::abs(err) <= s.sigma_residual_rad;
        }
        std::filesystem::remove(path);
      }
    }
  }
  const double p = 0.6827, band = 4 * std::sqrt(p * (1 - p) / runs);
  EXPECT_NEAR(double(cover) / runs, p, band);
  // The residual sigma comes from 12 windows: its own scatter widens the coverage spread
  // (Student t with 11 dof covers 66.9 % at +-1 s); the same 4-sigma binomial band applies.
  EXPECT_NEAR(double(cover_res) / runs, p, band + 0.02);
}

// Strapdown tilt rate: a 10"/h pitch rate over 20 min errs the uncompensated heading by about
// sec L * rate / W_z (e1 of the report); compensation removes it to the noise-free level.
TEST(Strapdown, TiltRateCompensation) {
  ImuSimConfig c;
  c.latitude_rad = 45 * u::deg;
  c.heading_rad = 30 * u::deg;
  c.pitch_rate_rad_s = 10 * u::arcsec_per_h;
  c.duration_s = 1200;
  c.sample_rate_hz = 10;
  const std::string path = tmp("tilt.csv");
  simulate_imu_log(c, path);
  LogColumns col = imu_columns();
  StrapdownConfig sc;
  sc.latitude_rad = c.latitude_rad;
  LogReader r1(path, {}, col);
  const AzimuthSolution raw = solve_strapdown(r1, sc);
  sc.compensate_tilt_rate = true;
  LogReader r2(path, {}, col);
  const AzimuthSolution comp = solve_strapdown(r2, sc);
  // A pitch rate is a rotation about the body's right axis (y_L); it adds to w_Ly, so the heading
  // error is -w_y / (Omega cos L) (psi = atan2(-w_Ly, w_Lx) at small angles; sign by derivation).
  const double expected =
      -(10 * u::arcsec_per_h) * std::cos(c.heading_rad) / (u::earth_rate * std::cos(c.latitude_rad));
  const double e_raw = wrap_pi(raw.azimuth_rad - c.heading_rad);
  EXPECT_NEAR(e_raw, expected, 0.02 * std::abs(expected));
  EXPECT_NEAR(wrap_pi(comp.azimuth_rad - c.heading_rad), 0.0, 1e-9);
  std::filesystem::remove(path);
}

// Carouseling: a table turning at 1 deg/s, IRA horizontal. Noise-free the sinusoid fit is exact
// for any azimuth; with white noise the 1 sigma from the residuals covers ~68 % (binomial 4 sigma).
TEST(Carousel, ExactAndCoverage) {
  CarouselSpec spec;
  spec.table_rate_rad_s = 1.0 * u::deg;
  spec.duration_s = 360;
  spec.sample_rate_hz = 5;
  spec.mount = make_triad("+N", "+E", "+D");
  SingleAxisConfig cfg;
  cfg.table_mount = spec.mount;
  cfg.carousel = true;
  LogColumns col = carousel_columns();
  const std::string path = tmp("carousel.csv");
  for (double az : {15.0, 160.0, 300.0}) {
    Scenario sc = scenario_with("four-position", 10, 10, az);
    cfg.latitude_rad = sc.site.latitude_rad;
    cfg.gravity_m_s2 = sc.site.gravity_m_s2;
    simulate_carousel_log(sc, spec, nullptr, path);
    LogReader r(path, {}, col);
    const AzimuthSolution s = solve_single_axis(r, cfg);
    EXPECT_NEAR(wrap_pi(s.azimuth_rad - az * u::deg), 0.0, 1e-9) << az;  // angle column has 15 digits
  }
  const int n = 150;
  int cover = 0;
  Scenario sc = scenario_with("four-position", 10, 10, 40.0);
  for (int seed = 0; seed < n; ++seed) {
    TestNoise noise(0.05 * u::deg_per_sqrt_h, 0, 0, 9000u + seed);
    simulate_carousel_log(sc, spec, &noise, path);
    LogReader r(path, {}, col);
    const AzimuthSolution s = solve_single_axis(r, cfg);
    cover += std::abs(wrap_pi(s.azimuth_rad - 40 * u::deg)) <= s.sigma_residual_rad;
  }
  const double p = 0.6827;
  EXPECT_NEAR(double(cover) / n, p, 4 * std::sqrt(p * (1 - p) / n));
  std::filesystem::remove(path);
}

// Tiltmeter compensation (single-axis): a North tilt of 20" and an East tilt rate of 100"/h cost the
// report's schedule e3 = tan L eps_N and e1 = -sec L deps_E/dt / W_z (Rhoades 1972 Sec. 2, first
// order); with the tiltmeter channels the solve removes both, leaving second-order terms only
// (here below 0.5 % of the uncompensated error).
TEST(SingleAxis, TiltmeterCompensation) {
  const std::string toml = R"(
[site]
latitude_deg = 45.0
longitude_deg = 10.0
[platform]
azimuth_arcsec = 30.0
tilt_north_arcsec = 20.0
tilt_rate_east_arcsec_per_h = 100.0
[schedule]
positions = "four-position"
dwell_s = 150
sample_rate_hz = 10
)";
  const Scenario sc = parse_scenario(toml, "<tilt>");
  SimulationOptions opt;
  opt.keep_samples = true;
  const SimulationResult sim = simulate(sc, opt);
  const std::string path = tmp("tilt_log.csv");
  {
    std::ofstream f(path);
    f << "t_s,position,rate_rad_s,tilt_n_arcsec,tilt_e_arcsec\n";
    for (std::size_t i = 0; i < sim.samples.t_s.size(); ++i) {
      const Attitude321 a = sc.attitude_at(sim.samples.t_s[i]);
      f << fmt::format("{:.6f},{},{:.17g},{:.12g},{:.12g}\n", sim.samples.t_s[i], sim.samples.position[i],
                       sim.samples.rate_rad_s[i], a.eps_N / u::arcsec, a.eps_E / u::arcsec);
    }
  }
  LogColumns c;
  c.time = "t_s";
  c.gyro = {"rate_rad_s"};
  c.position = "position";
  SingleAxisConfig cfg = config_for(sc);
  LogReader r1(path, {}, c);
  const double e_raw = wrap_pi(solve_single_axis(r1, cfg).azimuth_rad) - 30 * u::arcsec;
  const double L = sc.site.latitude_rad, Wz = sc.earth.rate_rad_s;
  const double first_order = std::tan(L) * 20 * u::arcsec - (100 * u::arcsec_per_h) / (std::cos(L) * Wz);
  EXPECT_NEAR(e_raw, first_order, 0.01 * std::abs(first_order));
  c.tilt_north = "tilt_n_arcsec";
  c.tilt_east = "tilt_e_arcsec";
  c.tilt_to_rad = u::arcsec;
  LogReader r2(path, {}, c);
  const double e_comp = wrap_pi(solve_single_axis(r2, cfg).azimuth_rad) - 30 * u::arcsec;
  EXPECT_LT(std::abs(e_comp), 0.005 * std::abs(e_raw));
  std::filesystem::remove(path);
}

// Disturbance detection: a 20-s burst of 0.5 deg/h (26 sigma of a 10-s window mean at 0.001 deg/sqrt(h)) (a person walking by) in position 2 of a
// white-noise record is flagged at its time, and --exclude-disturbed brings the error back within
// the noise (4 sigma) where, left in, it is many sigma.
TEST(SingleAxis, DisturbanceFlaggedAndExcluded) {
  const Scenario sc = scenario_with("four-position", 150, 10, 20.0);
  TestNoise noise(0.001 * u::deg_per_sqrt_h, 0, 0, 4242u);
  SimulationOptions opt;
  opt.keep_samples = true;
  opt.noise = &noise;
  SimulationResult sim = simulate(sc, opt);
  for (std::size_t i = 0; i < sim.samples.t_s.size(); ++i)
    if (sim.samples.t_s[i] > 200 && sim.samples.t_s[i] < 220) sim.samples.rate_rad_s[i] += 0.5 * u::deg_per_h;
  const std::string path = tmp("dist.csv");
  write_log(path, sim);
  SingleAxisConfig cfg = config_for(sc);
  cfg.noise_model = drift_model(0.001 * u::deg_per_sqrt_h);
  const AzimuthSolution in = solve_file(path, cfg);
  ASSERT_FALSE(in.disturbances.empty());
  EXPECT_LE(in.disturbances.front().t_start_s, 210.0);
  EXPECT_GE(in.disturbances.back().t_end_s, 210.0);
  EXPECT_GT(std::abs(wrap_pi(in.azimuth_rad - 20 * u::deg)), 4 * *in.sigma_model_rad);
  bool warned = false;
  for (const auto& w : in.warnings) warned = warned || w.find("disturbed") != std::string::npos;
  EXPECT_TRUE(warned);
  cfg.exclude_disturbed = true;
  const AzimuthSolution ex = solve_file(path, cfg);
  EXPECT_LT(std::abs(wrap_pi(ex.azimuth_rad - 20 * u::deg)), 4 * *ex.sigma_model_rad);
  std::filesystem::remove(path);
}

// The solve's flag model maps onto NoiseModel with sigma^2 = N k / 2.
TEST(DriftNoise, MapsOntoNoiseModel) {
  const double arw = 0.003 * u::deg_per_sqrt_h, sigma = 0.01 * u::deg_per_h, rrw = 0.002 * u::deg_per_h_sqrt_h;
  const NoiseModel m = drift_model(arw, sigma, 900.0, rrw);
  EXPECT_EQ(m.arw_rad_sqrt_s, arw);
  ASSERT_EQ(m.gauss_markov.size(), 1u);
  EXPECT_NEAR(m.gauss_markov[0].stationary_variance(), sigma * sigma, 1e-30);
  EXPECT_EQ(m.rrw_rad_s32, rrw);
  EXPECT_THROW(drift_model(0, sigma, 0), Error);  // a GM drift needs its correlation time
  EXPECT_THROW(drift_model(-1), Error);
}

// The solve weighted by a scenario's [gyro.noise] (noise_model.hpp), the log drawn by the noise
// engineer's generator: the GLS Monte Carlo sigma reaches the CRB (4 x 1/sqrt(2(n-1)) band).
TEST(SingleAxis, ScenarioNoiseModelWeighting) {
  const std::string toml = R"(
[site]
latitude_deg = -30.0
longitude_deg = 10.0
[platform]
azimuth_deg = 5.0
[schedule]
positions = "eight-position"
dwell_s = 30
sample_rate_hz = 5
[gyro.noise.white]
arw_dpsh = 0.0005
[gyro.noise.gauss_markov]
psd_arcmin2_per_h3 = 40.0
correlation_time_s = 300
)";
  const Scenario sc = parse_scenario(toml, "<noise>");
  ASSERT_FALSE(sc.noise.empty());
  const int n = 250;
  double sum2 = 0, crb = 0;
  int cover = 0;
  const auto gen = make_gyro_noise(sc.noise, 31337);
  for (int seed = 0; seed < n; ++seed) {
    SimulationOptions opt;
    opt.keep_samples = true;
    opt.noise = gen.get();
    const SimulationResult sim = simulate(sc, opt);
    const std::string path = tmp("nm.csv");
    write_log(path, sim);
    SingleAxisConfig cfg = config_for(sc);
    cfg.noise_model = sc.noise;
    const AzimuthSolution s = solve_file(path, cfg);
    const double e = wrap_pi(s.azimuth_rad - 5 * u::deg);
    sum2 += e * e;
    crb = *s.crb_rad;
    cover += std::abs(e) <= crb;
  }
  EXPECT_NEAR(std::sqrt(sum2 / n) / crb, 1.0, 4 / std::sqrt(2.0 * (n - 1)));
  const double p = 0.6827;
  EXPECT_NEAR(double(cover) / n, p, 4 * std::sqrt(p * (1 - p) / n));
}

// An indexing table logged by angle (no position index): runs of constant angle are positions, the
// gyro axes the mount turned by the angle. Noise-free eight-position log: exact (1e-11 rad).
TEST(SingleAxis, TableAngleColumn) {
  const Scenario sc = scenario_with("eight-position", 10, 10, 123.0);
  SimulationOptions opt;
  opt.keep_samples = true;
  const SimulationResult sim = simulate(sc, opt);
  const std::string path = tmp("table.csv");
  {
    std::ofstream f(path);
    f << "t_s,table_angle_deg,rate_rad_s\n";
    for (std::size_t i = 0; i < sim.samples.t_s.size(); ++i)
      f << fmt::format("{:.6f},{},{:.17g}\n", sim.samples.t_s[i], 45 * (sim.samples.position[i] - 1),
                       sim.samples.rate_rad_s[i]);
  }
  LogColumns c;
  c.time = "t_s";
  c.gyro = {"rate_rad_s"};
  c.table_angle = "table_angle_deg";
  c.table_angle_to_rad = u::deg;
  SingleAxisConfig cfg = config_for(sc);
  cfg.triads.clear();
  cfg.table_mount = make_triad("+N", "+E", "+D");
  LogReader r(path, {}, c);
  const AzimuthSolution s = solve_single_axis(r, cfg);
  EXPECT_EQ(s.dwells.size(), 8u);
  EXPECT_NEAR(wrap_pi(s.azimuth_rad - 123 * u::deg), 0.0, 1e-11);
  std::filesystem::remove(path);
}

// Strapdown, accelerometer noise dominant at 75 deg: the level error couples into azimuth through
// tan L (sigma_psi = tan L * VRW / (g sqrt(T)) here, ~60"); the model 1 sigma covers ~68 %
// (binomial 4-sigma band over n runs).
TEST(Strapdown, LevelErrorCouplesThroughTanL) {
  const int n = 120;
  int cover = 0;
  double sigma = 0;
  for (int seed = 0; seed < n; ++seed) {
    ImuSimConfig c;
    c.latitude_rad = 75 * u::deg;
    c.heading_rad = 300 * u::deg;
    c.duration_s = 120;
    c.sample_rate_hz = 20;
    c.arw_rad_sqrt_s = 1e-5 * u::deg_per_sqrt_h;
    c.vrw_m_s_sqrt_s = 0.5 / 60.0;
    c.seed = 7000 + seed;
    const std::string path = tmp("tanl.csv");
    simulate_imu_log(c, path);
    LogColumns col = imu_columns();
    LogReader r(path, {}, col);
    StrapdownConfig sc;
    sc.latitude_rad = c.latitude_rad;
    sc.gyro_noise_model = drift_model(c.arw_rad_sqrt_s);
    sc.vrw_m_s_sqrt_s = c.vrw_m_s_sqrt_s;
    sc.detect_disturbance = false;
    const AzimuthSolution s = solve_strapdown(r, sc);
    sigma = *s.sigma_model_rad;
    cover += std::abs(wrap_pi(s.azimuth_rad - c.heading_rad)) <= sigma;
    std::filesystem::remove(path);
  }
  // the model sigma is the tan L term to within the (tiny) gyro part
  EXPECT_NEAR(sigma, std::tan(75 * u::deg) * (0.5 / 60.0) / (u::g0 * std::sqrt(120.0)), 0.01 * sigma);
  const double p = 0.6827;
  EXPECT_NEAR(double(cover) / n, p, 4 * std::sqrt(p * (1 - p) / n));
}

namespace {
// Noise-free strapdown solve of a simulated record (FRD axes) with the given constant biases.
AzimuthSolution solve_biased(double lat_deg, double heading_deg, std::array<double, 3> gyro_bias_rad_s,
                             std::array<double, 3> accel_bias_m_s2, double sigma_bg = 0, double sigma_ba = 0,
                             double arw = 0, unsigned long long seed = 1) {
  ImuSimConfig c;
  c.latitude_rad = lat_deg * u::deg;
  c.heading_rad = heading_deg * u::deg;
  c.axes = "FRD";
  c.duration_s = 60;
  c.sample_rate_hz = 10;
  c.gyro_bias_rad_s = gyro_bias_rad_s;
  c.accel_bias_m_s2 = accel_bias_m_s2;
  c.arw_rad_sqrt_s = arw;
  c.seed = seed;
  const std::string path = tmp("bias.csv");
  simulate_imu_log(c, path);
  LogColumns col = imu_columns();
  LogReader r(path, {}, col);
  StrapdownConfig sc;
  sc.latitude_rad = c.latitude_rad;
  sc.axes = c.axes;
  sc.gyro_bias_sigma_rad_s = sigma_bg;
  sc.accel_bias_sigma_m_s2 = sigma_ba;
  if (arw > 0) sc.gyro_noise_model = drift_model(arw);
  sc.detect_disturbance = false;
  AzimuthSolution s = solve_strapdown(r, sc);
  std::filesystem::remove(path);
  return s;
}
}  // namespace

// A constant bias is not separable in a static record. Independent small-angle physics: a gyro
// bias b on the horizontal axis that points East adds to the East component of the measured Earth
// rate, turning the apparent North by b / (Omega cos L); on the North-pointing axis it only changes
// the magnitude. An accelerometer bias b on the East-pointing axis tilts the apparent vertical by
// b / g about North, which turns the vertical Earth rate Omega sin L into the East axis: an azimuth
// error tan L b / g; on the North-pointing axis it tilts about East (no first-order effect).
TEST(Strapdown, ConstantBiasSensitivity) {
  const double bg = 0.01 * u::deg_per_h, ba = 200e-6 * u::g0;
  for (double lat : {45.0, -30.0, 70.0}) {
    const double H = u::earth_rate * std::cos(lat * u::deg);
    for (double hd : {0.0, 90.0}) {
      // FRD body: x forward, y right. Heading 0: x North, y East; heading 90: x East, y South.
      const int east_axis = hd == 0.0 ? 1 : 0, north_axis = hd == 0.0 ? 0 : 1;
      std::array<double, 3> b{0, 0, 0};
      b[east_axis] = bg;
      EXPECT_NEAR(std::abs(wrap_pi(solve_biased(lat, hd, b, {0, 0, 0}).azimuth_rad - hd * u::deg)), bg / H,
                  0.01 * bg / H)
          << lat << " " << hd;
      b = {0, 0, 0};
      b[north_axis] = bg;
      EXPECT_LT(std::abs(wrap_pi(solve_biased(lat, hd, b, {0, 0, 0}).azimuth_rad - hd * u::deg)), 0.01 * bg / H);
      std::array<double, 3> a{0, 0, 0};
      a[east_axis] = ba;
      const double expected = std::abs(std::tan(lat * u::deg)) * ba / u::g0;
      EXPECT_NEAR(std::abs(wrap_pi(solve_biased(lat, hd, {0, 0, 0}, a).azimuth_rad - hd * u::deg)), expected,
                  0.01 * expected)
          << lat << " " << hd;
      a = {0, 0, 0};
      a[north_axis] = ba;
      EXPECT_LT(std::abs(wrap_pi(solve_biased(lat, hd, {0, 0, 0}, a).azimuth_rad - hd * u::deg)), 0.01 * expected);
    }
  }
}

// With the biases' 1 sigma given, the stated sigma covers random biases: 240 records, each with
// its own biases drawn N(0, sigma) on every axis (the test's own generator), at assorted headings
// and latitudes, plus a little ARW; |error| <= stated sigma about 68 % of the time (4-sigma
// binomial band), and the normalised errors have unit variance (chi-square, 240 dof: 0.70..1.36
// holds with probability > 0.999).
TEST(Strapdown, BiasSigmaCoversRandomBiases) {
  const double sbg = 0.02 * u::deg_per_h, sba = 300e-6 * u::g0, arw = 0.002 * u::deg_per_sqrt_h;
  std::mt19937_64 rng(20261214);
  std::normal_distribution<double> n01(0.0, 1.0);
  const int n = 240;
  int cover = 0;
  double sum_z2 = 0;
  for (int i = 0; i < n; ++i) {
    const double lat = -60.0 + 135.0 * (i % 10) / 9.0, hd = 37.0 * i;
    std::array<double, 3> bg{}, ba{};
    for (int k = 0; k < 3; ++k) bg[k] = sbg * n01(rng), ba[k] = sba * n01(rng);
    const AzimuthSolution s = solve_biased(lat, std::fmod(hd, 360.0), bg, ba, sbg, sba, arw, 900 + i);
    ASSERT_TRUE(s.sigma_bias_rad.has_value());
    const double sig = total_sigma(s);
    const double err = wrap_pi(s.azimuth_rad - std::fmod(hd, 360.0) * u::deg);
    cover += std::abs(err) <= sig;
    sum_z2 += (err / sig) * (err / sig);
  }
  const double p = 0.6827;
  EXPECT_NEAR(double(cover) / n, p, 4 * std::sqrt(p * (1 - p) / n));
  RecordProperty("coverage", std::to_string(double(cover) / n));
  RecordProperty("mean_z2", std::to_string(sum_z2 / n));
  EXPECT_GT(sum_z2 / n, 0.70);
  EXPECT_LT(sum_z2 / n, 1.36);
}

// Carousel under correlated noise: the fit is ordinary least squares over the samples, and its
// stated model sigma is the exact sandwich variance. Monte Carlo with the exact sample-level
// generator (make_gyro_noise): 160 records each for white + a Gauss-Markov drift of 300 s
// (comparable to the 360 s table period, where it matters most) and for white + rate random walk
// + angle quantisation. Coverage within the 4-sigma binomial band, mean normalised squared error
// within the chi-square band (160 dof: 0.66..1.40 at probability > 0.999); and the white-only sigma
// the solve used to state falls well short (the test can tell the two apart).
TEST(Carousel, CorrelatedNoiseSigmaIsTheSandwichVariance) {
  CarouselSpec spec;
  spec.table_rate_rad_s = 1.0 * u::deg;
  spec.duration_s = 720;
  spec.sample_rate_hz = 5;
  spec.mount = make_triad("+N", "+E", "+D");
  LogColumns col = carousel_columns();
  const std::string path = tmp("carousel_corr.csv");
  const Scenario sc = scenario_with("four-position", 10, 10, 40.0);
  NoiseModel gm, rq;
  gm.arw_rad_sqrt_s = rq.arw_rad_sqrt_s = 0.02 * u::deg_per_sqrt_h;
  GaussMarkovTerm g;
  g.correlation_time_s = 300;
  g.psd_rad2_s3 = 2.0 * std::pow(0.3 * u::deg_per_h, 2) / g.correlation_time_s;  // stationary sigma 0.3 deg/h
  g.start = GaussMarkovStart::stationary;
  gm.gauss_markov = {g};
  rq.rrw_rad_s32 = 4.0 * u::deg_per_h / std::sqrt(3600.0);  // 4 deg/h per sqrt(h)
  rq.quantization_rad = 2e-5;
  for (const NoiseModel* model : {&gm, &rq}) {
    SingleAxisConfig cfg;
    cfg.table_mount = spec.mount;
    cfg.carousel = true;
    cfg.latitude_rad = sc.site.latitude_rad;
    cfg.gravity_m_s2 = sc.site.gravity_m_s2;
    cfg.detect_disturbance = false;
    cfg.noise_model = *model;
    SingleAxisConfig white_cfg = cfg;
    NoiseModel white;
    white.arw_rad_sqrt_s = model->arw_rad_sqrt_s;
    white_cfg.noise_model = white;
    const int n = 160;
    int cover = 0;
    double sum_z2 = 0, sigma = 0, sigma_white = 0;
    for (int seed = 0; seed < n; ++seed) {
      auto noise = make_gyro_noise(*model, 31000u + static_cast<unsigned>(seed));
      simulate_carousel_log(sc, spec, noise.get(), path);
      LogReader r(path, {}, col);
      const AzimuthSolution s = solve_single_axis(r, cfg);
      sigma = *s.sigma_model_rad;
      const double err = wrap_pi(s.azimuth_rad - 40 * u::deg);
      cover += std::abs(err) <= sigma;
      sum_z2 += (err / sigma) * (err / sigma);
      if (seed == 0) {
        LogReader rw(path, {}, col);
        sigma_white = *solve_single_axis(rw, white_cfg).sigma_model_rad;
      }
    }
    const double p = 0.6827;
    EXPECT_NEAR(double(cover) / n, p, 4 * std::sqrt(p * (1 - p) / n)) << (model == &gm ? "GM" : "RRW+quantisation");
    EXPECT_GT(sum_z2 / n, 0.66) << (model == &gm ? "GM" : "RRW+quantisation");
    EXPECT_LT(sum_z2 / n, 1.40) << (model == &gm ? "GM" : "RRW+quantisation");
    EXPECT_GT(sigma / sigma_white, 1.5) << (model == &gm ? "GM" : "RRW+quantisation");
    RecordProperty(model == &gm ? "gm_mean_z2" : "rq_mean_z2", std::to_string(sum_z2 / n));
    RecordProperty(model == &gm ? "gm_sigma_ratio" : "rq_sigma_ratio", std::to_string(sigma / sigma_white));
  }
  std::filesystem::remove(path);
}

// The one unit-name table (core/units.hpp): rate, angle, accelerometer and velocity names to SI
// factors, exact; solve and allan accept the same names.
TEST(Units, OneTableForEveryEdge) {
  using units::UnitKind;
  EXPECT_EQ(*units::unit_factor(UnitKind::rate, "deg/h"), u::deg_per_h);
  EXPECT_EQ(*units::unit_factor(UnitKind::rate, "dph"), u::deg_per_h);
  EXPECT_EQ(*units::unit_factor(UnitKind::rate, "deg/s"), u::deg);
  EXPECT_EQ(*units::unit_factor(UnitKind::angle, "arcsec"), u::arcsec);
  EXPECT_EQ(*units::unit_factor(UnitKind::accel, "g"), u::g0);
  EXPECT_FALSE(units::unit_factor(UnitKind::rate, "furlong/s"));
  EXPECT_EQ(units::unit_names(UnitKind::angle), "rad, deg or arcsec");
  EXPECT_EQ(units::integrated_angle_unit("arcsec/h"), "arcsec");
  EXPECT_EQ(parse_gyro_unit("deg/s").to_si, u::deg);  // solve now takes allan's names too
  EXPECT_TRUE(parse_gyro_unit("deg").increment);
  EXPECT_EQ(unit_from_column_name("rate_dph", false), "deg/h");
  EXPECT_EQ(unit_from_column_name("dv_x_m_s", true), "m/s");
}

TEST(TextList, CommaListsAndTriads) {
  EXPECT_EQ(split_comma_list("a,,b,"), (std::vector<std::string>{"a", "b"}));
  EXPECT_EQ(split_comma_list(std::vector<std::string>{"x,y", "z"}), (std::vector<std::string>{"x", "y", "z"}));
  EXPECT_EQ(split_axis_names(" +N, +E +D"), (std::vector<std::string>{"+N", "+E", "+D"}));
  EXPECT_NEAR((parse_triad("+N +E +D").sra - Vec3(0, 0, 1)).norm(), 0.0, 0.0);
  EXPECT_THROW(parse_triad("+N +E"), Error);
}

// [log] settings of a scenario fill only what the request leaves unset; messages name fields.
TEST(SolveRequest, MergeAndFieldNames) {
  LogSettings req, file;
  req.to_s = 1200;
  file.to_s = 1800;
  file.from_s = 600;
  file.gyro_columns = {"a", "b", "c"};
  merge_log_settings(req, file);
  EXPECT_EQ(*req.to_s, 1200);
  EXPECT_EQ(*req.from_s, 600);
  EXPECT_EQ(req.gyro_columns.size(), 3u);
  SolveRequest q;
  q.log = "unused.csv";
  try {
    solve_log(q);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("latitude_deg"), std::string::npos) << e.what();
  }
  q.latitude_deg = 45;
  q.settings.gyro_bias_sigma_dph = 0.01;
  const std::string path = tmp("req.csv");
  std::ofstream(path) << "time_s,position,rate_rad_s\n0.05,1,0\n0.15,1,0\n";
  q.log = path;
  try {
    solve_log(q);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("gyro_bias_sigma_dph and accel_bias_sigma_ug apply to strapdown only"),
              std::string::npos)
        << e.what();
  }
  std::filesystem::remove(path);
}

namespace {

// A still, level base at latitude L facing North, FRD axes: w_b = W (cos L, 0, -sin L), f_b = (0, 0, -g).
// gyro_scale / accel_scale multiply the readings (a unit mistake); accel_quantum rounds the
// accelerometer readings (0 = none); bump_window offsets that 10 s window's z force by bump_m_s2.
AzimuthSolution still_base_strapdown(double gyro_scale, double accel_scale, double accel_quantum = 0.0,
                                     int bump_window = -1, double bump_m_s2 = 0.0, unsigned seed = 7) {
  const double L = 45 * u::deg, W = u::earth_rate, g = 9.80;
  StrapdownConfig cfg;
  cfg.latitude_rad = L;
  cfg.gravity_m_s2 = g;
  cfg.axes = "FRD";
  StrapdownSolver solver(cfg, "<still base>");
  std::mt19937 rng(seed);
  std::normal_distribution<double> n01(0.0, 1.0);
  const double dt = 0.01;
  for (int i = 0; i < 60000; ++i) {  // 600 s at 100 Hz
    LogSample s;
    s.t_s = s.t_mid_s = (i + 0.5) * dt;
    s.dt_s = dt;
    s.line = i + 2;
    s.gyro_rad_s = {gyro_scale * (W * std::cos(L) + 1e-7 * n01(rng)), gyro_scale * 1e-7 * n01(rng),
                    gyro_scale * (-W * std::sin(L) + 1e-7 * n01(rng))};
    double fz = -g + (static_cast<int>(s.t_s / 10.0) == bump_window ? bump_m_s2 : 0.0);
    std::array<double, 3> f{0.0, 0.0, fz};
    for (double& x : f) {
      x += accel_quantum > 0 ? 0.1 * accel_quantum * n01(rng) : 0.0;
      if (accel_quantum > 0) x = accel_quantum * std::round(x / accel_quantum);
    }
    s.accel_m_s2 = {accel_scale * f[0], accel_scale * f[1], accel_scale * f[2]};
    solver.add(s);
  }
  return solver.finish(60000, 60001);
}

}  // namespace

// Deg/s read as deg/h (a factor 1/3600), or m/s^2 read as g (9.81): refused with the unit to check,
// never a confident heading (a still base reads |w| ~ W and |f| ~ g).
TEST(Strapdown, RefusesImplausibleUnits) {
  EXPECT_NO_THROW(still_base_strapdown(1.0, 1.0));
  auto message = [](double gs, double as) {
    try {
      still_base_strapdown(gs, as);
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const std::string slow = message(1.0 / 3600, 1.0), fast = message(3600, 1.0), heavy = message(1.0, 9.80665);
  EXPECT_NE(slow.find("gyro_unit"), std::string::npos) << slow;
  EXPECT_NE(slow.find("0.0002778 times the Earth rate"), std::string::npos) << slow;
  EXPECT_NE(fast.find("gyro_unit"), std::string::npos) << fast;
  EXPECT_NE(heavy.find("accel_unit"), std::string::npos) << heavy;
  EXPECT_NE(heavy.find("9.807 g"), std::string::npos) << heavy;
}

// A quantised accelerometer (readings on a 0.01 m/s^2 grid, the noise a tenth of it, so they sit on
// one level): the robust floor includes quantisation, q / sqrt(12 n) per window mean, so no window
// is flagged; a real 0.05 m/s^2 bump (5 q, 0.5 % of g) in one window still is.
TEST(Strapdown, QuantisedRecordHasNoFalseDisturbances) {
  const AzimuthSolution quiet = still_base_strapdown(1.0, 1.0, 0.01);
  EXPECT_TRUE(quiet.disturbances.empty())
      << quiet.disturbances.size() << " flagged, first at " << quiet.disturbances.front().deviation_sigma << " sigma";
  const AzimuthSolution bumped = still_base_strapdown(1.0, 1.0, 0.01, 30, 0.05);
  ASSERT_EQ(bumped.disturbances.size(), 1u);
  EXPECT_NEAR(bumped.disturbances[0].t_start_s, 300.0, 0.02);
}

// Never a sigma the data reject. Four positions, 60 s dwells, white noise plus an unmodelled
// Gauss-Markov drift (sigma 1 deg/h, k = 120 s; the dwell means' white sigma is 0.08 deg/h) that the
// within-dwell scatter does not see: the
// residual sigma is scaled by the Birge ratio sqrt(chi2/dof) whenever it exceeds 1, and the stated
// sigma then covers the error about as often as a 1 sigma should (a Birge ratio on 2 dof is
// itself uncertain, so not to 68 % exactly), where the plain one covers it rarely. Under a noise model that understates
// the white noise five times, chi2 rejects it at 1 % and the model sigma is inflated by the same ratio.
TEST(SingleAxis, SigmaInflatedWhenTheDataRejectIt) {
  const Scenario sc = scenario_with("four-position", 60, 10, 20.0);
  const int n_seeds = 120;
  int cover_plain = 0, cover_stated = 0, inflated = 0, rejected = 0;
  for (int seed = 0; seed < n_seeds; ++seed) {
    TestNoise noise(0.01 * u::deg_per_sqrt_h, 1.0 * u::deg_per_h, 120.0, 4000u + seed);
    SimulationOptions opt;
    opt.keep_samples = true;
    opt.noise = &noise;
    const std::string path = tmp("birge.csv");
    write_log(path, simulate(sc, opt));
    SingleAxisConfig cfg = config_for(sc);
    const AzimuthSolution s = solve_file(path, cfg);
    ASSERT_EQ(s.dof, 2);
    const double R = std::sqrt(s.chi2 / s.dof);
    EXPECT_DOUBLE_EQ(s.sigma_inflation, std::max(1.0, R));
    EXPECT_DOUBLE_EQ(total_sigma(s), s.sigma_residual_rad * s.sigma_inflation);
    inflated += s.sigma_inflation > 1.0;
    const double err = std::abs(wrap_pi(s.azimuth_rad - 20.0 * u::deg));
    cover_plain += err <= s.sigma_residual_rad;
    cover_stated += err <= total_sigma(s);
    cfg.noise_model = drift_model(0.002 * u::deg_per_sqrt_h);  // a fifth of the white noise, no drift
    const AzimuthSolution m = solve_file(path, cfg);
    ASSERT_TRUE(m.sigma_model_rad);
    if (m.chi2 > chi_square_quantile(0.99, m.dof)) {
      ++rejected;
      EXPECT_DOUBLE_EQ(m.sigma_inflation, std::sqrt(m.chi2 / m.dof));
      EXPECT_DOUBLE_EQ(total_sigma(m), *m.sigma_model_rad * m.sigma_inflation);
    } else {
      EXPECT_EQ(m.sigma_inflation, 1.0);
    }
  }
  // Measured (seeds 4000..4119): inflated 115, plain sigma covers 18, stated 91 (76 %), rejected 120.
  EXPECT_GT(inflated, 0.8 * n_seeds);  // the drift makes chi2/dof > 1 in most runs
  EXPECT_LT(cover_plain, 0.3 * n_seeds);
  EXPECT_GT(cover_stated, 0.6 * n_seeds);
  EXPECT_GT(rejected, 0.9 * n_seeds);
}

// The GLS weights on the dwell means, dA/dm_k, against the estimate module's independent gain row
// (least_squares.hpp azimuth_weights, the same exact dwell-mean covariance): equal on a noise-free
// log of the report's four positions and of eight positions, and orthogonal to a common offset.
TEST(SingleAxis, GlsWeightsOnDwellMeansMatchTheEstimator) {
  for (const char* preset : {"four-position", "eight-position"}) {
    Scenario sc = scenario_with(preset, 60, 10, 20.0);
    sc.noise = drift_model(0.01 * u::deg_per_sqrt_h, 0.02 * u::deg_per_h, 600.0);
    SimulationOptions opt;
    opt.keep_samples = true;
    const std::string path = tmp("weights.csv");
    write_log(path, simulate(sc, opt));
    SingleAxisConfig cfg = config_for(sc);
    cfg.noise_model = sc.noise;
    const AzimuthSolution s = solve_file(path, cfg);
    const AzimuthWeights w =
        azimuth_weights(sc, AzimuthEstimator::gls, schedule_mean_covariance(sc.noise, sc.schedule));
    ASSERT_EQ(s.azimuth_weights_rad_per_rad_s.size(), w.weights.size()) << preset;
    double sum = 0, scale = 0;
    for (std::size_t k = 0; k < w.weights.size(); ++k) {
      EXPECT_NEAR(s.azimuth_weights_rad_per_rad_s[k], w.weights[k], 1e-7 * std::abs(w.weights[0])) << preset << k;
      sum += s.azimuth_weights_rad_per_rad_s[k];
      scale += std::abs(w.weights[k]);
    }
    EXPECT_NEAR(sum, 0.0, 1e-12 * scale) << preset;  // a common offset (the bias) leaves A unchanged
  }
}

TEST(Strapdown, PartialLastWindowDoesNotInflateTheResidualSigma) {
  // The residual sigma is batch means over 10-s windows; a record one sample longer than 90 s has a
  // last window of one sample. Weighted by its own length it changes the sigma by a few percent (one
  // more dof); weighted as a full window it inflated it ~20-fold. Same noise in both records: the
  // two sigmas agree within the sampling scatter of 8 vs 9 dof (well inside a factor 1.5).
  const double L = 45 * u::deg, W = u::earth_rate, g = 9.80;
  auto run = [&](int n) {
    StrapdownConfig cfg;
    cfg.latitude_rad = L;
    cfg.gravity_m_s2 = g;
    cfg.axes = "FRD";
    StrapdownSolver solver(cfg, "<still base>");
    std::mt19937 rng(3);
    std::normal_distribution<double> n01(0.0, 1.0);
    for (int i = 0; i < n; ++i) {
      LogSample s;
      s.t_s = s.t_mid_s = (i + 0.5) * 0.01;
      s.dt_s = 0.01;
      s.line = i + 2;
      s.gyro_rad_s = {W * std::cos(L) + 1e-6 * n01(rng), 1e-6 * n01(rng), -W * std::sin(L) + 1e-6 * n01(rng)};
      s.accel_m_s2 = {1e-3 * n01(rng), 1e-3 * n01(rng), -g + 1e-3 * n01(rng)};
      solver.add(s);
    }
    return solver.finish(n, n + 1).sigma_residual_rad;
  };
  const double full = run(9000), plus_one = run(9001);
  EXPECT_LT(plus_one / full, 1.5);
  EXPECT_GT(plus_one / full, 1.0 / 1.5);
}
