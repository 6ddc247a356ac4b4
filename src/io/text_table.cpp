#include "meridian/io/text_table.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstring>
#include <fast_float/fast_float.h>
#include <fmt/format.h>

#include "meridian/core/error.hpp"
#include "meridian/io/input_file.hpp"
#include "meridian/io/input_stream.hpp"
#include "io/detail/number_scan.hpp"

namespace meridian::inline io {

namespace {
constexpr std::size_t kBufferSize = 1 << 20;

// A ROS CSV export (rostopic echo -p, ROS 2 bag exports) starts its header with "%time"; the reader
// keeps that column as "time" (the '%' would otherwise make the line a comment), and a lookup by
// either spelling finds it.
constexpr std::string_view kRosTimeHeader = "%time";

// The name a column is kept under: the ROS header's "%time" is "time".
std::string_view kept_name(std::string_view name) { return name == kRosTimeHeader ? name.substr(1) : name; }

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t' || s.front() == '\r')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  return s;
}
}  // namespace

bool parse_finite_double(std::string_view text, double& out) {
  text = trim(text);
  if (!text.empty() && text.front() == '+') text.remove_prefix(1);
  if (text.empty()) return false;
  const char* first = text.data();
  const char* last = text.data() + text.size();
  // fast_float, inlined: the algorithm of std::from_chars in recent libraries (Eisel-Lemire, then
  // big-integer arithmetic; Lemire 2021), with its syntax: the correctly rounded double, as
  // std::from_chars and strtod give. ~20 % faster than libstdc++'s out-of-line from_chars on the
  // 17-digit numbers of a simulated IMU log (a 7-million-number loop: 21 vs 26 ns a number).
  const auto fast = fast_float::from_chars(first, last, out);
  const char* ptr = fast.ptr;
  std::errc ec = fast.ec;
  // One difference: fast_float rounds an underflow ("1e-400") to 0, std::from_chars reports it out
  // of range (and it is refused); a zero is therefore read again by std::from_chars.
  if (ec == std::errc() && out == 0) {
    const auto exact = std::from_chars(first, last, out);
    ptr = exact.ptr;
    ec = exact.ec;
  }
  return ec == std::errc() && ptr == last && std::isfinite(out);
}

TextTableReader::TextTableReader(const std::string& path, TextTableOptions options)
    : TextTableReader(std::make_unique<InputStream>(path), std::move(options)) {}

TextTableReader::TextTableReader(std::unique_ptr<InputStream> in, TextTableOptions options)
    : path_(in->path()), opt_(std::move(options)), in_(std::move(in)), buf_(new char[kBufferSize]) {
  compressed_ = in_->compressed();
  for (const auto& prefix : opt_.comment_prefixes) {
    if (prefix.empty())
      scan_ok_ = false;  // every line a comment: the general path says so
    else
      comment_first_ += prefix.front();
  }
  read_preamble();
}

void TextTableReader::read_preamble() {
  const std::string& path = path_;
  std::string_view line;
  for (std::size_t i = 0; i < opt_.skip_lines; ++i)
    if (!read_line(line)) throw Error(fmt::format("{}: file ends within the {} lines to skip", path, opt_.skip_lines));
  // First non-comment line: a header, or the first data row; a ROS CSV header although '%' starts a
  // comment (kRosTimeHeader).
  bool got = false, ros = false;
  while (read_line(line)) {
    if (line_no_ == 1 && line.substr(0, 3) == "\xEF\xBB\xBF") line.remove_prefix(3);  // UTF-8 BOM
    if (opt_.header != TextTableOptions::Header::absent && line.substr(0, kRosTimeHeader.size()) == kRosTimeHeader) {
      line.remove_prefix(1);
      ros = true;
    } else if (is_comment(line)) {
      continue;
    }
    got = true;
    break;
  }
  if (!got) throw Error(path + ": no data (only comments or blank lines)");
  if (opt_.delimiter == 0) opt_.delimiter = line.find(',') != std::string_view::npos ? ',' : ' ';
  split(line);
  if (fields_.size() > kMaxColumns)
    fail(fmt::format("{} fields: more than {} columns (the limit)", fields_.size(), kMaxColumns));
  bool header = ros;
  if (opt_.header == TextTableOptions::Header::present)
    header = true;
  else if (opt_.header == TextTableOptions::Header::detect && !header) {
    for (auto f : fields_) {
      double v;
      if (!parse_finite_double(f, v)) {
        header = true;
        break;
      }
    }
  }
  if (header) {
    for (auto f : fields_) columns_.emplace_back(trim(f));
    data_offset_ = offset_ + begin_;  // the data start after the header's newline
    data_line_ = line_no_ + 1;
  } else {
    pending_.assign(line);
    has_pending_ = true;
    pending_line_ = line_no_;
    data_offset_ = line_offset_;
    data_line_ = line_no_;
    for (std::size_t i = 0; i < fields_.size(); ++i) columns_.push_back(std::to_string(i + 1));
  }
  if (!opt_.column_names.empty()) {
    if (opt_.column_names.size() != columns_.size())
      throw Error(fmt::format("{}:{}: {} column names given but the file has {} columns", path, line_no_,
                              opt_.column_names.size(), columns_.size()));
    columns_ = opt_.column_names;
  }
}

TextTableReader::~TextTableReader() = default;

bool TextTableReader::is_comment(std::string_view line) const {
  line = trim(line);
  if (line.empty()) return true;
  for (const auto& p : opt_.comment_prefixes)
    if (line.substr(0, p.size()) == p) return true;
  return false;
}

bool TextTableReader::read_line(std::string_view& out) {
  carry_.clear();
  for (;;) {
    if (begin_ == end_) {
      if (eof_) {
        if (carry_.empty()) return false;
        // Follow mode ended by the idle timeout or stop(): the writer may be inside this line; what
        // it has not finished is not data yet.
        if (in_->ended_by_wait()) return false;
        ++line_no_;
        // A last line without its newline is where a file written by an interrupted program ends:
        // its final field may be cut, so it is refused rather than read as a short number.
        fail(
            fmt::format("the file ends inside this line (no newline after {} bytes): truncated? "
                        "Complete the line with a newline if it is whole",
                        carry_.size()));
      }
      offset_ += end_;
      // A regular file fills the buffer (so a whole 1 MiB is checked and split at a time, and the
      // end of a gzip member is seen before a line cut by it). A pipe, a terminal or a file in
      // follow mode hands out what one read brings (a pipe gives at most its 64 KiB, a live
      // source a few lines): waiting for a full buffer would hold back the rows of a slow writer.
      // A line cut between reads is joined in carry_; only a read of 0 is the end.
      const bool stream = in_->following() || !in_->regular_file();
      std::size_t got = 0;
      bool ended = false;
      while (got < kBufferSize && !ended) {
        const std::size_t m = in_->read(buf_.get() + got, kBufferSize - got);
        ended = m == 0;
        got += m;
        if (stream && got > 0) break;
      }
      end_ = got;
      begin_ = 0;
      check_not_binary(std::string_view(buf_.get(), end_), path_, offset_);
      const void* last = ::memrchr(buf_.get(), '\n', end_);
      last_newline_ = last ? static_cast<std::size_t>(static_cast<const char*>(last) - buf_.get()) + 1 : 0;
      if (ended) eof_ = true;
      if (end_ == 0) continue;
    }
    const char* start = buf_.get() + begin_;
    const void* nl = std::memchr(start, '\n', end_ - begin_);
    if (nl) {
      const std::size_t len = static_cast<const char*>(nl) - start;
      if (carry_.size() + len > kMaxLineBytes) line_too_long();
      line_offset_ = offset_ + begin_ - carry_.size();
      begin_ += len + 1;
      ++line_no_;
      if (carry_.empty()) {
        out = std::string_view(start, len);
      } else {
        carry_.append(start, len);
        out = carry_;
      }
      return true;
    }
    if (carry_.size() + (end_ - begin_) > kMaxLineBytes) line_too_long();
    carry_.append(start, end_ - begin_);
    begin_ = end_;
  }
}

void TextTableReader::line_too_long() {
  ++line_no_;
  fail(fmt::format("line longer than {} MiB (the limit for one line of a log)", kMaxLineBytes >> 20));
}

void TextTableReader::split(std::string_view line) {
  fields_.clear();
  if (opt_.delimiter == ',') {
    std::size_t pos = 0;
    for (;;) {
      const std::size_t c = line.find(',', pos);
      fields_.push_back(trim(line.substr(pos, c == std::string_view::npos ? std::string_view::npos : c - pos)));
      if (c == std::string_view::npos) break;
      pos = c + 1;
    }
  } else {
    std::size_t i = 0;
    const std::size_t n = line.size();
    while (i < n) {
      while (i < n && (line[i] == ' ' || line[i] == '\t' || line[i] == '\r')) ++i;
      if (i >= n) break;
      std::size_t j = i;
      while (j < n && line[j] != ' ' && line[j] != '\t' && line[j] != '\r') ++j;
      fields_.push_back(line.substr(i, j - i));
      i = j;
    }
  }
}

bool ColumnSource::has_column(std::string_view name) const {
  for (const auto& c : columns())
    if (c == name || c == kept_name(name)) return true;
  return false;
}

std::size_t ColumnSource::column_index(std::string_view name) const {
  const auto& cols = columns();
  for (std::size_t i = 0; i < cols.size(); ++i)
    if (cols[i] == name) return i;
  for (std::size_t i = 0; i < cols.size(); ++i)  // the header's spelling of a renamed column
    if (cols[i] == kept_name(name)) return i;
  double v;
  if (parse_finite_double(name, v) && v >= 1 && v <= static_cast<double>(cols.size()) && v == std::floor(v))
    return static_cast<std::size_t>(v) - 1;
  std::string list;
  for (const auto& c : cols) list += (list.empty() ? "" : ", ") + c;
  throw Error(fmt::format("{}: no column '{}'; the log has: {}", path(), quote_input(name), quote_input(list)));
}

std::string ColumnSource::where(long line) const { return fmt::format("{}:{}", path(), line); }

void ColumnSource::fail(const std::string& message) const {
  throw Error(fmt::format("{}: {}", where(line()), message));
}

void ColumnSource::fail_column(std::size_t col, const std::string& message) const {
  const auto& cols = columns();
  throw Error(
      fmt::format("{}: column '{}': {}", where(line()), col < cols.size() ? quote_input(cols[col]) : "?", message));
}

// The row reader's fast path: one plain row of numbers parsed in place from the buffer, without
// splitting it into fields first (which, with the per-field trimming, cost about as much as the
// numbers). It takes a line only when the general path below would take it and give the same
// values (detail::scan_number): anything else (a comment or blank line, a line not yet whole in
// the buffer, a field that is not a plain number, a wrong field count) is left to the general
// path, which reads it or names what is wrong.
bool TextTableReader::scan_row(std::span<const std::size_t> cols, std::span<double> values) {
  using detail::blank;
  if (!(slot_cols_.size() == cols.size() && std::equal(cols.begin(), cols.end(), slot_cols_.begin()))) {
    slot_cols_.assign(cols.begin(), cols.end());
    slot_.assign(columns_.size(), -1);
    // A column asked for twice (or one the row does not have) is left to the general path.
    slots_ok_ = true;
    for (std::size_t i = 0; i < cols.size(); ++i) {
      if (cols[i] >= slot_.size() || slot_[cols[i]] >= 0)
        slots_ok_ = false;
      else
        slot_[cols[i]] = static_cast<int>(i);
    }
  }
  if (!slots_ok_) return false;
  const std::size_t ncol = columns_.size();
  const bool csv = opt_.delimiter == ',';
  const char* const b = buf_.get() + begin_;
  const char* const e = buf_.get() + end_;
  const char* p = b;
  while (p < e && blank(*p)) ++p;
  if (p == e || *p == '\n' || comment_first_.find(*p) != std::string::npos) return false;
  if (csv) p = b;  // a CSV field's blanks are skipped where it is read
  for (std::size_t col = 0;; ++col) {
    if (col >= ncol) return false;
    if (const int slot = slot_[col]; slot >= 0) {
      while (p < e && blank(*p)) ++p;
      if (p == e || !detail::scan_number(p, e, values[static_cast<std::size_t>(slot)])) return false;
    } else if (csv) {
      while (p < e && *p != ',' && *p != '\n') ++p;
    } else {
      while (p < e && !blank(*p) && *p != '\n') ++p;
    }
    while (p < e && blank(*p)) ++p;
    if (p == e) return false;
    if (*p == '\n') {
      if (col + 1 != ncol) return false;
      break;
    }
    if (csv) {
      if (*p != ',') return false;
      ++p;
    } else if (p[-1] != ' ' && p[-1] != '\t' && p[-1] != '\r') {
      return false;  // a number run into the next field ("1,2" in a blank-separated log)
    }
  }
  line_offset_ = offset_ + begin_;
  begin_ = static_cast<std::size_t>(p + 1 - buf_.get());
  ++line_no_;
  return true;
}

// A data line whole in the buffer: the lines from begin_ to the last newline, skipping comments
// and blank lines (one look at the first character of each, usually only of the first).
bool TextTableReader::row_buffered() const {
  if (has_pending_) return true;
  std::size_t pos = begin_;
  while (pos < last_newline_) {
    const char* start = buf_.get() + pos;
    const char* p = start;
    while (detail::blank(*p)) ++p;  // a '\n' comes before last_newline_
    if (*p != '\n' && comment_first_.find(*p) == std::string::npos) return true;
    const auto* nl = static_cast<const char*>(std::memchr(start, '\n', last_newline_ - pos));
    if (!is_comment(std::string_view(start, static_cast<std::size_t>(nl - start)))) return true;
    pos = static_cast<std::size_t>(nl + 1 - buf_.get());
  }
  return false;
}

bool TextTableReader::next(std::span<const std::size_t> cols, std::span<double> values) {
  if (!has_pending_ && scan_ok_ && scan_row(cols, values)) return true;
  std::string_view line;
  if (has_pending_) {
    has_pending_ = false;
    line_no_ = pending_line_;
    split(pending_);
  } else {
    for (;;) {
      if (!read_line(line)) return false;
      if (!is_comment(line)) break;
    }
    split(line);
  }
  if (fields_.size() != columns_.size())
    fail(fmt::format("expected {} fields, found {}{}", columns_.size(), fields_.size(),
                     fields_.size() < columns_.size() ? " (truncated line?)" : ""));
  for (std::size_t i = 0; i < cols.size(); ++i) {
    const std::size_t c = cols[i];
    if (!parse_finite_double(fields_[c], values[i])) {
      const std::string_view f = fields_[c];
      if (f.empty()) fail_column(c, "empty field; expected a number");
      fail_column(c, fmt::format("expected a finite number, got '{}'", quote_input(f)));
    }
  }
  return true;
}

}  // namespace meridian::inline io
