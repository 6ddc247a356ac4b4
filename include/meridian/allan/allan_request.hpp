#pragma once
/// \file allan_request.hpp
/// One call from a gyro log to its stability analysis and IEEE Std 952 noise parameters: what
/// `meridian allan` (and Python) ask for, in the units people write.
///
/// The record is one or more columns of a log in any format io/column_source.hpp reads (text,
/// gzip, npy, binary), read at once (io/column_load.hpp), rate (frequency-like), increment or
/// angle (phase-like) data, uniformly sampled; channels are analysed in parallel: a fixed rate, or a time column whose every stamp lies
/// within 1e-3 tau0 of t_first + i tau0 (tau0 from the first interval, refined as the mean
/// interval over the record; gaps and jitter are errors naming file and line). The analysis is
/// allan::analyse (NIST SP 1065 estimators, allan_analysis.hpp); the gyro fit is fit_gyro_noise
/// (IEEE Std 952-1997 Annex C) on the OADEV at the points gyro_fit_points chooses.
///
/// Errors: meridian::Error; a message about a setting names its request field (units, input,
/// rate_hz, time_column, confidence, value_column, plot_unit), so that a front end can name its own spelling.

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "meridian/allan/allan_analysis.hpp"
#include "meridian/allan/gyro_allan.hpp"
#include "meridian/io/log_settings.hpp"

namespace meridian::allan {

/// The units of a record's deviations, for reports: rate deviations in rate_name (rate rad/s per
/// unit), TDEV and other angle statistics in angle_name (angle rad per unit).
struct AllanUnits {
  std::string rate_name = "rad/s";
  double rate = 1.0;
  std::string angle_name = "rad";
  double angle = 1.0;
};

/// Units of a record: input "rate" with a rate unit of core/units.hpp (rad/s default, deg/h, deg/s,
/// arcsec/s, arcsec/h; TDEV in the angle unit it integrates to), or "angle" with an angle unit
/// (rad default, deg, arcsec; rates then in that unit per second). Throws naming units or input.
AllanUnits allan_units(const std::string& input, const std::string& units);

struct AllanRequest {
  std::string file;
  /// How to read the log (io/log_settings.hpp; the keys and flags `solve` uses too). columns: the
  /// channels to analyse — "" = the one column that is not time, "ALL" = every sensor column (in a
  /// ROS export: angular_velocity.* and linear_acceleration.*), or a list. units: per column
  /// (COLUMN=UNIT) or for all; without one the column name's suffix decides (io/log.hpp
  /// unit_from_name), else rad/s (rate) or rad (angle). A unit may carry a count size:
  /// "rad*2.5e-7" reads counts of 2.5e-7 rad.
  LogReadSettings log;
  std::string input = "rate";        ///< "rate" (also increments) or "angle" (accumulated angle readings)
  std::string taus = "octave";       ///< parse_tau_set
  std::string estimators = "oadev";  ///< parse_estimator_list
  double confidence = 0.683;         ///< of the intervals, in (0, 1)
  int gm_terms = 0;                  ///< Gauss-Markov terms of the gyro fit: 0, 1 or 2
  unsigned threads = 0;              ///< reading threads and channels analysed at once; 0 = all cores
  /// Rate unit of the plotted gyro deviations (allan_units("rate", plot_unit)); "" = the data's.
  std::string plot_unit;
  /// Called with the fraction read (or -rows when the size is unknown), and the analysis' fraction done.
  std::function<void(double)> read_progress;
  std::function<void(double)> analysis_progress;
};

/// One analysed channel.
struct AllanChannel {
  std::string column;
  std::string sensor;     ///< "gyro" or "accel"
  std::string unit;       ///< the unit of the file's values, as read ("rad": increments; "deg/h": rates)
  std::string unit_from;  ///< "given", "column name" or "default"
  bool increments = false;
  AllanAnalysis analysis;
  AllanUnits units;                 ///< of the deviations (rate units; accel: m/s^2 or g family)
  std::optional<GyroNoiseFit> fit;  ///< when at least 2 OADEV points have an EDF
};

struct AllanResult {
  std::vector<AllanChannel> channels;
  std::size_t samples = 0;  ///< data values per channel (rate samples or angle readings)
  double tau0_s = 0.0;
  std::string format;                    ///< what the file was read as: text, gzip text, npy, binary
  std::string time;                      ///< "column 'time_s' (s)" or "fixed rate 100 Hz"
  std::vector<std::string> notes;        ///< inferred units and time units, stated in the output
  std::optional<AllanUnits> plot_units;  ///< of the gyro plot, when the request gave plot_unit
};

/// Reads, analyses and fits (see the file comment).
AllanResult run_allan(const AllanRequest& request);

/// The noise blocks of a result with a header naming its source: one channel → [gyro.noise]
/// (noise_block_toml; an accelerometer → [accel.noise]); several → [gyro.noise.x] ... per axis
/// and [accel.noise.x] ... (axis from the column name's x/y/z, else its position). Throws when no
/// channel has a fit.
std::string allan_noise_block(const AllanResult& result, const std::string& source);

/// Kalibr / imu_utils IMU noise YAML (Kalibr's imu.yaml keys): gyroscope_noise_density (rad/s/√Hz
/// = N in rad/√s), gyroscope_random_walk (rad/s²/√Hz = K in rad/s^1.5), accelerometer_noise_density
/// (m/s²/√Hz), accelerometer_random_walk (m/s³/√Hz), update_rate (Hz): the largest over a triad's
/// axes. A random walk the data do not resolve is written as its upper bound, with a comment.
std::string allan_kalibr_yaml(const AllanResult& result, const std::string& source);

}  // namespace meridian::allan
