#pragma once
// The reduction chain as a request: what a user gives (polar motion fixed or from an IERS file,
// deflection of the vertical, grid, input sigmas, an instrument calibration) in the units of its
// key names, checked and turned into ReductionInputs (reduction.hpp). Shared by `meridian reduce`,
// `meridian solve` and the Python bindings. Errors name the request's fields (xp_arcsec,
// eop_file, ...); a front end maps them to its own spelling.
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "meridian/geodesy/calibration.hpp"
#include "meridian/geodesy/eop.hpp"
#include "meridian/geodesy/reduction.hpp"

namespace meridian::inline geodesy {

struct ReductionRequest {
  std::optional<double> xp_arcsec, yp_arcsec;   ///< fixed polar motion (both or neither)
  std::string eop_file;                         ///< IERS EOP file, or "builtin" (with epoch_utc)
  std::string epoch_utc;                        ///< ISO 8601 UTC epoch of the observation
  std::string bulletin = "A";                   ///< finals2000A columns: A or B
  std::optional<double> xi_arcsec, eta_arcsec;  ///< deflection of the vertical (both or neither)
  std::optional<double> zenith_deg;             ///< zenith distance of the sight, (0, 180); default 90
  bool utm = false;                             ///< grid azimuth in the point's UTM zone
  std::optional<int> utm_zone;                  ///< force this UTM zone (with utm)
  std::optional<double> tm_lon0_deg, tm_k0;     ///< a transverse Mercator grid instead (k0 default 0.9996)
  /// 1 sigma of the inputs; x_p, y_p default to the EOP file's own errors.
  std::optional<double> xp_sigma_arcsec, yp_sigma_arcsec, xi_sigma_arcsec, eta_sigma_arcsec, latitude_sigma_arcsec,
      longitude_sigma_arcsec;
  std::string calibration_file;  ///< instrument calibration (calibration_file_toml): E and its sigma
  /// True if any reduction input is given.
  bool any() const;
};

/// The EOP row pair used, for reports.
struct EopLookup {
  std::shared_ptr<const EopTable> table;
  UtcEpoch epoch;
  EopSample sample;
  std::vector<std::string> warnings;  ///< predicted values used, etc. (eop_warnings)
};

/// `meridian eop`: the IERS Earth orientation of `eop_file` (a path or "builtin", resolve_eop_path)
/// interpolated to the ISO 8601 UTC epoch `epoch_utc`, finals2000A `bulletin` "A" or "B". Errors
/// name the fields eop_file, epoch_utc and bulletin.
EopLookup lookup_eop(const std::string& eop_file, const std::string& epoch_utc, const std::string& bulletin = "A");

struct PreparedReduction {
  ReductionInputs in;
  bool have_polar_motion = false;     ///< from the request or the fallback
  std::string polar_motion_source;    ///< "fixed", "eop", "scenario" or "none"
  std::optional<EopLookup> eop;       ///< eop source only
  std::vector<std::string> warnings;  ///< predicted EOP values used, etc. (eop_warnings)
  ReductionSigmas sigmas;             ///< the inputs' 1 sigma (azimuth: set by the caller)
  std::optional<InstrumentCalibration> calibration;
};

/// Checks the request and builds the inputs for an observed azimuth at (latitude, longitude), all
/// rad. With require_polar_motion, missing polar motion is an error; otherwise `fallback` (e.g.
/// from a scenario's [earth]) is used, or none. Throws meridian::Error naming the field.
PreparedReduction prepare_reduction(const ReductionRequest& r, double azimuth_rad, double latitude_rad,
                                    double longitude_rad, bool require_polar_motion,
                                    std::optional<PolarMotion> fallback = std::nullopt);

/// `meridian reduce`: one observed azimuth through the whole chain, with sigmas.
struct ReduceRequest {
  std::optional<double> azimuth_deg;    ///< observed astronomic azimuth (instantaneous pole), [-360, 360]
  std::optional<double> latitude_deg;   ///< astronomic latitude, |.| < kMaxLatitudeDeg
  std::optional<double> longitude_deg;  ///< astronomic longitude east, [-360, 360]
  double azimuth_sigma_arcsec = 0.0;    ///< 1 sigma of the observed azimuth
  std::optional<double> target_latitude_deg, target_longitude_deg;  ///< for the arc-to-chord t-T
  ReductionRequest reduction;
};

struct ReduceResult {
  double latitude_deg = 0.0, longitude_deg = 0.0;  ///< as given
  PreparedReduction prep;
  AzimuthReductions azimuths;
  ReductionUncertainty sigmas;
  std::optional<double> arc_to_chord_rad;  ///< t - T to the target (grid with a target only)
  /// 1 sigma of the observed azimuth with the instrument constant's, in quadrature (rad).
  double observed_sigma_rad() const;
};

/// Runs the chain (reduce_azimuth, propagate_reduction_uncertainty, arc_to_chord).
ReduceResult reduce(const ReduceRequest& r);

}  // namespace meridian::inline geodesy
