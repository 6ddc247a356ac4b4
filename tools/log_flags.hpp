#pragma once
// The log-reading flags `allan` and `solve` share (io/log_settings.hpp, docs/logs.md): one
// definition, so the two commands cannot spell them differently.
#include <CLI/CLI.hpp>

#include "cli_checks.hpp"
#include "field_flags.hpp"
#include "meridian/io/log_settings.hpp"

namespace meridian::cli {

inline void add_log_read_flags(CLI::App* cmd, LogReadSettings& s, FieldFlags& f, const char* columns_help) {
  const std::string group = "Reading the log (docs/logs.md)";
  auto add = [&](const std::string& flag, const std::string& field, auto& target, const std::string& help) {
    return cmd->add_option(f(flag, field), target, help)->group(group);
  };
  // Settings whose names are everyday words (columns, unit, names, format) are not rewritten in
  // messages (FieldFlags would turn every "columns" into "--columns"); messages name them as keys.
  auto add_plain = [&](const std::string& flag, auto& target, const std::string& help) {
    return cmd->add_option(flag, target, help)->group(group);
  };
  add_plain("--columns", s.columns, columns_help)->delimiter(',');
  add_plain("--unit", s.units,
            "unit of every sensor column, or COLUMN=UNIT (repeatable): rad/s, deg/s, deg/h, arcsec/s, meru; increments "
            "rad, deg, arcsec, counts; m/s^2, g, mg, ug; velocity increments m/s (default: from the column name)");
  add("--time-column", "time_column", s.time_column, "time column (default time_s, t_s or time; 'none' = fixed rate)");
  add("--time-unit", "time_unit", s.time_unit, "unit of the time column: s, ms, us, ns or auto (default)")
      ->check(CLI::IsMember({"s", "ms", "us", "ns", "auto"}));
  add("--sample-rate-hz", "sample_rate_hz", s.sample_rate_hz, "fixed sample rate when the log has no time column")
      ->check(positive(1e9));
  add("--from-s", "from_s", s.from_s, "window start (s, log time)");
  add("--to-s", "to_s", s.to_s, "window end (s, log time)");
  add_plain("--format", s.format, "auto (default), text, npy, binary")
      ->check(CLI::IsMember({"auto", "text", "npy", "binary"}));
  add("--binary-layout", "binary_layout", s.binary_layout,
      "binary records: [name:]type[*scale],... with f32 f64 i8 i16 i32 i64 u8 u16 u32 u64, little-endian");
  add("--comment-prefix", "comment_prefix", s.comment_prefixes, "comment prefix (repeatable; default # % //)");
  add("--delimiter", "delimiter", s.delimiter, "comma, space or tab (default: detect)")
      ->check(CLI::IsMember({"comma", ",", "space", "tab", "whitespace"}));
  cmd->add_flag(f("--no-header", "no_header"), s.no_header, "the file has no header line (columns are 1, 2, ...)")
      ->group(group);
  add_plain("--names", s.column_names, "column names for a file without a header (comma-separated)");
  add("--skip-lines", "skip_lines", s.skip_lines, "lines to skip at the top of the file")->check(in_range(0, 1e9));
}

}  // namespace meridian::cli
