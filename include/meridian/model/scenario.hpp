#pragma once
/// \file scenario.hpp
/// A scenario: the site, the Earth's rotation, the platform's attitude and motion, the gyro, and the
/// schedule. Loaded from TOML whose keys carry their units (README, "Scenario file"); everything in
/// the struct is SI (rad, s, rad/s, m/s^2).
///
/// Strictness: unknown or misspelled keys, missing required keys, wrong types and non-finite values
/// are errors naming file, line and key (meridian::Error). Nothing is silently defaulted except the
/// documented optional keys.

#include <optional>
#include <vector>
#include <cstdint>
#include <string>
#include <string_view>

#include "meridian/io/log_settings.hpp"
#include "meridian/model/disturbance.hpp"
#include "meridian/model/earth.hpp"
#include "meridian/core/frames.hpp"
#include "meridian/model/gyro.hpp"
#include "meridian/model/noise_model.hpp"
#include "meridian/model/schedule.hpp"

namespace meridian::inline model {

struct Site {
  double latitude_rad = 0.0;       ///< astronomic latitude L (of the plumb line), rad
  double longitude_rad = 0.0;      ///< astronomic east longitude l, rad
  double height_m = 0.0;           ///< ellipsoidal height, m (gravity only)
  double latitude_used_rad = 0.0;  ///< latitude fed to the estimator (e5 studies), rad
  double gravity_m_s2 = 0.0;       ///< |g| at the site, m/s^2 (default: WGS84 normal gravity)
};

/// Platform attitude at the MIDPOINT of the sequence, and constant rates about it.
struct PlatformMotion {
  Attitude321 attitude_mid;  ///< eps_N, eps_E, eps_D at t = T/2, rad
  Attitude321 rate;          ///< their time derivatives, rad/s
  /// [platform.disturbance] (disturbance.hpp): sway, bumps, seismic tilt added to the angles; the
  /// simulator applies it exactly (sim/simulate.hpp); absent = none.
  std::optional<PlatformDisturbance> disturbance;
};

/// Where x_p, y_p came from when [earth] gives epoch_utc and eop_file (all empty for fixed values).
struct EarthOrientationSource {
  std::string epoch_utc;   ///< ISO 8601 UTC, as normalised by parse_utc_epoch ("" if not used)
  std::string eop_file;    ///< the resolved path
  std::string eop_kind;    ///< eop_kind_key(): "c04_14", "c04_20", "finals2000A"
  double ut1_utc_s = 0.0;  ///< UT1-UTC at the epoch, s
  bool predicted = false;  ///< a predicted (P) value was used
};

/// [log]: how `meridian solve` reads a recorded log and the instrument settings it needs, the same
/// settings as its command-line flags (key = flag name with underscores; a flag given on the
/// command line wins). Every field is optional; simulate, budget and the other jobs ignore them.
/// [log]: how `meridian solve` reads a log (the reading settings shared with `allan`,
/// io/log_settings.hpp) and the solve-only column roles and instrument settings.
struct LogSettings : LogReadSettings {
  std::vector<std::string> gyro_columns, accel_columns;  ///< keys gyro_column, accel_column
  std::optional<std::string> gyro_unit, accel_unit;
  std::optional<double> gyro_scale_rad, accel_scale_m_s;  ///< per count (--gyro-unit/--accel-unit counts)
  std::optional<std::string> position_column, table_angle_column, table_angle_unit, table_mount;
  std::optional<std::string> tilt_north_column, tilt_east_column, tilt_unit;
  std::optional<std::string> tilt_rate;  ///< tiltmeter tilt rate: "slope" (default) or "integrated"
  std::optional<double> max_gap_factor;
  std::optional<double> window_s;  ///< disturbance-detection window (s)
  std::optional<bool> strapdown;
  std::optional<std::string> axes;  ///< strapdown body axes, e.g. "RFU"
  std::optional<double> vrw_m_s_sqrt_h, gyro_bias_sigma_dph, accel_bias_sigma_ug;
  bool empty() const;
};

struct Scenario {
  std::string source;  ///< file name, or "<embedded default>"
  std::string name;    ///< optional free text
  Site site;
  EarthRotation earth{7.292115e-5, 0.0, 0.0};
  EarthOrientationSource earth_orientation;
  PlatformMotion platform;
  GyroModel gyro;
  NoiseModel noise;  ///< [gyro.noise]: the random term sigma (noise_model.hpp, docs/noise.md)
  Schedule schedule;
  LogSettings log;  ///< [log] (optional): for `meridian solve`

  /// Attitude at time t (s from the start of the sequence): attitude_mid + rate (t - T/2).
  Attitude321 attitude_at(double t_s) const;
};

/// Parses a scenario from TOML text; file names the source in error messages.
Scenario parse_scenario(std::string_view toml_text, const std::string& file);
/// Loads a scenario file.
Scenario load_scenario(const std::string& path);

/// The embedded default scenario (the report's four-position gyrocompass at 45 deg), as TOML.
std::string_view default_scenario_toml();
/// The embedded default scenario, parsed.
Scenario default_scenario();

}  // namespace meridian::inline model
