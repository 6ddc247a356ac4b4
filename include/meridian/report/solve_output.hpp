#pragma once
// What a solve prints (docs/solve.md, docs/live.md), chosen here once for every front end: the
// batch solve's result, or a live solve's updates as they come and its final estimate, as text for
// standard output and standard error, and its picture. The front end parses its options, handles
// signals and writes the text.
#include <functional>
#include <string>

#include "meridian/report/solve_report.hpp"
#include "meridian/solve/online.hpp"
#include "meridian/solve/solve_request.hpp"

namespace meridian::inline report {

struct SolvePrintOptions {
  bool json = false;  ///< one JSON object (live: JSON Lines, one per update and the final one), else tables
  /// A warning or note in the front end's names (the fields it names as flags, say); none = as is.
  std::function<std::string(std::string)> rename;
  /// Live: the text of each update as it comes (a JSON line, or a table row after the head).
  std::function<void(const std::string&)> emit;
};

/// A solve as printed.
struct SolvePrint {
  SolveOutcome outcome;  ///< the solve, its warnings renamed
  SolveContext context;  ///< what the report says it was solved with (the log, site, noise model, schedule)
  std::string warnings;  ///< for standard error: warning_lines() of the warnings
  /// For standard output: the JSON object (live: on one line) and a newline, or the table (live:
  /// after a blank line when update rows were printed); "" when a live solve's input had a bad
  /// line before anything could be solved.
  std::string result;
  LiveEnd end = LiveEnd::input_end;  ///< live: how it ended
  /// Live: why it ended before its input did, naming the field that ended it (until_sigma_arcsec,
  /// max_duration_s, idle_timeout_s; renamed); on input_error the bad line's message and what
  /// `result` is of; "" at the end of the input.
  std::string note;
};

/// solve_log(request), rendered.
SolvePrint solve_print(const SolveRequest& request, const SolvePrintOptions& options);
/// solve_log_live(request, live) with each update rendered and handed to options.emit (live's own
/// on_update is replaced); the final estimate is the batch solve of what was read, up to a bad line.
SolvePrint solve_live_print(const SolveRequest& request, LiveOptions live, const SolvePrintOptions& options);
/// solve_plot() of a printed solve, atomically; Error about "plot" when it has nothing to plot.
void solve_print_plot(const std::string& path, const SolvePrint& print);

}  // namespace meridian::inline report
