#pragma once
// Presentation of a solve (meridian solve): JSON text for scripts, a table for people, a gnuplot
// picture. Units appear only here.
#include <optional>
#include <string>

#include "meridian/solve/alignment.hpp"
#include "meridian/solve/online.hpp"
#include "meridian/solve/solve.hpp"

namespace meridian::inline report {

struct SolveContext {
  std::string log;
  double latitude_rad = 0;
  std::optional<double> longitude_rad;  ///< none when not given: not printed, null in JSON
  std::string noise_source;             ///< where the noise model came from ("" = none)
  std::string schedule;                 ///< preset name / "scenario FILE" / "strapdown axes RFU"
};

/// One JSON object; with a heading history (strapdown inertial|kalman), also heading_deg and
/// heading_sigma_deg (forward axis against time, every heading_interval_s from heading_t0_s).
std::string solve_json(const SolveContext& ctx, const AzimuthSolution& s, const HeadingHistory* heading = nullptr);
/// The same object on one line (JSON Lines): the final line of a live solve (docs/live.md).
std::string solve_json_line(const SolveContext& ctx, const AzimuthSolution& s, const HeadingHistory* heading = nullptr);
/// One live update on one line (docs/live.md): log, t_s, state, method, azimuth_deg, azimuth_arcsec,
/// sigma_deg, sigma_arcsec, samples, current_position, next_position (null where they do not apply,
/// and the azimuth and sigma while warming up).
std::string live_update_json(const SolveContext& ctx, const OnlineEstimate& e);
/// The live table's column heads (with the position columns for an indexed schedule) and one row.
std::string live_table_head(bool indexed);
std::string live_table_row(const OnlineEstimate& e);
std::string solve_table(const SolveContext& ctx, const AzimuthSolution& s, const HeadingHistory* heading = nullptr);
/// Renders per-position rates and residuals (single-axis), window means (strapdown static) or,
/// given a heading history of more than one epoch (strapdown inertial|kalman), the heading against
/// time with its ±1σ band and its 1σ, with gnuplot to an SVG (or PNG), atomically. Throws
/// meridian::Error if gnuplot fails.
void solve_plot(const std::string& path, const SolveContext& ctx, const AzimuthSolution& s,
                const HeadingHistory* heading = nullptr);

}  // namespace meridian::inline report
