#pragma once
// What every command prints the same way: warnings (one line each on stderr, one prefix) and the
// version keys of every JSON object (docs/json.md).
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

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
