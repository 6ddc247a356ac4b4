#pragma once
/// \file units.hpp
/// Physical constants and unit conversions, in one place.
///
/// Everything inside Meridian is SI: rad, s, rad/s, m/s^2. Units meet people only at the edges
/// (scenario keys, JSON fields, tables), and every conversion used there is defined here.
///
/// References: IERS Conventions (2010), Table 1.1 (nominal mean Earth angular velocity);
/// CGPM 1901 (standard gravity); Rhoades (1972) footnote p. 10 (the meru).

#include <numbers>
#include <optional>
#include <string>
#include <string_view>

namespace meridian::inline core::units {

inline constexpr double pi = std::numbers::pi;

// --- angles ---
inline constexpr double rad = 1.0;
inline constexpr double deg = pi / 180.0;
inline constexpr double arcmin = deg / 60.0;
inline constexpr double arcsec = deg / 3600.0;
inline constexpr double mas = arcsec / 1000.0;

// --- time ---
inline constexpr double s = 1.0;
inline constexpr double minute = 60.0;
inline constexpr double hour = 3600.0;
inline constexpr double day = 86400.0;

// --- dimensionless ---
/// Parts per million (scale-factor errors).
inline constexpr double ppm = 1e-6;

// --- Earth ---
/// Nominal mean angular velocity of the Earth, rad/s (IERS Conventions 2010, Table 1.1).
inline constexpr double earth_rate = 7.292115e-5;
/// Standard acceleration of gravity, m/s^2: the "g" in per-g coefficients (IEEE Std 528).
inline constexpr double g0 = 9.80665;
/// Micro standard gravity (accelerometer bias), m/s^2.
inline constexpr double micro_g = 1e-6 * g0;

// --- angular rates ---
inline constexpr double deg_per_h = deg / hour;
inline constexpr double arcsec_per_h = arcsec / hour;
inline constexpr double arcsec_per_day = arcsec / day;
/// Milli-Earth-rate unit: Omega/1000 = 0.015041 deg/h (Rhoades 1972, p. 10 footnote).
inline constexpr double meru = earth_rate / 1000.0;
/// A g-sensitivity of 1 meru per g, in (rad/s)/(m/s^2).
inline constexpr double meru_per_g = meru / g0;

// --- noise densities ---
/// Angle random walk, deg/sqrt(h), in rad/sqrt(s).
inline constexpr double deg_per_sqrt_h = deg / 60.0;  // sqrt(3600 s) = 60 sqrt(s)
/// Rate random walk, deg/h^(3/2), in rad/s^(3/2).
inline constexpr double deg_per_h_sqrt_h = deg / (hour * 60.0);
/// PSD of the Gauss-Markov driving noise, arcmin^2/h^3 (Rhoades 1972, p. 8), in rad^2/s^3.
inline constexpr double arcmin2_per_h3 = arcmin * arcmin / (hour * hour * hour);

// --- unit names at the edges ---
/// The kinds of quantity whose unit a user names (log columns, --units flags).
enum class UnitKind {
  rate,      ///< angular rate, to rad/s: rad/s (rad_s), deg/h (deg_h, dph), deg/s, arcsec/s, arcsec/h
  angle,     ///< angle or angle increment, to rad: rad, deg, arcsec, urad
  accel,     ///< specific force, to m/s^2: m/s^2 (m_s2, mps2), g (= g0, standard gravity)
  velocity,  ///< velocity increment, to m/s: m/s (m_s)
};
/// The SI factor of a unit name of that kind (value_si = value * factor), or nullopt for a name
/// not in the table. Exact: the factors are the constants above.
std::optional<double> unit_factor(UnitKind kind, std::string_view name);
/// The canonical names of a kind, for messages: "rad/s, deg/h, deg/s, arcsec/s or arcsec/h"
/// (aliases such as dph, and urad, are accepted but not listed).
std::string unit_names(UnitKind kind);
/// The angle unit a rate unit integrates to (rad/s -> rad, deg/h and deg/s -> deg, arcsec/s and
/// arcsec/h -> arcsec); "" for a name that is not a rate unit.
std::string_view integrated_angle_unit(std::string_view rate_name);

}  // namespace meridian::inline core::units

namespace meridian::inline core {

/// Largest |latitude| (deg) at which Meridian estimates an azimuth: the horizontal Earth rate is
/// W cos L, and the azimuth error of every estimator grows as sec L (docs/theory.md §4); at 89.9 deg
/// sec L = 573. Scenario files, the solvers and the reduction refuse |L| >= this.
inline constexpr double kMaxLatitudeDeg = 89.9;

}  // namespace meridian::inline core
