#pragma once
// Presentation of EOP samples, azimuth reductions and calibrations: JSON text for scripts (keys
// carry units; unknown values are null) and tables for people. Units appear only here.
#include <string>

#include "meridian/geodesy/calibration.hpp"
#include "meridian/geodesy/eop.hpp"
#include "meridian/geodesy/reduction_request.hpp"

namespace meridian::inline report {

/// An interpolated EOP sample (`meridian eop --json`).
std::string eop_json(const EopTable& table, const UtcEpoch& epoch, const EopSample& s);
std::string eop_table(const EopTable& table, const UtcEpoch& epoch, const EopSample& s);
/// The reduction chain (`meridian reduce`).
std::string reduce_json(const ReduceResult& r);
std::string reduce_table(const ReduceResult& r);
/// A baseline calibration (`meridian calibrate`); `written`: the calibration file written, if any.
std::string calibration_json(const std::string& file, const CalibrationResult& r);
std::string calibration_table(const CalibrationInput& in, const CalibrationResult& r, const std::string& written);
/// What `calibrate` prints of calibrate_file(file, written): the JSON object and a newline, or the table.
std::string calibration_output(const CalibrationOutcome& c, const std::string& file, const std::string& written,
                               bool json);

}  // namespace meridian::inline report
