#pragma once
/// \file text_list.hpp
/// Comma-separated lists as people type them in flags and TOML strings ("a,b,c").

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace meridian::inline io {

/// The items of a comma-separated list, in order, empty items dropped ("a,,b," -> a, b). No
/// trimming: blanks belong to the item (column names may contain them).
std::vector<std::string> split_comma_list(std::string_view text);
/// The items of every element, each split at commas, concatenated (repeatable flags:
/// {"a,b", "c"} -> a, b, c).
std::vector<std::string> split_comma_list(const std::vector<std::string>& texts);

/// A finite number spelled as the whole text (std::from_chars: no blanks, an optional leading
/// '+'; "nan", "inf" and "1e999" are not), else nullopt.
std::optional<double> parse_finite_number(std::string_view text);
/// "0.005" or "0.005,0.006,0.004": every item a finite number (no empty item), else empty.
std::vector<double> parse_number_list(std::string_view text);

}  // namespace meridian::inline io
