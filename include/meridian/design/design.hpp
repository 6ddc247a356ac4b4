#pragma once
/// \file design.hpp
/// Schedule design: which schedule reaches a target azimuth uncertainty soonest for a given gyro
/// noise model. Candidates are the families a north-finder designer compares — 2, 4 (the report's)
/// and 8 positions of a single-axis gyro whose input axis is horizontal on an indexing table, and
/// continuous rotation (carouseling) — each with equal dwells and the scenario's slew time.
///
/// Estimator model (known Earth-rate magnitude, as the report's): the mean rate of dwell k is
///   m_k = ira_k . R3(A) w_ie_n + B + noise,   w_ie_n = W_z (cos L, 0, -sin L)
/// with unknowns the azimuth A and the bias B. Linearised at the scenario's azimuth, m = H (A, B) +
/// noise, and an estimator is a row of weights g on m:
///   - ols: g = first row of (H^T H)^-1 H^T — for the report's four positions exactly its
///     W = (W1 - W2 + W3 - W4)/4, eps_D = -W/(cos L W_z);
///   - gls: g = first row of (H^T S^-1 H)^-1 H^T S^-1 — the noise-weighted estimator, whose
///     variance [(H^T S^-1 H)^-1]_AA is the Cramér–Rao bound among estimators of dwell means.
/// Var A = g^T S g, S = interval_mean_covariance of the noise over the dwells (noise_model.hpp):
/// exact for any schedule and any sum of noise components. Carouseling is represented by bins of
/// the table angle (36 per revolution, fewer — at least 8 — for runs of more than 20 revolutions,
/// at most 90 revolutions: the covariance stays within 720 x 720) whose regressor is the bin average of the rate (exact for
/// the sinusoid: the sinc factor sin(d/2)/(d/2) of the bin width d).

#include <optional>
#include <string>
#include <vector>

#include "meridian/estimate/least_squares.hpp"
#include "meridian/model/scenario.hpp"

namespace meridian::inline design {

enum class ScheduleFamily { two_position, four_position, eight_position, carousel };
std::string to_string(ScheduleFamily f);
/// "two-position", "four-position", "eight-position", "carousel"; throws meridian::Error otherwise.
ScheduleFamily parse_schedule_family(const std::string& name);

/// The estimators design compares (least_squares.hpp): ols or gls (report is the ols of the four
/// positions).
using DesignEstimator = AzimuthEstimator;

/// Directions (rad in [0, 2 pi), clockwise from the platform x axis) of the family's input axes,
/// one per position, from the schedule presets (schedule.hpp); the carousel's 36 bin centres.
std::vector<double> family_table_angles(ScheduleFamily f);

/// The schedule of a family with equal dwells dwell_s (s), slew slew_s (s), sample rate (Hz): the
/// schedule module's preset of that name (preset_schedule), or for the carousel carousel_schedule
/// with carousel_revolutions revolutions of dwell_s each and 36 bins per revolution (fewer, >= 8,
/// beyond 20 revolutions).
Schedule make_family_schedule(ScheduleFamily f, double dwell_s, double slew_s, double sample_rate_hz,
                              int carousel_revolutions = 1);

/// Estimator weights on the dwell means and their variance for a scenario's own schedule.
struct AzimuthVariance {
  std::vector<double> weights;     ///< g: azimuth = g . m (linearised), rad per rad/s
  double variance_rad2 = 0.0;      ///< g^T S g
  double crb_variance_rad2 = 0.0;  ///< [(H^T S^-1 H)^-1]_AA (GLS / Cramér–Rao on dwell means)
  Eigen::MatrixXd covariance;      ///< of (A rad, B rad/s): G S G^T
};
/// The scenario's own schedule, azimuth_weights() of least_squares.hpp under the exact dwell-mean
/// covariance of its noise model; throws meridian::Error for an unobservable schedule.
AzimuthVariance azimuth_variance(const Scenario& sc, DesignEstimator estimator);

struct DesignPoint {
  ScheduleFamily family;
  int positions = 0;
  double dwell_s = 0.0;  ///< per position (carousel: per revolution)
  int revolutions = 0;   ///< carousel only
  double total_s = 0.0;
  double sigma_rad = 0.0;      ///< of the chosen estimator
  double crb_sigma_rad = 0.0;  ///< Cramér–Rao on dwell means
};

struct DesignOptions {
  std::vector<ScheduleFamily> families{ScheduleFamily::two_position, ScheduleFamily::four_position,
                                       ScheduleFamily::eight_position, ScheduleFamily::carousel};
  DesignEstimator estimator = DesignEstimator::ols;
  double min_total_s = 40.0;
  double max_total_s = 4.0 * 3600.0;
  int points_per_decade = 24;       ///< of the total-time grid
  double carousel_period_s = 60.0;  ///< nominal revolution time
  /// Fix the total time (s): every family is evaluated at this one length (min = max = total; a
  /// carousel's to whole revolutions and bins of whole samples) and the best is the lowest sigma
  /// that meets the target.
  std::optional<double> total_s;
};

/// The scenario's own schedule (any triads, table angles, order, dwells, slews), evaluated with the
/// same estimator and noise model as the families.
struct ScheduleEvaluation {
  std::string description;  ///< preset name and positions
  int positions = 0;
  double total_s = 0.0, sigma_rad = 0.0, crb_sigma_rad = 0.0;
};

struct DesignResult {
  double target_rad = 0.0;
  std::vector<std::vector<DesignPoint>> curves;   ///< one per family: sigma against total time
  std::optional<DesignPoint> best;                ///< shortest schedule meeting the target
  std::optional<DesignPoint> best_rejected;       ///< the next shorter grid point of the same family
  std::string reason;                             ///< why none meets the target, if none does
  ScheduleEvaluation scenario_schedule;           ///< the scenario's own schedule, for comparison
  std::optional<AzimuthVariance> best_estimator;  ///< the estimator on `best`: weights, covariance
};

/// The shortest schedule of the families meeting `target_rad` (with options.total_s: the lowest
/// sigma at that length). Among points of equal total time the lower sigma wins.
DesignResult design_schedule(const Scenario& sc, double target_rad, const DesignOptions& options = {});

}  // namespace meridian::inline design
