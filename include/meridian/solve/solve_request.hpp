#pragma once
/// \file solve_request.hpp
/// One call from a recorded log to an azimuth: what `meridian solve` (and Python) ask for, in the
/// units people write, turned into SI here and solved by the single-axis or strapdown solver.
///
/// A request names the log, the site (a scenario file and/or latitude), the schedule, the log's
/// columns and units, the noise model and the detection settings (docs/solve.md). The log and
/// instrument settings are the [log] keys of a scenario file (model/scenario.hpp LogSettings,
/// same names, same units); a setting given in the request wins over the file's. Defaults: time
/// column time_s, else t_s; gyro column rate_rad_s (single-axis) or dtheta_{x,y,z}_rad
/// (strapdown); accelerometer dv_{x,y,z}_m_s; position column "position"; a unit not given is
/// taken from the column name's suffix (io/log.hpp unit_from_column_name).
///
/// Errors: meridian::Error; a message about a setting names its request field (the [log] key,
/// e.g. "gyro_bias_sigma_dph"), so that a front end can name its own spelling of it.
/// Valid domain: |latitude| < kMaxLatitudeDeg (model/earth.hpp); the log's checks are LogReader's.

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "meridian/io/column_source.hpp"
#include "meridian/model/noise_model.hpp"
#include "meridian/geodesy/polar_motion.hpp"
#include "meridian/geodesy/reduction_request.hpp"
#include "meridian/model/scenario.hpp"
#include "meridian/solve/alignment.hpp"
#include "meridian/solve/solve.hpp"

namespace meridian::inline solve {

struct SolveRequest {
  std::string log;  ///< the log file (with `source`: the name messages give it)
  /// An in-memory table to read instead of the file (io/column_source.hpp open_arrays): called
  /// each time the log is opened; Python's arrays take this path, the same as a file's.
  std::function<std::unique_ptr<ColumnSource>()> source;
  std::string scenario;  ///< TOML scenario ([site], [earth], [schedule], [gyro.noise], [log]); "" = none
  std::optional<Scenario> scenario_data;  ///< a scenario already parsed (e.g. from a string); wins over `scenario`
  std::string schedule;                   ///< preset: four-position, two-position, eight-position; "" = the scenario's
  std::vector<std::string> triads;        ///< custom positions "IRA ORA SRA" (core/frames.hpp); win over schedule
  std::optional<double> latitude_deg;     ///< astronomic latitude (deg); wins over the scenario's latitude used
  std::optional<double> longitude_deg;    ///< east longitude (deg)
  double height_m = 0.0;                  ///< ellipsoidal height (m), for normal gravity when latitude_deg is given
  /// Log and instrument settings; unset fields are taken from the scenario's [log] table.
  LogSettings settings;
  bool carousel = false;              ///< continuously rotating table (needs a table angle column)
  bool fit_drift = false;             ///< also fit a linear drift of the bias
  bool fit_g_sensitivity = false;     ///< also fit the g-sensitivities
  bool compensate_tilt_rate = false;  ///< strapdown: remove the tilt rate seen by the accelerometers
  /// Gyro noise model given by the caller; a scenario with [gyro.noise] and this together is an error.
  std::optional<NoiseModel> gyro_noise;
  std::string gyro_noise_source = "request";  ///< where gyro_noise came from, for reports
  /// The gyro noise in the units people write, e.g. a front end's options: when gyro_noise is not
  /// given, the non-zero ones are its model (noise_model.hpp white_gauss_markov_rrw_model).
  double arw_dpsh = 0.0;            ///< angle random walk (deg/sqrt(h))
  double gm_sigma_dph = 0.0;        ///< Gauss-Markov drift std (deg/h)
  double gm_tau_s = 0.0;            ///< Gauss-Markov correlation time (s)
  double rrw_dph_per_sqrt_h = 0.0;  ///< rate random walk (deg/h/sqrt(h))
  bool detect_disturbance = true;
  double window_s = 10.0;        ///< disturbance-detection window (s)
  double threshold_sigma = 5.0;  ///< disturbance threshold (sigma of a window mean)
  bool exclude_disturbed = false;
  /// Strapdown method (docs/alignment.md): auto (the default: static on a still base, kalman where
  /// the record shows base motion, decided from the data), static, inertial (inertial-frame fit) or
  /// kalman (filter + smoother). Every method states a sigma, from the noise model if one is given
  /// (never smaller than the data show) or from the data.
  std::string method = "auto";
  /// IMU grade preset (model/imu_grade.hpp: navigation, tactical, industrial, consumer) as the noise
  /// model; "" = none. Explicit noise figures win over the grade's.
  std::string imu_grade;
  /// Report when the forward (running) sigma first reached this (arcsec); unset = no target.
  std::optional<double> target_sigma_arcsec;
  double heading_interval_s = 1.0;  ///< inertial|kalman: spacing of the heading history (s)
  bool method_given = false;        ///< method was set explicitly (it applies to strapdown only)
  /// The reduction chain for the solved azimuth (conventional pole, geodetic, grid) and an
  /// instrument calibration to apply; empty = none (a scenario's [earth] polar motion still reduces
  /// to the conventional pole).
  ReductionRequest reduction;
  /// A log still being written (solve_log_live, solve/online.hpp): wait for more at its end; log
  /// "-" is standard input. idle_timeout_s > 0 ends when no new data came for that long.
  bool follow = false;
  double idle_timeout_s = 0.0;
  /// Called every 10^7 samples with the count so far (single-axis), e.g. for a progress line.
  std::function<void(long)> progress;
};

/// The solution and what it was solved with, for reports.
struct SolveOutcome {
  AzimuthSolution solution;
  double latitude_rad = 0.0;            ///< the site used
  std::optional<double> longitude_rad;  ///< the site's longitude, if given (flag or scenario)
  std::string schedule;                 ///< description: preset, scenario schedule, table or strapdown axes
  std::string noise_source;             ///< "" (none), "<scenario> [gyro.noise]" or gyro_noise_source
  std::optional<PolarMotion> scenario_polar_motion;  ///< the scenario's [earth] x_p, y_p, if non-zero
  std::optional<HeadingHistory> heading;             ///< strapdown: the heading against time
};

/// Fills every unset field of `settings` from `file` ([log] of a scenario): the request wins.
void merge_log_settings(LogSettings& settings, const LogSettings& file);

/// Applies `reduction` to a solved azimuth: subtracts the instrument constant (its sigma joins the
/// total in quadrature), then reduces to the conventional pole, the ellipsoid and the grid with
/// propagated sigmas (geodesy/reduction.hpp). Warnings (predicted EOP) join the solution's.
void reduce_solution(const ReductionRequest& reduction, SolveOutcome& outcome);

/// Solves the request: loads the scenario, merges its [log], checks the settings, reads the log
/// once (streamed, constant memory) and runs the single-axis (indexed or carousel) or strapdown
/// solver, then reduce_solution(). Accuracy: that of the solvers (solve.hpp, strapdown.hpp).
SolveOutcome solve_log(const SolveRequest& request);

}  // namespace meridian::inline solve
