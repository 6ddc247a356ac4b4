#pragma once
// Presentation of an Allan analysis: table, JSON text, gnuplot plot. Units appear only here.
#include <string>

#include "meridian/allan/allan_analysis.hpp"
#include "meridian/allan/allan_request.hpp"
#include "meridian/allan/gyro_allan.hpp"

namespace meridian::inline report {

using allan::AllanUnits;

/// JSON text (one object, indented by one space: the arrays can be long).
std::string allan_json(const allan::AllanAnalysis& a, const AllanUnits& u, const allan::GyroNoiseFit* fit);
std::string allan_table(const allan::AllanAnalysis& a, const AllanUnits& u, const allan::GyroNoiseFit* fit);
/// Writes a log-log plot (SVG, or PNG if the name ends in .png) with gnuplot, atomically.
void allan_plot(const std::string& path, const allan::AllanAnalysis& a, const AllanUnits& u,
                const allan::GyroNoiseFit* fit, const std::string& title);

}  // namespace meridian::inline report
