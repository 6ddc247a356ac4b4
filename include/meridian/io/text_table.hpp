#pragma once
/// \file text_table.hpp
/// Streaming reader for numeric instrument logs: CSV or whitespace-separated text, plain or
/// gzip-compressed (zlib), with an optional header line, comment lines and a number of leading
/// lines to skip. A UTF-8 byte-order mark is skipped; a ROS CSV header (`%time,field...`) is read as
/// the header although `%` starts a comment.
///
/// Memory does not grow with the file: the reader holds one buffer (1 MiB) and one row; a line
/// longer than 1 MiB, more than 10000 columns, a NUL byte ("binary data at byte N") and a last line
/// without its newline (a truncated file) are errors (io/input_file.hpp). Every error
/// names the file and the 1-based line, and the column where one is involved: truncated lines, text
/// in numeric fields, NaN/Inf, a missing column. Numbers are parsed exactly and locale-free, as
/// std::from_chars parses them (the same syntax and the correctly rounded double), by fast_float
/// (parse_finite_double). A plain row of numbers is parsed in place from the buffer, without a
/// split into fields; any other line (comments, blanks, odd fields, errors) takes the per-field
/// path, with the same result.

#include <cstdio>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "meridian/io/column_source.hpp"
#include "meridian/io/input_stream.hpp"

namespace meridian::inline io {

class TextTableReader final : public ColumnSource {
 public:
  TextTableReader(const std::string& path, TextTableOptions options = {});
  /// Reads an input already opened (and perhaps peeked at: io/input_stream.hpp), e.g. standard input.
  TextTableReader(std::unique_ptr<InputStream> in, TextTableOptions options = {});
  ~TextTableReader() override;
  TextTableReader(const TextTableReader&) = delete;
  TextTableReader& operator=(const TextTableReader&) = delete;

  const std::string& path() const override { return path_; }
  const std::vector<std::string>& columns() const override { return columns_; }
  std::string kind() const override { return compressed_ ? "gzip text" : "text"; }
  bool next(std::span<const std::size_t> cols, std::span<double> values) override;
  long line() const override { return line_no_; }
  bool ended_by_wait() const override { return in_->ended_by_wait(); }
  bool row_buffered() const override;

  /// The delimiter in use (',' or ' ' for any run of blanks), detected or given.
  char delimiter() const { return opt_.delimiter; }
  /// True when the file is gzip-compressed (read through zlib).
  bool compressed() const { return compressed_; }
  /// Byte offset (in the uncompressed text) and 1-based line of the first data row: where a bulk
  /// reader may start (io/column_load.hpp). Valid right after construction.
  std::size_t data_offset() const { return data_offset_; }
  long data_line() const { return data_line_; }
  /// The input: a regular file may also be read by offset through its descriptor (column_load).
  const InputStream& input() const { return *in_; }
  const TextTableOptions& options() const { return opt_; }

 private:
  void read_preamble();  // skipped lines, comments, the header or the first data row
  bool read_line(std::string_view& out);
  [[noreturn]] void line_too_long();
  void split(std::string_view line);
  bool scan_row(std::span<const std::size_t> cols, std::span<double> values);  // next()'s fast path
  bool is_comment(std::string_view line) const;

  std::string path_;
  TextTableOptions opt_;
  std::unique_ptr<InputStream> in_;  // plain or gzip, opened once
  bool compressed_ = false;
  std::unique_ptr<char[]> buf_;  // not zero-filled: a page is touched only when data arrive
  std::size_t begin_ = 0, end_ = 0;
  std::size_t offset_ = 0;       // file offset of buf_[0]
  std::size_t line_offset_ = 0;  // file offset of the line last read
  std::size_t data_offset_ = 0;
  long data_line_ = 0;
  bool eof_ = false;
  std::size_t last_newline_ = 0;  // one past the buffer's last '\n' (0: none)
  std::string carry_;
  long line_no_ = 0;
  std::vector<std::string> columns_;
  std::vector<std::string_view> fields_;
  bool scan_ok_ = true;                 // scan_row may be tried
  std::string comment_first_;           // the first character of each comment prefix
  std::vector<std::size_t> slot_cols_;  // the columns slot_ was made for
  bool slots_ok_ = false;               // each of slot_cols_ once, and in the row
  std::vector<int> slot_;               // per field: its place in next()'s values, or -1
  std::string pending_;                 // first data line read while detecting the header
  bool has_pending_ = false;
  long pending_line_ = 0;
};

/// Parses a whole string as a finite double (no surrounding text); false if it is not one.
bool parse_finite_double(std::string_view text, double& out);

}  // namespace meridian::inline io
