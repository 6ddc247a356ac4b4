#pragma once
/// \file earth.hpp
/// The Earth's rotation vector and gravity at a site.
///
/// Polar motion convention (IERS Conventions 2010, ch. 5): x_p is the pole offset toward Greenwich,
/// y_p toward 90 deg W. The instantaneous rotation axis, as a unit vector in e, is
/// (sin x_p, -sin y_p cos x_p, cos x_p cos y_p): the third row of W = R1(y_p) R2(x_p) transposed,
/// i.e. W * e3 with ERFA's eraPom00 at s' = 0. To first order W_x/W_z = x_p, W_y/W_z = -y_p.

#include "meridian/core/frames.hpp"
#include "meridian/core/units.hpp"

namespace meridian::inline model {

/// Earth rotation: magnitude and polar motion (rad).
struct EarthRotation {
  double rate_rad_s;    ///< |w_ie|, rad/s
  double xp_rad = 0.0;  ///< polar motion x_p, rad
  double yp_rad = 0.0;  ///< polar motion y_p, rad
};

/// w_ie in e (rad/s), exact for the given x_p, y_p.
Vec3 w_ie_e(const EarthRotation& earth);

/// w_ie in n (NED at astronomic latitude lat, east longitude lon; rad): n_R_e * w_ie_e. Exact.
/// With x_p = y_p = 0 this is (Omega cos lat, 0, -Omega sin lat).
Vec3 w_ie_n(double lat, double lon, const EarthRotation& earth);

/// WGS84 normal gravity magnitude (m/s^2) on or above the ellipsoid at geodetic latitude lat (rad)
/// and height h (m); GeographicLib::NormalGravity (Somigliana, with the height expansion).
double normal_gravity(double lat, double height_m);

}  // namespace meridian::inline model
