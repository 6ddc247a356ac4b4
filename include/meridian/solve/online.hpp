#pragma once
/// \file online.hpp
/// Live north finding: the azimuth and its sigma while the record grows (docs/live.md; the API:
/// docs/live-api.md).
///
/// OnlineSolver wraps the streaming solvers (solve.hpp IndexedSolver and CarouselSolver,
/// strapdown.hpp StrapdownSolver, alignment.hpp AlignmentSolver) behind push()/estimate(): samples
/// arrive in any chunking, estimate() is cheap at any moment, and finish() is the batch solve of
/// the same samples (the same object runs the batch finish, so the final result is the batch one).
///  - indexed: each finished dwell enters the estimate (the dwell in progress does not, so that the
///    live estimate is the batch solve of the dwells finished so far);
///  - carousel and strapdown static: the estimate of the samples so far;
///  - strapdown inertial, kalman and auto: a causal forward error-state filter started after a
///    warm-up (its nominal attitude from the inertial fit of the warm-up epochs), sigma from its
///    covariance; the smoother and the data-driven sigma of the batch run in finish(). The
///    warm-up is min_duration_s (60 s) and at least 10 epochs; inertial's live estimate is this
///    filter too (method "kalman-forward"), not the running Wahba fit.
///  - carousel and static: estimate() runs finish() on a copy of the state; indexed: on a copy of
///    the finished dwells, once per finished dwell (kept until the next).
/// Work per sample is that of the batch solver; memory is constant except the alignment's store of
/// decimated epochs (alignment.hpp; 320 B per epoch, 1.15 MB per hour at 1-s epochs), which
/// finish() needs, and the indexed solver's per-dwell moments.

#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <span>
#include <string>

#include "meridian/io/log.hpp"
#include "meridian/solve/alignment.hpp"
#include "meridian/solve/solve.hpp"
#include "meridian/solve/solve_request.hpp"
#include "meridian/solve/strapdown.hpp"

namespace meridian::inline solve {

/// warming_up: no heading yet (too few positions or samples); converging: a heading and sigma;
/// disturbed: the last detection window (or the Kalman innovation test) flags base motion or a
/// disturbance; target_met: sigma <= the target (set_target_sigma).
enum class OnlineState { warming_up, converging, disturbed, target_met };
/// "warming_up", "converging", "disturbed", "target_met".
const char* online_state_name(OnlineState s);

struct OnlineEstimate {
  double t_s = 0;                                                 ///< log time of the last sample pushed (s)
  bool valid = false;                                             ///< a heading exists (false while warming up)
  double azimuth_rad = std::numeric_limits<double>::quiet_NaN();  ///< [0, 2 pi)
  double sigma_rad = std::numeric_limits<double>::quiet_NaN();    ///< stated 1 sigma (total_sigma form)
  long samples = 0;                                               ///< samples that entered the estimate
  OnlineState state = OnlineState::warming_up;
  std::string method;                   ///< the estimator behind this estimate ("least-squares", "kalman-forward", ...)
  std::optional<int> current_position;  ///< indexed: the position of the dwell in progress (1-based)
  std::optional<int> next_position;     ///< indexed: the position expected next (1-based)
};

class OnlineSolver {
 public:
  /// Single-axis: indexed, or carousel when config.carousel.
  OnlineSolver(SingleAxisConfig config, std::string source);
  /// Strapdown with the alignment method of `options` (static, inertial, kalman, auto).
  OnlineSolver(StrapdownConfig config, AlignmentOptions options, std::string source);
  ~OnlineSolver();
  OnlineSolver(OnlineSolver&&) noexcept;
  OnlineSolver& operator=(OnlineSolver&&) noexcept;

  /// Samples in time order (LogReader's SI), in any chunking.
  void push(const LogSample& s);
  void push(std::span<const LogSample> samples);
  /// sigma <= this (rad) makes the state target_met; 0 = no target.
  void set_target_sigma(double sigma_rad);
  /// The estimate of what was pushed so far. Cheap: no pass over the record.
  OnlineEstimate estimate() const;
  /// The batch solution of every sample pushed (the same as the batch solver's finish()); the
  /// solver cannot be pushed to afterwards. Throws meridian::Error as the batch solver does.
  AzimuthSolution finish(long rows_read, long last_line);
  /// Strapdown inertial/kalman/auto: the heading history of the batch finish (after finish()).
  const std::optional<HeadingHistory>& heading() const;

  struct Impl;  ///< opaque (src/solve/online.cpp)

 private:
  std::unique_ptr<Impl> impl_;
};

/// The online solver a request describes: the site, schedule, noise, method and settings resolved
/// as solve_log resolves them, without reading the request's log (added beside solve_log_live for
/// front ends that feed the samples themselves, e.g. Python's OnlineSolver, so that their final
/// result is the batch solve of the same request). Set the log's columns' units in the request as
/// for a file (time_column must be given or the log is not looked at for one). `source` names the
/// samples in messages.
OnlineSolver online_solver_for(const SolveRequest& request, const std::string& source);

/// How a live solve ends.
enum class LiveEnd { input_end, target_met, max_duration, idle_timeout, stopped, input_error };

struct LiveOptions {
  double every_s = 1.0;                                  ///< log time between updates (s)
  std::optional<double> until_sigma_arcsec;              ///< finish when sigma <= this
  std::optional<double> max_duration_s;                  ///< finish at this much log time (from the first sample)
  std::function<void(const OnlineEstimate&)> on_update;  ///< called every every_s of log time
  /// Polled between samples and while waiting for input: true = finish now (a signal). A text log
  /// is read on a thread of its own (io/read_ahead.hpp), which polls it too while it waits: it
  /// must be safe to call from another thread (an atomic flag, as io/stop_signals.hpp gives).
  std::function<bool()> stop;
};

struct LiveOutcome {
  SolveOutcome outcome;  ///< the final solve of what was read (as solve_log would give for it)
  LiveEnd end = LiveEnd::input_end;
  /// input_error: the message of the bad line (naming file and line); outcome holds what was solved up to it.
  std::string input_error;
};

/// solve_log (solve_request.hpp) with updates while it reads: the request's log may be "-"
/// (standard input) or a file still being written (request.follow: read what is there, then wait
/// for more; request.idle_timeout_s). Run to the end of the input, the outcome equals solve_log's.
LiveOutcome solve_log_live(const SolveRequest& request, const LiveOptions& live);

}  // namespace meridian::inline solve
