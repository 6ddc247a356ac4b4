#pragma once
// The options' building blocks, shared by the commands:
// - strict command-line numbers (docs/reliability.md): make_numbers_strict() gives every numeric
//   option of every subcommand a validator by its type, so that CLI11's lenient conversions cannot
//   turn "-1" or "18446744073709551616" into 2^64-1 or "nan" into a NaN; the range validators add
//   the plausible range of one option in one line (->check(cli::in_range(0, 360)));
// - FieldOptions: options that register their request field (field_flags.hpp);
// - the option groups several commands share, each defined once so that they cannot spell them
//   differently: the log-reading flags (allan, solve; io/log_settings.hpp, docs/logs.md) and the
//   reduction chain's flags (reduce, solve: polar motion, deflection, grid, sigmas, calibration).
#include <CLI/CLI.hpp>
#include <optional>
#include <string>
#include <type_traits>
#include <vector>

#include "field_flags.hpp"
#include "meridian/geodesy/reduction_request.hpp"
#include "meridian/io/log_settings.hpp"
#include "meridian/io/text_list.hpp"

namespace meridian::cli {

/// Unsigned options take digits only (no sign) that fit 64 bits; signed ones an optional sign and
/// digits that fit; floating ones a finite number (from_chars, the whole text).
void make_numbers_strict(CLI::App& app);

/// A number in [lo, hi]; the message states the range.
CLI::Validator in_range(double lo, double hi);
/// A number in (0, hi].
CLI::Validator positive(double hi);

/// A comma-separated list of numbers in [lo, hi] with one of the given counts ("0.005" or
/// "0.005,0.006,0.004"); the message states the form.
CLI::Validator number_list(double lo, double hi, std::vector<std::size_t> counts, std::string form);
/// The numbers of a list that number_list accepted (io/text_list.hpp).
using io::parse_number_list;

/// Declares options whose request field is the flag's name ("--gyro-column" sets gyro_column),
/// registered in `flags` so that library messages name the flag; a bool (or optional bool) is a flag.
struct FieldOptions {
  CLI::App* cmd;
  FieldFlags& flags;
  template <class T>
  CLI::Option* operator()(const std::string& flag, T& target, const std::string& help) const {
    if constexpr (std::is_same_v<T, bool> || std::is_same_v<T, std::optional<bool>>)
      return cmd->add_flag(flags(flag), target, help);
    else
      return cmd->add_option(flags(flag), target, help);
  }
};

/// The log-reading flags into `s`; `columns_help` is the command's help for --columns.
void add_log_read_flags(CLI::App* cmd, LogReadSettings& s, FieldFlags& f, const char* columns_help);

/// The reduction chain's flags into a meridian::ReductionRequest, their request fields registered.
void add_reduction_options(CLI::App* cmd, ReductionRequest& r, FieldFlags& f);

}  // namespace meridian::cli
