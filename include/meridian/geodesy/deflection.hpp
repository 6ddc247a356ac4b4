#pragma once
/// \file deflection.hpp
/// Astronomic -> geodetic: the deflection of the vertical, the Laplace equation for azimuth, and the
/// gyrocompass error e5 from feeding the estimator a latitude other than the astronomic one.
///
/// Conventions (Torge & Mueller, Geodesy, 4th ed. 2012, sec. 2.7 / 6.1; Vanicek & Krakiwsky, Geodesy:
/// the Concepts, 2nd ed. 1986, sec. 16.2): astronomic (P, L, A) refer to the plumb line and the
/// conventional pole; geodetic (phi, lambda, alpha) to the ellipsoid normal. The deflection components
///   xi  = P - phi                    (north-south, positive when the plumb line's zenith is north)
///   eta = (L - lambda) cos phi       (east-west, positive east)
/// Laplace equation for a sight at zenith distance z (z = 90 deg for a horizontal sight):
///   alpha = A - eta tan phi - (xi sin A - eta cos A) cot z
/// Its first term is the rotation of the meridian plane about the vertical; the second, the tilt of the
/// horizon under an inclined sight. Accuracy: first order in the deflection; the neglected terms are
/// of order theta^2 (1 + tan^2 phi + cot^2 z) with theta = |deflection|: at most ~0.01" for theta = 20",
/// |phi| <= 60 deg and z >= 45 deg. The exact rotation between the two local
/// frames is in tests/test_reduction.cpp.
///
/// e5 (docs/theory.md): the four-position estimate scales as sec(latitude used), so feeding latitude
/// P + delta instead of the astronomic P makes eps_D_hat = eps_D (1 + tan P delta), an error
///   e5 = eps_D tan P delta;  with the geodetic latitude, delta = phi - P = -xi.

namespace meridian::inline geodesy {

struct DeflectionOfVertical {
  double xi_rad = 0.0;   ///< xi = P - phi, rad
  double eta_rad = 0.0;  ///< eta = (L - lambda) cos phi, rad
};

/// Geodetic latitude and longitude (rad) from astronomic ones (CTP) and the deflection:
/// phi = P - xi, lambda = L - eta sec phi.
void geodetic_from_astronomic(double lat_astro_rad, double lon_astro_rad, const DeflectionOfVertical& d,
                              double& lat_geod_rad, double& lon_geod_rad);

/// Laplace equation: geodetic azimuth from an astronomic (CTP) azimuth A of a sight at zenith distance
/// z (rad; pi/2 for horizontal), at geodetic latitude phi (rad).
double geodetic_azimuth(double azimuth_astro_rad, double lat_geod_rad, const DeflectionOfVertical& d,
                        double zenith_rad);
/// The inverse: astronomic azimuth from a geodetic one (same first order).
double astronomic_azimuth(double azimuth_geod_rad, double lat_geod_rad, const DeflectionOfVertical& d,
                          double zenith_rad);

/// e5 = eps_D tan P delta (rad): azimuth error when the estimator is given latitude P + delta.
double e5_latitude_error(double azimuth_rad, double lat_astro_rad, double delta_lat_rad);

}  // namespace meridian::inline geodesy
