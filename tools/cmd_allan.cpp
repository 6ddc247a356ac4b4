// meridian allan: flags -> AllanRequest -> run_allan (allan_request.hpp) -> report; NIST SP 1065
// stability analysis of a gyro log, IEEE Std 952 noise parameters, the [gyro.noise] block.
#include <fmt/format.h>
#include <unistd.h>

#include <iostream>
#include <optional>

#include "meridian/report/allan_report.hpp"
#include "cli_checks.hpp"
#include "commands.hpp"
#include "field_flags.hpp"
#include "meridian/allan/allan_request.hpp"
#include "meridian/core/error.hpp"
#include "meridian/core/units.hpp"
#include "meridian/io/atomic_file.hpp"

namespace meridian::cli {

namespace {

struct AllanOpts {
  allan::AllanRequest req;
  std::string plot, noise_block, plot_unit;
  bool json = false;
  FieldFlags flags;
};

class Progress {
 public:
  explicit Progress(const char* what) : on_(::isatty(2) != 0), what_(what) {}
  ~Progress() {
    if (on_ && shown_) std::cerr << "\r\033[K" << std::flush;
  }
  void lines(long n) {
    if (on_ && n % 1000000 == 0) {
      std::cerr << fmt::format("\r{}: {} M lines", what_, n / 1000000) << std::flush;
      shown_ = true;
    }
  }
  void fraction(double f) {
    if (on_) {
      std::cerr << fmt::format("\r{}: {:3.0f} %", what_, 100 * f) << std::flush;
      shown_ = true;
    }
  }

 private:
  bool on_, shown_ = false;
  const char* what_;
};

int run_allan(const AllanOpts& o) {
  allan::AllanRequest q = o.req;
  allan::AllanResult r;
  std::string block;
  std::optional<allan::AllanUnits> plot_units;  // --plot-unit: checked before the analysis runs
  if (!o.plot_unit.empty()) {
    if (!units::unit_factor(units::UnitKind::rate, o.plot_unit))
      throw Error(fmt::format("--plot-unit '{}': expected {}", o.plot_unit, units::unit_names(units::UnitKind::rate)));
    plot_units = allan::allan_units("rate", o.plot_unit);
  }
  try {
    Progress read_progress("reading"), analysis_progress("allan");
    q.read_progress = [&](long n) { read_progress.lines(n); };
    q.analysis_progress = [&](double f) { analysis_progress.fraction(f); };
    r = allan::run_allan(q);
    if (!o.noise_block.empty()) block = allan::allan_noise_block(r, q.file);
  } catch (const Error& e) {
    throw Error(o.flags.flags_in(e.what()));
  }
  const allan::GyroNoiseFit* fit = r.fit ? &*r.fit : nullptr;
  if (!o.noise_block.empty()) write_file_atomic(o.noise_block, block);
  if (!o.plot.empty())
    allan_plot(o.plot, r.analysis, plot_units.value_or(r.units), fit, fmt::format("{}  ({})", q.file, q.estimators));
  if (o.json)
    std::cout << allan_json(r.analysis, r.units, fit) << "\n";
  else
    std::cout << allan_table(r.analysis, r.units, fit);
  return 0;
}

}  // namespace

Runner register_allan(CLI::App& app) {
  auto* cmd = app.add_subcommand("allan",
                                 "Allan/modified/Hadamard/total deviations of a gyro log (NIST SP 1065), "
                                 "IEEE Std 952 noise parameters and the [gyro.noise] block");
  auto o = std::make_shared<AllanOpts>();
  FieldFlags& f = o->flags;
  cmd->add_option("file", o->req.file, "log file (CSV or whitespace; same formats as solve)")->required();
  cmd->add_option(f("--column", "value_column"), o->req.value_column,
                  "column with the rate (or angle): name, or 1-based number");
  auto* rate = cmd->add_option(f("--rate-hz", "rate_hz"), o->req.rate_hz, "sample rate, Hz")->check(positive(1e9));
  auto* tcol = cmd->add_option(f("--time-column", "time_column"), o->req.time_column,
                               "column with the sample time, s (uniform)");
  rate->excludes(tcol);
  tcol->excludes(rate);
  cmd->add_option(f("--input", "input"), o->req.input,
                  "rate (gyro output, frequency-like) or angle (phase-like); default rate");
  cmd->add_option(f("--units", "units"), o->req.units,
                  "rate: rad/s (default), deg/h, deg/s, arcsec/s, arcsec/h; angle: rad (default), deg, arcsec");
  cmd->add_option(f("--taus", "taus"), o->req.taus,
                  "octave (default), decade, all, log:K (K per decade) or a list of tau in s: 1,10,100");
  cmd->add_option(f("--estimators", "estimators"), o->req.estimators,
                  "comma list of adev,oadev,mdev,tdev,hdev,ohdev,totdev,mtotdev,ttotdev,htotdev,theo1,mtie,tierms,pdev "
                  "(default oadev)");
  cmd->add_option(f("--confidence", "confidence"), o->req.confidence,
                  "confidence level of the intervals (default 0.683)")
      ->check(in_range(0.01, 0.9999));
  cmd->add_flag("--json", o->json, "print one JSON object");
  cmd->add_option("--plot", o->plot, "write a log-log plot with gnuplot (SVG, or PNG if FILE ends .png)");
  cmd->add_option("--plot-unit", o->plot_unit,
                  "unit of the plotted deviations: rad/s, deg/h, deg/s, arcsec/s or arcsec/h (default: --units)");
  cmd->add_option(f("--noise-block", "noise_block"), o->noise_block,
                  "write the fitted [gyro.noise] block (TOML) to this file");
  cmd->add_option("--gm-terms", o->req.gm_terms, "Gauss-Markov terms in the noise fit: 0 (default), 1 or 2");
  cmd->add_option("--skip-lines", o->req.skip_lines, "lines to skip at the top of the file");
  cmd->add_option("--comment", o->req.comment_prefixes, "comment prefix (repeatable; default # % //)");
  cmd->add_option(f("--delimiter", "delimiter"), o->req.delimiter, "',' or space (default: detect)");
  cmd->add_flag("--no-header", o->req.no_header, "the file has no header line");
  cmd->add_option("--columns", o->req.column_names, "column names for a file without header: a,b,c");
  return [o]() { return run_allan(*o); };
}

}  // namespace meridian::cli
