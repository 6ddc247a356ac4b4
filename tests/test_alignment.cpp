// North on a base that moves (solve/alignment.hpp, solve/imu_motion.hpp; docs/alignment.md):
// the simulator's kinematics, the exactness of the estimators without noise, statistical tests of
// the stated sigma on a swaying, vibrating base, agreement with the static solver on a still base,
// and every bad input.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <numeric>

#include <fmt/format.h>

#include "meridian/model/earth.hpp"
#include "meridian/core/error.hpp"
#include "meridian/core/gaussian.hpp"
#include "meridian/sim/imu_motion.hpp"
#include "meridian/solve/alignment.hpp"
#include "meridian/core/units.hpp"
#include "solve/detail/alignment_detail.hpp"
#include "solve/detail/white_floor.hpp"

using namespace meridian;
namespace u = meridian::units;

namespace {

constexpr double kLat = 34.0 * u::deg;
constexpr double kGyroBias = 0.005 * u::deg_per_h;  // navigation grade, 1 sigma per axis
constexpr double kArw = 0.002 * u::deg_per_sqrt_h;
constexpr double kAccelBias = 30e-6 * u::g0;
constexpr double kVrw = 0.01 / 60.0;

// A navigation-grade IMU at 34 deg N, 10 min at 100 Hz, random heading and level, random biases.
ImuMotionConfig nav_config(std::uint64_t seed, bool sway, double duration_s = 600) {
  Rng r(derive_seed(seed, 77));
  ImuMotionConfig c;
  ImuSimConfig& s = c.sensor;
  s.latitude_rad = kLat;
  s.longitude_rad = 108.9 * u::deg;
  s.gravity_m_s2 = normal_gravity(kLat, 0);
  s.heading_rad = 2 * u::pi * r.uniform();
  s.pitch_rad = 2 * u::deg * (2 * r.uniform() - 1);
  s.roll_rad = 2 * u::deg * (2 * r.uniform() - 1);
  s.axes = "RFU";
  s.duration_s = duration_s;
  s.sample_rate_hz = 100;
  s.arw_rad_sqrt_s = kArw;
  s.vrw_m_s_sqrt_s = kVrw;
  for (int k = 0; k < 3; ++k) {
    s.gyro_bias_rad_s[k] = kGyroBias * r.normal();
    s.accel_bias_m_s2[k] = kAccelBias * r.normal();
  }
  s.seed = seed;
  if (sway) {
    c.sway.amplitude_rad = {1 * u::deg, 1 * u::deg, 1 * u::deg};
    c.sway.period_s = {5, 5, 5};
    c.angular_vibration = {1e-7, 2.0, 20.0, 8};  // (rad/s)^2/Hz: 1.3 mrad/s rms rate, 8 sinusoids per axis
    c.linear_vibration = {1e-5, 2.0, 20.0, 8};   // (m/s^2)^2/Hz: 0.013 m/s^2 rms
  }
  return c;
}

StrapdownConfig nav_strapdown(bool with_bias_sigma = true) {
  StrapdownConfig c;
  c.latitude_rad = kLat;
  c.gravity_m_s2 = normal_gravity(kLat, 0);
  c.axes = "RFU";
  c.gyro_noise_model = white_gauss_markov_rrw_model(kArw, 0, 0, 0);
  c.vrw_m_s_sqrt_s = kVrw;
  if (with_bias_sigma) {
    c.gyro_bias_sigma_rad_s = kGyroBias;
    c.accel_bias_sigma_m_s2 = kAccelBias;
  }
  return c;
}

AlignmentOptions method(AlignmentMethod m) {
  AlignmentOptions o;
  o.method = m;
  return o;
}

double heading_error(const AlignmentSolution& s, const BaseMotion& truth) {
  return wrap_pi(s.azimuth.azimuth_rad - truth.heading_rad(s.azimuth.epoch_s));
}

bool has_warning(const AlignmentSolution& s, const std::string& text) {
  for (const auto& w : s.azimuth.warnings)
    if (w.find(text) != std::string::npos) return true;
  return false;
}

}  // namespace

// --- geometry and the simulator ------------------------------------------------------------------

TEST(Alignment, AlphaIsTheIntegralOfTheTurningGravity) {
  const Vec3 w = w_ie_n(kLat, 0, EarthRotation{u::earth_rate, 0, 0});
  const double g = 9.8, t = 600;
  Vec3 num = Vec3::Zero();
  const int n = 20000;
  for (int i = 0; i < n; ++i) {  // midpoint rule on n0_R_n (0, 0, -g)
    const double tau = (i + 0.5) * t / n;
    num += alignment_detail::n_R_n0(w, tau).transpose() * Vec3(0, 0, -g) * (t / n);
  }
  EXPECT_LT((num - alignment_detail::alpha_n0(w, g, t)).norm(), 1e-8 * num.norm());
}

TEST(Alignment, HeadingGradientMatchesFiniteDifferences) {
  const Mat3 C = (Eigen::AngleAxisd(1.1, Vec3::UnitZ()) * Eigen::AngleAxisd(0.3, Vec3::UnitY()) *
                  Eigen::AngleAxisd(-0.2, Vec3::UnitX()))
                     .toRotationMatrix();
  const Vec3 h = alignment_detail::heading_gradient(C);
  for (int a = 0; a < 3; ++a) {
    const double e = 1e-7;
    const Mat3 Cp = Eigen::AngleAxisd(e, Vec3::Unit(a)).toRotationMatrix() * C;
    const double d = wrap_pi(alignment_detail::heading_of(Cp) - alignment_detail::heading_of(C)) / e;
    EXPECT_NEAR(d, h(a), 1e-6) << a;
  }
}

TEST(Alignment, SimulatorRatesAreTheAttitudeKinematics) {
  ImuMotionConfig c = nav_config(3, true);
  c.bumps.push_back({100.0, {0.5 * u::deg, -0.3 * u::deg, 0.2 * u::deg}, 2.0, 0.05});
  c.lever_arm_m = {0.3, -0.2, 0.5};
  c.seismic.enabled = true;
  c.seismic.db_above_nlnm = 40;
  const BaseMotion m(c);
  const Vec3 w_ie = w_ie_n(c.sensor.latitude_rad, c.sensor.longitude_rad, EarthRotation{u::earth_rate, 0, 0});
  for (double t : {3.3, 100.02, 101.7, 250.0}) {
    Vec3 w, f;
    m.sense(t, w, f);
    const double e = 1e-6;
    const Mat3 dC = (m.n_R_b(t + e) - m.n_R_b(t - e)) / (2 * e);
    const Mat3 W = m.n_R_b(t).transpose() * dC;  // [w_nb_b x]
    const Vec3 w_nb(W(2, 1), W(0, 2), W(1, 0));
    EXPECT_LT((w - m.n_R_b(t).transpose() * w_ie - w_nb).norm(), 1e-8) << t;
  }
}

TEST(Alignment, SimulatorIncrementsAreExactIntegrals) {
  ImuMotionConfig c = nav_config(5, true, 2.0);
  c.sensor.arw_rad_sqrt_s = c.sensor.vrw_m_s_sqrt_s = 0;
  c.sensor.gyro_bias_rad_s = {0, 0, 0};
  c.sensor.accel_bias_m_s2 = {0, 0, 0};
  c.lever_arm_m = {0.5, 0.1, -0.2};
  c.bumps.push_back({1.005, {1 * u::deg, 0, 0}, 0.5, 0.05});  // onset inside sample 100
  const ImuRecord rec = simulate_imu_motion(c);
  const BaseMotion m(c);
  const Mat3 body_R_frd = frd_R_body("RFU").transpose();
  for (long i : {0L, 37L, 100L, 101L, 199L}) {
    const double a = i * rec.dt_s, b = (i + 1) * rec.dt_s;
    Vec3 sw = Vec3::Zero(), sf = Vec3::Zero();
    std::vector<double> edges{a, b};
    if (a < 1.005 && 1.005 < b) edges = {a, 1.005, b};  // Simpson on each side of the bump onset
    for (std::size_t p = 0; p + 1 < edges.size(); ++p) {
      const int n = 4000;
      const double lo = edges[p], hi = edges[p + 1];
      for (int k = 0; k <= n; ++k) {
        const double t = std::min(lo + (hi - lo) * k / n, hi - 1e-13);  // left limits at the onset
        const double wgt = ((k == 0 || k == n) ? 1 : (k % 2 ? 4 : 2)) * (hi - lo) / (3.0 * n);
        Vec3 w, f;
        m.sense(t, w, f);
        sw += wgt * w;
        sf += wgt * f;
      }
    }
    const auto& r = rec.increments[i];
    // Three-point Gauss–Legendre: relative error ~ (w dt)^6 / 2e6 per component (header).
    EXPECT_LT((body_R_frd * sw - Vec3(r[0], r[1], r[2])).norm(), 1e-6 * sw.norm()) << i;
    EXPECT_LT((body_R_frd * sf - Vec3(r[3], r[4], r[5])).norm(), 1e-8) << i;
  }
}

TEST(Alignment, NlnmMatchesPetersonAtTabulatedPeriods) {
  // Peterson (1993) Table 3: at T = 1 s, A + B log10 T = A of the 0.80..1.24 s segment = -166.40 dB.
  EXPECT_NEAR(nlnm_db(1.0), -166.40, 1e-12);
  EXPECT_NEAR(nlnm_db(0.1), -162.36 + 5.64 * std::log10(0.1), 1e-12);
}

// --- exactness without sensor noise --------------------------------------------------------------

TEST(Alignment, NoiseFreeRecordsGiveTheTrueHeading) {
  for (bool sway : {false, true}) {
    ImuMotionConfig c = nav_config(11, sway);
    c.sensor.arw_rad_sqrt_s = c.sensor.vrw_m_s_sqrt_s = 0;
    c.sensor.gyro_bias_rad_s = {0, 0, 0};
    c.sensor.accel_bias_m_s2 = {0, 0, 0};
    c.angular_vibration.psd = c.linear_vibration.psd = 0;
    const ImuRecord rec = simulate_imu_motion(c);
    const BaseMotion truth(c);
    for (AlignmentMethod m : {AlignmentMethod::inertial, AlignmentMethod::kalman}) {
      const AlignmentSolution s = align_record(rec, nav_strapdown(), method(m));
      EXPECT_LT(std::abs(heading_error(s, truth)), 0.5 * u::arcsec)
          << "sway " << sway << " method " << alignment_method_name(m);
      // and along the whole record
      for (std::size_t k = 0; k < s.heading.t_s.size(); k += 60)
        EXPECT_LT(std::abs(wrap_pi(s.heading.heading_rad[k] - truth.heading_rad(s.heading.t_s[k]))), 1 * u::arcsec)
            << k;
    }
  }
}

// --- the statistical test of the alignment's sigma ----------------------------------------------------------------

// 400 seeded runs (>= 200 required; 400 halve the sampling noise of the coverage): 10 min at 100 Hz, sway 1 deg at 5 s on all three axes plus random angular and
// linear vibration, random biases drawn from their stated 1 sigma. The heading error's RMS is within
// 25 % of the mean stated sigma and within 1.5x the static solver's sigma on a still base; 68 +- 5 %
// of the runs fall inside +-1 sigma.
TEST(AlignmentStatistics, SwayingBaseSigmaIsHonest) {
  const int runs = 400;
  const auto t0 = std::chrono::steady_clock::now();
  double sig_still = 0;
  {
    const ImuRecord still = simulate_imu_motion(nav_config(999, false));
    sig_still = total_sigma(align_record(still, nav_strapdown(), method(AlignmentMethod::static_base)).azimuth);
  }
  struct Acc {
    double se = 0, ss = 0, nse = 0;
    int inside = 0;
  };
  Acc acc[2];
  for (int i = 0; i < runs; ++i) {
    const ImuMotionConfig c = nav_config(1000 + i, true);
    const ImuRecord rec = simulate_imu_motion(c);
    const BaseMotion truth(c);
    for (int m = 0; m < 2; ++m) {
      const AlignmentSolution s =
          align_record(rec, nav_strapdown(), method(m == 0 ? AlignmentMethod::inertial : AlignmentMethod::kalman));
      const double e = heading_error(s, truth), sg = *s.azimuth.sigma_model_rad;
      acc[m].se += e * e;
      acc[m].ss += sg * sg;
      acc[m].inside += std::abs(e) <= sg;
      acc[m].nse += (e / sg) * (e / sg);
    }
  }
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  for (int m = 0; m < 2; ++m) {
    const double rms = std::sqrt(acc[m].se / runs), sig = std::sqrt(acc[m].ss / runs),
                 cover = double(acc[m].inside) / runs;
    std::printf(
        "[ stats    ] %s: rms error %.2f arcsec, stated sigma %.2f arcsec (ratio %.3f), inside 1 sigma %.1f %%, mean "
        "(e/sigma)^2 %.3f, still-base static sigma %.2f arcsec (ratio %.3f); %d runs in %.1f s\n",
        m == 0 ? "inertial" : "kalman", rms / u::arcsec, sig / u::arcsec, rms / sig, 100 * cover, acc[m].nse / runs,
        sig_still / u::arcsec, rms / sig_still, runs, secs);
    EXPECT_NEAR(rms / sig, 1.0, 0.25) << m;
    EXPECT_LT(rms, 1.5 * sig_still) << m;
    EXPECT_NEAR(cover, 0.68, 0.05) << m;
  }
}

// On a still base the new methods agree with the static solver within their sigma.
TEST(AlignmentStatistics, StillBaseAgreesWithStaticSolver) {
  const int runs = 40;
  double d2[2] = {0, 0}, s2[2] = {0, 0};
  for (int i = 0; i < runs; ++i) {
    const ImuRecord rec = simulate_imu_motion(nav_config(5000 + i, false));
    const AlignmentSolution st = align_record(rec, nav_strapdown(), method(AlignmentMethod::static_base));
    for (int m = 0; m < 2; ++m) {
      const AlignmentSolution s =
          align_record(rec, nav_strapdown(), method(m == 0 ? AlignmentMethod::inertial : AlignmentMethod::kalman));
      const double d = wrap_pi(s.azimuth.azimuth_rad - st.azimuth.azimuth_rad);
      const double sg = std::hypot(*s.azimuth.sigma_model_rad, total_sigma(st.azimuth));
      EXPECT_LT(std::abs(d), 3 * sg) << i << " " << m;
      EXPECT_FALSE(s.base_moved || s.model_rejected)
          << i << " " << m << ": " << (s.azimuth.warnings.empty() ? "" : s.azimuth.warnings[0]);
      d2[m] += d * d;
      s2[m] += *s.azimuth.sigma_model_rad * *s.azimuth.sigma_model_rad;
    }
  }
  for (int m = 0; m < 2; ++m) {
    std::printf("[ still    ] %s - static: rms difference %.2f arcsec, the method's sigma %.2f arcsec\n",
                m == 0 ? "inertial" : "kalman", std::sqrt(d2[m] / runs) / u::arcsec,
                std::sqrt(s2[m] / runs) / u::arcsec);
    EXPECT_LT(std::sqrt(d2[m] / runs), std::sqrt(s2[m] / runs)) << m;
  }
}

// --- memory --------------------------------------------------------------------------------------

TEST(Alignment, StoreIsBoundedPerSecondOfRecord) {
  std::size_t bytes[2];
  for (int i = 0; i < 2; ++i) {
    const ImuRecord rec = simulate_imu_motion(nav_config(7, false, i == 0 ? 300 : 600));
    bytes[i] = align_record(rec, nav_strapdown(), method(AlignmentMethod::kalman)).stored_bytes;
  }
  EXPECT_LT(bytes[1] / 600.0, 5120.0);  // < 5 KB per second at 1 Hz updates, independent of the 100 Hz rate
  EXPECT_LT(bytes[1], 2.2 * bytes[0]);
}

// --- bad input -----------------------------------------------------------------------------------

namespace {
template <class F>
std::string error_of(F f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}
AlignmentSolution run(const ImuRecord& rec, AlignmentMethod m = AlignmentMethod::kalman) {
  return align_record(rec, nav_strapdown(), method(m));
}
}  // namespace

TEST(AlignmentBadInput, TooShort) {
  const ImuRecord rec = simulate_imu_motion(nav_config(1, true, 30));
  EXPECT_NE(error_of([&] { run(rec); }).find("at least 60 s"), std::string::npos);
  EXPECT_NE(error_of([&] { run(rec, AlignmentMethod::inertial); }).find("30.0 s long"), std::string::npos);
}

TEST(AlignmentBadInput, ChangingSampleRate) {
  const ImuRecord rec = simulate_imu_motion(nav_config(1, false, 120));
  AlignmentSolver s(nav_strapdown(), method(AlignmentMethod::kalman), "imu.csv");
  const Mat3 T = frd_R_body("RFU");
  double t = 0;
  const std::string msg = error_of([&] {
    for (std::size_t i = 0; i < rec.increments.size(); ++i) {
      const double dt = i < 6000 ? 0.01 : 0.005;  // 100 Hz, then 200 Hz
      t += dt;
      const auto& r = rec.increments[i];
      s.add_increments(t, dt, T * Vec3(r[0], r[1], r[2]), T * Vec3(r[3], r[4], r[5]), long(i) + 2);
    }
  });
  EXPECT_NE(msg.find("imu.csv:6002: the sample interval changes"), std::string::npos) << msg;
}

TEST(AlignmentBadInput, ConstantAndStuckChannels) {
  ImuRecord rec = simulate_imu_motion(nav_config(2, false, 120));
  // A stuck accelerometer y for 2 s: flagged with its time span. Stuck values are seen on the log
  // path (raw LogSample values), as here.
  AlignmentSolver s(nav_strapdown(), method(AlignmentMethod::kalman), "imu.csv");
  LogSample ls;
  for (std::size_t i = 0; i < rec.increments.size(); ++i) {
    ls.dt_s = 0.01;
    ls.t_mid_s = (i + 0.5) * 0.01;
    for (int k = 0; k < 3; ++k) {
      ls.gyro_rad_s[k] = rec.increments[i][k] / 0.01;
      ls.accel_m_s2[k] = rec.increments[i][3 + k] / 0.01;
    }
    static double held = 0;
    if (i == 5000) held = ls.accel_m_s2[1];
    if (i >= 5000 && i < 5200) ls.accel_m_s2[1] = held;  // stuck at its last reading
    ls.line = long(i) + 2;
    s.add(ls);
  }
  const AlignmentSolution sol = s.finish(12000, 12001);
  EXPECT_TRUE(has_warning(sol, "accel y stuck or saturated identical values over t = 50.00"));
  // Constant over the whole record: an error.
  AlignmentSolver s2(nav_strapdown(), method(AlignmentMethod::inertial), "imu.csv");
  for (std::size_t i = 0; i < rec.increments.size(); ++i) {
    ls.t_mid_s = (i + 0.5) * 0.01;
    for (int k = 0; k < 3; ++k) {
      ls.gyro_rad_s[k] = rec.increments[i][k] / 0.01;
      ls.accel_m_s2[k] = rec.increments[i][3 + k] / 0.01;
    }
    ls.gyro_rad_s[2] = 0.0;
    s2.add(ls);
  }
  EXPECT_NE(error_of([&] { s2.finish(12000, 12001); }).find("gyro z is constant over the whole record"),
            std::string::npos);
}

TEST(AlignmentBadInput, SwappedOrWrongUnitSensors) {
  const ImuRecord rec = simulate_imu_motion(nav_config(3, true, 300));
  ImuRecord swapped = rec, deg_as_rad = rec, g_unit = rec;
  for (auto& r : swapped.increments) std::swap_ranges(r.begin(), r.begin() + 3, r.begin() + 3);
  for (auto& r : deg_as_rad.increments)
    for (int k = 0; k < 3; ++k) r[k] *= u::deg;  // rad written where deg was meant
  for (auto& r : g_unit.increments)
    for (int k = 3; k < 6; ++k) r[k] /= u::g0;  // g read as m/s^2
  EXPECT_NE(error_of([&] { run(swapped); }).find("gyro and accelerometer swapped"), std::string::npos);
  EXPECT_NE(error_of([&] { run(g_unit, AlignmentMethod::inertial); }).find("not gravity"), std::string::npos);
  const std::string e = error_of([&] { run(deg_as_rad); });
  EXPECT_TRUE(e.find("do not see the Earth rate") != std::string::npos || e.find("not consistent") != std::string::npos)
      << e;
}

TEST(AlignmentBadInput, BaseThatDrivesAway) {
  for (double start : {200.0, 500.0}) {
    ImuRecord rec = simulate_imu_motion(nav_config(4, true, 600));
    // The vehicle accelerates North-ish along its forward axis at 0.5 m/s^2 for 2 s, then keeps 1 m/s.
    for (std::size_t i = 0; i < rec.increments.size(); ++i) {
      const double t = (i + 0.5) * rec.dt_s;
      if (t > start && t < start + 2) rec.increments[i][4] += 0.5 * rec.dt_s;  // y = forward in RFU
    }
    std::string msg;
    AlignmentSolution s;
    try {
      s = run(rec, start < 300 ? AlignmentMethod::inertial : AlignmentMethod::kalman);
    } catch (const Error& e) {
      msg = e.what();
    }
    // Either a clear error, or a warning that names the span, the flag, and an inflated sigma.
    if (msg.empty()) {
      EXPECT_TRUE(s.base_moved);
      // One warning per span of consecutive flagged windows; a span holds the start of the drive.
      bool covered = false;
      for (const auto& d : s.azimuth.disturbances)
        covered |= d.channel == "base motion" && d.t_start_s <= start + 1e-9 && d.t_end_s > start;
      EXPECT_TRUE(covered) << start;
      EXPECT_TRUE(has_warning(s, "the base moved at t = ")) << start;
      EXPECT_GT(s.sigma_inflation, 1.5);
    } else {
      EXPECT_NE(msg.find("not consistent with a base at rest"), std::string::npos) << msg;
    }
  }
}

TEST(AlignmentBadInput, NearThePoleTheHeadingIsNotConfident) {
  ImuMotionConfig c = nav_config(6, false);
  c.sensor.latitude_rad = 89.5 * u::deg;
  c.sensor.gravity_m_s2 = normal_gravity(c.sensor.latitude_rad, 0);
  const ImuRecord rec = simulate_imu_motion(c);
  StrapdownConfig sc = nav_strapdown();
  sc.latitude_rad = c.sensor.latitude_rad;
  sc.gravity_m_s2 = c.sensor.gravity_m_s2;
  const BaseMotion truth(c);
  for (AlignmentMethod m : {AlignmentMethod::inertial, AlignmentMethod::kalman}) {
    const AlignmentSolution s = align_record(rec, sc, method(m));
    std::printf("[ pole     ] %s: error %.3f deg, sigma %.3f deg\n", alignment_method_name(m),
                heading_error(s, truth) / u::deg, *s.azimuth.sigma_model_rad / u::deg);
    EXPECT_TRUE(has_warning(s, "near a pole"));
    EXPECT_GT(*s.azimuth.sigma_model_rad, 1 * u::deg);
    EXPECT_LT(std::abs(heading_error(s, truth)), 4 * *s.azimuth.sigma_model_rad);
  }
}

TEST(AlignmentBadInput, UnmodelledVelocityIsRejectedByTheNisTest) {
  ImuMotionConfig c = nav_config(8, true);
  c.lever_arm_m = {0.0, 0.0, 1.0};  // 1 m above the sway centre: ~2 cm/s of sway velocity
  const ImuRecord rec = simulate_imu_motion(c);
  AlignmentOptions o = method(AlignmentMethod::kalman);
  o.velocity_sigma_m_s = 1e-4;  // claims a base still to 0.1 mm/s
  const AlignmentSolution s = align_record(rec, nav_strapdown(), o);
  EXPECT_TRUE(s.model_rejected);
  EXPECT_GT(s.sigma_inflation, 3.0);
  EXPECT_TRUE(has_warning(s, "the zero-velocity model is rejected from 0 to "));
  // With the velocity sigma taken from the data the same record passes, and the heading is honest.
  const AlignmentSolution d = align_record(rec, nav_strapdown(), method(AlignmentMethod::kalman));
  std::printf("[ nis      ] velocity sigma %.3g m/s: mean NIS %.3f, inflation %.3f\n", d.velocity_sigma_m_s, d.nis_mean,
              d.sigma_inflation);
  EXPECT_LT(d.sigma_inflation, 1.5);
  EXPECT_LT(std::abs(heading_error(d, BaseMotion(c))), 4 * *d.azimuth.sigma_model_rad);
}

TEST(AlignmentBadInput, NoNoiseModelGivesASigmaFromTheData) {
  // Without a noise model every method states a sigma from the sub-window scatter, and says so.
  const ImuRecord rec = simulate_imu_motion(nav_config(9, true, 300));
  StrapdownConfig sc = nav_strapdown(false);
  sc.gyro_noise_model.reset();
  sc.vrw_m_s_sqrt_s = 0;
  for (AlignmentMethod m : {AlignmentMethod::inertial, AlignmentMethod::kalman, AlignmentMethod::automatic}) {
    const AlignmentSolution s = align_record(rec, sc, method(m));
    EXPECT_FALSE(s.azimuth.sigma_model_rad);
    EXPECT_TRUE(std::isfinite(s.azimuth.sigma_residual_rad) && s.azimuth.sigma_residual_rad > 0);
    EXPECT_EQ(s.azimuth.sigma_basis.rfind("data: white noise measured on the record", 0), 0u) << s.azimuth.sigma_basis;
  }
  // Too short for six sub-windows of ten epochs: a clear error without a model, a warning with one.
  const ImuRecord shortrec = simulate_imu_motion(nav_config(9, true, 59.5));
  AlignmentOptions o = method(AlignmentMethod::kalman);
  o.min_duration_s = 30;
  EXPECT_NE(error_of([&] { align_record(shortrec, sc, o); }).find("a sigma from the data needs at least 60"),
            std::string::npos);
  EXPECT_TRUE(has_warning(align_record(shortrec, nav_strapdown(), o), "too short to test the noise model"));
  EXPECT_NE(error_of([] {
              parse_alignment_method("ekf");
            }).find("unknown method 'ekf': expected one of auto, static, inertial, kalman"),
            std::string::npos);
}

TEST(AlignmentAuto, StillBaseIsStaticAndAMovingBaseIsKalman) {
  // auto: the still-base test (block and within-block scatter against the sample-to-sample white
  // level) picks the static solver on a still record and the filter under sway or vibration.
  const AlignmentSolution still = align_record(simulate_imu_motion(nav_config(21, false, 300)), nav_strapdown(),
                                               method(AlignmentMethod::automatic));
  EXPECT_EQ(still.method, AlignmentMethod::static_base) << still.azimuth.method_reason;
  EXPECT_EQ(still.azimuth.method_reason.rfind("still base", 0), 0u) << still.azimuth.method_reason;
  EXPECT_LT(still.still_ratio, 1.5);
  EXPECT_FALSE(still.heading.forward_sigma_rad.empty());
  ImuMotionConfig vib = nav_config(22, false, 300);
  vib.angular_vibration = {1e-7, 2.0, 20.0, 8};
  ImuMotionConfig sway = nav_config(23, false, 300);
  sway.sway.amplitude_rad = {0.1 * u::deg, 0.1 * u::deg, 0.1 * u::deg};
  sway.sway.period_s = {5, 6, 7};
  for (const ImuMotionConfig& c : {vib, sway}) {
    const AlignmentSolution s =
        align_record(simulate_imu_motion(c), nav_strapdown(), method(AlignmentMethod::automatic));
    EXPECT_EQ(s.method, AlignmentMethod::kalman) << s.azimuth.method_reason;
    EXPECT_EQ(s.azimuth.method_reason.rfind("base motion", 0), 0u) << s.azimuth.method_reason;
    EXPECT_GT(s.still_ratio, 3.0);  // the bound is 2
    EXPECT_LT(std::abs(heading_error(s, BaseMotion(c))), 4 * total_sigma(s.azimuth));
  }
}

TEST(AlignmentAuto, ForwardSigmaFallsAndTimesTheTarget) {
  // The filter's forward sigma falls with time; a target of twice the final forward sigma is met at
  // about a quarter of the record (sigma ~ 1/sqrt(t) for white noise), within a factor 2.
  const ImuRecord rec = simulate_imu_motion(nav_config(24, true, 600));
  AlignmentOptions o = method(AlignmentMethod::kalman);
  o.heading_interval_s = 10;
  AlignmentSolution s = align_record(rec, nav_strapdown(false), o);
  const auto& f = s.heading.forward_sigma_rad;
  ASSERT_GT(f.size(), 10u);
  EXPECT_GT(f[f.size() / 4], f.back());
  EXPECT_GT(f[5], f[f.size() / 4]);
  o.target_sigma_rad = 2 * f.back();
  s = align_record(rec, nav_strapdown(false), o);
  ASSERT_TRUE(s.heading.time_to_target_s);
  EXPECT_GT(*s.heading.time_to_target_s, 600.0 / 8);
  EXPECT_LT(*s.heading.time_to_target_s, 600.0 / 2);
}

TEST(AlignmentAuto, EarthRateSearchOverManyTurns) {
  // Six days at 1 Hz: the cost in the rate scale oscillates with the Earth's turns; the grid finds
  // the global minimum (ratio 1) where a golden section on [0, 3] alone did not.
  ImuMotionConfig c = nav_config(25, false, 518400);
  c.sensor.sample_rate_hz = 1;
  const AlignmentSolution s = align_record(simulate_imu_motion(c), nav_strapdown(), method(AlignmentMethod::inertial));
  EXPECT_NEAR(*s.azimuth.horizontal_rate_ratio, 1.0, 0.01);
}

TEST(AlignmentStatistics, AutoWithoutNoiseModelIsCalibrated) {
  // The default method with no noise model on 60 seeded 300-s records (navigation grade, no
  // constant biases, sway 0.1 deg at 5-7 s through a lever arm): the RMS of error / stated sigma
  // is 1 within its sampling scatter (1/sqrt(2 n) = 0.09, bounds at ~3 of it), and +-1 sigma holds
  // 68 % within 4 binomial sigma (sd 6 points at n = 60).
  double z2 = 0;
  int inside = 0, n = 0;
  for (int k = 0; k < 60; ++k) {
    ImuMotionConfig c = nav_config(3000 + k, false, 300);
    c.sensor.gyro_bias_rad_s = {0, 0, 0};
    c.sensor.accel_bias_m_s2 = {0, 0, 0};
    c.sway.amplitude_rad = {0.1 * u::deg, 0.1 * u::deg, 0.1 * u::deg};
    c.sway.period_s = {5, 6, 7};
    c.lever_arm_m = {0.2, 0.1, 0.5};
    StrapdownConfig sc = nav_strapdown(false);
    sc.gyro_noise_model.reset();
    sc.vrw_m_s_sqrt_s = 0;
    const AlignmentSolution s = align_record(simulate_imu_motion(c), sc, method(AlignmentMethod::automatic));
    const double z = heading_error(s, BaseMotion(c)) / total_sigma(s.azimuth);
    z2 += z * z;
    inside += std::abs(z) <= 1.0;
    ++n;
  }
  const double rms = std::sqrt(z2 / n), share = double(inside) / n;
  std::printf("[ auto     ] no noise model: RMS error/sigma %.3f, inside 1 sigma %.1f %% (%d runs)\n", rms, 100 * share,
              n);
  EXPECT_GT(rms, 0.75);
  EXPECT_LT(rms, 1.3);
  EXPECT_NEAR(share, 0.683, 0.24);
}

TEST(AlignmentNoise, PeriodogramFloorIsTheWhiteLevelUnderVibrationAndBumps) {
  // White noise of variance 1 per sample, 64 groups of 16 segments of 256: each group's median
  // over 127 bins of a 32-dof average has a relative sd of about 1.25 sqrt(2/32) / sqrt(127) = 2.8 %;
  // the median over the groups 1.25 * 2.8 % / 8 = 0.5 %. Bounds at 6 of that.
  Rng r(derive_seed(11, 3));
  meridian::solve::detail::WhiteFloor<3> f(16);
  const int n = 64 * 16 * 256;
  for (int i = 0; i < n; ++i) {
    const double t = 0.01 * i;  // 100 Hz
    const double w0 = r.normal(), w1 = r.normal(), w2 = r.normal();
    // Channel 1: a vibration 1e4 times the white power in 8 lines over 2-20 Hz (a third of the
    // band, as an engine's); channel 2: a bump (an impulse of 1e3 sample sigmas) every 164 s, which
    // lifts the bins of one group in four.
    double vib = 0;
    for (int k = 0; k < 8; ++k) vib += 100.0 * std::sin(2 * M_PI * (2.0 + 2.3 * k) * t + k);
    const double bump = (i % (4 * 16 * 256)) == 2000 ? 1e3 : 0.0;
    f.add({w0, w1 + vib, w2 + bump});
  }
  EXPECT_EQ(f.segments(), 64 * 16);
  EXPECT_NEAR(f.variance(0), 1.0, 0.03);
  // The lines stand 56 dB above a bin's floor; Hann leakage (-31 dB at 1.5 bins, then -18 dB an
  // octave) lifts +-4 bins of each: 2-20 Hz becomes some 50 of the 127 bins (c = 0.39). The median
  // then reads the clean bins' 0.5 / (1 - c) = 0.82 quantile, 1.23 for chi2(32)/32 (1.26 after the
  // median correction): conservative, never below the white level. Bounds 0.97 and 1.35.
  EXPECT_GT(f.variance(1), 0.97);
  EXPECT_LT(f.variance(1), 1.35);
  EXPECT_NEAR(f.variance(2), 1.0, 0.05);
}

TEST(AlignmentStatistics, VibrationWithoutNoiseModelIsAsTightAsTheTrueModel) {
  // A navigation-grade IMU under angular vibration 1e-7 (rad/s)^2/Hz and linear 1e-5 (m/s^2)^2/Hz
  // over 2-20 Hz (3e5 and 360 times the sensors' white power): the second differences read the
  // vibration as noise (ARW 60x too large); the periodogram floor does not. The default command
  // with no noise model must state a sigma within 1.5x of the filter's with the true model
  // (median over 12 records; the floor reads a third of the band contaminated as ~1.13x) and be
  // within 3 sigma of the truth on every record.
  std::vector<double> ratio;
  for (int k = 0; k < 12; ++k) {
    ImuMotionConfig c = nav_config(5000 + k, false, 300);
    c.sensor.gyro_bias_rad_s = {0, 0, 0};
    c.sensor.accel_bias_m_s2 = {0, 0, 0};
    c.angular_vibration = {1e-7, 2, 20, 8};
    c.linear_vibration = {1e-5, 2, 20, 8};
    const ImuRecord rec = simulate_imu_motion(c);
    StrapdownConfig none = nav_strapdown(false);
    none.gyro_noise_model.reset();
    none.vrw_m_s_sqrt_s = 0;
    const AlignmentSolution a = align_record(rec, none, method(AlignmentMethod::automatic));
    const AlignmentSolution t = align_record(rec, nav_strapdown(false), method(AlignmentMethod::kalman));
    const double z = heading_error(a, BaseMotion(c)) / total_sigma(a.azimuth);
    EXPECT_LT(std::abs(z), 3.0) << "record " << k;
    ratio.push_back(total_sigma(a.azimuth) / total_sigma(t.azimuth));
  }
  std::sort(ratio.begin(), ratio.end());
  const double median = 0.5 * (ratio[5] + ratio[6]);
  std::printf("[ vibration] sigma without a noise model / kalman with the true one: median %.3f (%.3f .. %.3f)\n",
              median, ratio.front(), ratio.back());
  EXPECT_LT(median, 1.5);
  EXPECT_GT(median, 0.7);
}
