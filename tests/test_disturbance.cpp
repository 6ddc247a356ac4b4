// Platform disturbances in the single-axis simulator (model/disturbance.hpp, sim/disturbance_motion.hpp,
// sim/simulate.hpp; docs/disturbances.md): closed forms of sway and bumps, the exactness of the
// interval means, the seismic realisation against its PSD, the scenario keys' errors, and the
// solver's tiltmeter compensation of the disturbance.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fmt/format.h>
#include <string>

#include "meridian/core/error.hpp"
#include "meridian/core/units.hpp"
#include "meridian/design/gyrocompass.hpp"
#include "meridian/model/disturbance.hpp"
#include "meridian/model/scenario.hpp"
#include "meridian/report/run_report.hpp"
#include "meridian/sim/disturbance_motion.hpp"
#include "meridian/sim/simulate.hpp"
#include "meridian/solve/solve_request.hpp"
#include "temp_dir.hpp"

using namespace meridian;
namespace u = meridian::units;

namespace {

// The report's four positions (IRA +E, -E, +E, -E), level, no pendulosity: the IRA reads
// -Omega cos L sin eps_D + d_E' exactly for a disturbance about East (frames.hpp: with eps_N = 0
// the y component of R2(.) R3(eps_D) w_ie does not depend on eps_E, and that of w_np_p is eps_E').
std::string base_toml(const std::string& disturbance, double rate_hz = 10, double dwell_s = 150) {
  return "[site]\nlatitude_deg = 45.0\nlongitude_deg = -71.0\n[platform]\nazimuth_arcsec = 30.0\n" + disturbance +
         "\n[schedule]\npositions = \"four-position\"\ndwell_s = " + std::to_string(dwell_s) +
         "\nsample_rate_hz = " + std::to_string(rate_hz) + "\n";
}

using meridian::test::tmp;

}  // namespace

// A sinusoidal tilt a sin(w t + phi) about East adds a w cos(w t + phi) to the IRA (+-E) rate: each
// sample's interval mean gains a (sin(w t_b + phi) - sin(w t_a + phi)) / dt and each dwell's mean
// a (sin(w t_end + phi) - sin(w t_start + phi)) / T, with the sign of the IRA's East component.
// The report's W = (W1 - W2 + W3 - W4)/4 then telescopes over the back-to-back dwells to
// a (sin(w T_seq + phi) - sin phi) / T_seq, and the azimuth error to -that / (Omega cos L).
TEST(Disturbance, SwayAboutEastClosedForm) {
  const double a = 5 * u::arcsec, P = 7.3, phi = 0.4, w = 2 * u::pi / P;
  const Scenario still = parse_scenario(base_toml(""), "<still>");
  const Scenario sway = parse_scenario(
      base_toml("[platform.disturbance]\nsway_east_arcsec = 5.0\nsway_east_period_s = 7.3\nsway_east_phase_deg = " +
                fmt::format("{:.17g}", phi / u::deg)),
      "<sway>");
  SimulationOptions opt;
  opt.keep_samples = true;
  const SimulationResult s0 = simulate(still, opt), s1 = simulate(sway, opt);
  const double T = 150;
  for (std::size_t k = 0; k < 4; ++k) {
    const double sign = still.schedule.positions[k].ira.y();
    const double t0 = T * k, t1 = T * (k + 1);
    const double expect = sign * a * (std::sin(w * t1 + phi) - std::sin(w * t0 + phi)) / T;
    EXPECT_NEAR(s1.position_truth_rates_rad_s[k] - s0.position_truth_rates_rad_s[k], expect, 1e-16) << k;
  }
  // per sample (interval means), a few of them
  const double dt = 0.1;
  for (std::size_t i : {std::size_t(0), std::size_t(1234), std::size_t(4321), std::size_t(5999)}) {
    const double t = s1.samples.t_s[i], sign = still.schedule.positions[s1.samples.position[i] - 1].ira.y();
    const double expect = sign * a * (std::sin(w * (t + dt / 2) + phi) - std::sin(w * (t - dt / 2) + phi)) / dt;
    EXPECT_NEAR(s1.samples.input_rate_rad_s[i] - s0.samples.input_rate_rad_s[i], expect, 1e-15) << i;
    EXPECT_NEAR(s1.samples.tilt_east_rad[i], a * std::sin(w * t + phi), 1e-18) << i;
    EXPECT_EQ(s1.samples.tilt_north_rad[i], 0.0);
  }
  const GyrocompassRun r0 = run_gyrocompass(still), r1 = run_gyrocompass(sway);
  const double Wsway = a * (std::sin(w * 600 + phi) - std::sin(phi)) / 600;
  const double H = still.earth.rate_rad_s * std::cos(still.site.latitude_used_rad);
  EXPECT_NEAR(r1.error_linear_rad - r0.error_linear_rad, -Wsway / H, 1e-9 * u::arcsec);
  EXPECT_GT(std::abs(r1.error_linear_rad - r0.error_linear_rad), 10 * u::arcsec);  // not a small effect
  bool warned = false;
  for (const auto& m : r1.warnings) warned = warned || m.find("platform.disturbance") != std::string::npos;
  EXPECT_TRUE(warned);
}

// A tilt about North d_N turns the vertical Earth rate into the IRA (+-E): the IRA reads
// -Omega cos L sin eps_D cos d_N - Omega sin L sin d_N exactly, so a dwell's mean gains
// -Omega sin L mean(sin d_N) (the report's e3 with the sway's dwell mean), second order ~a^2.
TEST(Disturbance, SwayAboutNorthClosedForm) {
  const double a = 20 * u::arcsec, P = 11.0, w = 2 * u::pi / P;
  const Scenario still = parse_scenario(base_toml(""), "<still>");
  const Scenario sway =
      parse_scenario(base_toml("[platform.disturbance]\nsway_north_arcsec = 20.0\nsway_north_period_s = 11.0"), "<n>");
  const SimulationResult s0 = simulate(still), s1 = simulate(sway);
  const double L = still.site.latitude_rad, W = still.earth.rate_rad_s, T = 150;
  for (std::size_t k = 0; k < 4; ++k) {
    const double sign = still.schedule.positions[k].ira.y();
    const double t0 = T * k, t1 = T * (k + 1);
    const double mean_d = -a * (std::cos(w * t1) - std::cos(w * t0)) / (w * T);
    EXPECT_NEAR(s1.position_truth_rates_rad_s[k] - s0.position_truth_rates_rad_s[k], -sign * W * std::sin(L) * mean_d,
                1e-16)
        << k;
  }
}

// A bump A (1 - e^{-x/t_r})^2 e^{-x/tau} about East with its onset inside a sample interval, near
// the end of dwell 2: dwell 2's mean gains -d(300)/T (IRA -E), dwell 3's +(d(450) - d(300))/T.
TEST(Disturbance, BumpClosedForm) {
  const double A = 30 * u::arcsec, tb = 295.03, tau = 4.0, tr = 0.02;
  const Scenario still = parse_scenario(base_toml(""), "<still>");
  const Scenario bump = parse_scenario(base_toml("[platform.disturbance]\n[[platform.disturbance.bump]]\nt_s = "
                                                 "295.03\ntilt_east_arcsec = 30.0\nrelax_s = 4.0\nrise_s = 0.02"),
                                       "<bump>");
  auto d = [&](double t) {
    const double x = t - tb;
    return x <= 0 ? 0.0 : A * std::pow(1 - std::exp(-x / tr), 2) * std::exp(-x / tau);
  };
  const SimulationResult s0 = simulate(still), s1 = simulate(bump);
  const double T = 150;
  for (std::size_t k = 0; k < 4; ++k) {
    const double sign = still.schedule.positions[k].ira.y();
    const double expect = sign * (d(T * (k + 1)) - d(T * k)) / T;
    EXPECT_NEAR(s1.position_truth_rates_rad_s[k] - s0.position_truth_rates_rad_s[k], expect, 1e-17) << k;
  }
  EXPECT_GT(std::abs(d(300)) / T, 1e-8);  // the bump is seen (0.0015 deg/h)
}

// The interval means against an independent composite Simpson rule (2000 panels per sample) of the
// instantaneous Eq. (1), with every term on: tilts, rates, pendulosity, scale factor, sway on three
// axes near the Nyquist limit, a sharp bump and seismic tilt.
TEST(Disturbance, IntervalMeansAreExact) {
  const std::string toml = R"(
[site]
latitude_deg = 34.0
longitude_deg = 108.9
[platform]
azimuth_deg = 37.0
tilt_north_arcsec = 40.0
tilt_east_arcsec = -25.0
tilt_rate_east_arcsec_per_h = 3.0
[platform.disturbance]
sway_north_arcsec = 30.0
sway_north_period_s = 0.45
sway_east_arcsec = 50.0
sway_east_period_s = 3.1
sway_azimuth_arcsec = 10.0
sway_azimuth_period_s = 17.0
[[platform.disturbance.bump]]
t_s = 10.013
tilt_north_arcsec = 100.0
tilt_east_arcsec = -60.0
azimuth_arcsec = 20.0
relax_s = 0.7
rise_s = 0.003
[platform.disturbance.seismic]
db_above_nlnm = 80
f_max_hz = 4.0
[gyro]
bias_dph = 0.1
pendulosity_sra_meru_per_g = 30.0
pendulosity_ira_meru_per_g = -20.0
scale_factor_error_ppm = 300
[schedule]
positions = ["+E +D +N", "+N +E +D", "-E -D +N", "+D +N +E"]
dwell_s = 10.0
sample_rate_hz = 10.0
)";
  const Scenario sc = parse_scenario(toml, "<exact>");
  SimulationOptions opt;
  opt.keep_samples = true;
  const SimulationResult s = simulate(sc, opt);
  const double dt = 0.1;
  double worst = 0;
  for (std::size_t i = 0; i < s.samples.t_s.size(); i += 13) {
    const std::size_t k = static_cast<std::size_t>(s.samples.position[i] - 1);
    const double a = s.samples.t_s[i] - dt / 2, h = dt / 2000;
    double sum = deterministic_rate(sc, k, a) + deterministic_rate(sc, k, a + dt);
    for (int j = 1; j < 2000; ++j) sum += (j % 2 ? 4 : 2) * deterministic_rate(sc, k, a + j * h);
    const double ref = sum * h / 3 / dt;
    worst = std::max(worst, std::abs(s.samples.truth_rate_rad_s[i] - ref) / std::abs(ref));
  }
  EXPECT_LT(worst, 1e-11) << worst;
  RecordProperty("worst_relative", fmt::format("{:.3g}", worst));
}

// The rate of the realised disturbance is the derivative of its angle (central differences),
// sway, bump and seismic together; the seismic realisation is a pure function of its seed.
TEST(Disturbance, RateIsTheDerivativeAndSeedsAreReproducible) {
  PlatformDisturbance d;
  d.sway.amplitude_rad = {5 * u::arcsec, 3 * u::arcsec, 1 * u::arcsec};
  d.sway.period_s = {7, 9, 13};
  d.bumps.push_back({20.0, {10 * u::arcsec, -4 * u::arcsec, 2 * u::arcsec}, 3.0, 0.2});
  SeismicTilt s;
  s.db_above_nlnm = 60;
  s.axes = {true, true, true};
  d.seismic = s;
  const DisturbanceMotion m(d, 9.8);
  for (double t : {3.3, 20.5, 25.0, 99.9}) {
    Attitude321 a0, r0, ap, am, r;
    const double h = 1e-5;
    m.at(t, a0, r0);
    m.at(t + h, ap, r);
    m.at(t - h, am, r);
    EXPECT_NEAR(r0.eps_N, (ap.eps_N - am.eps_N) / (2 * h), 1e-12) << t;
    EXPECT_NEAR(r0.eps_E, (ap.eps_E - am.eps_E) / (2 * h), 1e-12) << t;
    EXPECT_NEAR(r0.eps_D, (ap.eps_D - am.eps_D) / (2 * h), 1e-12) << t;
  }
  const DisturbanceMotion same(d, 9.8);
  d.seismic->seed = 2;
  const DisturbanceMotion other(d, 9.8);
  Attitude321 a1, a2, a3, r;
  m.at(42.0, a1, r);
  same.at(42.0, a2, r);
  other.at(42.0, a3, r);
  EXPECT_EQ(a1.eps_N, a2.eps_N);
  EXPECT_NE(a1.eps_N, a3.eps_N);
}

// The realised seismic tilt has the variance of its PSD: for a flat table S0 over [f1, f2] the
// components' sum of a^2/2 has expectation S0 (f2 - f1) exactly (log bins with jitter); with
// 4096 components its scatter is well under 2 %. The NLNM spectrum is Peterson's dB over g^2.
TEST(Disturbance, SeismicVarianceFollowsThePsd) {
  PlatformDisturbance d;
  SeismicTilt s;
  s.spectrum = SeismicSpectrum::table;
  const double S0 = 0.01 * u::arcsec * u::arcsec;
  s.table_f_hz = {0.01, 1.0};
  s.table_psd_rad2_hz = {S0, S0};
  s.f_min_hz = 0.01;
  s.f_max_hz = 1.0;
  s.components = 4096;
  d.seismic = s;
  const DisturbanceMotion m(d, 9.8);
  double var_n = 0, var_e = 0;
  for (const auto& c : m.components()) (c.axis == 0 ? var_n : var_e) += 0.5 * c.a * c.a;
  EXPECT_NEAR(var_n / (S0 * 0.99), 1.0, 0.02);
  EXPECT_NEAR(var_e / (S0 * 0.99), 1.0, 0.02);
  SeismicTilt n;
  EXPECT_NEAR(seismic_tilt_psd(n, 0.2, 9.8), std::pow(10.0, nlnm_db(5.0) / 10) / (9.8 * 9.8), 1e-40);
  n.db_above_nlnm = 20;
  EXPECT_NEAR(seismic_tilt_psd(n, 0.2, 9.8) / seismic_tilt_psd(SeismicTilt{}, 0.2, 9.8), 100.0, 1e-9);
  // table: log-log interpolation, zero outside
  SeismicTilt t;
  t.spectrum = SeismicSpectrum::table;
  t.table_f_hz = {0.1, 10.0};
  t.table_psd_rad2_hz = {1e-10, 1e-14};
  EXPECT_NEAR(seismic_tilt_psd(t, 1.0, 9.8), 1e-12, 1e-24);
  EXPECT_EQ(seismic_tilt_psd(t, 20.0, 9.8), 0.0);
}

// The keys' errors name file, line and key.
TEST(Disturbance, ScenarioKeysAreChecked) {
  auto message = [](const std::string& dist) {
    try {
      parse_scenario(base_toml(dist), "s.toml");
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  EXPECT_NE(message("[platform.disturbance]\nsway_east_arcsec = 5\nsway_east_period_s = 0.1")
                .find("s.toml:8: key 'platform.disturbance.sway_east_period_s'"),
            std::string::npos)
      << message("[platform.disturbance]\nsway_east_arcsec = 5\nsway_east_period_s = 0.1");
  EXPECT_NE(message("[platform.disturbance]\nsway_east_arcsec = 5").find("sway_east_period_s"), std::string::npos);
  EXPECT_NE(message("[platform.disturbance]\nsway_east_period_s = 5").find("sway_east_arcsec"), std::string::npos);
  EXPECT_NE(message("[platform.disturbance]\nsway_est_arcsec = 5").find("platform.disturbance.sway_est_arcsec"),
            std::string::npos);
  EXPECT_NE(
      message("[platform.disturbance]\nsway_east_arcsec = 50000\nsway_east_period_s = 5").find("sway_east_arcsec"),
      std::string::npos);
  EXPECT_NE(message("[platform.disturbance.seismic]\nf_max_hz = 6").find("Nyquist"), std::string::npos);
  EXPECT_NE(message("[platform.disturbance.seismic]\nspectrum = \"table\"\npsd_table_arcsec2_per_hz = [[1, 1], [0.5, "
                    "1]]")
                .find("must increase"),
            std::string::npos);
  EXPECT_NE(
      message("[platform.disturbance.seismic]\nspectrum = \"white\"").find("platform.disturbance.seismic.spectrum"),
      std::string::npos);
  EXPECT_NE(message("[platform.disturbance.seismic]\naxes = [\"up\"]").find("axes"), std::string::npos);
  EXPECT_NE(message("[[platform.disturbance.bump]]\ntilt_east_arcsec = 3").find("t_s"), std::string::npos);
  EXPECT_NE(message("[[platform.disturbance.bump]]\nt_s = 3\nrise_s = 9").find("rise_s"), std::string::npos);
  EXPECT_EQ(message("[platform.disturbance]\n[[platform.disturbance.bump]]\nt_s = 3\ntilt_north_deg = 0.01\n"
                    "[platform.disturbance.seismic]\nspectrum = \"table\"\npsd_table_arcsec2_per_hz = [[0.01, 1e-4], "
                    "[1, 1e-8]]\nseed = 7"),
            "(no error)");
}

// Tiltmeter compensation of the disturbance by the solver: the simulated log's tilt columns (the
// true tilt at each stamp) with solve's integrated tilt rate recover the azimuth to a small
// fraction of the disturbance's error, while the least-squares slope, blind to a sway that returns
// within the dwell, leaves it. 100 Hz: the end-boundary error O(dt^2 eps'') is 1e-4 of 10 Hz's.
TEST(Disturbance, TiltmeterCompensationRecoversTheAzimuth) {
  const std::string dist = R"([platform.disturbance]
sway_north_arcsec = 3.0
sway_north_period_s = 11.0
sway_east_arcsec = 5.0
sway_east_period_s = 7.3
[[platform.disturbance.bump]]
t_s = 290.0
tilt_east_arcsec = 20.0
relax_s = 5.0
[platform.disturbance.seismic]
db_above_nlnm = 40
)";
  for (double rate : {10.0, 100.0}) {
    const Scenario sc = parse_scenario(base_toml(dist, rate), "<comp>");
    const GyrocompassRun run = run_gyrocompass(sc, SimulationOptions{true, nullptr});
    const std::string path = tmp(fmt::format("comp_{}.csv", rate));
    write_sample_log(path, sc, run.sim, std::nullopt);
    SolveRequest q;
    q.log = path;
    q.scenario_data = sc;
    const double raw = wrap_pi(solve_log(q).solution.azimuth_rad - 30 * u::arcsec);
    q.settings.tilt_north_column = "tilt_north_arcsec";
    q.settings.tilt_east_column = "tilt_east_arcsec";
    const double slope = wrap_pi(solve_log(q).solution.azimuth_rad - 30 * u::arcsec);
    q.settings.tilt_rate = "integrated";
    const double integrated = wrap_pi(solve_log(q).solution.azimuth_rad - 30 * u::arcsec);
    std::filesystem::remove(path);
    EXPECT_GT(std::abs(raw), 50 * u::arcsec) << rate;
    EXPECT_GT(std::abs(slope), 50 * u::arcsec) << rate;
    EXPECT_LT(std::abs(integrated), (rate < 50 ? 1.0 : 0.01) * u::arcsec) << rate << " " << integrated / u::arcsec;
    std::printf("%g Hz: error raw %.4f\", slope %.4f\", integrated %.6f\"\n", rate, raw / u::arcsec, slope / u::arcsec,
                integrated / u::arcsec);
  }
}
