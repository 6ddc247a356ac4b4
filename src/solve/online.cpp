// Live north finding (solve/online.hpp; docs/live-api.md): the streaming solvers behind
// push()/estimate(), and solve_log_live, which reads a log the way solve_log does (the same
// prepared request: solve/detail/request_detail.hpp) with an update every every_s of log time.
#include "meridian/solve/online.hpp"

#include <atomic>
#include <cmath>
#include <fmt/format.h>
#include <functional>
#include <thread>

#include "meridian/core/enum_names.hpp"
#include "meridian/core/error.hpp"
#include "meridian/core/units.hpp"
#include "solve/detail/alignment_detail.hpp"
#include "solve/detail/live_filter.hpp"
#include "solve/detail/request_detail.hpp"

namespace meridian::inline solve {

namespace u = units;

namespace {
constexpr EnumName<OnlineState> kStateNames[] = {{OnlineState::warming_up, "warming_up"},
                                                 {OnlineState::converging, "converging"},
                                                 {OnlineState::disturbed, "disturbed"},
                                                 {OnlineState::target_met, "target_met"}};
}  // namespace

const char* online_state_name(OnlineState s) { return enum_name(kStateNames, s).data(); }

struct OnlineSolver::Impl {
  enum class Kind { single_axis, strapdown_static, alignment } kind;
  std::string source;
  double target_sigma = 0;
  long n = 0, last_line = 0;
  double t_last = 0;
  bool finished = false;
  int positions = 0;  // indexed by a position column: the schedule's length (0 otherwise)
  double window_s = 10;
  std::unique_ptr<SingleAxisSolver> single;
  std::unique_ptr<StrapdownSolver> still;
  std::unique_ptr<AlignmentSolver> align;
  std::unique_ptr<alignment_detail::LiveFilter> forward;  // inertial, kalman, auto: the live estimate
  std::size_t epochs_seen = 1;
  long samples_at_epoch = 0;
  std::optional<HeadingHistory> heading;
  // indexed: the estimate changes only when a dwell finishes; it is kept until then.
  mutable int cached_dwells = -1;
  mutable OnlineEstimate cached;

  void check_open() const {
    if (finished) throw Error("the online solver was finished: it cannot take more samples");
  }
  void add(const LogSample& s) {
    if (single)
      single->add(s);
    else if (still)
      still->add(s);
    else
      align->add(s);
    ++n;
    if (align && align->epochs().size() != epochs_seen) {  // an epoch was made: one filter step
      epochs_seen = align->epochs().size();
      samples_at_epoch = n;
      forward->advance(align->epochs(), align->mean_second_differences(), align->sample_interval_s());
    }
    t_last = s.t_s;
    last_line = s.line;
  }
  // The estimate of a solution: heading and stated sigma; disturbed when a disturbance ends in the
  // solution's last detection window.
  OnlineEstimate from_solution(const AzimuthSolution& sol) const {
    OnlineEstimate e;
    e.method = sol.method;
    e.azimuth_rad = sol.azimuth_rad;
    e.sigma_rad = total_sigma(sol);
    e.samples = sol.samples_used;
    e.valid = std::isfinite(e.azimuth_rad) && std::isfinite(e.sigma_rad) && e.sigma_rad > 0;
    if (!e.valid) {
      e.azimuth_rad = e.sigma_rad = std::numeric_limits<double>::quiet_NaN();
      e.samples = 0;
      return e;
    }
    bool disturbed = false;
    if (!sol.windows.empty()) {
      disturbed = sol.windows.back().disturbed;
    } else {
      for (const auto& d : sol.disturbances)
        if (d.t_end_s >= sol.t_last_s - window_s) disturbed = true;
    }
    e.state = disturbed ? OnlineState::disturbed : OnlineState::converging;
    return e;
  }
  OnlineEstimate solve_now() const {
    try {
      if (single && single->indexed()) {
        const IndexedSolver& ix = *single->indexed();
        if (ix.finished_dwells() < 2) return OnlineEstimate{};
        return from_solution(ix.solve_finished_dwells(n, last_line));
      }
      if (single) return from_solution(CarouselSolver(*single->carousel()).finish(n, last_line));
      if (still) return from_solution(still->finish(n, last_line));  // finish() leaves the solver as it is
      if (forward && forward->ready()) {
        OnlineEstimate e;
        e.method = "kalman-forward";
        e.azimuth_rad = forward->heading_rad();
        e.sigma_rad = forward->sigma_rad();
        e.samples = samples_at_epoch;
        e.valid = std::isfinite(e.azimuth_rad) && std::isfinite(e.sigma_rad) && e.sigma_rad > 0;
        if (!e.valid) return OnlineEstimate{};
        e.state = forward->disturbed() ? OnlineState::disturbed : OnlineState::converging;
        return e;
      }
    } catch (const Error&) {
      // Not solvable yet (too few positions or samples, an unobservable parameter): warming up.
    }
    return OnlineEstimate{};
  }
};

OnlineSolver::OnlineSolver(SingleAxisConfig config, std::string source) : impl_(std::make_unique<Impl>()) {
  Impl& I = *impl_;
  I.kind = Impl::Kind::single_axis;
  I.source = source;
  I.window_s = config.window_s;
  if (!config.carousel && !config.table_mount) I.positions = static_cast<int>(config.triads.size());
  I.single = std::make_unique<SingleAxisSolver>(std::move(config), std::move(source));
}

OnlineSolver::OnlineSolver(StrapdownConfig config, AlignmentOptions options, std::string source)
    : impl_(std::make_unique<Impl>()) {
  Impl& I = *impl_;
  I.source = source;
  I.window_s = config.window_s;
  if (options.method == AlignmentMethod::static_base) {
    I.kind = Impl::Kind::strapdown_static;
    I.still = std::make_unique<StrapdownSolver>(std::move(config), std::move(source));
  } else {
    I.kind = Impl::Kind::alignment;
    I.forward = std::make_unique<alignment_detail::LiveFilter>(config, options);
    I.align = std::make_unique<AlignmentSolver>(std::move(config), options, std::move(source));
  }
}

OnlineSolver::~OnlineSolver() = default;
OnlineSolver::OnlineSolver(OnlineSolver&&) noexcept = default;
OnlineSolver& OnlineSolver::operator=(OnlineSolver&&) noexcept = default;

void OnlineSolver::push(const LogSample& s) {
  impl_->check_open();
  impl_->add(s);
}

void OnlineSolver::push(std::span<const LogSample> samples) {
  impl_->check_open();
  for (const LogSample& s : samples) impl_->add(s);
}

void OnlineSolver::set_target_sigma(double sigma_rad) {
  if (!(sigma_rad >= 0) || !std::isfinite(sigma_rad))
    throw Error(fmt::format("target sigma {}: expected a sigma >= 0 (0 = no target)", sigma_rad));
  impl_->target_sigma = sigma_rad;
}

OnlineEstimate OnlineSolver::estimate() const {
  const Impl& I = *impl_;
  OnlineEstimate e;
  if (I.single && I.single->indexed()) {
    const IndexedSolver& ix = *I.single->indexed();
    if (ix.finished_dwells() != I.cached_dwells) {
      I.cached = I.solve_now();
      I.cached_dwells = ix.finished_dwells();
    }
    e = I.cached;
    if (const int p = ix.current_position(); p > 0) {
      e.current_position = p;
      if (I.positions > 0) e.next_position = p % I.positions + 1;
    }
  } else {
    e = I.solve_now();
  }
  e.t_s = I.t_last;
  if (e.valid && e.state == OnlineState::converging && I.target_sigma > 0 && e.sigma_rad <= I.target_sigma)
    e.state = OnlineState::target_met;
  return e;
}

AzimuthSolution OnlineSolver::finish(long rows_read, long last_line) {
  Impl& I = *impl_;
  I.check_open();
  I.finished = true;
  if (I.single) return I.single->finish(rows_read, last_line);
  if (I.still) {
    AlignmentSolution al = alignment_detail::static_alignment_solution(I.still->finish(rows_read, last_line));
    I.heading = std::move(al.heading);
    return std::move(al.azimuth);
  }
  AlignmentSolution al = I.align->finish(rows_read, last_line);
  I.heading = std::move(al.heading);
  return std::move(al.azimuth);
}

const std::optional<HeadingHistory>& OnlineSolver::heading() const { return impl_->heading; }

OnlineSolver online_solver_for(const SolveRequest& request, const std::string& source) {
  const detail::PreparedSolve p = detail::prepare_solve(request, FollowOptions{}, false);
  OnlineSolver solver = p.strapdown ? OnlineSolver(p.strap, p.alignment, source) : OnlineSolver(p.single_axis, source);
  if (request.target_sigma_arcsec) solver.set_target_sigma(*request.target_sigma_arcsec * u::arcsec);
  return solver;
}

LiveOutcome solve_log_live(const SolveRequest& request, const LiveOptions& live) {
  if (!(live.every_s > 0) || !std::isfinite(live.every_s))
    throw Error::about("every_s", fmt::format("every_s {}: expected an update interval > 0 s", live.every_s));
  if (live.until_sigma_arcsec && !(*live.until_sigma_arcsec > 0 && std::isfinite(*live.until_sigma_arcsec)))
    throw Error::about("until_sigma_arcsec",
                       fmt::format("until_sigma_arcsec {}: expected a sigma > 0", *live.until_sigma_arcsec));
  if (live.max_duration_s && !(*live.max_duration_s > 0))
    throw Error::about("max_duration_s",
                       fmt::format("max_duration_s {}: expected a duration > 0 s", *live.max_duration_s));
  // A text log, with two cores or more, is read and parsed on a thread of its own, ahead of the
  // solver (io/read_ahead.hpp): reading text is most of a live solve's work. (A binary record's
  // reading is cheap: a first version of the read-ahead made binary static slower, 16 to 9-10 M
  // rows/s.) `cancel` ends the reader's waits for input when the solve ends first.
  auto cancel = std::make_shared<std::atomic<bool>>(false);
  std::function<bool()> stop = [cancel, user = live.stop] { return cancel->load() || (user && user()); };
  detail::PreparedSolve p =
      detail::prepare_solve(request, FollowOptions{request.follow, request.idle_timeout_s, std::move(stop)});
  LogReader& reader = *p.reader;
  if (std::thread::hardware_concurrency() >= 2 && reader.format().find("text") != std::string::npos)
    reader.read_ahead(cancel);
  OnlineSolver solver =
      p.strapdown ? OnlineSolver(p.strap, p.alignment, p.solver_source) : OnlineSolver(p.single_axis, p.solver_source);
  if (live.until_sigma_arcsec) solver.set_target_sigma(*live.until_sigma_arcsec * u::arcsec);
  LiveOutcome lo;
  LogSample s;
  bool first = true;
  double t0 = 0, next_update = 0;
  long k = 0;
  try {
    while (true) {
      if (live.stop && live.stop()) {
        lo.end = LiveEnd::stopped;
        break;
      }
      if (!reader.next(s)) {
        lo.end = LiveEnd::input_end;
        if (live.stop && live.stop())
          lo.end = LiveEnd::stopped;
        else if (request.follow && reader.ended_by_wait())
          lo.end = LiveEnd::idle_timeout;  // the wait ended it, and not by stop(): idle
        break;
      }
      if (first) {
        first = false;
        t0 = s.t_s;
        next_update = t0 + live.every_s;
      }
      if (live.max_duration_s && s.t_s - t0 > *live.max_duration_s) {
        lo.end = LiveEnd::max_duration;
        break;
      }
      solver.push(s);
      if (request.progress && (++k % 10000000) == 0) request.progress(k);
      if (s.t_s >= next_update) {
        // Several intervals without a sample (a gap) give one update, at the next interval's end.
        next_update += live.every_s * std::max(1.0, std::floor((s.t_s - next_update) / live.every_s) + 1.0);
        const OnlineEstimate e = solver.estimate();
        if (live.on_update) live.on_update(e);
        if (live.until_sigma_arcsec && e.state == OnlineState::target_met) {
          lo.end = LiveEnd::target_met;
          break;
        }
      }
    }
  } catch (const Error& e) {
    // A bad line: the outcome is the solve of what was read before it.
    lo.end = LiveEnd::input_error;
    lo.input_error = e.what();
  }
  try {
    p.out.solution = solver.finish(reader.rows_read(), reader.line());
  } catch (const Error& e) {
    if (lo.end != LiveEnd::input_error) throw;
    // Too little before the bad line to solve anything: the bad line is the error to report.
    throw Error(lo.input_error + " (nothing could be solved before it: " + e.what() + ")");
  }
  p.out.heading = solver.heading();
  reduce_solution(request.reduction, p.out);
  lo.outcome = std::move(p.out);
  return lo;
}

}  // namespace meridian::inline solve
