// Reductions of a gyro azimuth: polar motion (vs ERFA's eraPom00), Laplace / deflection (vs an exact
// rotation of the local frames), e5 (vs the report's estimator), grid convergence and arc-to-chord (vs
// GeographicLib, Karney's published convergence series and the curvature formula), geodesic azimuths
// (Karney 2013 worked examples), the chain, baseline calibration, and the scenario's EOP keys.
#include <gtest/gtest.h>

#include <GeographicLib/Geodesic.hpp>
#include <GeographicLib/TransverseMercator.hpp>
#include <array>
#include <cmath>
#include <functional>
#include <string>
#include <vector>
#include <cstdio>
#include <fstream>

#include "meridian/geodesy/calibration.hpp"
#include "meridian/geodesy/eop.hpp"
#include "meridian/estimate/estimate.hpp"
#include "meridian/core/frames.hpp"
#include "meridian/geodesy/reduction.hpp"
#include "meridian/model/scenario.hpp"
#include "meridian/core/units.hpp"
#include "error_of.hpp"
#include "meridian/core/error.hpp"
#include "meridian/geodesy/grid.hpp"
#include "meridian/report/geodesy_report.hpp"

namespace meridian {
namespace {

namespace u = units;

// ---- polar motion ----------------------------------------------------------------------------------

TEST(PolarMotion, FormulaAgreesWithEraPom00AroundTheGlobe) {
  // The first-order formulas drop O(alpha^2 tan^2 P) terms: alpha = 0.6" = 2.9e-6 rad gives
  // alpha^2 (1 + tan^2 70 deg) = 7e-11 rad = 1.4e-5" at worst at 70 deg; the requirement is < 1e-5"
  // at sites around the globe, which holds up to |P| = 60 deg (1.8e-6"). Measured max is printed.
  const std::array<PolarMotion, 4> pms{{{0.25 * u::arcsec, 0.45 * u::arcsec},
                                        {-0.3 * u::arcsec, 0.1 * u::arcsec},
                                        {0.05 * u::arcsec, -0.02 * u::arcsec},
                                        {0.0766 * u::arcsec, 0.2823 * u::arcsec}}};
  double worst_a = 0, worst_p = 0, worst_l = 0;
  for (const PolarMotion& pm : pms)
    for (double lat = -60; lat <= 60; lat += 15)
      for (double lon = -180; lon < 180; lon += 30)
        for (double az : {0.0, 37.0, 90.0, 179.0, 251.0, 333.0}) {
          const AstronomicFix o{az * u::deg, lat * u::deg, lon * u::deg};
          const AstronomicFix f = reduce_to_ctp(o, pm);
          const AstronomicFix e = reduce_to_ctp_exact(o, pm);
          worst_a = std::max(worst_a, std::abs(f.azimuth_rad - e.azimuth_rad) / u::arcsec);
          worst_p = std::max(worst_p, std::abs(f.latitude_rad - e.latitude_rad) / u::arcsec);
          worst_l = std::max(worst_l, std::abs(f.longitude_rad - e.longitude_rad) * std::cos(lat * u::deg) / u::arcsec);
        }
  EXPECT_LT(worst_a, 1e-5);
  EXPECT_LT(worst_p, 1e-5);
  EXPECT_LT(worst_l, 1e-5);
  RecordProperty("max_azimuth_difference_arcsec", std::to_string(worst_a));
}

TEST(PolarMotion, ExactReductionIsNotTrivial) {
  // Guard against a vacuous comparison: the exact correction itself is of order alpha sec P.
  const PolarMotion pm{0.3 * u::arcsec, 0.4 * u::arcsec};
  const AstronomicFix o{10 * u::deg, 45 * u::deg, 0.0};
  const AstronomicFix e = reduce_to_ctp_exact(o, pm);
  // At L = 0: A_CTP - A_obs = -y_p sec P = -0.4 sqrt(2)"; P_CTP - P_obs = -x_p.
  EXPECT_NEAR((e.azimuth_rad - o.azimuth_rad) / u::arcsec, -0.4 * std::sqrt(2.0), 1e-6);
  EXPECT_NEAR((e.latitude_rad - o.latitude_rad) / u::arcsec, -0.3, 1e-6);
}

TEST(PolarMotion, MaximumAt45DegreesIsAlphaSqrt2) {
  // Rhoades (1972) e4(max) = alpha sec L = alpha sqrt(2) at 45 deg (docs/theory.md), with
  // alpha = |(x_p, y_p)|. Scan longitude in 0.05 deg steps with the exact ERFA computation; the
  // sampled maximum misses the true one by at most alpha sqrt2 (1 - cos 0.025 deg) = 9e-8 alpha.
  const PolarMotion pm{0.12 * u::arcsec, 0.35 * u::arcsec};
  const double alpha = std::hypot(0.12, 0.35);
  double worst = 0.0;
  for (double lon = -180; lon < 180; lon += 0.05) {
    const AstronomicFix o{0.0, 45 * u::deg, lon * u::deg};
    worst = std::max(worst, std::abs(reduce_to_ctp_exact(o, pm).azimuth_rad - o.azimuth_rad) / u::arcsec);
  }
  EXPECT_NEAR(worst, alpha * std::sqrt(2.0), 1e-5);
}

// ---- Laplace equation -----------------------------------------------------------------------------

// Exact: build both local frames in the Earth frame (geodetic from phi, lambda; astronomic from
// P = phi + xi, L = lambda + eta sec phi), a sight at astronomic azimuth A and zenith distance z, and
// read its azimuth in the geodetic frame. Independent of the formula under test.
double exact_geodetic_azimuth(double A, double z, double phi, double lambda, const DeflectionOfVertical& d) {
  const double P = phi + d.xi_rad, L = lambda + d.eta_rad / std::cos(phi);
  const Mat3 a_R_e = n_R_e(P, L), g_R_e = n_R_e(phi, lambda);
  const Vec3 sight_a(std::sin(z) * std::cos(A), std::sin(z) * std::sin(A), -std::cos(z));  // NED
  const Vec3 sight_g = g_R_e * a_R_e.transpose() * sight_a;
  return std::atan2(sight_g.y(), sight_g.x());
}

TEST(Laplace, AgreesWithTheExactFrameRotation) {
  // Neglected terms are O(theta^2 (tan^2 phi + cot^2 z)), theta = |deflection| (deflection.hpp):
  // for theta <= 25" (1.2e-4 rad), |phi| <= 60 deg, z >= 60 deg that is <= 1.5e-8 (3 + 1/3) rad
  // = 1e-2"; assert 5 theta^2 (1 + tan^2 phi + cot^2 z) per case.
  for (double phi : {-60.0, -20.0, 0.0, 35.0, 60.0})
    for (double z : {60.0, 85.0, 90.0, 100.0})
      for (double A : {0.0, 45.0, 123.0, 270.0})
        for (auto [xi, eta] : std::array<std::array<double, 2>, 3>{{{5.0, -8.0}, {-20.0, 15.0}, {0.0, 3.0}}}) {
          const DeflectionOfVertical d{xi * u::arcsec, eta * u::arcsec};
          const double f = geodetic_azimuth(A * u::deg, phi * u::deg, d, z * u::deg);
          const double e = exact_geodetic_azimuth(A * u::deg, z * u::deg, phi * u::deg, 0.3, d);
          const double th = std::hypot(xi, eta) * u::arcsec;
          const double tol =
              5 * th * th * (1 + std::pow(std::tan(phi * u::deg), 2) + std::pow(1 / std::tan(z * u::deg), 2));
          EXPECT_NEAR(std::remainder(f - e, 2 * u::pi), 0.0, tol)
              << phi << " " << z << " " << A << " " << xi << " " << eta;
          // and the correction is really there (not a trivial pass): |alpha - A| ~ theta
          if (eta != 0 && phi != 0) {
            EXPECT_GT(std::abs(std::remainder(e - A * u::deg, 2 * u::pi)), 0.1 * tol);
          }
        }
}

TEST(Laplace, HorizontalSightAndInverse) {
  // z = 90 deg: alpha = A - eta tan phi exactly to first order; e.g. eta = -5", phi = 45 deg -> +5".
  const DeflectionOfVertical d{3 * u::arcsec, -5 * u::arcsec};
  EXPECT_NEAR((geodetic_azimuth(0.5, 45 * u::deg, d, u::pi / 2) - 0.5) / u::arcsec, 5.0, 1e-9);
  const double alpha = geodetic_azimuth(1.1, 40 * u::deg, d, 80 * u::deg);
  EXPECT_NEAR(astronomic_azimuth(alpha, 40 * u::deg, d, 80 * u::deg), 1.1, 1e-9);  // inverse to O(theta^2)
  double phi = 0, lambda = 0;
  geodetic_from_astronomic(45 * u::deg, -71 * u::deg, d, phi, lambda);
  EXPECT_NEAR((45 * u::deg - phi) / u::arcsec, 3.0, 1e-9);                       // xi = P - phi
  EXPECT_NEAR((-71 * u::deg - lambda) * std::cos(phi) / u::arcsec, -5.0, 1e-9);  // eta = (L - lambda) cos phi
}

TEST(E5, MatchesTheFourPositionEstimatorFedTheGeodeticLatitude) {
  // For a level platform W = -W_z cos P sin(eps_D) exactly (estimate.hpp). Feeding the geodetic
  // latitude phi = P - xi gives eps_hat = asin(sin eps cos P / cos phi); e5 = eps tan P (phi - P) is
  // its first-order part; cos P / cos(P + delta) = 1 + tan P delta + (1/2 + tan^2 P) delta^2 + ..., so
  // the rest is eps (1/2 + tan^2 P) delta^2 (+ O(eps^3 delta)): bound 2 |eps| delta^2 (1 + tan^2 P).
  const double W_z = u::earth_rate;
  for (double P : {20.0, 45.0, 70.0})
    for (double eps_arcsec : {30.0, -600.0})
      for (double xi : {10.0, -25.0}) {
        const double eps = eps_arcsec * u::arcsec, lat = P * u::deg, phi = lat - xi * u::arcsec;
        const double W = -W_z * std::cos(lat) * std::sin(eps);
        const std::vector<double> rates{W, -W, W, -W};  // W = (W1 - W2 + W3 - W4)/4
        const FourPositionEstimate est = estimate_four_position(rates, phi, W_z);
        const double e5 = e5_latitude_error(eps, lat, phi - lat);
        const double delta = xi * u::arcsec, tol = 2 * std::abs(eps) * delta * delta * (1 + std::pow(std::tan(lat), 2));
        EXPECT_NEAR((est.azimuth_exact_rad - eps) / u::arcsec, e5 / u::arcsec, tol / u::arcsec + 1e-9);
        EXPECT_GT(std::abs(e5), 100 * tol);  // the effect itself is far above the bound
        EXPECT_NEAR(e5 / u::arcsec, -eps_arcsec * std::tan(lat) * xi * u::arcsec, 1e-12);
      }
}

// ---- grid ------------------------------------------------------------------------------------------

TEST(Grid, ConvergenceAgainstKarneySeriesAndFirstOrder) {
  // Karney (2008, PROJ mailing list "Transverse Mercator algorithm"): gamma = atan2(sin phi sin l
  // carg, cos l), carg accurate to O(e'^4); its remainder O(e'^6) ~ 1e-7 relative: < 1e-9 deg here.
  // First order: gamma = l sin phi with a remainder O(l^3): |l|^3 bound.
  const double f = GeographicLib::Constants::WGS84_f(), e2 = f * (2 - f), ep2 = e2 / (1 - e2);
  for (double phi = -80; phi <= 84; phi += 8)
    for (double dl = -3.0; dl <= 3.0; dl += 0.75) {
      const double lon0 = -75.0, lon = lon0 + dl;
      GridProjection tm{GridProjection::Kind::TransverseMercator, lon0 * u::deg, 0.9996, -1};
      const GridPoint p = project_to_grid(tm, phi * u::deg, lon * u::deg);
      const double pr = phi * u::deg, l = dl * u::deg, c = std::cos(pr), s = std::sin(l), c2 = c * c, s2 = s * s,
                   d = 1 - s2 * c2;
      const double carg =
          1 + c2 * c2 * s2 / d * ep2 * (1 + c2 / (3 * d * d) * (2 - s2 * (c2 * ((4 * c2 - 1) * s2 - 9) + 8)) * ep2);
      EXPECT_NEAR(p.convergence_rad / u::deg, std::atan2(std::sin(pr) * s * carg, std::cos(l)) / u::deg, 1e-9);
      EXPECT_NEAR(p.convergence_rad, l * std::sin(pr), std::pow(std::abs(l), 3) + 1e-15);
    }
}

TEST(Grid, UtmZoneFalseOriginAndGridAzimuth) {
  const GridProjection utm;  // standard zone
  const GridPoint p = project_to_grid(utm, 45 * u::deg, -71 * u::deg);
  EXPECT_EQ(p.zone, 19);  // zone = floor((lon + 180)/6) + 1 = 19, central meridian -69 deg
  EXPECT_EQ(p.label, "UTM 19N");
  double x, y, g, k;
  GeographicLib::TransverseMercator::UTM().Forward(-69.0, 45.0, -71.0, x, y, g, k);
  EXPECT_NEAR(p.easting_m, x + 500000.0, 1e-6);
  EXPECT_NEAR(p.northing_m, y, 1e-6);
  EXPECT_LT(p.convergence_rad, 0.0);  // west of the central meridian in the north: grid north is west of true north
  EXPECT_NEAR(grid_azimuth(30 * u::deg, p), 30 * u::deg - p.convergence_rad, 1e-15);
  const GridPoint s = project_to_grid(utm, -33.9 * u::deg, 18.4 * u::deg);  // Cape Town: 34S
  EXPECT_EQ(s.label, "UTM 34S");
  EXPECT_GT(s.northing_m, 6e6);  // false northing 10 000 km in the south
  EXPECT_THROW(project_to_grid(utm, 85 * u::deg, 0.0), Error);
}

TEST(Grid, ArcToChordAgainstTheCurvatureFormula) {
  // t - T = -(N2 - N1)(2 E1 + E2) / (6 k0^2 R^2) (grid.hpp); neglected: O((E/R)^2) relative and terms
  // in (E2 - E1): assert 2% + 0.002" for 10..20 km lines 50..250 km from the central meridian.
  const GeographicLib::Geodesic& geod = GeographicLib::Geodesic::WGS84();
  const double a = GeographicLib::Constants::WGS84_a(), f = GeographicLib::Constants::WGS84_f(), e2 = f * (2 - f);
  const GridProjection tm{GridProjection::Kind::TransverseMercator, 0.0, 0.9996, -1};
  for (double lat1 : {10.0, 45.0, 60.0})
    for (double lon1 : {-2.0, 0.7, 2.5})
      for (double az : {0.0, 30.0, 150.0, 200.0})
        for (double dist : {10e3, 20e3}) {
          double lat2, lon2;
          geod.Direct(lat1, lon1, az, dist, lat2, lon2);
          const double exact = arc_to_chord(tm, lat1 * u::deg, lon1 * u::deg, lat2 * u::deg, lon2 * u::deg);
          const GridPoint p1 = project_to_grid(tm, lat1 * u::deg, lon1 * u::deg),
                          p2 = project_to_grid(tm, lat2 * u::deg, lon2 * u::deg);
          const double sm = std::sin(0.5 * (lat1 + lat2) * u::deg), w = 1 - e2 * sm * sm;
          const double R2 = a * a * (1 - e2) / (w * w);  // rho nu
          const double approx =
              -(p2.northing_m - p1.northing_m) * (2 * p1.easting_m + p2.easting_m) / (6 * 0.9996 * 0.9996 * R2);
          EXPECT_NEAR(exact / u::arcsec, approx / u::arcsec, 0.02 * std::abs(approx / u::arcsec) + 0.002)
              << lat1 << " " << lon1 << " " << az << " " << dist;
        }
}

// ---- geodesic (baseline) ----------------------------------------------------------------------------

TEST(Calibration, GeodesicAzimuthMatchesKarney2013WorkedExample) {
  // Karney, "Algorithms for geodesics", J. Geodesy 87 (2013): inverse example on WGS84, phi1 = -30,
  // phi2 = 29.9, lambda12 = 179.8 deg -> alpha1 = 161.890524736 deg, s12 = 19 989 832.827 m.
  CalibrationInput in;
  in.source = "karney";
  in.from_lat_rad = -30 * u::deg;
  in.to_lat_rad = 29.9 * u::deg;
  in.to_lon_rad = 179.8 * u::deg;
  in.azimuth_gyro_rad = {161.890524736 * u::deg, 161.890524736 * u::deg + 2 * u::arcsec};
  const CalibrationResult r = calibrate_baseline(in);
  EXPECT_NEAR(r.geodesic_azimuth_rad / u::deg, 161.890524736, 1e-9);
  EXPECT_NEAR(r.distance_m, 19989832.827, 2e-3);
  EXPECT_NEAR(r.constant_rad / u::arcsec, 1.0, 1e-5);  // 1e-9 deg of the published digits = 3.6e-6"
}

TEST(Calibration, MeanScatterWeightsAndChiSquare) {
  // Short baseline; gyro azimuths = A_ref + E + r_i with E = 12.3" and residuals r = (1, -1, 2, -2, 0)":
  // mean E, s = sqrt(10/4) = 1.58114", standard error s/sqrt5. Weighted with sigma = (1, 1, 2, 2, 1)":
  // w = (1, 1, 1/4, 1/4, 1), sum w = 3.5, sum w r = 1 - 1 + 0.5 - 0.5 + 0 = 0 -> E_w = E; internal
  // 1/sqrt(3.5); chi2 = 1 + 1 + 1 + 1 + 0 = 4 with 4 dof; external = internal sqrt(4/4).
  CalibrationInput in;
  in.source = "synthetic";
  in.from_lat_rad = 45 * u::deg;
  in.from_lon_rad = -71 * u::deg;
  in.to_lat_rad = 45.01 * u::deg;
  in.to_lon_rad = -70.99 * u::deg;
  in.deflection = DeflectionOfVertical{3 * u::arcsec, -5 * u::arcsec};
  in.polar_motion = {0.1 * u::arcsec, 0.3 * u::arcsec};
  in.polar_motion_source = "fixed";
  in.zenith_rad = 89 * u::deg;
  const CalibrationResult ref = calibrate_baseline([&] {
    auto c = in;
    c.azimuth_gyro_rad = {0, 1e-9};  // two that agree exactly state no sigma: only the reference is used
    return c;
  }());
  const double E = 12.3 * u::arcsec;
  for (double r : {1.0, -1.0, 2.0, -2.0, 0.0})
    in.azimuth_gyro_rad.push_back(ref.reference_azimuth_rad + E + r * u::arcsec);
  in.sigma_rad = {1 * u::arcsec, 1 * u::arcsec, 2 * u::arcsec, 2 * u::arcsec, 1 * u::arcsec};
  const CalibrationResult c = calibrate_baseline(in);
  EXPECT_NEAR(c.constant_rad / u::arcsec, 12.3, 1e-9);
  EXPECT_NEAR(c.std_dev_rad / u::arcsec, std::sqrt(2.5), 1e-9);
  EXPECT_NEAR(c.std_error_rad / u::arcsec, std::sqrt(2.5 / 5), 1e-9);
  EXPECT_TRUE(c.weighted);
  EXPECT_NEAR(c.weighted_constant_rad / u::arcsec, 12.3, 1e-9);
  EXPECT_NEAR(c.weighted_internal_error_rad / u::arcsec, 1 / std::sqrt(3.5), 1e-9);
  EXPECT_NEAR(c.chi2, 4.0, 1e-6);
  EXPECT_EQ(c.dof, 4);
  EXPECT_NEAR(c.weighted_external_error_rad / u::arcsec, 1 / std::sqrt(3.5), 1e-6);
  // The reference is the geodesic azimuth taken to the instantaneous astronomic frame: reducing it
  // back through the chain (polar motion, Laplace) returns the geodesic azimuth to O(theta^2).
  ReductionInputs back;
  back.azimuth_rad = c.reference_azimuth_rad;
  back.latitude_rad = in.from_lat_rad + in.deflection->xi_rad;
  back.longitude_rad = in.from_lon_rad + in.deflection->eta_rad / std::cos(in.from_lat_rad);
  back.polar_motion = in.polar_motion;
  back.deflection = in.deflection;
  back.zenith_rad = in.zenith_rad;
  const AzimuthReductions red = reduce_azimuth(back);
  EXPECT_NEAR((red.geodetic->azimuth_rad - c.geodesic_azimuth_rad) / u::arcsec, 0.0, 1e-3);
  EXPECT_NEAR((c.reference_azimuth_rad - c.geodesic_azimuth_rad) / u::arcsec,
              -red.geodetic->laplace_correction_rad / u::arcsec - red.polar_motion_correction_rad / u::arcsec, 1e-3);
}

TEST(Calibration, FileFormatAndErrors) {
  const char* good = R"(
[baseline]
from_latitude_deg = 45.0
from_longitude_deg = -71.0
to_latitude_deg = 45.01
to_longitude_deg = -70.99
[reduction]
xi_arcsec = 0.0
eta_arcsec = 0.0
epoch_utc = "2020-01-01T00:00:00Z"
eop_file = "builtin"
[[observation]]
azimuth_deg = 35.3
sigma_arcsec = 2.0
[[observation]]
azimuth_deg = 35.3001
sigma_arcsec = 2.0
)";
  const CalibrationInput in = parse_calibration(good, "cal.toml");
  EXPECT_EQ(in.azimuth_gyro_rad.size(), 2u);
  EXPECT_NEAR(in.polar_motion.xp_rad / u::arcsec, 0.076577, 1e-12);  // finals 2020-01-01 row
  EXPECT_EQ(in.line[1], 15);
  auto message = [](const std::string& text) {
    try {
      parse_calibration(text, "cal.toml");
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  std::string typo = good;
  typo.replace(typo.find("azimuth_deg = 35.3\n"), 11, "azimuth_dgg");
  EXPECT_NE(message(typo).find("cal.toml:12: key 'observation[0].azimuth_deg'"), std::string::npos) << message(typo);
  std::string half_sigma = good;
  half_sigma.erase(half_sigma.rfind("sigma_arcsec = 2.0"), 18);
  EXPECT_NE(message(half_sigma).find("every observation"), std::string::npos) << message(half_sigma);
  std::string late = good;
  late.replace(late.find("2020-01-01T00:00:00Z"), 20, "2031-01-01T00:00:00Z");
  EXPECT_NE(message(late).find("outside"), std::string::npos) << message(late);
  EXPECT_NE(message(late).find("cal.toml:11"), std::string::npos) << message(late);
}

// ---- the chain -------------------------------------------------------------------------------------

TEST(ReduceAzimuth, ChainsTheStagesAndNeedsDeflectionForGrid) {
  ReductionInputs in;
  in.azimuth_rad = 30 * u::deg;
  in.latitude_rad = 45 * u::deg;
  in.longitude_rad = -71 * u::deg;
  in.polar_motion = {0.1 * u::arcsec, 0.3 * u::arcsec};
  AzimuthReductions r = reduce_azimuth(in);
  // docs/theory.md: A_CTP = A_obs - (x_p sin L + y_p cos L) sec P
  const double corr = (0.1 * std::sin(-71 * u::deg) + 0.3 * std::cos(-71 * u::deg)) / std::cos(45 * u::deg);
  EXPECT_NEAR((r.ctp.azimuth_rad - in.azimuth_rad) / u::arcsec, -corr, 1e-9);  // rounding of 30 deg in rad: ~2e-11"
  EXPECT_FALSE(r.geodetic.has_value());
  in.grid = GridProjection{};
  EXPECT_THROW(reduce_azimuth(in), Error);
  in.deflection = DeflectionOfVertical{3 * u::arcsec, -5 * u::arcsec};
  r = reduce_azimuth(in);
  ASSERT_TRUE(r.geodetic && r.grid);
  EXPECT_NEAR(r.grid->azimuth_rad, r.geodetic->azimuth_rad - r.grid->point.convergence_rad, 1e-15);
  EXPECT_NEAR(r.geodetic->latitude_rad, r.ctp.latitude_rad - 3 * u::arcsec, 1e-15);
}

// ---- scenario [earth] epoch_utc + eop_file ----------------------------------------------------------

std::string scenario_with_earth(const std::string& earth) {
  return "[site]\nlatitude_deg = 45.0\nlongitude_deg = -71.0\n[earth]\n" + earth +
         "[schedule]\npositions = \"four-position\"\ndwell_s = 10.0\nsample_rate_hz = 1.0\n";
}

TEST(ScenarioEop, BuiltinAndRelativePaths) {
  const Scenario a =
      parse_scenario(scenario_with_earth("epoch_utc = \"2020-01-01T00:00:00Z\"\neop_file = \"builtin\"\n"), "s.toml");
  EXPECT_NEAR(a.earth.xp_rad / u::arcsec, 0.076577, 1e-12);
  EXPECT_NEAR(a.earth.yp_rad / u::arcsec, 0.282336, 1e-12);
  EXPECT_EQ(a.earth_orientation.eop_kind, "finals2000A");
  EXPECT_FALSE(a.earth_orientation.predicted);
  // relative to the scenario file's folder: data/x.toml names eop/eopc04_IAU2000.2019-2022
  const Scenario b =
      parse_scenario(scenario_with_earth("epoch_utc = \"2020-01-01\"\neop_file = \"eop/eopc04_IAU2000.2019-2022\"\n"),
                     std::string(MERIDIAN_SOURCE_DATA_DIR) + "/x.toml");
  EXPECT_NEAR(b.earth.xp_rad / u::arcsec, 0.076609, 1e-12);
  EXPECT_EQ(b.earth_orientation.eop_kind, "c04_14");
}

TEST(ScenarioEop, ConflictsAndBadValuesNameKeyAndLine) {
  auto message = [](const std::string& earth) {
    try {
      parse_scenario(scenario_with_earth(earth), "s.toml");
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  const std::string both = message("polar_motion_x_arcsec = 0.1\nepoch_utc = \"2020-01-01\"\neop_file = \"builtin\"\n");
  EXPECT_NE(both.find("s.toml:6"), std::string::npos) << both;
  EXPECT_NE(both.find("earth.epoch_utc"), std::string::npos) << both;
  EXPECT_NE(message("epoch_utc = \"2020-01-01\"\n").find("go together"), std::string::npos);
  const std::string late = message("epoch_utc = \"2040-01-01\"\neop_file = \"builtin\"\n");
  EXPECT_NE(late.find("earth.eop_file"), std::string::npos) << late;
  EXPECT_NE(late.find("outside"), std::string::npos) << late;
  EXPECT_NE(message("epoch_utc = \"2020-02-30\"\neop_file = \"builtin\"\n").find("s.toml:5"), std::string::npos);
}

}  // namespace
}  // namespace meridian

namespace meridian {
namespace {
constexpr auto grid_error = &test::error_of;
}  // namespace

// A projection far from the point gives a convergence that means nothing there.
TEST(Grid, RefusedBeyondTheProjectionsUsefulWidth) {
  namespace u = units;
  GridProjection utm;
  utm.utm_zone = 3;  // central meridian -165 deg; a point at 80 deg E is 115 deg away
  EXPECT_NE(grid_error([&] { project_to_grid(utm, 10 * u::deg, 80 * u::deg); }).find("central meridian -165"),
            std::string::npos);
  utm.utm_zone = 41;  // 63 deg: 17 deg away, ~1860 km at 10 N
  EXPECT_NE(grid_error([&] { project_to_grid(utm, 10 * u::deg, 80 * u::deg); }).find("utm_zone: the point"),
            std::string::npos);
  // The neighbouring zone's edge is still that zone's grid: 1.5 deg past the zone at 45 N is ~354 km out.
  utm.utm_zone = 19;  // -69 deg
  EXPECT_EQ(grid_error([&] { project_to_grid(utm, 45 * u::deg, -73.5 * u::deg); }), "(no error)");
  // 7.5 deg at the equator is ~835 km from the central meridian: beyond 500 km.
  EXPECT_NE(grid_error([&] { project_to_grid(utm, 0.0, -76.5 * u::deg); }).find("500 km"), std::string::npos);
  GridProjection tm{GridProjection::Kind::TransverseMercator, 89.5 * u::deg, 0.9996, -1};
  EXPECT_NE(grid_error([&] { project_to_grid(tm, 10 * u::deg, 0.0); }).find("more than 35 deg"), std::string::npos);
  tm.lon0_rad = 0;
  tm.k0 = 1.3;
  EXPECT_NE(grid_error([&] { project_to_grid(tm, 10 * u::deg, 0.0); }).find("tm_k0"), std::string::npos);
}

// No azimuth from a pole; no sigma from a scatter of exactly 0.
TEST(Calibration, RefusesAPoleAndAScatterOfZero) {
  namespace u = units;
  CalibrationInput in;
  in.source = "c.toml";
  in.from_lat_rad = 90 * u::deg;  // before: -520690.944" +- 0.237"
  in.to_lat_rad = 89.9 * u::deg;
  in.polar_motion = {0.1 * u::arcsec, 0.3 * u::arcsec};
  in.azimuth_gyro_rad = {0.1, 0.1001};
  EXPECT_NE(grid_error([&] { calibrate_baseline(in); }).find("baseline.from_latitude_deg"), std::string::npos);
  in.from_lat_rad = 45 * u::deg;
  in.to_lat_rad = 45.01 * u::deg;
  in.azimuth_gyro_rad = {0.1, 0.1};  // before: sigma 0
  EXPECT_NE(grid_error([&] { calibrate_baseline(in); }).find("agree exactly"), std::string::npos);
  in.sigma_rad = {1 * u::arcsec, 1 * u::arcsec};  // their own sigmas state one: 1/sqrt(2) arcsec
  EXPECT_NEAR(calibrate_baseline(in).sigma_rad, u::arcsec / std::sqrt(2.0), 1e-15);
}

// Points on UTM's latitude limits are valid, and their sigmas too (the finite-difference
// step of the convergence partials stays off the band's edge).
TEST(Grid, SigmasAtTheUtmLatitudeLimits) {
  namespace u = units;
  for (double lat : {84.0, 83.99995, -80.0}) {
    ReductionInputs in;
    in.azimuth_rad = 30 * u::deg;
    in.latitude_rad = lat * u::deg;
    in.longitude_rad = 10 * u::deg;
    in.deflection = DeflectionOfVertical{0.0, 0.0};
    in.grid = GridProjection{};
    ReductionSigmas s;
    s.latitude_rad = 1 * u::arcsec;
    s.longitude_rad = 1 * u::arcsec;
    s.azimuth_rad = 1 * u::arcsec;
    ReductionUncertainty r;
    EXPECT_EQ(grid_error([&] { r = propagate_reduction_uncertainty(in, s); }), "(no error)") << lat;
    // d gamma / d lambda ~ sin(phi) (first order), so the grid sigma is ~ sqrt(1 + sin^2 phi) arcsec (+ the
    // azimuth's 1"): between 1 and 2 arcsec.
    EXPECT_GT(r.grid_sigma_rad, 1.0 * u::arcsec);
    EXPECT_LT(r.grid_sigma_rad, 2.0 * u::arcsec);
  }
}
// calibrate_file (geodesy/calibration.hpp), `meridian calibrate`'s one call: the file's constant,
// and the written calibration reads back with it.
TEST(Calibration, CalibrateFileWritesWhatItEstimated) {
  const std::string dir = ::testing::TempDir();
  const std::string in = dir + "/meridian_cal_in.toml", out = dir + "/meridian_cal_out.toml";
  {
    std::ofstream f(in);
    f << "[baseline]\nfrom_latitude_deg = 45.0\nfrom_longitude_deg = -71.0\nto_latitude_deg = 45.01\n"
         "to_longitude_deg = -70.99\n[reduction]\nxi_arcsec = 3.0\neta_arcsec = -5.0\n"
         "polar_motion_x_arcsec = 0.1\npolar_motion_y_arcsec = 0.3\n"
         "[[observation]]\nazimuth_deg = 35.3536\n[[observation]]\nazimuth_deg = 35.3538\n";
  }
  const CalibrationOutcome c = calibrate_file(in, out);
  const CalibrationResult ref = calibrate_baseline(load_calibration(in));
  EXPECT_EQ(c.result.constant_rad, ref.constant_rad);
  EXPECT_EQ(c.result.sigma_rad, ref.sigma_rad);
  const InstrumentCalibration back = load_instrument_calibration(out);
  EXPECT_NEAR(back.constant_rad, ref.headline_constant_rad,
              1e-12 * u::arcsec + 1e-14 * std::abs(ref.headline_constant_rad));
  EXPECT_EQ(back.observations, 2);
  // What `calibrate` prints of it: the JSON object on a line, or the table naming the file written.
  EXPECT_EQ(calibration_output(c, in, out, true), calibration_json(in, c.result) + "\n");
  EXPECT_EQ(calibration_output(c, in, out, false), calibration_table(c.input, c.result, out));
  EXPECT_NE(calibration_output(c, in, out, false).find(out), std::string::npos);
  std::remove(in.c_str());
  std::remove(out.c_str());
}

}  // namespace meridian
