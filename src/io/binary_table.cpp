// Raw little-endian records and NumPy .npy files as column sources (column_source.hpp).
#include <fcntl.h>
#include <fmt/format.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <bit>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <functional>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

#include "meridian/core/error.hpp"
#include "meridian/io/column_source.hpp"
#include "meridian/io/input_file.hpp"
#include "meridian/io/input_stream.hpp"
#include "meridian/io/text_list.hpp"
#include "meridian/io/text_table.hpp"
#include "io/detail/memory.hpp"

namespace meridian::inline io {

namespace {

static_assert(std::endian::native == std::endian::little, "binary logs are read on little-endian hosts");

enum class Type { f32, f64, i8, i16, i32, i64, u8, u16, u32, u64 };

struct Field {
  std::string name;
  Type type = Type::f64;
  std::size_t offset = 0;  // bytes from the record start
  double scale = 1.0;
};

std::size_t type_size(Type t) {
  switch (t) {
    case Type::i8:
    case Type::u8:
      return 1;
    case Type::i16:
    case Type::u16:
      return 2;
    case Type::f32:
    case Type::i32:
    case Type::u32:
      return 4;
    default:
      return 8;
  }
}

bool parse_type(std::string_view s, Type& t) {
  static const std::pair<std::string_view, Type> names[] = {
      {"f32", Type::f32}, {"f64", Type::f64}, {"i8", Type::i8},   {"i16", Type::i16}, {"i32", Type::i32},
      {"i64", Type::i64}, {"u8", Type::u8},   {"u16", Type::u16}, {"u32", Type::u32}, {"u64", Type::u64}};
  for (const auto& [n, v] : names)
    if (s == n) {
      t = v;
      return true;
    }
  return false;
}

template <class T>
double load(const unsigned char* p) {
  T v;
  std::memcpy(&v, p, sizeof v);
  return static_cast<double>(v);
}

double value_at(const unsigned char* p, Type t) {
  switch (t) {
    case Type::f32:
      return load<float>(p);
    case Type::f64:
      return load<double>(p);
    case Type::i8:
      return load<std::int8_t>(p);
    case Type::i16:
      return load<std::int16_t>(p);
    case Type::i32:
      return load<std::int32_t>(p);
    case Type::i64:
      return load<std::int64_t>(p);
    case Type::u8:
      return load<std::uint8_t>(p);
    case Type::u16:
      return load<std::uint16_t>(p);
    case Type::u32:
      return load<std::uint32_t>(p);
    default:
      return load<std::uint64_t>(p);
  }
}

// A read-only file: mapped (pages fault in only where the header or a row is read) for next(),
// and read by offset (pread) in blocks for read_all: one copy from the page cache into a buffer in
// the core's cache, nothing of the file added to the resident memory, no fault per page.
// The column names of a record layout: `names` (a header-less log's, one a field) replace the
// layout's own; an empty record is refused. Shared by the mapped and the streamed readers.
std::vector<std::string> name_fields(std::vector<Field>& fields, std::size_t record_bytes,
                                     const std::vector<std::string>& names, const std::string& path) {
  if (!names.empty()) {
    if (names.size() != fields.size())
      throw Error(
          fmt::format("{}: {} column names given but the records have {} fields", path, names.size(), fields.size()));
    for (std::size_t i = 0; i < names.size(); ++i) fields[i].name = names[i];
  }
  std::vector<std::string> out;
  for (const auto& f : fields) out.push_back(f.name);
  if (record_bytes == 0) throw Error(path + ": empty record layout");
  return out;
}

class Mapping {
 public:
  explicit Mapping(const std::string& path) {
    check_input_path(path);
    fd_ = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd_ < 0) throw Error(path + ": cannot open file for reading (" + std::strerror(errno) + ")");
    struct stat st {};
    if (::fstat(fd_, &st) != 0 || !S_ISREG(st.st_mode)) {
      ::close(fd_);
      throw Error(path + ": binary logs must be regular files (they are memory-mapped)");
    }
    size_ = static_cast<std::size_t>(st.st_size);
    if (size_ > 0) {
      void* p = ::mmap(nullptr, size_, PROT_READ, MAP_PRIVATE, fd_, 0);
      if (p == MAP_FAILED) {
        ::close(fd_);
        throw Error(path + ": cannot map file (" + std::strerror(errno) + ")");
      }
      data_ = static_cast<const unsigned char*>(p);
    }
  }
  ~Mapping() {
    if (data_) ::munmap(const_cast<unsigned char*>(data_), size_);
    ::close(fd_);
  }
  Mapping(const Mapping&) = delete;
  Mapping& operator=(const Mapping&) = delete;
  const unsigned char* data() const { return data_; }
  std::size_t size() const { return size_; }
  // Reads exactly n bytes at offset; false on an error or a short file.
  bool read(unsigned char* to, std::size_t n, std::size_t offset) const {
    while (n > 0) {
      const ssize_t got = ::pread(fd_, to, n, static_cast<off_t>(offset));
      if (got < 0 && errno == EINTR) continue;
      if (got <= 0) return false;
      to += got;
      n -= static_cast<std::size_t>(got);
      offset += static_cast<std::size_t>(got);
    }
    return true;
  }

 private:
  int fd_ = -1;
  const unsigned char* data_ = nullptr;
  std::size_t size_ = 0;
};

class RecordReader final : public ColumnSource {
 public:
  RecordReader(const std::string& path, std::string kind) : path_(path), kind_(std::move(kind)), map_(path) {}

  void set_layout(std::vector<Field> fields, std::size_t record_bytes, std::size_t data_offset,
                  const std::vector<std::string>& names) {
    fields_ = std::move(fields);
    record_ = record_bytes;
    begin_ = data_offset;
    names_ = name_fields(fields_, record_, names, path_);
    const std::size_t bytes = map_.size() > begin_ ? map_.size() - begin_ : 0;
    rows_ = bytes / record_;
    if (bytes % record_ != 0)
      throw Error(
          fmt::format("{}: {} bytes of data are not a whole number of {}-byte records ({} records and {} bytes over): "
                      "truncated file or wrong layout?",
                      path_, bytes, record_, rows_, bytes % record_));
    if (rows_ == 0) throw Error(path_ + ": no data records");
  }

  const std::string& path() const override { return path_; }
  const std::vector<std::string>& columns() const override { return names_; }
  std::string kind() const override { return kind_; }
  long line() const override { return static_cast<long>(row_); }
  std::string where(long line) const override { return fmt::format("{}: record {}", path_, line); }
  bool row_buffered() const override { return true; }  // mapped: nothing to wait for

  bool next(std::span<const std::size_t> cols, std::span<double> values) override {
    if (row_ >= rows_) return false;
    const unsigned char* r = map_.data() + begin_ + row_ * record_;
    ++row_;
    for (std::size_t i = 0; i < cols.size(); ++i) {
      const Field& f = fields_[cols[i]];
      values[i] = value_at(r + f.offset, f.type) * f.scale;
      if (!std::isfinite(values[i])) fail_column(cols[i], "not a finite number (NaN or Inf)");
    }
    return true;
  }

  bool read_all(std::span<const std::size_t> cols, std::vector<std::vector<double>>& out, std::size_t spare) override {
    const std::size_t n = rows_ - row_;
    out.resize(cols.size());
    std::vector<double*> dst(cols.size());
    const unsigned threads =
        n * record_ >= (std::size_t{64} << 20) ? std::max(1u, std::thread::hardware_concurrency()) : 1;
    for (std::size_t i = 0; i < cols.size(); ++i) {
      auto& v = out[i];
      const std::size_t start = v.size();
      v.reserve(start + n + spare);
      detail::advise_huge_pages(v);
      detail::populate(v.data(), v.capacity(), threads);  // see column_load.cpp
      v.resize(start + n);
      dst[i] = v.data() + start;
    }
    // Rows [r0, r1) of the remaining ones, a block of records at a time; the first row that holds
    // a value that is not finite (npos: none) and its column.
    struct Bad {
      std::size_t row = static_cast<std::size_t>(-1), col = 0;
      bool io = false;
    };
    auto run = [&](std::size_t r0, std::size_t r1, Bad& bad) {
      const std::size_t per_block = std::max<std::size_t>(1, (std::size_t{256} << 10) / record_);
      std::unique_ptr<unsigned char[]> buf(new unsigned char[per_block * record_]);
      for (std::size_t r = r0; r < r1; r += per_block) {
        const std::size_t m = std::min(per_block, r1 - r);
        if (!map_.read(buf.get(), m * record_, begin_ + (row_ + r) * record_)) {
          bad.io = true;
          return;
        }
        for (std::size_t i = 0; i < cols.size(); ++i) {
          const Field& f = fields_[cols[i]];
          const unsigned char* p = buf.get() + f.offset;
          double* d = dst[i] + r;
          auto copy = [&]<class T>(T) {
            for (std::size_t k = 0; k < m; ++k, p += record_) d[k] = load<T>(p) * f.scale;
          };
          switch (f.type) {
            case Type::f32:
              copy(float{});
              break;
            case Type::f64:
              copy(double{});
              break;
            case Type::i16:
              copy(std::int16_t{});
              break;
            case Type::i32:
              copy(std::int32_t{});
              break;
            default:
              for (std::size_t k = 0; k < m; ++k, p += record_) d[k] = value_at(p, f.type) * f.scale;
          }
          for (std::size_t k = 0; k < m; ++k)
            if (!std::isfinite(d[k]) && r + k < bad.row) {
              bad.row = r + k;
              bad.col = i;
            }
        }
        if (bad.row != static_cast<std::size_t>(-1)) return;
      }
    };
    std::vector<Bad> bad(threads);
    {
      std::vector<std::thread> pool;
      for (unsigned k = 1; k < threads; ++k)
        pool.emplace_back(run, n * k / threads, n * (k + 1) / threads, std::ref(bad[k]));
      run(0, n / threads, bad[0]);
      for (auto& t : pool) t.join();
    }
    for (const Bad& b : bad) {
      if (b.io) throw Error(fmt::format("{}: read error (the file changed while it was read?)", path_));
      if (b.row != static_cast<std::size_t>(-1)) {
        row_ += b.row + 1;
        fail_column(cols[b.col], "not a finite number (NaN or Inf)");
      }
    }
    row_ = rows_;
    return true;
  }

  const Mapping& map() const { return map_; }

 private:
  std::string path_, kind_;
  Mapping map_;
  std::vector<Field> fields_;
  std::vector<std::string> names_;
  std::size_t record_ = 0, begin_ = 0, rows_ = 0, row_ = 0;
};

std::vector<Field> parse_layout(const std::string& layout, std::size_t& record_bytes) {
  std::vector<Field> fields;
  std::size_t offset = 0;
  for (const std::string& item : split_comma_list(layout)) {
    Field f;
    std::string_view s = item;
    if (const auto colon = s.find(':'); colon != std::string_view::npos) {
      f.name = std::string(s.substr(0, colon));
      s.remove_prefix(colon + 1);
    }
    if (const auto star = s.find('*'); star != std::string_view::npos) {
      if (!parse_finite_double(s.substr(star + 1), f.scale) || f.scale == 0)
        throw Error(fmt::format("binary_layout: field '{}': scale '{}' is not a finite non-zero number",
                                quote_input(item), quote_input(s.substr(star + 1))));
      s = s.substr(0, star);
    }
    if (!parse_type(s, f.type))
      throw Error(fmt::format(
          "binary_layout: field '{}': unknown type '{}'; expected f32, f64, i8, i16, i32, i64, u8, u16, u32 or u64 "
          "(as [name:]type[*scale])",
          quote_input(item), quote_input(s)));
    if (f.name.empty()) f.name = std::to_string(fields.size() + 1);
    f.offset = offset;
    offset += type_size(f.type);
    fields.push_back(std::move(f));
  }
  if (fields.empty()) throw Error("binary_layout: no fields; expected e.g. time_s:f64,gx:f32,gy:f32,gz:f32");
  if (fields.size() > kMaxColumns)
    throw Error(fmt::format("binary_layout: {} fields: more than {} columns (the limit)", fields.size(), kMaxColumns));
  record_bytes = offset;
  return fields;
}

// --- NumPy .npy (format versions 1.0, 2.0, 3.0) ---

bool npy_type(std::string_view descr, Type& t) {
  if (descr.size() < 3) return false;
  const char order = descr[0];
  if (order != '<' && order != '|' && order != '=') return false;
  const std::string_view code = descr.substr(1);
  static const std::pair<std::string_view, Type> names[] = {
      {"f4", Type::f32}, {"f8", Type::f64}, {"i1", Type::i8},  {"i2", Type::i16}, {"i4", Type::i32},
      {"i8", Type::i64}, {"u1", Type::u8},  {"u2", Type::u16}, {"u4", Type::u32}, {"u8", Type::u64}};
  for (const auto& [n, v] : names)
    if (code == n) {
      t = v;
      return true;
    }
  return false;
}

// The value of `key` in the header dict: the text after "'key':" up to the matching end.
std::string_view dict_value(std::string_view h, std::string_view key, const std::string& path) {
  const std::string k = fmt::format("'{}'", key);
  auto p = h.find(k);
  if (p == std::string_view::npos) throw Error(fmt::format("{}: .npy header has no '{}'", path, key));
  p = h.find(':', p + k.size());
  if (p == std::string_view::npos) throw Error(fmt::format("{}: malformed .npy header", path));
  ++p;
  while (p < h.size() && h[p] == ' ') ++p;
  std::size_t e = p;
  int depth = 0;
  char quote = 0;
  for (; e < h.size(); ++e) {
    const char c = h[e];
    if (quote) {
      if (c == quote) quote = 0;
      continue;
    }
    if (c == '\'' || c == '"')
      quote = c;
    else if (c == '(' || c == '[' || c == '{')
      ++depth;
    else if (c == ')' || c == ']' || c == '}') {
      if (depth == 0) break;
      --depth;
    } else if (c == ',' && depth == 0)
      break;
  }
  return h.substr(p, e - p);
}

std::vector<std::string_view> quoted_strings(std::string_view s) {
  std::vector<std::string_view> out;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s[i] != '\'' && s[i] != '"') continue;
    const auto j = s.find(s[i], i + 1);
    if (j == std::string_view::npos) break;
    out.push_back(s.substr(i + 1, j - i - 1));
    i = j;
  }
  return out;
}

// The layout an .npy header describes (NumPy format spec: magic, version, header length, a
// Python dict literal): its fields, record size and the number of records its shape gives.
struct NpyLayout {
  std::vector<Field> fields;
  std::size_t record = 0, rows = 0;
};

// The length of the preamble before the header dict (10 bytes for version 1, 12 for 2 and 3) and
// the dict's length, from the first bytes `d` (at least 12, or all the input has); throws on a file
// that is not .npy or a version that is not read.
std::size_t npy_preamble(const unsigned char* d, std::size_t size, std::size_t& hlen, const std::string& path) {
  if (size < 10 || std::memcmp(d, "\x93NUMPY", 6) != 0) throw Error(path + ": not a NumPy .npy file");
  const int major = d[6];
  if (major == 1) {
    hlen = d[8] | (std::size_t{d[9]} << 8);
    return 10;
  }
  if (major == 2 || major == 3) {
    if (size < 12) throw Error(path + ": truncated .npy header");
    hlen = d[8] | (std::size_t{d[9]} << 8) | (std::size_t{d[10]} << 16) | (std::size_t{d[11]} << 24);
    return 12;
  }
  throw Error(fmt::format("{}: .npy format version {} (1, 2 or 3 are read)", path, major));
}

NpyLayout parse_npy_header(std::string_view h, const std::string& path) {
  if (dict_value(h, "fortran_order", path).substr(0, 4) != "Fals")
    throw Error(path + ": a Fortran-order .npy array; save it in C order (np.ascontiguousarray)");
  const std::string_view descr = dict_value(h, "descr", path);
  const std::string_view shape = dict_value(h, "shape", path);
  // The shape: a tuple of non-negative integers (NumPy format spec); each bounded before use, so
  // that no dimension and no product of them can wrap.
  std::vector<std::size_t> dims;
  auto bad_shape = [&](std::string_view why) {
    return Error(fmt::format("{}: .npy header shape '{}': {}", path, quote_input(shape), why));
  };
  for (std::size_t i = 0; i < shape.size();) {
    const char c = shape[i];
    if (c >= '0' && c <= '9') {
      std::size_t v = 0;
      while (i < shape.size() && shape[i] >= '0' && shape[i] <= '9') {
        if (v > (std::size_t{1} << 52)) throw bad_shape("a dimension larger than the file could hold");
        v = v * 10 + static_cast<std::size_t>(shape[i++] - '0');
      }
      dims.push_back(v);
    } else if (c == '(' || c == ')' || c == ',' || c == ' ' || c == 'L') {  // 'L': Python 2 longs
      ++i;
    } else {
      throw bad_shape("expected a tuple of non-negative integers");
    }
  }
  NpyLayout out;
  std::vector<Field>& fields = out.fields;
  std::size_t& record = out.record;
  auto bad_type = [&](std::string_view t) {
    return Error(
        fmt::format("{}: .npy dtype '{}': expected little-endian f4, f8, i1..i8 or u1..u8", path, quote_input(t)));
  };
  if (!descr.empty() && descr.front() == '[') {  // structured: [('t', '<f8'), ('gx', '<f4'), ...]
    const auto names = quoted_strings(descr);
    if (names.size() % 2 != 0) throw Error(path + ": cannot read the .npy structured dtype");
    for (std::size_t i = 0; i < names.size(); i += 2) {
      Field f;
      f.name = std::string(names[i]);
      if (!npy_type(names[i + 1], f.type)) throw bad_type(names[i + 1]);
      f.offset = record;
      record += type_size(f.type);
      fields.push_back(std::move(f));
    }
    if (dims.size() != 1) throw Error(path + ": a structured .npy array must be one-dimensional");
  } else {
    const auto q = quoted_strings(descr);
    Type t{};
    if (q.size() != 1 || !npy_type(q[0], t)) throw bad_type(q.empty() ? descr : q[0]);
    if (dims.empty() || dims.size() > 2)
      throw Error(fmt::format("{}: a .npy array of {} dimensions; 1 (one channel) or 2 (rows x columns) are read", path,
                              dims.size()));
    const std::size_t ncol = dims.size() == 2 ? dims[1] : 1;
    if (ncol == 0 || ncol > kMaxColumns) throw Error(fmt::format("{}: {} columns in the .npy array", path, ncol));
    for (std::size_t c = 0; c < ncol; ++c) {
      fields.push_back({std::to_string(c + 1), t, record, 1.0});
      record += type_size(t);
    }
  }
  if (fields.size() > kMaxColumns)
    throw Error(fmt::format("{}: {} fields in the .npy dtype: more than {} columns (the limit)", path, fields.size(),
                            kMaxColumns));
  out.rows = dims.empty() ? 0 : dims[0];
  return out;
}

std::unique_ptr<ColumnSource> open_npy(const std::string& path, const TextTableOptions& text) {
  auto r = std::make_unique<RecordReader>(path, "npy");
  const unsigned char* d = r->map().data();
  const std::size_t size = r->map().size();
  std::size_t hlen = 0;
  const std::size_t hstart = npy_preamble(d, size, hlen, path);
  if (hstart + hlen > size) throw Error(path + ": truncated .npy header");
  NpyLayout npy = parse_npy_header(std::string_view(reinterpret_cast<const char*>(d + hstart), hlen), path);
  const std::size_t data = hstart + hlen;
  // In floating point first (cannot wrap): rows x record bytes against the bytes the file has.
  const double rows = static_cast<double>(npy.rows);
  if (rows * static_cast<double>(npy.record) > static_cast<double>(size))
    throw Error(fmt::format("{}: .npy data is {} bytes, the header's shape needs {:.17g}: truncated file?", path,
                            size - data, rows * static_cast<double>(npy.record)));
  const std::size_t expect = npy.rows * npy.record;
  if (size - data != expect)
    throw Error(fmt::format("{}: .npy data is {} bytes, the header's shape needs {}: truncated file?", path,
                            size - data, expect));
  r->set_layout(std::move(npy.fields), npy.record, data, text.column_names);
  return r;
}

// Records from a stream — a pipe, standard input, a file in follow mode — taken as they arrive:
// whole records are handed out from a buffer refilled by InputStream::read (which, in follow mode,
// waits for more); a record cut between two reads is completed by the next. Row numbers are record
// numbers, as in the mapped reader. The end inside a record is a truncated log, unless the
// follow-mode wait ended the input (the writer may be in the middle of it: ended_by_wait()).
class StreamRecordReader final : public ColumnSource {
 public:
  StreamRecordReader(std::unique_ptr<InputStream> in, std::string kind)
      : in_(std::move(in)), path_(in_->path()), kind_(std::move(kind)) {}

  // .npy: the preamble and the header dict, read as soon as they have arrived.
  void read_npy_header(const TextTableOptions& text) {
    std::size_t hlen = 0;
    fill_to(10, "the .npy preamble");
    if (buf_[6] >= 2) fill_to(12, "the .npy preamble");  // versions 2 and 3: a 4-byte header length
    const std::size_t hstart = npy_preamble(buf_.data(), end_ - begin_, hlen, path_);
    fill_to(hstart + hlen, "the .npy header");
    NpyLayout npy =
        parse_npy_header(std::string_view(reinterpret_cast<const char*>(buf_.data() + hstart), hlen), path_);
    begin_ = hstart + hlen;
    shape_rows_ = npy.rows;
    npy_ = true;
    set_layout(std::move(npy.fields), npy.record, text.column_names);
  }

  void set_layout(std::vector<Field> fields, std::size_t record_bytes, const std::vector<std::string>& names) {
    fields_ = std::move(fields);
    record_ = record_bytes;
    names_ = name_fields(fields_, record_, names, path_);
    // Room for many records per read (a pipe brings up to 64 KiB at a time), at least two.
    buf_.resize(std::max<std::size_t>(kBufferBytes, 2 * record_));
  }

  const std::string& path() const override { return path_; }
  const std::vector<std::string>& columns() const override { return names_; }
  std::string kind() const override { return kind_; }
  long line() const override { return static_cast<long>(row_); }
  std::string where(long line) const override { return fmt::format("{}: record {}", path_, line); }
  bool ended_by_wait() const override { return in_->ended_by_wait(); }
  bool row_buffered() const override { return end_ - begin_ >= record_; }

  bool next(std::span<const std::size_t> cols, std::span<double> values) override {
    if (end_ - begin_ < record_ && !refill()) return false;
    const unsigned char* r = buf_.data() + begin_;
    begin_ += record_;
    ++row_;
    if (npy_ && row_ > shape_rows_)
      fail(fmt::format("more records than the .npy header's shape holds ({})", shape_rows_));
    for (std::size_t i = 0; i < cols.size(); ++i) {
      const Field& f = fields_[cols[i]];
      values[i] = value_at(r + f.offset, f.type) * f.scale;
      if (!std::isfinite(values[i])) fail_column(cols[i], "not a finite number (NaN or Inf)");
    }
    return true;
  }

 private:
  static constexpr std::size_t kBufferBytes = std::size_t{1} << 18;

  // Moves the unread bytes to the front and reads once more; false at the end of the input.
  bool read_more() {
    if (begin_ > 0) {
      std::memmove(buf_.data(), buf_.data() + begin_, end_ - begin_);
      end_ -= begin_;
      begin_ = 0;
    }
    if (buf_.size() - end_ < std::max<std::size_t>(record_, 1)) buf_.resize(buf_.size() * 2);
    const std::size_t got = in_->read(reinterpret_cast<char*>(buf_.data() + end_), buf_.size() - end_);
    end_ += got;
    return got > 0;
  }

  // The header: at least n bytes from the start (it is read before any record).
  void fill_to(std::size_t n, const char* what) {
    if (buf_.size() < n) buf_.resize(std::max(n, kBufferBytes));
    while (end_ < n)
      if (!read_more()) throw Error(fmt::format("{}: the input ends after {} bytes, inside {}", path_, end_, what));
  }

  // At least one whole record in the buffer; false at the end of the input (checked).
  bool refill() {
    while (end_ - begin_ < record_) {
      if (read_more()) continue;
      const std::size_t have = end_ - begin_;
      if (in_->ended_by_wait()) return false;  // the writer may be inside the next record
      if (have > 0)
        throw Error(fmt::format("{}: the input ends inside this record ({} of its {} bytes): truncated log?",
                                where(static_cast<long>(row_) + 1), have, record_));
      if (npy_ && row_ != shape_rows_)
        throw Error(fmt::format("{}: the .npy data end after {} records, the header's shape has {}: truncated file?",
                                path_, row_, shape_rows_));
      return false;
    }
    return true;
  }

  std::unique_ptr<InputStream> in_;
  std::string path_, kind_;
  std::vector<Field> fields_;
  std::vector<std::string> names_;
  std::vector<unsigned char> buf_ = std::vector<unsigned char>(kBufferBytes);
  std::size_t begin_ = 0, end_ = 0, record_ = 0, row_ = 0, shape_rows_ = 0;
  bool npy_ = false;
};

// A stream of records (StreamRecordReader): npy (header first) or binary with the layout given.
std::unique_ptr<ColumnSource> open_record_stream(std::unique_ptr<InputStream> in, const std::string& kind,
                                                 const LogFormat& f) {
  if (in->compressed()) throw Error(in->path() + ": gzip-compressed " + kind + " logs are not read; decompress it");
  auto r = std::make_unique<StreamRecordReader>(std::move(in), kind);
  if (kind == "npy") {
    r->read_npy_header(f.text);
    return r;
  }
  if (f.binary_layout.empty())
    throw Error("format binary needs binary_layout, e.g. time_s:f64,gx:f32,gy:f32,gz:f32 ([name:]type[*scale])");
  std::size_t record = 0;
  auto fields = parse_layout(f.binary_layout, record);
  r->set_layout(std::move(fields), record, f.text.column_names);
  return r;
}

}  // namespace

char parse_delimiter(std::string_view s) {
  if (s.empty()) return 0;
  if (s == "," || s == "comma") return ',';
  if (s == " " || s == "space" || s == "whitespace" || s == "tab" || s == "\t") return ' ';
  throw Error(fmt::format("delimiter: expected comma (','), space or tab, got '{}'", quote_input(s)));
}

namespace {

// The format a log is read as: f.format, or for "auto" what the first bytes of `in` show.
std::string sniff_kind(const LogFormat& f, InputStream* in) {
  if (f.format != "auto") return f.format;
  if (!f.binary_layout.empty()) return "binary";
  // In follow mode peek returns once a whole line has arrived (input_stream.hpp).
  return in->peek(6) == std::string_view("\x93NUMPY", 6) ? "npy" : "text";
}

void check_format(const LogFormat& f) {
  if (f.format != "auto" && f.format != "text" && f.format != "npy" && f.format != "binary")
    throw Error(fmt::format("format: expected auto, text, npy or binary, got '{}'", quote_input(f.format)));
}

// A log read from a stream (a pipe, standard input, follow mode): text, or records as they arrive.
std::unique_ptr<ColumnSource> open_stream(std::unique_ptr<InputStream> in, const LogFormat& f) {
  // Raw binary records are taken as they are: their first bytes may happen to be the gzip magic.
  if (f.format == "binary" || !f.binary_layout.empty()) in->set_uncompressed();
  const std::string kind = sniff_kind(f, in.get());
  if (kind == "text") {
    if (!f.binary_layout.empty()) throw Error("binary_layout is given but format is text");
    return std::make_unique<TextTableReader>(std::move(in), f.text);
  }
  return open_record_stream(std::move(in), kind, f);
}

// A handle on the one standard-input reader of the process (open_log, path "-").
class SharedSource final : public ColumnSource {
 public:
  explicit SharedSource(std::shared_ptr<ColumnSource> s) : s_(std::move(s)) {}
  const std::string& path() const override { return s_->path(); }
  const std::vector<std::string>& columns() const override { return s_->columns(); }
  std::string kind() const override { return s_->kind(); }
  bool next(std::span<const std::size_t> cols, std::span<double> values) override { return s_->next(cols, values); }
  long line() const override { return s_->line(); }
  std::string where(long line) const override { return s_->where(line); }
  bool ended_by_wait() const override { return s_->ended_by_wait(); }
  bool row_buffered() const override { return s_->row_buffered(); }

 private:
  std::shared_ptr<ColumnSource> s_;
};

// Standard input can be read once: every open of "-" gets a handle on the same reader, which goes
// on where the last handle stopped. A first open that read only the header (a look at the column
// names, as a solve does to find the time column) leaves every row to the next one.
std::unique_ptr<ColumnSource> open_standard_input(const LogFormat& f) {
  static std::mutex mutex;
  static std::shared_ptr<ColumnSource> source;
  static InputStream* input = nullptr;  // owned by source's reader
  const std::lock_guard<std::mutex> lock(mutex);
  if (!source) {
    check_format(f);
    auto in = InputStream::standard_input();
    in->set_follow(f.follow);
    InputStream* raw = in.get();
    source = open_stream(std::move(in), f);
    input = raw;
  } else if (f.follow.enabled) {
    input->set_follow(f.follow);  // the latest stop predicate and idle timeout
  }
  return std::make_unique<SharedSource>(source);
}

}  // namespace

std::unique_ptr<ColumnSource> open_log(const std::string& path, const LogFormat& f) {
  if (path == "-") return open_standard_input(f);
  check_format(f);
  const bool records = f.format == "npy" || f.format == "binary" || (f.format == "auto" && !f.binary_layout.empty());
  auto in = std::make_unique<InputStream>(path);  // opened once: a pipe can be read only once
  in->set_follow(f.follow);
  // Records in a regular file, not followed: memory-mapped and read by offset (read_all's blocks).
  // Everything else streams: text, and records from a pipe or a file still being written.
  if (!f.follow.enabled && in->regular_file() && (records || sniff_kind(f, in.get()) == "npy")) {
    const std::string kind = sniff_kind(f, in.get());
    in.reset();
    if (kind == "npy") return open_npy(path, f.text);
    if (f.binary_layout.empty())
      throw Error("format binary needs binary_layout, e.g. time_s:f64,gx:f32,gy:f32,gz:f32 ([name:]type[*scale])");
    std::size_t record = 0;
    auto fields = parse_layout(f.binary_layout, record);
    auto r = std::make_unique<RecordReader>(path, "binary");
    r->set_layout(std::move(fields), record, 0, f.text.column_names);
    return r;
  }
  return open_stream(std::move(in), f);
}

}  // namespace meridian::inline io
