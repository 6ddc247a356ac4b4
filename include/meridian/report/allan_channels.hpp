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

}  // namespace meridian::inline report
