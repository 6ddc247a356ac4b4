// Whole columns of a log, in parallel where the format allows (column_load.hpp).
#include "meridian/io/column_load.hpp"

#include <fcntl.h>
#include <cerrno>
#include <fmt/format.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <bit>
#include <cstdint>
#include <cmath>
#include <cstring>
#include <limits>
#include <memory>
#include <thread>

#include "meridian/core/error.hpp"
#include "meridian/io/text_table.hpp"
#include "io/detail/memory.hpp"
#include "io/detail/number_scan.hpp"

namespace meridian::inline io {

namespace {

using detail::blank;

// Steps of a column checked as it is parsed (a time column), for one chunk.
struct StepCheck {
  double dt = 0, tol = 0;
  bool have = false;
  double first = 0, prev = 0;
  std::size_t bad_row = static_cast<std::size_t>(-1);
  double bad_prev = 0, bad_value = 0;
  // The first step and its tolerance: 1e-3 of it plus the rounding of the values (8 ulp of the first).
  void start(double v0, double v1) {
    dt = v1 - v0;
    tol = 1e-3 * std::abs(dt) + 8.0 * std::abs(v0) * std::numeric_limits<double>::epsilon();
  }
  void add(double v, std::size_t row) {
    if (have && bad_row == static_cast<std::size_t>(-1) && std::abs(v - prev - dt) > tol) {
      bad_row = row;
      bad_prev = prev;
      bad_value = v;
    }
    if (!have) first = v;
    have = true;
    prev = v;
  }
};

struct Target {
  std::size_t column;  // field index in the line
  double* out;         // where row 0 of this chunk goes (null: checked, not kept)
  StepCheck* check = nullptr;
};

// Newlines in [b, e), sixteen bytes at a time (GCC vector extension: SSE2, in the baseline ISA):
// a compare gives -1 per '\n' byte, subtracted into byte counters that are summed every 255 rounds.
std::size_t count_newlines(const char* b, const char* e) {
  using v16 = signed char __attribute__((vector_size(16)));
  std::size_t n = 0;
  const v16 nl = {10, 10, 10, 10, 10, 10, 10, 10, 10, 10, 10, 10, 10, 10, 10, 10};
  while (e - b >= 16) {
    v16 acc = {};
    int rounds = 0;
    for (; rounds < 255 && e - b >= 16; ++rounds, b += 16) {
      v16 w;
      std::memcpy(&w, b, 16);
      acc -= (w == nl);
    }
    for (int k = 0; k < 16; ++k) n += static_cast<unsigned char>(acc[k]);
  }
  while (b < e) n += *b++ == '\n';
  return n;
}

constexpr std::size_t npos = static_cast<std::size_t>(-1);

// Parses the whole lines of [b, e) (e[-1] == '\n') as rows row0, row0 + 1, ... (before row_end).
// Returns the rows parsed, or npos at the first thing that is not a plain row of ncol finite
// numbers where wanted, or at a row past row_end; targets sorted by column.
std::size_t parse_lines(const char* b, const char* e, char delim, std::size_t ncol, std::span<const Target> targets,
                        std::size_t row0, std::size_t row_end) {
  const char* p = b;
  const std::size_t last_col = targets.back().column;
  std::size_t r = row0;
  for (; p < e; ++r) {
    if (r == row_end) return npos;
    std::size_t t = 0, col = 0;
    if (delim == ' ')
      while (p < e && blank(*p)) ++p;
    if (p >= e || *p == '\n') return npos;  // blank line
    for (;;) {
      // p is at the start of field `col` (blanks skipped for ' ').
      if (t < targets.size() && targets[t].column == col) {
        while (delim == ',' && blank(*p)) ++p;
        double v;
        if (!detail::scan_number(p, e, v)) return npos;
        if (targets[t].out)
          targets[t].out[r] = v;
        else
          targets[t].check->add(v, r);
        ++t;
        while (p < e && blank(*p) && *p != '\n') ++p;
        if (p >= e) return npos;
        if (*p == '\n') break;
        if (delim == ',') {
          if (*p != ',') return npos;
          ++p;
        }
      } else if (col > last_col && delim == ',') {
        // Only the field count is left to check: count the commas to the end of the line.
        const char* nl = static_cast<const char*>(std::memchr(p, '\n', static_cast<std::size_t>(e - p)));
        if (!nl) return npos;
        col += static_cast<std::size_t>(std::count(p, nl, ','));
        p = nl;
        break;
      } else {
        // Skip an unwanted field.
        if (delim == ',') {
          while (p < e && *p != ',' && *p != '\n') ++p;
          if (p >= e) return npos;
          if (*p == '\n') break;
          ++p;
        } else {
          while (p < e && !blank(*p) && *p != '\n') ++p;
          while (p < e && blank(*p)) ++p;
          if (p >= e) return npos;
          if (*p == '\n') break;
        }
      }
      ++col;
    }
    if (col + 1 != ncol || t != targets.size()) return npos;
    ++p;  // past '\n'
  }
  return r - row0;
}

// A file opened for reading by offset (pread: one copy from the page cache into a buffer that
// stays in the core's cache; on this class of machine that is several times cheaper than the page
// faults of a mapping, and it adds nothing to the resident memory).
class File {
 public:
  // The reader's own descriptor (a duplicate: pread does not move the reader's offset), so the
  // path is not opened a second time.
  explicit File(const InputStream& in) : fd_(in.regular_file() ? ::fcntl(in.fd(), F_DUPFD_CLOEXEC, 0) : -1) {
    struct stat st {};
    if (fd_ >= 0 && ::fstat(fd_, &st) == 0 && S_ISREG(st.st_mode)) size_ = static_cast<std::size_t>(st.st_size);
  }
  ~File() {
    if (fd_ >= 0) ::close(fd_);
  }
  File(const File&) = delete;
  File& operator=(const File&) = delete;
  std::size_t size() const { return size_; }
  // Reads up to n bytes at offset; the bytes read (0 at the end or on an error).
  std::size_t read(char* to, std::size_t n, std::size_t offset) const {
    for (;;) {
      const ssize_t got = ::pread(fd_, to, n, static_cast<off_t>(offset));
      if (got >= 0) return static_cast<std::size_t>(got);
      if (errno != EINTR) return 0;
    }
  }
  // The first line start at or after offset (size() if none).
  std::size_t line_start(std::size_t offset) const {
    char c;
    if (offset == 0 || (read(&c, 1, offset - 1) == 1 && c == '\n')) return offset;
    char buf[4096];
    while (offset < size_) {
      const std::size_t got = read(buf, sizeof buf, offset);
      if (got == 0) return size_;
      if (const void* nl = std::memchr(buf, '\n', got))
        return offset + static_cast<std::size_t>(static_cast<const char*>(nl) - buf) + 1;
      offset += got;
    }
    return size_;
  }
  // A read buffer, not zero-filled (on this class of machine every first touch of a page is a
  // costly fault: pread touches only what it fills), kept by a thread for both of its passes.
  struct Buffer {
    std::unique_ptr<char[]> data;
    std::size_t size = 0;
  };
  // Calls f(b, e) on the whole lines of bytes [from, to) (to: a line start) a block at a time;
  // false when f does, on a read error, or when [from, to) does not end a line.
  template <class F>
  bool for_each_block(std::size_t from, std::size_t to, Buffer& buf, F&& f) const {
    constexpr std::size_t kBlock = std::size_t{256} << 10;
    if (!buf.data) buf = {std::unique_ptr<char[]>(new char[kBlock]), kBlock};
    std::size_t have = 0;  // a partial line carried over, at buf[0, have)
    while (from < to) {
      if (have == buf.size) {  // a line longer than the buffer
        Buffer bigger{std::unique_ptr<char[]>(new char[2 * buf.size]), 2 * buf.size};
        std::memcpy(bigger.data.get(), buf.data.get(), have);
        buf = std::move(bigger);
      }
      char* const b = buf.data.get();
      const std::size_t got = read(b + have, std::min(buf.size - have, to - from), from);
      if (got == 0) return false;
      from += got;
      have += got;
      const char* nl = static_cast<const char*>(::memrchr(b, '\n', have));
      if (!nl) continue;
      const std::size_t whole = static_cast<std::size_t>(nl - b) + 1;
      if (!f(b, b + whole, from)) return false;
      std::memmove(b, b + whole, have - whole);
      have -= whole;
    }
    return have == 0;
  }

 private:
  int fd_;
  std::size_t size_ = 0;
};

// Field `col` of the plain row that starts at byte `at` (a line start): its value, and where the
// next line starts; false when that line is not a plain row or is longer than 64 KiB.
bool value_at_line(const File& file, const TextTableReader& reader, std::size_t at, std::size_t col, double& value,
                   std::size_t& next) {
  char buf[std::size_t{64} << 10];
  const std::size_t got = file.read(buf, sizeof buf, at);
  const char* nl = static_cast<const char*>(std::memchr(buf, '\n', got));
  const Target target{col, &value};
  if (!nl || parse_lines(buf, nl + 1, reader.delimiter(), reader.columns().size(), {&target, 1}, 0, 1) != 1)
    return false;
  next = at + static_cast<std::size_t>(nl + 1 - buf);
  return true;
}

// Row positions from the stamps of a uniformly sampled log, without counting its newlines: the
// row of a line whose time is t is (t - t0) / dt, rounded, so the first line of each chunk and the
// last line of the file give every chunk's first row and the total. Only a guess: the parse checks
// it (each chunk must hold exactly the rows between its first row and the next chunk's, and the
// steps are checked as always); a log whose stamps drift or jump sends the loader back to counting.
bool rows_from_stamps(const File& file, const TextTableReader& reader, std::size_t time_col,
                      std::span<const std::size_t> cut, double t0, double t1, std::vector<std::size_t>& first,
                      std::vector<std::size_t>& rows) {
  const double dt = t1 - t0;
  if (!(dt > 0) || !std::isfinite(dt)) return false;
  const std::size_t ncol = reader.columns().size(), threads = cut.size() - 1, end = cut.back();
  auto row_of_line = [&](std::size_t at, std::size_t& row) {
    double t = 0;
    std::size_t next;
    if (!value_at_line(file, reader, at, time_col, t, next)) return false;
    const double r = std::round((t - t0) / dt);
    // A sane row: not before the first, and not more rows than the bytes could hold (two a field).
    if (!(r >= 0) || r > static_cast<double>(end - cut[0]) / static_cast<double>(2 * ncol)) return false;
    row = static_cast<std::size_t>(r);
    return true;
  };
  // The last line's start: after the last newline but the final one.
  const std::size_t tail = std::min<std::size_t>(end - cut[0], std::size_t{64} << 10);
  std::vector<char> t(tail);
  if (file.read(t.data(), tail, end - tail) != tail) return false;
  const void* nl = tail >= 2 ? ::memrchr(t.data(), '\n', tail - 1) : nullptr;
  const std::size_t last = nl ? end - tail + static_cast<std::size_t>(static_cast<const char*>(nl) - t.data()) + 1
                              : (tail == end - cut[0] ? cut[0] : end);
  if (last >= end) return false;
  std::size_t total = 0;
  if (!row_of_line(last, total)) return false;
  ++total;
  // Within a factor of two of the rows the tail's line lengths suggest: stamps that mislead
  // grossly (a first step far shorter than the rest) must not allocate columns for rows that
  // do not exist before the parse finds out.
  const double est = static_cast<double>(end - cut[0]) * static_cast<double>(std::count(t.begin(), t.end(), '\n')) /
                     static_cast<double>(tail);
  if (static_cast<double>(total) > 2 * est + 16 || static_cast<double>(total) < 0.5 * est - 16) return false;
  first.assign(threads, 0);
  rows.assign(threads, 0);
  for (std::size_t k = 1; k < threads; ++k)
    if (cut[k] < end && !row_of_line(cut[k], first[k])) return false;
  for (std::size_t k = 0; k < threads; ++k) {
    const std::size_t next = k + 1 < threads && cut[k + 1] < end ? first[k + 1] : total;
    if (cut[k] == cut[k + 1]) {
      first[k] = next;  // an empty chunk
      continue;
    }
    if (next < first[k] || (k > 0 && first[k] < first[k - 1])) return false;
    rows[k] = next - first[k];
  }
  return true;
}

// The parallel path; false when the file is not plain rows (nothing kept then).
bool load_text_parallel(const TextTableReader& reader, std::span<const std::size_t> cols, const ColumnLoadOptions& opt,
                        ColumnLoad& out) {
  if (reader.compressed() || cols.empty()) return false;
  const File file(reader.input());
  const std::size_t begin = reader.data_offset(), end = file.size();
  if (begin >= end) return false;
  char last = 0;
  if (file.read(&last, 1, end - 1) != 1 || last != '\n') return false;  // the row reader names the truncated line
  unsigned threads = opt.threads ? opt.threads : std::max(1u, std::thread::hardware_concurrency());
  const std::size_t bytes = end - begin;
  threads = static_cast<unsigned>(std::clamp<std::size_t>(bytes >> 22, 1, threads));  // >= 4 MiB a chunk
  // Chunks split at line starts.
  std::vector<std::size_t> cut(threads + 1);
  cut[0] = begin;
  cut[threads] = end;
  for (unsigned k = 1; k < threads; ++k) cut[k] = std::max(cut[k - 1], file.line_start(begin + bytes * k / threads));
  // Targets sorted by field index (a column asked twice goes to the row reader).
  std::vector<std::size_t> order(cols.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return cols[a] < cols[b]; });
  for (std::size_t i = 1; i < order.size(); ++i)
    if (cols[order[i]] == cols[order[i - 1]]) return false;
  // The uniform column's first step, from the first two rows (plain rows, or this path is not taken).
  const bool uniform = opt.uniform_column < cols.size();
  double v0 = 0, v1 = 0;
  if (uniform) {
    const std::size_t c = cols[opt.uniform_column];
    std::size_t second = 0, third = 0;
    if (!value_at_line(file, reader, begin, c, v0, second) || second >= end ||
        !value_at_line(file, reader, second, c, v1, third))
      return false;
    out.uniform.first = v0;
    out.uniform.second = v1;
  }
  // Where each thread's rows go: from the stamps where the time column is uniform (no pass over
  // the file), else from the newlines counted first.
  std::vector<std::size_t> rows(threads, 0), first(threads, 0);
  std::vector<File::Buffer> buffers(threads);
  bool guessed = uniform && rows_from_stamps(file, reader, cols[opt.uniform_column], cut, v0, v1, first, rows);
  for (;;) {
    std::atomic<bool> ok{true};
    if (!guessed) {
      std::vector<std::thread> pool;
      for (unsigned k = 0; k < threads; ++k)
        pool.emplace_back([&, k] {
          std::size_t n = 0;
          if (!file.for_each_block(cut[k], cut[k + 1], buffers[k], [&](const char* b, const char* e, std::size_t) {
                n += count_newlines(b, e);
                return true;
              }))
            ok = false;
          rows[k] = n;
        });
      for (auto& t : pool) t.join();
      if (!ok) return false;
      for (unsigned k = 1; k < threads; ++k) first[k] = first[k - 1] + rows[k - 1];
    }
    const std::size_t total = first[threads - 1] + rows[threads - 1];
    if (uniform && total < 2) return false;
    std::vector<std::vector<double>> values(cols.size());
    for (std::size_t i = 0; i < values.size(); ++i) {
      if (i == opt.uniform_column) continue;
      values[i].reserve(total + opt.spare);
      detail::advise_huge_pages(values[i]);
      // Faulted in on every thread before resize() writes its zeros: at 10^8 rows this took the
      // allocation from 0.7-1.6 s in most runs (one thread faulting 800 MB of huge pages) to 0.06 s.
      detail::populate(values[i].data(), values[i].capacity(), threads);
      values[i].resize(total);
    }
    std::vector<StepCheck> checks(threads);
    for (auto& c : checks) c.start(v0, v1);
    {
      std::vector<std::thread> pool;
      for (unsigned k = 0; k < threads; ++k)
        pool.emplace_back([&, k] {
          std::vector<Target> targets;
          for (std::size_t i : order)
            targets.push_back({cols[i], i == opt.uniform_column ? nullptr : values[i].data(),
                               i == opt.uniform_column ? &checks[k] : nullptr});
          const std::function<void(double)>* progress = (k == 0 && opt.progress) ? &opt.progress : nullptr;
          std::size_t row = first[k];
          const double span = static_cast<double>(cut[k + 1] - cut[k]);
          const bool read =
              file.for_each_block(cut[k], cut[k + 1], buffers[k], [&](const char* b, const char* e, std::size_t at) {
                const std::size_t n =
                    parse_lines(b, e, reader.delimiter(), reader.columns().size(), targets, row, first[k] + rows[k]);
                if (n == npos) return false;
                row += n;
                if (progress) (*progress)(static_cast<double>(at - cut[k]) / span);
                return true;
              });
          if (!read || row != first[k] + rows[k]) ok = false;
        });
      for (auto& t : pool) t.join();
    }
    if (!ok) {
      if (!guessed) return false;
      guessed = false;  // the stamps misled (a drift, a gap, a line that is not a row): count
      first.assign(threads, 0);
      continue;
    }
    if (uniform) {
      // Within chunks, then across their boundaries; the first bad step in file order.
      for (unsigned k = 0; k < threads; ++k) {
        const StepCheck& c = checks[k];
        if (k > 0 && checks[k - 1].have && c.have && out.uniform.bad_row == npos &&
            std::abs(c.first - checks[k - 1].prev - c.dt) > c.tol) {
          out.uniform.bad_row = first[k];
          out.uniform.bad_prev = checks[k - 1].prev;
          out.uniform.bad_value = c.first;
        }
        if (out.uniform.bad_row == npos && c.bad_row != npos) {
          out.uniform.bad_row = c.bad_row;
          out.uniform.bad_prev = c.bad_prev;
          out.uniform.bad_value = c.bad_value;
        }
      }
      out.uniform.last = checks[threads - 1].prev;
    }
    out.values = std::move(values);
    out.rows = total;
    out.parallel = true;
    out.rows_from_stamps = guessed;
    return true;
  }
}

}  // namespace

ColumnLoad load_columns(ColumnSource& source, std::span<const std::size_t> cols, const ColumnLoadOptions& opt) {
  ColumnLoad out;
  if (const auto* text = dynamic_cast<const TextTableReader*>(&source))
    if (load_text_parallel(*text, cols, opt, out)) return out;
  out.values.assign(cols.size(), {});
  if (source.read_all(cols, out.values, opt.spare)) {
    out.rows = out.values.empty() ? 0 : out.values[0].size();
    if (opt.uniform_column < cols.size()) {
      std::vector<double>& v = out.values[opt.uniform_column];
      StepCheck check;
      if (v.size() >= 2) {
        check.start(v[0], v[1]);
        out.uniform.first = v[0];
        out.uniform.second = v[1];
        out.uniform.last = v.back();
      }
      for (std::size_t i = 0; i < v.size(); ++i) check.add(v[i], i);
      out.uniform.bad_row = check.bad_row;
      out.uniform.bad_prev = check.bad_prev;
      out.uniform.bad_value = check.bad_value;
      std::vector<double>().swap(v);
    }
    return out;
  }
  std::vector<double> row(cols.size());
  StepCheck check;
  while (source.next(cols, row)) {
    for (std::size_t i = 0; i < cols.size(); ++i)
      if (i != opt.uniform_column) out.values[i].push_back(row[i]);
    if (opt.uniform_column < cols.size()) {
      const double v = row[opt.uniform_column];
      if (out.rows == 0) out.uniform.first = v;
      if (out.rows == 1) {
        out.uniform.second = v;
        check.start(out.uniform.first, v);
      }
      check.add(v, out.rows);
      out.uniform.last = v;
    }
    if (++out.rows % 1000000 == 0 && opt.progress) opt.progress(-static_cast<double>(out.rows));
  }
  out.uniform.bad_row = check.bad_row;
  out.uniform.bad_prev = check.bad_prev;
  out.uniform.bad_value = check.bad_value;
  for (auto& v : out.values) v.reserve(v.size() + opt.spare);
  return out;
}

}  // namespace meridian::inline io
