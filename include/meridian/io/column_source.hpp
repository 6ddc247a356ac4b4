#pragma once
/// \file column_source.hpp
/// One reader for every log format Meridian takes (docs/logs.md): a table of named numeric
/// columns read row by row, whatever the file holds.
///
/// Formats (LogFormat::format; "auto" chooses by content):
///  - text: CSV or whitespace-separated (io/text_table.hpp), also gzip-compressed (zlib; detected
///    by its magic bytes, any file name); a UTF-8 byte-order mark is skipped; a ROS 1/2 CSV export
///    (`rostopic echo -p`, header line `%time,field.header.seq,...`) has its header read, not
///    skipped as a comment;
///  - npy: NumPy .npy version 1-3, little-endian, C order: a 1-D or 2-D array of f4, f8, i1..i8,
///    u1..u8 (columns "1", "2", ...), or a 1-D structured array whose field names are the columns;
///  - binary: raw little-endian interleaved records described by binary_layout, a comma list of
///    `[name:]type[*scale]` with type f32, f64, i8, i16, i32, i64, u8, u16, u32, u64 (e.g.
///    `time_s:f64,gx:i32*1e-9,gy:i32*1e-9,gz:i32*1e-9`); each value is multiplied by its scale.
/// Auto: the NumPy magic "\x93NUMPY" → npy; a binary_layout → binary; otherwise text (gzip or not).
///
/// Errors (meridian::Error) name the file and the line (text) or the record (binary, npy), and the
/// column: text in a numeric field, NaN/Inf, a truncated last line or record.

#include <cstddef>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "meridian/io/input_stream.hpp"

namespace meridian::inline io {

/// Text settings (io/text_table.hpp).
struct TextTableOptions {
  /// ',' or ' ' (any run of spaces/tabs) or 0 = detect from the first non-comment line.
  char delimiter = 0;
  /// Lines starting with any of these (after leading blanks) are skipped; blank lines too.
  std::vector<std::string> comment_prefixes{"#", "%", "//"};
  /// Lines skipped unconditionally at the top (before comments are considered).
  std::size_t skip_lines = 0;
  /// Header handling: detect (the first non-comment line is a header if any field is not a number),
  /// always, or never (then column_names must be given, or columns are named "1", "2", ...).
  enum class Header { detect, present, absent } header = Header::detect;
  /// Column names to use when the file has no header (or to override it).
  std::vector<std::string> column_names;
};

/// How to read a log: the same settings for `allan`, `solve` and the library (docs/logs.md).
struct LogFormat {
  std::string format = "auto";  ///< auto, text, npy, binary
  TextTableOptions text;        ///< delimiter, comment prefixes, skip_lines, header, column names
  std::string binary_layout;    ///< binary records (see the file comment)
  FollowOptions follow;         ///< wait for more at the end (io/input_stream.hpp); path "-" is standard input
};

class ColumnSource {
 public:
  virtual ~ColumnSource() = default;
  virtual const std::string& path() const = 0;
  virtual const std::vector<std::string>& columns() const = 0;
  /// "text", "gzip text", "npy" or "binary": what the file was read as, for messages and reports.
  virtual std::string kind() const = 0;
  /// Reads the next row into values (one per requested column index, in that order); false at
  /// the end. Throws meridian::Error on a bad row.
  virtual bool next(std::span<const std::size_t> cols, std::span<double> values) = 0;
  /// The 1-based line (text) or record (binary) of the row last returned.
  virtual long line() const = 0;
  /// True when next() returned false because follow mode's wait ended the input (the idle timeout
  /// or the stop predicate: InputStream::ended_by_wait), not because the input ended.
  virtual bool ended_by_wait() const { return false; }
  /// True when the next row is already in the reader's buffer, so next() will not wait for input
  /// (a read-ahead hands over the rows it has before it waits: io/read_ahead.hpp). False, the
  /// default, is always safe.
  virtual bool row_buffered() const { return false; }
  /// "path:12" (text) or "path: record 12" (binary): where row `line` is, for messages.
  virtual std::string where(long line) const;
  /// Reads every remaining row of the requested columns at once, appending to out[i] (reserving
  /// `spare` extra elements), when the source can do so faster than row by row (binary, npy);
  /// false (nothing read) otherwise.
  virtual bool read_all(std::span<const std::size_t> cols, std::vector<std::vector<double>>& out, std::size_t spare) {
    (void)cols, (void)out, (void)spare;
    return false;
  }

  /// A name finds a column as the reader keeps it or as the file's header spells it: a ROS CSV
  /// export's "%time" is kept as "time", and "%time" and "time" both find it.
  bool has_column(std::string_view name) const;
  /// Index of a column by name (as has_column), or by 1-based number given as text ("3"); the error
  /// lists the columns.
  std::size_t column_index(std::string_view name) const;
  /// Throws meridian::Error "<where>: message" for the row last returned.
  [[noreturn]] void fail(const std::string& message) const;
  /// Throws "<where>: column 'name': message".
  [[noreturn]] void fail_column(std::size_t col, const std::string& message) const;
};

/// Opens a log in the format the settings give (or detect); throws meridian::Error naming the
/// file and what was expected.
/// Path "-" is standard input ("<stdin>" in messages). It can be read only once, so
/// every open of "-" in a process returns a handle on the same reader, which goes on where the last
/// handle stopped: a first open that read only the header (a look at the column names) leaves all
/// the rows to the next. The first open's text settings hold; a later open in follow mode sets the
/// wait's idle timeout and stop predicate.
/// Standard input, a pipe and follow mode (format.follow) stream: text, binary and npy are read as
/// they arrive (an .npy header first, then whole records; a record cut between reads is completed
/// by the next); a regular file not followed is memory-mapped when it holds records. Row numbers
/// of records are record numbers; the input ending inside a record is a truncated log (an error
/// naming the record) unless the follow-mode wait ended it.
std::unique_ptr<ColumnSource> open_log(const std::string& path, const LogFormat& format);

/// An in-memory table (Python arrays, a caller's buffers) read as a log: `columns` names the
/// columns, `data[i]` holds column i (all of one length; the memory is the caller's and must
/// outlive the source). Rows are numbered from 1 like the lines of a headerless file, and
/// `name` stands for the file in messages ("<arrays>:12"). Non-finite values are refused by row and
/// column as in a file; unequal lengths throw meridian::Error naming the column.
std::unique_ptr<ColumnSource> open_arrays(std::string name, std::vector<std::string> columns,
                                          std::vector<std::span<const double>> data);

/// Parses a delimiter setting: "" (detect), "," or "comma", "space"/"whitespace"/" ", "tab".
/// Throws naming the key `delimiter`.
char parse_delimiter(std::string_view text);

}  // namespace meridian::inline io
