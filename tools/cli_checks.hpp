#pragma once
// Strict command-line numbers (docs/reliability.md). make_numbers_strict() gives every numeric
// option of every subcommand a validator by its type, so that CLI11's lenient conversions cannot
// turn "-1" or "18446744073709551616" into 2^64-1 or "nan" into a NaN; the range validators below
// add the plausible range of one option in one line (->check(cli::in_range(0, 360))).
#include <CLI/CLI.hpp>
#include <limits>
#include <string>
#include <vector>

#include "meridian/io/text_list.hpp"

namespace meridian::cli {

/// Unsigned options take digits only (no sign) that fit 64 bits; signed ones an optional sign and
/// digits that fit; floating ones a finite number (from_chars, the whole text).
void make_numbers_strict(CLI::App& app);

/// A number in [lo, hi]; the message states the range.
CLI::Validator in_range(double lo, double hi);
/// A number in (0, hi].
CLI::Validator positive(double hi = std::numeric_limits<double>::max());

/// A comma-separated list of numbers in [lo, hi] with one of the given counts ("0.005" or
/// "0.005,0.006,0.004"); the message states the form.
CLI::Validator number_list(double lo, double hi, std::vector<std::size_t> counts, std::string form);
/// The numbers of a list that number_list accepted (io/text_list.hpp).
using io::parse_number_list;

}  // namespace meridian::cli
