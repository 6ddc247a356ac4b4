// Frames and rotations: properties any correct implementation must have, and the report's first-order
// matrix C_{g'}^{g} (Rhoades 1972, p. 4) as the small-angle limit of p_R_n.
#include <gtest/gtest.h>

#include <cmath>

#include "meridian/model/earth.hpp"
#include "meridian/core/error.hpp"
#include "meridian/core/frames.hpp"
#include "meridian/core/units.hpp"

using namespace meridian;
namespace u = meridian::units;

TEST(Frames, RotationsAreOrthonormalAndComposeWithInverse) {
  for (double a : {-2.0, -0.3, 0.0, 1e-7, 0.7, 3.0}) {
    for (const Mat3& R : {R1(a), R2(a), R3(a)}) {
      EXPECT_LT((R * R.transpose() - Mat3::Identity()).norm(), 1e-15);
      EXPECT_NEAR(R.determinant(), 1.0, 1e-15);
    }
    EXPECT_LT((R3(a) * R3(-a) - Mat3::Identity()).norm(), 1e-15);
  }
}

TEST(Frames, PassiveRotationSense) {
  // A frame turned by +90 deg about z (azimuth clockwise seen from above, NED): North in the new
  // frame's components is (0, -1, 0): the old x axis is now on the new frame's -y side.
  const Vec3 v = R3(u::pi / 2) * Vec3::UnitX();
  EXPECT_NEAR(v.x(), 0.0, 1e-15);
  EXPECT_NEAR(v.y(), -1.0, 1e-15);
}

TEST(Frames, SmallAngleLimitIsTheReportsMatrix) {
  const double eN = 2e-6, eE = -3e-6, eD = 5e-6;
  Mat3 report;  // Rhoades (1972) p. 4
  report << 1, eD, -eE, -eD, 1, eN, eE, -eN, 1;
  const Mat3 C = p_R_n({eN, eE, eD});
  EXPECT_LT((C - report).cwiseAbs().maxCoeff(),
            3e-11);  // second-order products: |eD eE| = 1.5e-11, sums of two < 3e-11
}

TEST(Frames, AzimuthIsThatOfPlatformX) {
  const double A = 0.4;
  const Vec3 x_n = p_R_n({0, 0, A}).transpose() * Vec3::UnitX();
  EXPECT_NEAR(std::atan2(x_n.y(), x_n.x()), A, 1e-15);
}

TEST(Frames, EulerRatesMatchFiniteDifferences) {
  // w_np_p from the kinematic formula equals the skew part of -dC/dt C^T (p_R_n = C, dC/dt = -[w x] C).
  const Attitude321 a{0.3, -0.2, 1.1}, r{1e-3, -2e-3, 3e-3};
  const double h = 1e-4;
  auto at = [&](double t) { return p_R_n({a.eps_N + r.eps_N * t, a.eps_E + r.eps_E * t, a.eps_D + r.eps_D * t}); };
  const Mat3 dC = (at(h) - at(-h)) / (2 * h);
  const Mat3 W = -dC * at(0).transpose();  // [w x]
  const Vec3 w_fd(W(2, 1), W(0, 2), W(1, 0));
  EXPECT_LT((w_fd - w_np_p(a, r)).norm(), 1e-10);
}

TEST(Frames, ReportFourPositionsAreRightHandedAndAsEq2) {
  const auto p = report_four_positions();
  const char* expect[4][3] = {{"+E", "+D", "+N"}, {"-E", "-D", "+N"}, {"+E", "-D", "-N"}, {"-E", "+D", "-N"}};
  for (int k = 0; k < 4; ++k) {
    EXPECT_LT((p[k].ira - axis_from_name(expect[k][0])).norm(), 1e-15);
    EXPECT_LT((p[k].ora - axis_from_name(expect[k][1])).norm(), 1e-15);
    EXPECT_LT((p[k].sra - axis_from_name(expect[k][2])).norm(), 1e-15);
    EXPECT_LT((p[k].ira.cross(p[k].ora) - p[k].sra).norm(), 1e-15);
  }
  EXPECT_THROW(make_triad("+E", "+D", "-N"), Error);  // left-handed
  EXPECT_THROW(axis_from_name("Q"), Error);
  EXPECT_LT((axis_from_name("W") + Vec3::UnitY()).norm(), 1e-15);
  EXPECT_LT((axis_from_name("-U") - Vec3::UnitZ()).norm(), 1e-15);
}

TEST(Earth, RateInNedWithoutPolarMotion) {
  const double L = 0.7;
  const Vec3 w = w_ie_n(L, 1.3, {u::earth_rate, 0, 0});
  EXPECT_NEAR(w.x(), u::earth_rate * std::cos(L), 1e-20);
  EXPECT_NEAR(w.y(), 0.0, 1e-20);
  EXPECT_NEAR(w.z(), -u::earth_rate * std::sin(L), 1e-20);
}

TEST(Earth, PolarMotionFirstOrderAsTheReport) {
  // Rhoades p. 5 with W_x/W_z = x_p, W_y/W_z = -y_p (IERS): East component = -sin l W_x + cos l W_y.
  const double L = 0.8, l = -1.2, xp = 0.3 * u::arcsec, yp = 0.4 * u::arcsec;
  const Vec3 w = w_ie_n(L, l, {u::earth_rate, xp, yp});
  EXPECT_NEAR(w.y() / u::earth_rate, -std::sin(l) * xp - std::cos(l) * yp, 1e-16);
  EXPECT_NEAR(w.norm(), u::earth_rate, 1e-19);
}

TEST(Earth, NormalGravityWgs84) {
  // Somigliana on the ellipsoid: equator 9.7803253359, pole 9.8321849379 m/s^2 (NIMA TR8350.2, 4-1).
  EXPECT_NEAR(normal_gravity(0.0, 0.0), 9.7803253359, 1e-9);
  EXPECT_NEAR(normal_gravity(u::pi / 2 - 1e-12, 0.0), 9.8321849379, 1e-9);
}

TEST(Units, Conversions) {
  EXPECT_NEAR(u::meru / u::deg_per_h, 0.01504107, 1e-8);  // docs/theory.md: 0.015041 deg/h
  EXPECT_NEAR(u::arcsec, 4.84813681109536e-6, 1e-20);
  EXPECT_NEAR(u::arcmin2_per_h3 * std::pow(3600.0, 3) / std::pow(u::arcmin, 2), 1.0, 1e-15);
}
