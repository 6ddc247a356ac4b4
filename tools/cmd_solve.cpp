// meridian solve: flags -> SolveRequest -> solve_print (report/solve_output.hpp) -> print; with
// --follow, solve_live_print: an update line every --every-s of log time (docs/live.md).
#include <cstdio>

#include "commands.hpp"
#include "meridian/core/error.hpp"
#include "meridian/io/stop_signals.hpp"
#include "meridian/report/solve_output.hpp"

namespace meridian::cli {

namespace {

struct SolveOpts {
  SolveRequest req;
  LiveOptions live;  // --follow: with the request's follow and idle_timeout_s
  std::string plot;
  bool json = false, strapdown = false, no_detect = false;
};

// The flags in --help order: the site and schedule, how to read the log, the noise model and the
// disturbance detection.
void add_options(CLI::App* cmd, SolveOpts& o, FieldFlags& f) {
  const FieldOptions opt{cmd, f};
  SolveRequest& r = o.req;
  LogSettings& s = r.settings;
  cmd->add_option("log", r.log, "log file (CSV or whitespace-separated text); - for standard input")->required();
  cmd->add_option("--scenario", r.scenario,
                  "TOML scenario file: [site], [schedule] (the triads of each position index), [gyro.noise] and [log] "
                  "(these flags as keys; a flag given here wins)");
  opt("--schedule", r.schedule, "schedule preset: four-position, two-position, eight-position");
  opt("--latitude-deg", r.latitude_deg, "astronomic latitude (deg); overrides the scenario's")
      ->check(in_range(-90, 90));
  opt("--longitude-deg", r.longitude_deg, "east longitude (deg)")->check(in_range(-360, 360));
  opt("--height-m", r.height_m, "ellipsoidal height (m), for normal gravity");
  opt("--strapdown", o.strapdown, "3-axis IMU record: level from accelerometers, azimuth from the Earth rate");
  opt("--axes", s.axes, "body axes of the IMU's x y z: three of R L F B U D, or NED, ENU (default RFU)");
  opt("--method", r.method,
      "strapdown: auto (default: static on a still base, kalman where the record shows base motion; decided "
      "from the data), static, inertial (inertial-frame fit), kalman (filter + smoother) — docs/alignment.md")
      ->check(CLI::IsMember({"auto", "static", "inertial", "kalman"}));
  opt("--imu-grade", r.imu_grade,
      "strapdown noise model from an IMU grade: navigation, tactical, industrial, consumer (ARW, VRW, bias "
      "instability, bias repeatability; explicit noise flags win) — docs/alignment.md")
      ->check(CLI::IsMember({"navigation", "tactical", "industrial", "consumer"}));
  opt("--target-sigma-arcsec", r.target_sigma_arcsec,
      "strapdown: report when the forward (running) sigma first reached this (time_to_target_s)")
      ->check(positive(1e9));
  opt("--heading-interval-s", r.heading_interval_s, "strapdown inertial|kalman: spacing of heading_deg in --json (s)")
      ->check(positive(1e6));
  opt("--compensate-tilt-rate", r.compensate_tilt_rate, "strapdown: remove the tilt rate seen by the accelerometers");
  opt("--table-mount", s.table_mount, "gyro triad \"IRA ORA SRA\" at table angle 0 (default \"+N +E +D\")");
  cmd->add_flag("--carousel", r.carousel, "continuous rotation: fit a sinusoid of rate against table angle");
  opt("--fit-drift", r.fit_drift, "also fit a linear drift of the bias in time");
  opt("--fit-g-sensitivity", r.fit_g_sensitivity, "also fit the g-sensitivities P_SRA/H, P_IRA/H");

  add_log_read_flags(cmd, s, f,
                     "sensor columns, each a gyro or an accelerometer by its unit (or use --gyro-column and "
                     "--accel-column)");
  opt("--gyro-column", s.gyro_columns, "gyro column(s): one, or x,y,z for strapdown (name or 1-based number)");
  opt("--gyro-unit", s.gyro_unit,
      "rad/s, deg/h, deg/s, arcsec/s, arcsec/h (rates); rad, deg, arcsec, counts (increments); default from the "
      "column name");
  opt("--gyro-scale-rad", s.gyro_scale_rad, "rad per count for --gyro-unit counts");
  opt("--accel-column", s.accel_columns, "accelerometer columns x,y,z (strapdown)");
  opt("--accel-unit", s.accel_unit, "m/s^2, g (specific force); m/s, counts (increments)");
  opt("--accel-scale-m-s", s.accel_scale_m_s, "m/s per count for --accel-unit counts");
  opt("--position-column", s.position_column, "1-based position index column (default position)");
  opt("--table-angle-column", s.table_angle_column, "indexing-table angle column (instead of a position index)");
  opt("--table-angle-unit", s.table_angle_unit, "deg (default), rad, arcsec, urad");
  opt("--tilt-north-column", s.tilt_north_column, "tiltmeter: tilt about the platform x (North) axis");
  opt("--tilt-east-column", s.tilt_east_column, "tiltmeter: tilt about the platform y (East) axis");
  opt("--tilt-unit", s.tilt_unit, "arcsec (default), urad, rad, deg");
  opt("--tilt-rate", s.tilt_rate,
      "tiltmeter tilt rate of a dwell: slope (least squares, default) or integrated (the tilt change the gyro "
      "integrates; sway and bumps)")
      ->check(CLI::IsMember({"slope", "integrated"}));
  opt("--max-gap-factor", s.max_gap_factor, "a time step longer than this times the first one is a gap (default 1.5)")
      ->check(in_range(1, 1e6));

  f("--arw-dpsh/--gm-sigma-dph/--gm-tau-s/--rrw-dph-per-sqrt-h", "gyro_noise");
  opt("--arw-dpsh", r.arw_dpsh, "noise model: angle random walk (deg/sqrt(h))");
  opt("--gm-sigma-dph", r.gm_sigma_dph, "noise model: Gauss-Markov drift std (deg/h)");
  opt("--gm-tau-s", r.gm_tau_s, "noise model: Gauss-Markov correlation time (s)");
  // The name of simulate-imu, the noise files and allan's fit; --rrw-dph-sqrt-h was solve's first.
  cmd->add_option(f("--rrw-dph-per-sqrt-h", "rrw_dph_per_sqrt_h") + ",--rrw-dph-sqrt-h", r.rrw_dph_per_sqrt_h,
                  "noise model: rate random walk (deg/h/sqrt(h))");
  opt("--vrw-m-s-sqrt-h", s.vrw_m_s_sqrt_h, "strapdown noise model: velocity random walk (m/s/sqrt(h))");
  opt("--gyro-bias-sigma-dph", s.gyro_bias_sigma_dph,
      "strapdown: 1 sigma per axis of the constant gyro bias (deg/h), added to the stated sigma");
  opt("--accel-bias-sigma-ug", s.accel_bias_sigma_ug,
      "strapdown: 1 sigma per axis of the constant accelerometer bias (micro-g), added to the stated sigma");
  opt("--window-s", s.window_s, "disturbance-detection window (s, default 10)")->check(in_range(1e-3, 1e7));
  opt("--threshold-sigma", r.threshold_sigma, "disturbance threshold in sigma of a window mean (default 5)")
      ->check(in_range(0.1, 1e6));
  opt("--exclude-disturbed", r.exclude_disturbed, "leave disturbed windows out of the solve");
  cmd->add_flag("--no-disturbance-detection", o.no_detect, "skip disturbance detection");
}

void add_live_options(CLI::App* cmd, SolveOpts& o, FieldFlags& f) {
  const FieldOptions opt{cmd, f};
  const std::string group = "Live: a log still being written (docs/live.md)";
  const auto live = [&](const std::string& flag, auto& target, const std::string& help, double hi) {
    return opt(flag, target, help)->check(positive(hi))->needs("--follow")->group(group);
  };
  opt("--follow", o.req.follow,
      "read LOG (a file still being written, or - for a pipe) as it grows: an estimate every --every-s, the "
      "final one at the end of the input, --idle-timeout-s, --until-sigma-arcsec, --max-duration-s or Ctrl-C")
      ->group(group);
  live("--every-s", o.live.every_s, "log time between two updates (s, default 1)", 1e9);
  live("--until-sigma-arcsec", o.live.until_sigma_arcsec, "finish as soon as the 1 sigma is at most this (arcsec)",
       1e9);
  live("--idle-timeout-s", o.req.idle_timeout_s,
       "finish when no new data came for this long (s, wall-clock; default: wait on)", 1e9);
  live("--max-duration-s", o.live.max_duration_s, "finish at this much log time from the first sample (s)", 1e12);
}

// Live output goes straight to standard output, a line at a time: meridian.cpp holds std::cout
// until a command ends, which suits a result, not a stream of updates.
void emit(const std::string& text) {
  std::fwrite(text.data(), 1, text.size(), stdout);
  std::fflush(stdout);
}

int run(const SolveOpts& o, const CLI::App* cmd, const FieldFlags& flags) {
  SolveRequest req = o.req;
  req.method_given = cmd->count("--method") > 0;
  if (o.strapdown) req.settings.strapdown = true;
  req.detect_disturbance = !o.no_detect;
  req.gyro_noise_source = "flags";
  const SolvePrintOptions print{o.json, [&flags](std::string t) { return flags.rename(std::move(t)); }, emit};
  if (!req.follow) {
    ProgressLine progress = ProgressLine::on_terminal("solve");  // a count: the total is not known
    req.progress = progress.count_callback();
    const SolvePrint p = solve_print(req, print);
    progress.clear();
    if (!o.plot.empty()) solve_print_plot(o.plot, p);
    std::cerr << p.warnings;
    std::cout << p.result;
    return 0;
  }
  // SIGINT and SIGTERM end the live solve with the estimate of what was read; a second one ends
  // the process at once (io/stop_signals.hpp).
  const StopSignals stop;
  LiveOptions live = o.live;
  live.stop = [&stop] { return stop.requested(); };
  SolvePrint p;
  try {
    p = solve_live_print(req, live, print);
  } catch (const Error& e) {
    if (!stop.requested()) throw;
    // Stopped before there was anything to solve (e.g. before the header arrived).
    std::cerr << "meridian: stopped by a signal: " << flags.message(e) << "\n";
    return stop.exit_status();
  }
  std::cerr << p.warnings;
  if (p.end == LiveEnd::input_error) {
    emit(p.result);  // Exit 1, as for every bad input (meridian.cpp); the estimate is of the lines before it.
    std::cerr << "meridian: error: " << p.note << "\n";
    return 1;
  }
  if (!p.note.empty()) std::cerr << "meridian: finished: " << p.note << "\n";
  emit(p.result);
  if (!o.plot.empty()) solve_print_plot(o.plot, p);  // after a signal too: the picture of what was read
  return p.end == LiveEnd::stopped ? stop.exit_status() : 0;
}

}  // namespace

Runner register_solve(CLI::App& app, FieldFlags& f) {
  auto* cmd = app.add_subcommand(
      "solve", "Solve a recorded log for azimuth: single-axis indexed/carousel or strapdown IMU (docs/solve.md)");
  auto o = std::make_shared<SolveOpts>();
  add_options(cmd, *o, f);
  add_live_options(cmd, *o, f);
  cmd->add_option(f("--plot"), o->plot, "write rates and residuals as an SVG (gnuplot)");
  add_reduction_options(cmd, o->req.reduction, f);
  cmd->add_flag("--json", o->json,
                "print one JSON object instead of a table (--follow: one per update and the final one, a line each)");
  return [o, cmd, &f]() { return run(*o, cmd, f); };
}

}  // namespace meridian::cli
