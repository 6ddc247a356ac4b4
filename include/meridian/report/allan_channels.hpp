#pragma once
// `meridian allan` on one or several channels (gyro and accelerometer): the per-channel table with
// the IEEE 952 parameters, their intervals and the terms left out, and the JSON document.
#include <string>

#include "meridian/allan/allan_request.hpp"

namespace meridian::inline report {

/// The parameter table of one channel's fit, in the sensor's units (gyro: N deg/√h, B deg/h,
/// K deg/h/√h, Q arcsec, R deg/h²; accelerometer: VRW m/s/√h, B µg, K µg/√h, Q m/s, R µg/h).
std::string allan_fit_table(const allan::AllanChannel& channel, double confidence);
/// The whole result as a table: how it was read (format, time, notes), then per channel its
/// deviations and its fit.
std::string allan_result_table(const allan::AllanResult& result, const std::string& file);
/// The whole result as one JSON object (docs/json.md): how it was read, and "channels": one object
/// per channel (its deviations, noise identification, fit, parameters with intervals, terms left out).
std::string allan_result_json(const allan::AllanResult& result, const std::string& file);
/// Log-log plots of the result (gnuplot, report/allan_report.hpp), one per sensor triad: `path`
/// for the gyros, with "-accel" before its extension for the accelerometers when the log has
/// both. One channel: its fitted terms; several: each channel's fitted total. Gyro deviations in
/// result.plot_units when set. The title names the file and the estimators.
void allan_plots(const std::string& path, const allan::AllanResult& result, const std::string& file,
                 const std::string& estimators);

/// What `allan` makes of a result besides its text: files to write ("" = none).
struct AllanOutputs {
  std::string noise_block;  ///< the fitted [gyro.noise] / [accel.noise] blocks (TOML, allan_noise_block)
  std::string yaml;         ///< the Kalibr / imu_utils YAML (allan_kalibr_yaml)
  std::string plot;         ///< the plots (allan_plots)
  bool json = false;        ///< the text is the JSON object, else the table
};
/// Writes `outputs`' files for `result` of `request` (the noise block and YAML atomically, both
/// made before either is written), then returns the text: the JSON object and a newline, or the table.
std::string allan_output(const allan::AllanResult& result, const allan::AllanRequest& request,
                         const AllanOutputs& outputs);

}  // namespace meridian::inline report
