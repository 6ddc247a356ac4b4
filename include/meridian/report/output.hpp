#pragma once
// What every command prints the same way: warnings (one line each on stderr, one prefix) and the
// version keys of every JSON object (docs/json.md).
#include <chrono>
#include <cstdint>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "meridian/sim/progress.hpp"

namespace meridian::inline report {

/// The prefix of every warning line (stderr); errors use "meridian: error: ".
inline constexpr std::string_view warning_prefix = "meridian: warning: ";

/// Version of the JSON schema of docs/json.md: every JSON object a command prints carries it as
/// `schema_version`, beside `meridian_version`. Raised when a key is renamed or removed.
inline constexpr int json_schema_version = 1;

/// One line "meridian: warning: TEXT\n" per warning (a warning that already carries the prefix
/// keeps one; a multi-line text gives one prefixed line per line).
std::string warning_lines(const std::vector<std::string>& warnings);

/// A progress line: "label: 42 % (4.2e6 of 1e7 samples), ETA 3 s" for `fraction` done after
/// `elapsed_s`, the ETA extrapolated at the mean rate so far ("?" below 2 %, minutes from 120 s);
/// `counts` is the parenthesis (progress_counts) or "".
std::string progress_text(std::string_view label, double fraction, double elapsed_s, std::string_view counts);
/// " (4.2e6 of 1e7 samples)": counts below 1e5 in full, then two significant digits (98304, 1.3e5, 1e7).
std::string progress_counts(std::uint64_t done, std::uint64_t total, std::string_view unit);

/// A progress line with ETA for a long job (progress_text), redrawn in place ("\r" ... erase to the
/// end of the line) at most 4 times a second once the job has run for a second, so a short job
/// shows none; erased by clear() and at the end. `draw` writes the text (a front end: to a
/// terminal's stderr); without one there is no line at all.
class ProgressLine {
 public:
  /// unit names what update() counts ("samples", "trials").
  explicit ProgressLine(std::string label, std::function<void(const std::string&)> draw, std::string unit = "samples");
  /// The line on standard error when it is a terminal, else none (CI, pipes, files: no escape
  /// codes in a log): `ProgressLine p = ProgressLine::on_terminal("simulate");` (returned as a
  /// prvalue, so no copy is made).
  static ProgressLine on_terminal(std::string label, std::string unit = "samples");
  ~ProgressLine() { clear(); }
  ProgressLine(const ProgressLine&) = delete;
  ProgressLine& operator=(const ProgressLine&) = delete;
  /// update() as the library's progress callback (sim/progress.hpp); empty (no calls) without draw.
  SampleProgress callback();
  /// fraction() as the progress callback of work known as a fraction done (allan's reading and
  /// analysis; a negative value, a count of rows read, draws nothing); empty without draw.
  std::function<void(double)> fraction_callback();
  /// count() as the progress callback of work known only as a count so far (solve's samples,
  /// SolveRequest::progress); empty without draw.
  std::function<void(long)> count_callback();
  void update(std::uint64_t done, std::uint64_t total);
  /// The same for work known only as a fraction done (0..1): "allan: 42 %, ETA 3 s".
  void fraction(double f);
  /// The same for work of unknown total, a count so far: "solve: 2e7 samples" (no ETA).
  void count(std::uint64_t done);
  void clear();

 private:
  void show(double f, const std::string& counts);
  bool due();  // a redraw now: not before a second, at most 4 a second
  void draw(const std::string& text);
  std::string label_, unit_;
  std::function<void(const std::string&)> draw_;
  bool shown_ = false;
  std::chrono::steady_clock::time_point start_, last_;
};

/// Throws meridian::Error "result 'KEY' is not a number (…)" (or infinite): every writer of a
/// result (JSON, tables, CSV, YAML) refuses a value that is not finite, naming its key.
[[noreturn]] void throw_non_finite(std::string_view key, double value);

/// Throws throw_non_finite for the first token "nan"/"inf" of a finished text report, naming the
/// row's label (the text before the value on its line) as the key; text without one passes.
void refuse_non_finite_text(std::string_view text);
/// text, after refuse_non_finite_text: what every text report returns.
inline std::string checked_text(std::string text) {
  refuse_non_finite_text(text);
  return text;
}

}  // namespace meridian::inline report
