#pragma once
// What every command prints the same way: warnings, one line each on stderr with one prefix.
#include <string>
#include <string_view>
#include <vector>

namespace meridian::inline report {

/// The prefix of every warning line (stderr); errors use "meridian: error: ".
inline constexpr std::string_view warning_prefix = "meridian: warning: ";

/// One line "meridian: warning: TEXT\n" per warning (a warning that already carries the prefix
/// keeps one; a multi-line text gives one prefixed line per line).
std::string warning_lines(const std::vector<std::string>& warnings);

}  // namespace meridian::inline report
