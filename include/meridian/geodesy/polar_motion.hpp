#pragma once
/// \file polar_motion.hpp
/// Reduction of astronomic azimuth, latitude and longitude from the instantaneous rotation pole (which a
/// gyro and the stars sense) to the conventional terrestrial pole (CTP, the ITRS z axis).
///
/// Conventions (IERS Conventions 2010, ch. 5; docs/theory.md): x_p toward Greenwich, y_p toward 90 deg W;
/// longitude east-positive; azimuth clockwise from north. First order in (x_p, y_p):
///   A_CTP = A_obs - (x_p sin L + y_p cos L) sec P         (the gyro's e4 with the opposite sign)
///   P_CTP = P_obs - (x_p cos L - y_p sin L)
///   L_CTP = L_obs - (x_p sin L + y_p cos L) tan P
/// (P, L: astronomic latitude and longitude.) The azimuth correction's maximum over longitude is
/// alpha sec P with alpha = sqrt(x_p^2 + y_p^2): alpha sqrt(2) at 45 deg (Rhoades 1972, e4(max)).
///
/// Exact form: the observed quantities are coordinates in the frame whose z axis is the instantaneous
/// pole (the CIP, "TIRS"); V(ITRS) = W V(TIRS) with W = eraPom00(x_p, y_p, s'). The plumb line and the
/// sighted horizontal direction are built in TIRS, rotated to ITRS, and the latitude, longitude and
/// azimuth read off again. The first-order formulas agree with it to O(alpha^2 (1 + tan^2 P)): below
/// 1e-5" (measured max 2e-6") for |x_p|, |y_p| <= 0.5" and |P| <= 60 deg (tests/test_reduction.cpp),
/// ~1.4e-5" at 70 deg. s' (TIO locator, ~47 uas per
/// century, IERS 2010 eq. 5.13) only shifts the longitude origin and is 0 unless given.
///
/// References: IERS Conventions (2010) eq. 5.3 and 5.13; ERFA eraPom00; Mueller, Spherical and
/// Practical Astronomy as Applied to Geodesy (1969), ch. 5 (reduction to the CTP).

namespace meridian::inline geodesy {

struct PolarMotion {
  double xp_rad = 0.0;  ///< x_p, rad (toward Greenwich)
  double yp_rad = 0.0;  ///< y_p, rad (toward 90 deg W)
};

/// Astronomic azimuth, latitude, longitude (rad) referred to one pole.
struct AstronomicFix {
  double azimuth_rad = 0.0;  ///< of a horizontal direction, clockwise from north
  double latitude_rad = 0.0;
  double longitude_rad = 0.0;  ///< east-positive
};

/// The first-order reduction (formulas above) of an observed fix to the CTP.
AstronomicFix reduce_to_ctp(const AstronomicFix& observed, const PolarMotion& pm);
/// The exact reduction through ERFA's polar-motion matrix (eraPom00); s' in rad.
AstronomicFix reduce_to_ctp_exact(const AstronomicFix& observed, const PolarMotion& pm, double sprime_rad = 0.0);
/// (x_p sin L + y_p cos L) sec P: what is subtracted from an observed azimuth (rad).
double polar_motion_azimuth_correction(double latitude_rad, double longitude_rad, const PolarMotion& pm);

}  // namespace meridian::inline geodesy
