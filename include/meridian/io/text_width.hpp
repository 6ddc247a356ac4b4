#pragma once
/// \file text_width.hpp
/// Display width of UTF-8 text, for the columns of printed tables: a code point is one column,
/// a combining mark (U+0300–U+036F and the other combining blocks) none, an East Asian wide or
/// fullwidth character two. Cells are truncated at whole code points (a cut is marked "…") and
/// padded with spaces, so a table never splits a multi-byte character. A byte that is not part of
/// valid UTF-8 counts as one column and is kept as it is.
#include <cstddef>
#include <string>
#include <string_view>

namespace meridian::inline io {

/// One code point of UTF-8 text: its value and how many bytes spell it.
struct CodePoint {
  char32_t value;
  std::size_t bytes;  ///< 1 for a byte that is not valid UTF-8 (value = 0xFFFD then)
};
/// The code point that starts at byte i < utf8.size(); a sequence that is not valid UTF-8
/// (truncated, overlong, a surrogate, beyond U+10FFFF) gives U+FFFD for its first byte.
CodePoint decode_utf8(std::string_view utf8, std::size_t i);

/// Columns the text takes on a terminal (see above).
std::size_t display_width(std::string_view utf8);
/// The longest prefix of whole code points (with their combining marks) that fits in `width`
/// columns; when text is cut, its last column is "…".
std::string truncate_to_width(std::string_view utf8, std::size_t width);
/// Left-aligned in exactly `width` columns: truncated, then padded with spaces on the right.
std::string pad_right(std::string_view utf8, std::size_t width);
/// Right-aligned in exactly `width` columns: truncated, then padded with spaces on the left.
std::string pad_left(std::string_view utf8, std::size_t width);

}  // namespace meridian::inline io
