#pragma once
/// \file calibration.hpp
/// Baseline calibration of a gyro's instrument constant: the gyro observes the azimuth of a line whose
/// ends are known geodetic points; the constant is E = mean(A_gyro - A_reference).
///
/// Reference azimuth: the geodesic azimuth alpha_12 at the first point (GeographicLib
/// Geodesic::Inverse on WGS84, accurate to 15 nm, Karney 2013, J. Geodesy 87, 43-55), taken to what
/// the gyro senses - astronomic azimuth about the instantaneous pole - by the inverse Laplace equation
/// (deflection at the station, zenith distance of the sight) and the polar-motion correction:
///   A_ref = alpha + eta tan phi + (xi sin alpha - eta cos alpha) cot z + (x_p sin L + y_p cos L) sec P.
/// Without a deflection or polar motion those terms are zero and the constant absorbs them (stated in
/// the result's `reference` text).
///
/// Statistics (n observations d_i = A_gyro,i - A_ref, wrapped to +-180 deg):
///  - unweighted: E = mean d, s = sample standard deviation (n - 1), standard error s / sqrt(n);
///  - weighted (every observation has sigma_i): E_w = sum(w d)/sum(w), w = 1/sigma^2, internal error
///    1/sqrt(sum w), chi^2 = sum w (d - E_w)^2 with n - 1 degrees of freedom, and the external error
///    internal * sqrt(chi^2/(n - 1)) (Birge ratio), to use when chi^2/(n-1) is well above 1.
/// Requires n >= 2.
///
/// The headline 1 sigma of the constant (sigma_rad) never understates: it is the larger of the
/// internal error (weighted only) and the external one (the scatter), the latter multiplied by the
/// Student-t coverage factor k = t_{0.8413}(n - 1) so that +-sigma keeps 68.27 % coverage with few
/// observations (GUM, JCGM 100:2008, G.3; k = 1.84 for n = 2, 1.20 for n = 4, 1.05 for n = 11).
/// sigma_basis says which was taken.
///
/// The headline 1 sigma of the constant (sigma_rad) never understates: it is the larger of the
/// internal error (weighted only) and the external one (the scatter), the latter multiplied by the
/// Student-t coverage factor k = t_{0.8413}(n - 1) so that +-sigma keeps 68.27 % coverage with few
/// observations (GUM, JCGM 100:2008, G.3; k = 1.84 for n = 2, 1.20 for n = 4, 1.05 for n = 11).
/// sigma_basis says which was taken.

#include <optional>
#include <string>
#include <vector>

#include "meridian/geodesy/deflection.hpp"
#include "meridian/geodesy/polar_motion.hpp"
#include "meridian/core/units.hpp"

namespace meridian::inline geodesy {

struct CalibrationInput {
  std::string source;                              ///< file name for messages
  double from_lat_rad = 0.0, from_lon_rad = 0.0;   ///< geodetic (WGS84) station
  double to_lat_rad = 0.0, to_lon_rad = 0.0;       ///< geodetic target
  double zenith_rad = units::pi / 2;               ///< zenith distance of the sight to the target
  std::optional<DeflectionOfVertical> deflection;  ///< at the station
  PolarMotion polar_motion;
  std::string polar_motion_source;  ///< "fixed", "none" or "<eop file> at <epoch>"
  std::vector<double> azimuth_gyro_rad;
  std::vector<double> sigma_rad;  ///< empty, or one per observation
  std::vector<int> line;          ///< source line of each observation
  std::string epoch_utc;          ///< [reduction] epoch_utc, when given (ISO 8601)
};

struct CalibrationResult {
  double geodesic_azimuth_rad = 0.0;   ///< alpha_12 at the station
  double distance_m = 0.0;             ///< geodesic length
  double reference_azimuth_rad = 0.0;  ///< A_ref (astronomic, instantaneous pole)
  std::string reference;               ///< which corrections went into A_ref
  std::size_t n = 0;
  double constant_rad = 0.0;   ///< unweighted mean
  double std_dev_rad = 0.0;    ///< sample standard deviation of d
  double std_error_rad = 0.0;  ///< s / sqrt(n)
  bool weighted = false;
  double weighted_constant_rad = 0.0;
  double weighted_internal_error_rad = 0.0;
  double weighted_external_error_rad = 0.0;
  double chi2 = 0.0;
  int dof = 0;
  std::vector<double> residual_rad;    ///< d_i - E (unweighted) per observation
  double headline_constant_rad = 0.0;  ///< weighted constant when weighted, else the mean
  double sigma_rad = 0.0;              ///< headline 1 sigma (see above)
  double student_t_factor = 1.0;       ///< k applied to the external error
  std::string sigma_basis;             ///< "internal ..." or "external (scatter of n ..., Student-t k = ...)"
};

CalibrationResult calibrate_baseline(const CalibrationInput& in);

/// An instrument constant ready to apply: A_corrected = A_gyro - constant (reduction.hpp), its
/// 1 sigma added in quadrature.
struct InstrumentCalibration {
  std::string source;  ///< file it came from
  double constant_rad = 0.0;
  double sigma_rad = 0.0;
  std::string sigma_basis;
  int observations = 0;
  double from_lat_rad = 0.0, from_lon_rad = 0.0, to_lat_rad = 0.0, to_lon_rad = 0.0;  ///< the baseline
  std::string epoch_utc;                                                              ///< empty when unknown
};
/// The calibration file written by `meridian calibrate --write FILE` (TOML, one [calibration]
/// table: instrument_constant_arcsec, sigma_arcsec, sigma_basis, observations, baseline ends in
/// deg, epoch_utc).
std::string calibration_file_toml(const CalibrationInput& in, const CalibrationResult& r);
/// Reads such a file; strict keys, errors name file, line and key.
InstrumentCalibration parse_instrument_calibration(std::string_view toml_text, const std::string& file);
InstrumentCalibration load_instrument_calibration(const std::string& path);

/// Reads a calibration file (TOML, keys with units; docs/geodesy.md "meridian calibrate"):
///   [baseline] from_latitude_deg, from_longitude_deg, to_latitude_deg, to_longitude_deg, zenith_deg?
///   [reduction]? xi_arcsec, eta_arcsec; polar_motion_x_arcsec + polar_motion_y_arcsec, or
///                epoch_utc + eop_file ("builtin" or a path relative to the file)
///   [[observation]] azimuth_deg, sigma_arcsec? (all or none), label?
CalibrationInput load_calibration(const std::string& path);
CalibrationInput parse_calibration(std::string_view toml_text, const std::string& file);

/// `meridian calibrate`: the calibration file's observations and the constant estimated from them;
/// with `write`, calibration_file_toml is written there (atomically).
struct CalibrationOutcome {
  CalibrationInput input;
  CalibrationResult result;
};
CalibrationOutcome calibrate_file(const std::string& file, const std::string& write = "");

}  // namespace meridian::inline geodesy
