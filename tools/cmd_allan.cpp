// meridian allan: flags -> AllanRequest -> run_allan (allan_request.hpp) -> print; NIST SP 1065
// stability analysis of one or several channels of a log (gyros and accelerometers), IEEE Std 952
// noise parameters, the [gyro.noise] / [accel.noise] blocks and the Kalibr YAML.
#include "commands.hpp"
#include "meridian/allan/allan_request.hpp"
#include "meridian/report/allan_channels.hpp"

namespace meridian::cli {

Runner register_allan(CLI::App& app, FieldFlags& f) {
  auto* cmd = app.add_subcommand("allan",
                                 "Allan/modified/Hadamard/total deviations of a log's gyro and accelerometer channels "
                                 "(NIST SP 1065), IEEE Std 952 noise parameters, [gyro.noise]/[accel.noise] blocks");
  struct Opts {
    allan::AllanRequest req;
    AllanOutputs out;
  };
  auto o = std::make_shared<Opts>();
  cmd->add_option("file", o->req.file, "log file: CSV or whitespace text (also .gz), ROS CSV, .npy or binary")
      ->required();
  add_log_read_flags(cmd, o->req.log, f,
                     "channels to analyse: names or 1-based numbers, or ALL (default: the one column that is not "
                     "time)");
  cmd->add_option(f("--input"), o->req.input,
                  "rate (gyro output or increments, frequency-like) or angle (accumulated angle, phase-like)");
  cmd->add_option(f("--taus"), o->req.taus,
                  "octave (default), decade, all, log:K (K per decade) or a list of tau in s: 1,10,100");
  cmd->add_option(f("--estimators"), o->req.estimators,
                  "comma list of adev,oadev,mdev,tdev,hdev,ohdev,totdev,mtotdev,ttotdev,htotdev,theo1,mtie,tierms,pdev "
                  "(default oadev)");
  cmd->add_option(f("--confidence"), o->req.confidence, "confidence level of the intervals (default 0.683)")
      ->check(in_range(0.01, 0.9999));
  cmd->add_option("--threads", o->req.threads, "threads (default: all cores)")->check(in_range(1, 256));
  cmd->add_flag("--json", o->out.json, "print one JSON object");
  cmd->add_option(f("--plot"), o->out.plot,
                  "write a log-log plot per sensor triad with gnuplot (SVG, or PNG if FILE ends .png; "
                  "accelerometers in FILE-accel.svg)");
  cmd->add_option(
      f("--plot-unit"), o->req.plot_unit,
      "unit of the plotted deviations: rad/s, deg/h, deg/s, arcsec/s or arcsec/h (default: the data's unit, --unit)");
  cmd->add_option(f("--noise-block"), o->out.noise_block,
                  "write the fitted [gyro.noise] (and [accel.noise]) blocks (TOML) to this file");
  cmd->add_option("--yaml", o->out.yaml, "write the Kalibr / imu_utils IMU noise YAML to this file");
  cmd->add_option("--gm-terms", o->req.gm_terms, "Gauss-Markov terms in the noise fit: 0 (default), 1 or 2");
  return [o]() {
    allan::AllanRequest q = o->req;
    // On a terminal only, with an ETA; the row reader (gzip, a text log it must read row by row)
    // reports rows read (negative), not a fraction, which the line does not draw.
    ProgressLine read_progress = ProgressLine::on_terminal("allan: reading " + q.file);
    ProgressLine analysis_progress = ProgressLine::on_terminal("allan: analysing");
    q.read_progress = read_progress.fraction_callback();
    q.analysis_progress = analysis_progress.fraction_callback();
    const allan::AllanResult r = allan::run_allan(q);
    read_progress.clear();
    analysis_progress.clear();
    std::cout << allan_output(r, q, o->out);
    return 0;
  };
}

}  // namespace meridian::cli
