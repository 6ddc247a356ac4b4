// meridian solve: flags -> SolveRequest -> solve_log (solve_request.hpp) -> report; with --follow,
// solve_log_live (solve/online.hpp) with an update line every --every-s of log time (docs/live.md).
#include <iostream>
#include <signal.h>
#include <unistd.h>

#include <fmt/format.h>

#include <atomic>
#include <cmath>
#include <cstdio>
#include <optional>

#include "cli_checks.hpp"
#include "commands.hpp"
#include "field_flags.hpp"
#include "log_flags.hpp"
#include "reduction_options.hpp"
#include "meridian/core/error.hpp"
#include "meridian/io/log_settings.hpp"
#include "meridian/model/scenario.hpp"
#include "meridian/solve/online.hpp"
#include "meridian/solve/solve_request.hpp"
#include "meridian/report/output.hpp"
#include "meridian/report/solve_report.hpp"

namespace meridian::cli {

namespace u = units;

namespace {

struct SolveOpts {
  SolveRequest req;
  std::string plot;
  bool json = false, strapdown = false, no_detect = false;
  double arw_dpsh = 0, gm_sigma_dph = 0, gm_tau_s = 0, rrw_dph_sqrt_h = 0;  // the noise flags
  // Live (--follow): LiveOptions and the request's follow fields.
  bool follow = false;
  double every_s = 1.0, idle_timeout_s = 0;
  std::optional<double> until_sigma_arcsec, max_duration_s;
  FieldFlags flags;
};

void add_site_options(CLI::App* cmd, SolveOpts& o) {
  SolveRequest& r = o.req;
  LogSettings& s = r.settings;
  FieldFlags& f = o.flags;
  cmd->add_option("log", r.log, "log file (CSV or whitespace-separated text); - for standard input")->required();
  cmd->add_option("--scenario", r.scenario,
                  "TOML scenario file: [site], [schedule] (the triads of each position index), [gyro.noise] and [log] "
                  "(these flags as keys; a flag given here wins)");
  cmd->add_option(f("--schedule", "schedule"), r.schedule,
                  "schedule preset: four-position, two-position, eight-position");
  cmd->add_option(f("--latitude-deg", "latitude_deg"), r.latitude_deg,
                  "astronomic latitude (deg); overrides the scenario's")
      ->check(in_range(-90, 90));
  cmd->add_option(f("--longitude-deg", "longitude_deg"), r.longitude_deg, "east longitude (deg)")
      ->check(in_range(-360, 360));
  cmd->add_option("--height-m", r.height_m, "ellipsoidal height (m), for normal gravity");
  cmd->add_flag(f("--strapdown", "strapdown"), o.strapdown,
                "3-axis IMU record: level from accelerometers, azimuth from the Earth rate");
  cmd->add_option(f("--axes", "axes"), s.axes,
                  "body axes of the IMU's x y z: three of R L F B U D, or NED, ENU (default RFU)");
  cmd->add_option(
         f("--method", "method"), r.method,
         "strapdown: auto (default: static on a still base, kalman where the record shows base motion; decided "
         "from the data), static, inertial (inertial-frame fit), kalman (filter + smoother) — docs/alignment.md")
      ->check(CLI::IsMember({"auto", "static", "inertial", "kalman"}));
  cmd->add_option(f("--imu-grade", "imu_grade"), r.imu_grade,
                  "strapdown noise model from an IMU grade: navigation, tactical, industrial, consumer (ARW, VRW, bias "
                  "instability, bias repeatability; explicit noise flags win) — docs/alignment.md")
      ->check(CLI::IsMember({"navigation", "tactical", "industrial", "consumer"}));
  cmd->add_option(f("--target-sigma-arcsec", "target_sigma_arcsec"), r.target_sigma_arcsec,
                  "strapdown: report when the forward (running) sigma first reached this (time_to_target_s)")
      ->check(positive(1e9));
  cmd->add_option("--heading-interval-s", r.heading_interval_s,
                  "strapdown inertial|kalman: spacing of heading_deg in --json (s)")
      ->check(positive(1e6));
  cmd->add_flag("--compensate-tilt-rate", r.compensate_tilt_rate,
                "strapdown: remove the tilt rate seen by the accelerometers");
  cmd->add_option(f("--table-mount", "table_mount"), s.table_mount,
                  "gyro triad \"IRA ORA SRA\" at table angle 0 (default \"+N +E +D\")");
  cmd->add_flag("--carousel", r.carousel, "continuous rotation: fit a sinusoid of rate against table angle");
  cmd->add_flag(f("--fit-drift", "fit_drift"), r.fit_drift, "also fit a linear drift of the bias in time");
  cmd->add_flag(f("--fit-g-sensitivity", "fit_g_sensitivity"), r.fit_g_sensitivity,
                "also fit the g-sensitivities P_SRA/H, P_IRA/H");
}

void add_log_options(CLI::App* cmd, SolveOpts& o) {
  LogSettings& s = o.req.settings;
  FieldFlags& f = o.flags;
  add_log_read_flags(cmd, s, f,
                     "sensor columns, each a gyro or an accelerometer by its unit (or use --gyro-column and "
                     "--accel-column)");
  cmd->add_option(f("--gyro-column", "gyro_column"), s.gyro_columns,
                  "gyro column(s): one, or x,y,z for strapdown (name or 1-based number)");
  cmd->add_option(f("--gyro-unit", "gyro_unit"), s.gyro_unit,
                  "rad/s, deg/h, deg/s, arcsec/s, arcsec/h (rates); rad, deg, arcsec, counts (increments); default "
                  "from the column name");
  cmd->add_option(f("--gyro-scale-rad", "gyro_scale_rad"), s.gyro_scale_rad, "rad per count for --gyro-unit counts");
  cmd->add_option(f("--accel-column", "accel_column"), s.accel_columns, "accelerometer columns x,y,z (strapdown)");
  cmd->add_option(f("--accel-unit", "accel_unit"), s.accel_unit, "m/s^2, g (specific force); m/s, counts (increments)");
  cmd->add_option(f("--accel-scale-m-s", "accel_scale_m_s"), s.accel_scale_m_s,
                  "m/s per count for --accel-unit counts");
  cmd->add_option(f("--position-column", "position_column"), s.position_column,
                  "1-based position index column (default position)");
  cmd->add_option(f("--table-angle-column", "table_angle_column"), s.table_angle_column,
                  "indexing-table angle column (instead of a position index)");
  cmd->add_option(f("--table-angle-unit", "table_angle_unit"), s.table_angle_unit, "deg (default), rad, arcsec, urad");
  cmd->add_option(f("--tilt-north-column", "tilt_north_column"), s.tilt_north_column,
                  "tiltmeter: tilt about the platform x (North) axis");
  cmd->add_option(f("--tilt-east-column", "tilt_east_column"), s.tilt_east_column,
                  "tiltmeter: tilt about the platform y (East) axis");
  cmd->add_option(f("--tilt-unit", "tilt_unit"), s.tilt_unit, "arcsec (default), urad, rad, deg");
  cmd->add_option(f("--tilt-rate", "tilt_rate"), s.tilt_rate,
                  "tiltmeter tilt rate of a dwell: slope (least squares, default) or integrated (the tilt change "
                  "the gyro integrates; sway and bumps)")
      ->check(CLI::IsMember({"slope", "integrated"}));
  cmd->add_option(f("--max-gap-factor", "max_gap_factor"), s.max_gap_factor,
                  "a time step longer than this times the first one is a gap (default 1.5)")
      ->check(in_range(1, 1e6));
}

void add_noise_options(CLI::App* cmd, SolveOpts& o) {
  LogSettings& s = o.req.settings;
  FieldFlags& f = o.flags;
  f("--arw-dpsh/--gm-sigma-dph/--gm-tau-s/--rrw-dph-sqrt-h", "gyro_noise");
  cmd->add_option("--arw-dpsh", o.arw_dpsh, "noise model: angle random walk (deg/sqrt(h))");
  cmd->add_option("--gm-sigma-dph", o.gm_sigma_dph, "noise model: Gauss-Markov drift std (deg/h)");
  cmd->add_option("--gm-tau-s", o.gm_tau_s, "noise model: Gauss-Markov correlation time (s)");
  cmd->add_option("--rrw-dph-sqrt-h", o.rrw_dph_sqrt_h, "noise model: rate random walk (deg/h/sqrt(h))");
  cmd->add_option(f("--vrw-m-s-sqrt-h", "vrw_m_s_sqrt_h"), s.vrw_m_s_sqrt_h,
                  "strapdown noise model: velocity random walk (m/s/sqrt(h))");
  cmd->add_option(f("--gyro-bias-sigma-dph", "gyro_bias_sigma_dph"), s.gyro_bias_sigma_dph,
                  "strapdown: 1 sigma per axis of the constant gyro bias (deg/h), added to the stated sigma");
  cmd->add_option(
      f("--accel-bias-sigma-ug", "accel_bias_sigma_ug"), s.accel_bias_sigma_ug,
      "strapdown: 1 sigma per axis of the constant accelerometer bias (micro-g), added to the stated sigma");
  cmd->add_option(f("--window-s", "window_s"), s.window_s, "disturbance-detection window (s, default 10)")
      ->check(in_range(1e-3, 1e7));
  cmd->add_option("--threshold-sigma", o.req.threshold_sigma,
                  "disturbance threshold in sigma of a window mean (default 5)")
      ->check(in_range(0.1, 1e6));
  cmd->add_flag(f("--exclude-disturbed", "exclude_disturbed"), o.req.exclude_disturbed,
                "leave disturbed windows out of the solve");
  cmd->add_flag("--no-disturbance-detection", o.no_detect, "skip disturbance detection");
}

void add_live_options(CLI::App* cmd, SolveOpts& o) {
  FieldFlags& f = o.flags;
  const std::string group = "Live: a log still being written (docs/live.md)";
  CLI::Option* follow =
      cmd->add_flag(f("--follow", "follow"), o.follow,
                    "read LOG (a file still being written, or - for a pipe) as it grows: an estimate every --every-s, "
                    "the final one at the end of the input, --idle-timeout-s, --until-sigma-arcsec, "
                    "--max-duration-s or Ctrl-C")
          ->group(group);
  cmd->add_option(f("--every-s", "every_s"), o.every_s, "log time between two updates (s, default 1)")
      ->check(positive(1e9))
      ->needs(follow)
      ->group(group);
  cmd->add_option(f("--until-sigma-arcsec", "until_sigma_arcsec"), o.until_sigma_arcsec,
                  "finish as soon as the 1 sigma is at most this (arcsec)")
      ->check(positive(1e9))
      ->needs(follow)
      ->group(group);
  cmd->add_option(f("--idle-timeout-s", "idle_timeout_s"), o.idle_timeout_s,
                  "finish when no new data came for this long (s, wall-clock; default: wait on)")
      ->check(positive(1e9))
      ->needs(follow)
      ->group(group);
  cmd->add_option(f("--max-duration-s", "max_duration_s"), o.max_duration_s,
                  "finish at this much log time from the first sample (s)")
      ->check(positive(1e12))
      ->needs(follow)
      ->group(group);
}

// The flags that are not request fields as such: the noise flags become a NoiseModel here.
SolveRequest request_of(const SolveOpts& o, const CLI::App* cmd) {
  SolveRequest r = o.req;
  r.method_given = cmd->count("--method") > 0;
  if (o.strapdown) r.settings.strapdown = true;
  r.detect_disturbance = !o.no_detect;
  const NoiseModel m = white_gauss_markov_rrw_model(o.arw_dpsh * u::deg_per_sqrt_h, o.gm_sigma_dph * u::deg_per_h,
                                                    o.gm_tau_s, o.rrw_dph_sqrt_h * u::deg_per_h_sqrt_h);
  if (!m.empty()) r.gyro_noise = m;
  r.gyro_noise_source = "flags";
  if (::isatty(2)) r.progress = [](long k) { std::cerr << fmt::format("\r{} samples…", k) << std::flush; };
  return r;
}

// --follow: SIGINT and SIGTERM end the live solve with the estimate of what was read. The
// handler only records the signal (installed without SA_RESTART, so that a wait for input returns
// EINTR and asks LiveOptions::stop at once).
std::atomic<int> g_signal{0};
extern "C" void on_stop_signal(int sig) { g_signal.store(sig); }

void install_stop_handlers() {
  struct sigaction sa {};
  sa.sa_handler = on_stop_signal;
  sigemptyset(&sa.sa_mask);
  // No SA_RESTART; SA_RESETHAND: the first signal asks for the final estimate, a second one (the
  // default action again) ends the process at once, should the finish take too long.
  sa.sa_flags = SA_RESETHAND;
  ::sigaction(SIGINT, &sa, nullptr);
  ::sigaction(SIGTERM, &sa, nullptr);
}

// Live output goes straight to standard output, a line at a time: meridian.cpp holds std::cout
// until a command ends, which suits a result, not a stream of updates.
void emit(const std::string& text) {
  std::fwrite(text.data(), 1, text.size(), stdout);
  std::fflush(stdout);
}

const char* end_name(LiveEnd e) {
  switch (e) {
    case LiveEnd::target_met:
      return "the 1 sigma reached --until-sigma-arcsec";
    case LiveEnd::max_duration:
      return "--max-duration-s of log time read";
    case LiveEnd::idle_timeout:
      return "no new data for --idle-timeout-s";
    case LiveEnd::stopped:
      return "stopped by a signal";
    case LiveEnd::input_error:
      return "a bad line";
    default:
      return "end of the input";
  }
}

int run_follow(const SolveOpts& o, const CLI::App* cmd) {
  SolveRequest req = request_of(o, cmd);
  req.follow = true;
  req.idle_timeout_s = o.idle_timeout_s;
  req.progress = nullptr;  // the update lines are the progress
  LiveOptions live;
  live.every_s = o.every_s;
  live.until_sigma_arcsec = o.until_sigma_arcsec;
  live.max_duration_s = o.max_duration_s;
  live.stop = [] { return g_signal.load() != 0; };
  bool head = false;
  const SolveContext update_ctx{o.req.log, 0, std::nullopt, "", ""};
  live.on_update = [&](const OnlineEstimate& e) {
    if (o.json) {
      emit(live_update_json(update_ctx, e) + "\n");
      return;
    }
    if (!head) emit(live_table_head(e.current_position || e.next_position));
    head = true;
    emit(live_table_row(e));
  };
  g_signal.store(0);
  install_stop_handlers();
  const auto signal_status = [] { return 128 + (g_signal.load() ? g_signal.load() : SIGINT); };
  LiveOutcome lo;
  try {
    lo = solve_log_live(req, live);
  } catch (const Error& e) {
    if (g_signal.load() == 0) throw Error(o.flags.message(e));
    // Stopped before there was anything to solve (e.g. before the header arrived).
    std::cerr << "meridian: stopped by a signal: " << o.flags.message(e) << "\n";
    return signal_status();
  }
  SolveOutcome& out = lo.outcome;
  AzimuthSolution& sol = out.solution;
  const std::vector<std::string> fields = o.flags.fields();
  for (auto& w : sol.warnings) w = o.flags.rename(w, fields);
  const SolveContext ctx{o.req.log, out.latitude_rad, out.longitude_rad, out.noise_source, out.schedule};
  const HeadingHistory* heading = out.heading ? &*out.heading : nullptr;
  // The final estimate: the batch solve of what was read (up to the bad line on an input error).
  std::string final_text;
  try {
    final_text = o.json ? solve_json_line(ctx, sol, heading) + "\n"
                        : std::string(head ? "\n" : "") + solve_table(ctx, sol, heading);
  } catch (const Error& e) {
    if (lo.end != LiveEnd::input_error) throw;
    final_text.clear();  // nothing could be solved before the bad line
  }
  if (lo.end == LiveEnd::input_error) {
    std::cerr << warning_lines(sol.warnings);
    emit(final_text);
    // Exit 1, as for every bad input (meridian.cpp); the estimate above is of the lines before it.
    std::cerr << "meridian: error: " << lo.input_error
              << (final_text.empty() ? " (nothing solved before it)\n"
                                     : " (the estimate printed is of the lines before it)\n");
    return 1;
  }
  std::cerr << warning_lines(sol.warnings);
  if (lo.end != LiveEnd::input_end) std::cerr << "meridian: finished: " << end_name(lo.end) << "\n";
  emit(final_text);
  if (!o.plot.empty()) {  // after a signal too: the picture of what was read
    if (sol.dwells.empty() && sol.windows.empty() && !(heading && heading->t_s.size() > 1))
      throw Error("--plot: nothing to plot");
    solve_plot(o.plot, ctx, sol, heading);  // atomically, renamed into place when the command ends
  }
  return lo.end == LiveEnd::stopped ? signal_status() : 0;
}

int run(const SolveOpts& o, const CLI::App* cmd) {
  if (o.follow) return run_follow(o, cmd);
  SolveOutcome out;
  try {
    out = solve_log(request_of(o, cmd));
  } catch (const Error& e) {
    throw Error(o.flags.message(e));
  }
  if (out.solution.samples_used >= 10000000 && ::isatty(2)) std::cerr << "\n";
  AzimuthSolution& sol = out.solution;
  // Warnings are text, not structured yet: the fields that have a flag here are written as flags.
  const std::vector<std::string> fields = o.flags.fields();
  for (auto& w : sol.warnings) w = o.flags.rename(w, fields);
  const SolveContext ctx{o.req.log, out.latitude_rad, out.longitude_rad, out.noise_source, out.schedule};
  if (!o.plot.empty()) {
    const HeadingHistory* heading = out.heading ? &*out.heading : nullptr;
    if (sol.dwells.empty() && sol.windows.empty() && !(heading && heading->t_s.size() > 1))
      throw Error("--plot: nothing to plot");
    solve_plot(o.plot, ctx, sol, heading);
  }
  std::cerr << warning_lines(sol.warnings);
  std::cout << (o.json ? solve_json(ctx, sol, out.heading ? &*out.heading : nullptr) + "\n"
                       : solve_table(ctx, sol, out.heading ? &*out.heading : nullptr));
  return 0;
}

}  // namespace

Runner register_solve(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "solve", "Solve a recorded log for azimuth: single-axis indexed/carousel or strapdown IMU (docs/solve.md)");
  auto o = std::make_shared<SolveOpts>();
  add_site_options(cmd, *o);
  add_log_options(cmd, *o);
  add_noise_options(cmd, *o);
  add_live_options(cmd, *o);
  cmd->add_option("--plot", o->plot, "write rates and residuals as an SVG (gnuplot)");
  add_reduction_options(cmd, o->req.reduction, o->flags);
  cmd->add_flag("--json", o->json,
                "print one JSON object instead of a table (--follow: one per update and the final one, a line each)");
  return [o, cmd]() { return run(*o, cmd); };
}

}  // namespace meridian::cli
