#pragma once
/// \file optimize.hpp
/// `meridian design --optimize`: the indexing-table schedule of a fixed total time T that minimises
/// the azimuth sigma of the chosen estimator (for gls: the Cramér–Rao bound on the dwell means)
/// under the scenario's noise model (least_squares.hpp, noise_model.hpp), with slews priced: every
/// slew is time not spent measuring. Searched:
///  1. every combination of: N = 2..16 table angles equally spaced; the set visited R = 1, 2, 3, 5
///     or 10 times (an indexed carousel); in turn, or each angle followed by its opposite; rotated
///     by 0 or half a step against the gyro's mount; equal dwells filling T after the slews;
///  2. for the best (up to 16 dwells), the split of T among the dwells: coordinate descent moving
///     1/40 of T between two dwells while the sigma falls (dwells stay whole numbers of samples).
/// The result is compared with the families of design.hpp at the same T (the report's four
/// positions, two and eight positions, the carousel): the winner is never worse than the best
/// family point; a carousel, which a scenario file cannot describe, is reported beside it.
#include <optional>
#include <string>
#include <vector>

#include "meridian/design/design.hpp"

namespace meridian::inline design {

struct OptimizedSchedule {
  Schedule schedule;                     ///< the winner (table triads of the default mount)
  std::vector<double> table_angles_deg;  ///< in visiting order
  double total_s = 0.0, sigma_rad = 0.0, crb_sigma_rad = 0.0;
  double four_position_sigma_rad = 0.0;    ///< the report's four positions in the same T
  double gain_vs_four_position = 1.0;      ///< four_position_sigma_rad / sigma_rad
  std::vector<std::string> steps;          ///< what each freedom bought, one line each
  std::optional<DesignPoint> best_family;  ///< the best family point at T (may be a carousel)
  AzimuthVariance estimator;               ///< the estimator on the winner: weights, covariance
};

/// Throws meridian::Error when T cannot hold two positions of one sample each (with the slews)
/// or the scenario has no noise model.
OptimizedSchedule optimize_schedule(const Scenario& sc, double total_s, DesignEstimator estimator);

/// The scenario text with its [schedule] table replaced by the optimised one (positions = "table",
/// table_angles_deg, dwell_s per position, slew_s, sample_rate_hz): a file `meridian montecarlo`
/// and `meridian budget` read. `scenario_text` must be the scenario's own TOML.
std::string scenario_with_schedule(const std::string& scenario_text, const OptimizedSchedule& o);

}  // namespace meridian::inline design
