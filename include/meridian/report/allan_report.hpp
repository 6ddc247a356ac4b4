#pragma once
// Presentation of an Allan analysis: table, JSON text, gnuplot plot. Units appear only here.
#include <cstddef>
#include <string>
#include <vector>

#include "meridian/allan/allan_analysis.hpp"
#include "meridian/allan/allan_request.hpp"
#include "meridian/allan/gyro_allan.hpp"

namespace meridian::inline report {

using allan::AllanUnits;

/// JSON text (one object, indented by one space: the arrays can be long).
std::string allan_json(const allan::AllanAnalysis& a, const AllanUnits& u, const allan::GyroNoiseFit* fit);
std::string allan_table(const allan::AllanAnalysis& a, const AllanUnits& u, const allan::GyroNoiseFit* fit);

/// One channel of an Allan plot: a sensor axis ("gyro x"), its analysis, the unit its rate
/// deviations are drawn in (allan_units(); the analysis holds SI, deviation / units.rate is drawn;
/// an accelerometer channel has rate_name "m/s^2") and its IEEE Std 952 fit (may be null).
struct AllanPlotChannel {
  std::string label;  ///< "" for a single channel
  const allan::AllanAnalysis& analysis;
  AllanUnits units;
  const allan::GyroNoiseFit* fit = nullptr;
};

struct AllanPlotOptions {
  /// Fit lines per channel: none; the fitted total (thin, the channel's colour); or each fitted
  /// term with its value in the key ("angle random walk N = 0.00500 deg/√h") and the total. A term
  /// is drawn when it reaches 1 % of the fitted variance somewhere in the fit's τ range; the
  /// others are named in a note.
  enum class FitLines { none, total, terms };
  FitLines fit_lines = FitLines::total;
  /// At most this many τ per decade are drawn (log-spaced, the first τ kept); the table and JSON
  /// keep every τ. A curve drawn at more than 40 τ gets its interval as a shaded band, otherwise as
  /// error bars; the plot says how many τ it drew.
  std::size_t tau_per_decade = 200;
};

/// Writes a log-log plot of one or more channels (up to 6; a triad x, y, z in three colours, point
/// types and dash types) with gnuplot (SVG, or PNG if the name ends in .png), atomically. The
/// channels must share a rate unit. Rate statistics only (TDEV, MTIE ... are angles): throws
/// meridian::Error when a channel has none, or the units differ.
void allan_plot_channels(const std::string& path, const std::vector<AllanPlotChannel>& channels,
                         const std::string& title, const AllanPlotOptions& options = {});
/// One channel with its fitted terms: allan_plot_channels({{"", a, u, fit}}, title, terms).
void allan_plot(const std::string& path, const allan::AllanAnalysis& a, const AllanUnits& u,
                const allan::GyroNoiseFit* fit, const std::string& title);

}  // namespace meridian::inline report
