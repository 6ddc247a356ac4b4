#include "meridian/report/solve_output.hpp"

#include "meridian/core/error.hpp"
#include "meridian/report/output.hpp"
#include "meridian/report/solve_report.hpp"

namespace meridian::inline report {

namespace {

SolveContext context_of(const SolveRequest& request, const SolveOutcome& out) {
  return {request.log, out.latitude_rad, out.longitude_rad, out.noise_source, out.schedule};
}

const HeadingHistory* heading_of(const SolveOutcome& out) { return out.heading ? &*out.heading : nullptr; }

// Warnings are text, not structured yet: the front end renames the fields they name before they are
// rendered (the JSON's "warnings" too).
void rename_warnings(SolvePrint& p, const SolvePrintOptions& o) {
  if (o.rename)
    for (std::string& w : p.outcome.solution.warnings) w = o.rename(std::move(w));
  p.warnings = warning_lines(p.outcome.solution.warnings);
}

// Why a live solve ended before its input did; the fields it names are LiveOptions' and the request's.
std::string end_note(LiveEnd e) {
  switch (e) {
    case LiveEnd::target_met:
      return "the 1 sigma reached until_sigma_arcsec";
    case LiveEnd::max_duration:
      return "max_duration_s of log time read";
    case LiveEnd::idle_timeout:
      return "no new data for idle_timeout_s";
    case LiveEnd::stopped:
      return "stopped by a signal";
    default:
      return "";
  }
}

}  // namespace

SolvePrint solve_print(const SolveRequest& request, const SolvePrintOptions& options) {
  SolvePrint p;
  p.outcome = solve_log(request);
  rename_warnings(p, options);
  p.context = context_of(request, p.outcome);
  const AzimuthSolution& sol = p.outcome.solution;
  p.result = options.json ? solve_json(p.context, sol, heading_of(p.outcome)) + "\n"
                          : solve_table(p.context, sol, heading_of(p.outcome));
  return p;
}

SolvePrint solve_live_print(const SolveRequest& request, LiveOptions live, const SolvePrintOptions& options) {
  bool head = false;  // the table's head is printed before its first row
  const SolveContext update_ctx{request.log, 0, std::nullopt, "", ""};
  live.on_update = [&](const OnlineEstimate& e) {
    if (options.json) {
      options.emit(live_update_json(update_ctx, e) + "\n");
      return;
    }
    if (!head) options.emit(live_table_head(e.current_position || e.next_position));
    head = true;
    options.emit(live_table_row(e));
  };
  LiveOutcome lo = solve_log_live(request, live);
  SolvePrint p;
  p.outcome = std::move(lo.outcome);
  p.end = lo.end;
  rename_warnings(p, options);
  p.context = context_of(request, p.outcome);
  const AzimuthSolution& sol = p.outcome.solution;
  try {
    p.result = options.json ? solve_json_line(p.context, sol, heading_of(p.outcome)) + "\n"
                            : std::string(head ? "\n" : "") + solve_table(p.context, sol, heading_of(p.outcome));
  } catch (const Error&) {
    if (lo.end != LiveEnd::input_error) throw;
    p.result.clear();  // nothing could be solved before the bad line
  }
  if (lo.end == LiveEnd::input_error)
    p.note = lo.input_error +
             (p.result.empty() ? " (nothing solved before it)" : " (the estimate printed is of the lines before it)");
  else
    p.note = options.rename ? options.rename(end_note(lo.end)) : end_note(lo.end);
  return p;
}

void solve_print_plot(const std::string& path, const SolvePrint& print) {
  const AzimuthSolution& sol = print.outcome.solution;
  const HeadingHistory* heading = heading_of(print.outcome);
  if (sol.dwells.empty() && sol.windows.empty() && !(heading && heading->t_s.size() > 1))
    throw Error::about("plot", "plot: nothing to plot");
  solve_plot(path, print.context, sol, heading);
}

}  // namespace meridian::inline report
