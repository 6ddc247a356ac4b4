// The one input reader (io/input_stream.hpp) and the one bounded whole-file reader
// (io/input_file.hpp): pipes read once and whole, gzip members checked to their trailer,
// calibration files bounded like every file read whole.
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <pthread.h>
#include <sys/ioctl.h>
#include <unistd.h>
#include <zlib.h>

#include <array>
#include <atomic>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <csignal>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <random>
#include <thread>

#include "error_of.hpp"
#include "meridian/core/error.hpp"
#include "meridian/geodesy/calibration.hpp"
#include "meridian/io/column_load.hpp"
#include "meridian/io/column_source.hpp"
#include "meridian/io/input_file.hpp"
#include "meridian/io/input_stream.hpp"
#include "meridian/io/log.hpp"
#include "meridian/io/read_ahead.hpp"
#include "meridian/io/text_table.hpp"
#include "temp_dir.hpp"

using namespace meridian;

namespace {

using test::error_of;

using test::tmp;

std::string write(const std::string& name, const std::string& bytes) {
  const std::string p = tmp(name);
  std::ofstream(p, std::ios::binary) << bytes;
  return p;
}

// n rows "t,rate" with a header: ~16 bytes a row, so 5000 rows are far more than a pipe holds.
std::string rates(int n) {
  std::string s = "time_s,rate_rad_s\n";
  for (int i = 0; i < n; ++i) s += fmt::format("{:.1f},{:.6e}\n", 0.1 * i, 1e-5 * (i % 7));
  return s;
}

// gzip of text (one member); flush: Z_FINISH for a whole member, Z_SYNC_FLUSH for one cut at a
// sync point (no end-of-stream block, no trailer).
std::string gzip(const std::string& text, int flush = Z_FINISH) {
  z_stream s{};
  EXPECT_EQ(deflateInit2(&s, 6, Z_DEFLATED, 16 + MAX_WBITS, 8, Z_DEFAULT_STRATEGY), Z_OK);
  std::string out(text.size() + 1024, '\0');
  s.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(text.data()));
  s.avail_in = static_cast<uInt>(text.size());
  s.next_out = reinterpret_cast<Bytef*>(out.data());
  s.avail_out = static_cast<uInt>(out.size());
  deflate(&s, flush);
  out.resize(s.total_out);
  deflateEnd(&s);
  return out;
}

// Rows of the first column read from path (the loader a command uses).
std::size_t rows_of(const std::string& path, std::string* kind = nullptr, std::vector<std::string>* names = nullptr) {
  auto src = open_log(path, {});
  if (kind) *kind = src->kind();
  if (names) *names = src->columns();
  const std::size_t col = 1;
  return load_columns(*src, std::span<const std::size_t>(&col, 1)).values[0].size();
}

// What a reader of /dev/fd/N sees when another process writes bytes into a pipe (bash's <(cat f)).
struct Pipe {
  int fd[2] = {-1, -1};
  std::thread writer;
  explicit Pipe(std::string bytes) {
    std::signal(SIGPIPE, SIG_IGN);  // a reader that stops early must not kill the test
    EXPECT_EQ(::pipe(fd), 0);
    writer = std::thread([this, b = std::move(bytes)] {
      std::size_t at = 0;
      while (at < b.size()) {
        const ssize_t n = ::write(fd[1], b.data() + at, b.size() - at);
        if (n <= 0) break;
        at += static_cast<std::size_t>(n);
      }
      ::close(fd[1]);
    });
  }
  std::string path() const { return fmt::format("/dev/fd/{}", fd[0]); }
  ~Pipe() {
    ::close(fd[0]);  // first, so that a writer blocked on a full pipe returns
    writer.join();
  }
};

}  // namespace

TEST(InputStream, APipeIsReadOnceAndWhole) {
  // Before: the format sniff read the pipe through stdio (4 KiB gone) and the reader opened it again.
  const std::string text = rates(5000);
  ASSERT_GT(text.size(), 65536u);  // more than one pipe buffer
  std::vector<std::string> names;
  {
    Pipe p(text);
    EXPECT_EQ(rows_of(p.path(), nullptr, &names), 5000u);
  }
  EXPECT_EQ(names, (std::vector<std::string>{"time_s", "rate_rad_s"}));  // the header is kept
  std::string kind;
  {
    Pipe p(gzip(text));
    EXPECT_EQ(rows_of(p.path(), &kind), 5000u);
  }
  EXPECT_EQ(kind, "gzip text");
  // The same file from disk gives the same count (the parallel loader reads it by offset).
  EXPECT_EQ(rows_of(write("rates.csv", text)), 5000u);
}

TEST(InputStream, AnOpenDescriptorSuchAsStandardInput) {
  Pipe p(rates(3000));
  TextTableReader r(std::make_unique<InputStream>(p.fd[0], "<stdin>", false));
  std::vector<std::size_t> cols{1};
  std::vector<double> v(1);
  std::size_t n = 0;
  while (r.next(cols, v)) ++n;
  EXPECT_EQ(n, 3000u);
  EXPECT_EQ(r.path(), "<stdin>");
}

TEST(InputStream, GzipIsCheckedToItsTrailer) {
  const std::string text = rates(4000);
  const std::string whole = gzip(text);
  EXPECT_EQ(rows_of(write("whole.csv.gz", whole)), 4000u);
  // Two members (RFC 1952 §2.2): both read.
  const std::string half = rates(2000);
  EXPECT_EQ(rows_of(write("two.csv.gz", gzip(half) + gzip(half.substr(half.find('\n') + 1)))), 4000u);
  // Cut at a sync-flush point: whole lines, but no end-of-stream block and no trailer.
  const std::string cut = gzip(text.substr(0, text.size() / 2 - 7) + "\n", Z_SYNC_FLUSH);
  EXPECT_NE(error_of([&] { rows_of(write("cut.csv.gz", cut)); }).find("truncated file?"), std::string::npos);
  // A trailer cut short (4 of its 8 bytes).
  EXPECT_NE(error_of([&] { rows_of(write("short.csv.gz", whole.substr(0, whole.size() - 4))); }).find("truncated"),
            std::string::npos);
  // Garbage after the member.
  EXPECT_NE(error_of([&] { rows_of(write("tail.csv.gz", whole + "garbage\n")); }).find("not gzip after the end"),
            std::string::npos);
  // A wrong CRC.
  std::string bad = whole;
  bad[bad.size() - 6] ^= 0x55;
  EXPECT_NE(error_of([&] { rows_of(write("crc.csv.gz", bad)); }).find("corrupt gzip data"), std::string::npos);
}

TEST(InputFile, CalibrationFilesAreReadThroughTheBoundedReader) {
  // Before: an ifstream read /dev/zero (GBs) before the parser refused it.
  EXPECT_NE(error_of([] { load_instrument_calibration("/dev/zero"); }).find("/dev/zero: is a character device"),
            std::string::npos);
  const std::string p = write("big.toml", std::string(5000, '#'));
  EXPECT_NE(error_of([&] {
              read_whole_file(p, "calibration file", 4096, false);
            }).find("calibration file is larger than 4096 bytes"),
            std::string::npos);
  EXPECT_EQ(read_whole_file(p, "calibration file", 5000, false).size(), 5000u);
  {
    Pipe big(std::string(5000, '#'));
    EXPECT_NE(error_of([&] { read_whole_file(big.path(), "calibration file", 4096, false); }).find("larger than"),
              std::string::npos);
  }
}

namespace {
// A .npy file (format 1.0) with the header dict padded to a multiple of 64 bytes.
std::string npy(const std::string& dict, const std::string& data) {
  std::string h = dict;
  while ((10 + h.size() + 1) % 64 != 0) h += ' ';
  h += '\n';
  std::string out("\x93NUMPY\x01\x00", 8);
  out += static_cast<char>(h.size() & 0xff);
  out += static_cast<char>(h.size() >> 8);
  return out + h + data;
}
}  // namespace

TEST(NpyHeader, ShapesThatCannotBeAreRefused) {
  const std::string data(4000 * 8, '\0');  // 4000 float64 zeros
  EXPECT_EQ(rows_of(write("ok.npy", npy("{'descr': '<f8', 'fortran_order': False, 'shape': (2000, 2), }", data))),
            2000u);
  // 2^62 + 1000 rows of 4 columns of 8 bytes: the byte count wraps 2^64 to 32000, the size of the data.
  // Before: read as 1000 rows.
  const std::string wrap = npy("{'descr': '<f8', 'fortran_order': False, 'shape': (4611686018427388904, 4), }", data);
  EXPECT_NE(error_of([&] { rows_of(write("wrap.npy", wrap)); }).find("shape"), std::string::npos);
  // Within the digit bound, but more rows than the file holds (the product formed in floating point).
  const std::string many = npy("{'descr': '<f8', 'fortran_order': False, 'shape': (1000000000000000, 4), }", data);
  EXPECT_NE(error_of([&] { rows_of(write("many.npy", many)); }).find("truncated file?"), std::string::npos);
  // A negative dimension (before: the '-' was skipped and 4000 rows read).
  const std::string neg = npy("{'descr': '<f8', 'fortran_order': False, 'shape': (-4000,), }", data);
  EXPECT_NE(error_of([&] { rows_of(write("neg.npy", neg)); }).find("non-negative integers"), std::string::npos);
  // A dimension of more digits than any file.
  const std::string big = npy("{'descr': '<f8', 'fortran_order': False, 'shape': (99999999999999999999999,), }", data);
  EXPECT_NE(error_of([&] { rows_of(write("big.npy", big)); }).find("larger than the file"), std::string::npos);
}

TEST(BinaryLayout, TheColumnBoundHolds) {
  std::string layout;
  for (std::size_t i = 0; i <= kMaxColumns; ++i) layout += i ? ",u8" : "u8";
  LogFormat f;
  f.binary_layout = layout;
  const std::string p = write("wide.bin", std::string(2 * (kMaxColumns + 1), '\0'));
  EXPECT_NE(error_of([&] { open_log(p, f); }).find("10001 fields: more than 10000 columns"), std::string::npos);
  f.binary_layout = layout.substr(3);  // exactly 10000 fields: read
  EXPECT_EQ(open_log(write("wide2.bin", std::string(2 * kMaxColumns, '\0')), f)->columns().size(), kMaxColumns);
}

// --- Follow mode (io/input_stream.hpp FollowOptions): a log still being written ---

namespace {

double now_s() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }

// Every row of column `col` of a log opened in follow mode.
std::vector<double> follow_rows(const std::string& path, FollowOptions follow, std::size_t col = 0,
                                std::vector<std::string>* names = nullptr) {
  LogFormat f;
  f.follow = std::move(follow);
  f.follow.enabled = true;
  auto src = open_log(path, f);
  if (names) *names = src->columns();
  std::vector<double> out, v(1);
  const std::size_t c[1] = {col};
  while (src->next(c, v)) out.push_back(v[0]);
  return out;
}

// The first column of rates(n): 0.1 i.
void expect_times(const std::vector<double>& t, int n) {
  ASSERT_EQ(t.size(), static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) ASSERT_DOUBLE_EQ(t[i], std::stod(fmt::format("{:.1f}", 0.1 * i))) << "row " << i;
}

// A pipe fed by a writer thread with a script of (bytes, sleep before them) steps; the write end
// closes after the last step unless keep_open (then at destruction).
struct ScriptedPipe {
  int fd[2] = {-1, -1};
  std::thread writer;
  std::atomic<bool> done{false};
  ScriptedPipe(std::vector<std::pair<std::string, double>> steps, bool one_byte_reads = false) {
    std::signal(SIGPIPE, SIG_IGN);
    EXPECT_EQ(::pipe(fd), 0);
    writer = std::thread([this, s = std::move(steps), one_byte_reads] {
      for (const auto& [bytes, sleep_s] : s) {
        std::this_thread::sleep_for(std::chrono::duration<double>(sleep_s));
        std::size_t at = 0;
        while (at < bytes.size()) {
          const std::size_t m = one_byte_reads ? 1 : bytes.size() - at;
          const ssize_t n = ::write(fd[1], bytes.data() + at, m);
          if (n <= 0) return;
          at += static_cast<std::size_t>(n);
          // One byte at a time: wait until the reader took it, so that each read(2) returns 1 byte.
          int queued = 1;
          while (one_byte_reads && ::ioctl(fd[1], FIONREAD, &queued) == 0 && queued > 0 && !done)
            std::this_thread::sleep_for(std::chrono::microseconds(50));
        }
      }
      ::close(fd[1]);
      fd[1] = -1;
    });
  }
  std::string path() const { return fmt::format("/dev/fd/{}", fd[0]); }
  ~ScriptedPipe() {
    done = true;
    ::close(fd[0]);
    writer.join();
  }
};

}  // namespace

TEST(FollowMode, AFileAppendedEvery50msIsReadToTheIdleTimeout) {
  const int n = 400;
  const std::string text = rates(n);
  const std::string p = write("growing.csv", "");
  std::atomic<double> last_write_s{0};
  std::thread appender([&] {
    // The header alone first (a late header), then 20 appends 50 ms apart; lines cut across appends.
    std::ofstream out(p, std::ios::binary | std::ios::app);
    const std::size_t step = text.size() / 20 + 1;
    for (std::size_t at = 0; at < text.size(); at += step) {
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
      out << text.substr(at, step) << std::flush;
      last_write_s = now_s();
    }
  });
  const double idle_s = 1.0;  // well above the 50 ms pauses, also on a loaded machine
  const std::vector<double> t = follow_rows(p, {true, idle_s, {}}, 0);
  const double ended_s = now_s();
  appender.join();
  expect_times(t, n);
  // It waited across the 50 ms pauses and ended by the idle timeout after the last append (the
  // upper bound: the 50 ms wait step plus scheduling on a loaded machine).
  EXPECT_GE(ended_s - last_write_s, idle_s);
  EXPECT_LT(ended_s - last_write_s, idle_s + 2.0);
}

TEST(FollowMode, APipeInRandomChunksEndsWhenItsWriterCloses) {
  std::mt19937 rng(7);
  const int n = 30000;  // ~500 kB
  const std::string text = rates(n);
  std::vector<std::pair<std::string, double>> steps;
  std::uniform_int_distribution<std::size_t> size(1, 200000);
  std::uniform_real_distribution<double> pause(0.0, 0.005);
  for (std::size_t at = 0; at < text.size();) {
    const std::size_t m = std::min(size(rng), text.size() - at);
    steps.emplace_back(text.substr(at, m), pause(rng));
    at += m;
  }
  ASSERT_GT(steps.size(), 3u);
  ScriptedPipe pipe(std::move(steps));
  std::vector<std::string> names;
  expect_times(follow_rows(pipe.path(), {true, 0, {}}, 0, &names), n);
  EXPECT_EQ(names, (std::vector<std::string>{"time_s", "rate_rad_s"}));
  // The same bytes gzip-compressed, in chunks: follow mode reads gzip too.
  const std::string z = gzip(text);
  ScriptedPipe zpipe({{z.substr(0, 100), 0.0}, {z.substr(100, 5000), 0.05}, {z.substr(5100), 0.05}});
  expect_times(follow_rows(zpipe.path(), {true, 0, {}}, 0), n);
}

TEST(FollowMode, ALineSplitAcrossOneByteReadsIsJoined) {
  const std::string text = "# a comment\ntime_s,rate_rad_s\n" + rates(40).substr(18);
  for (const bool follow : {true, false}) {
    ScriptedPipe pipe({{text, 0.0}}, /*one_byte_reads=*/true);
    LogFormat f;
    f.follow.enabled = follow;
    auto src = open_log(pipe.path(), f);
    EXPECT_EQ(src->columns(), (std::vector<std::string>{"time_s", "rate_rad_s"}));
    std::vector<double> v(2);
    const std::size_t cols[2] = {0, 1};
    int rows = 0;
    while (src->next(cols, v)) {
      EXPECT_DOUBLE_EQ(v[0], std::stod(fmt::format("{:.1f}", 0.1 * rows)));
      EXPECT_DOUBLE_EQ(v[1], 1e-5 * (rows % 7));
      ++rows;
    }
    EXPECT_EQ(rows, 40) << (follow ? "follow" : "batch");
    EXPECT_EQ(src->line(), 42);  // comment, header, 40 rows
  }
}

TEST(FollowMode, ALateHeaderIsWaitedFor) {
  // The sniff must not wait for 64 KiB: the first line comes late and in two pieces.
  ScriptedPipe pipe({{"time", 0.3}, {"_s,rate_rad_s\n0.0,1e-5\n", 0.1}, {"0.1,2e-5\n", 0.2}}, false);
  std::vector<std::string> names;
  const double t0 = now_s();
  const std::vector<double> r = follow_rows(pipe.path(), {true, 0, {}}, 1, &names);
  EXPECT_GE(now_s() - t0, 0.55);  // the rows waited for, not an early end
  EXPECT_EQ(names, (std::vector<std::string>{"time_s", "rate_rad_s"}));
  EXPECT_EQ(r, (std::vector<double>{1e-5, 2e-5}));
  // A regular file that is empty at the open and gets its header later.
  const std::string p = write("late.csv", "");
  std::thread later([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    std::ofstream(p, std::ios::binary | std::ios::app) << "time_s,rate_rad_s\n0.0,3e-5\n" << std::flush;
  });
  const std::vector<double> f = follow_rows(p, {true, 1.0, {}}, 1, &names);
  later.join();
  EXPECT_EQ(f, (std::vector<double>{3e-5}));
}

namespace {
std::atomic<bool> g_signalled{false};
extern "C" void on_signal(int) { g_signalled = true; }
}  // namespace

TEST(FollowMode, StopEndsAWaitAndASignalMakesItAsk) {
  // A pipe whose writer sends two rows and then stays silent (keeps the pipe open).
  int fd[2];
  ASSERT_EQ(::pipe(fd), 0);
  const std::string head = "time_s,rate_rad_s\n0.0,1e-5\n0.1,2e-5\n0.2,3";  // the last line is unfinished
  ASSERT_EQ(::write(fd[1], head.data(), head.size()), static_cast<ssize_t>(head.size()));
  {
    std::atomic<bool> stop{false};
    std::thread stopper([&] {
      std::this_thread::sleep_for(std::chrono::milliseconds(300));
      stop = true;
    });
    const double t0 = now_s();
    const auto r = follow_rows(fmt::format("/dev/fd/{}", fd[0]), {true, 0, [&] { return stop.load(); }}, 1);
    const double waited = now_s() - t0;
    stopper.join();
    EXPECT_EQ(r, (std::vector<double>{1e-5, 2e-5}));  // the unfinished line is not data yet, nor an error
    EXPECT_GE(waited, 0.3);
    EXPECT_LT(waited, 3.0);
  }
  // A signal (handler without SA_RESTART) interrupts the wait; the predicate reads its flag.
  struct sigaction sa {
  }, old{};
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = 0;
  ASSERT_EQ(::sigaction(SIGUSR1, &sa, &old), 0);
  g_signalled = false;
  const pthread_t reader = ::pthread_self();
  std::thread sender([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    ::pthread_kill(reader, SIGUSR1);
  });
  const std::string p = write("still.csv", "time_s,rate_rad_s\n0.0,4e-5\n");
  const auto r = follow_rows(p, {true, 0, [] { return g_signalled.load(); }}, 1);
  sender.join();
  ::sigaction(SIGUSR1, &old, nullptr);
  EXPECT_TRUE(g_signalled);
  EXPECT_EQ(r, (std::vector<double>{4e-5}));
  ::close(fd[0]);
  ::close(fd[1]);
}

TEST(FollowMode, APipeClosedInsideALineIsStillATruncatedFile) {
  ScriptedPipe pipe({{"time_s,rate_rad_s\n0.0,1e-5\n0.1,2", 0.0}});
  EXPECT_NE(error_of([&] {
              follow_rows(pipe.path(), {true, 0, {}}, 1);
            }).find("ends inside this line"),
            std::string::npos);
}

// --- Binary and .npy records streamed (a pipe, standard input, follow mode) ---

namespace {

// n records of (t_s f64, rate f32, count i16): t = 0.1 i, rate = 1e-5 (i % 7) as float, count = i - 300;
// 14 bytes each, so records straddle every chunk boundary of a pipe. A structured .npy of the same.
constexpr const char* kLayout = "t_s:f64,rate:f32,count:i16";
std::string records(int n) {
  std::string s;
  for (int i = 0; i < n; ++i) {
    const double t = 0.1 * i;
    const float r = static_cast<float>(1e-5 * (i % 7));
    const std::int16_t c = static_cast<std::int16_t>(i - 300);
    s.append(reinterpret_cast<const char*>(&t), 8).append(reinterpret_cast<const char*>(&r), 4);
    s.append(reinterpret_cast<const char*>(&c), 2);
  }
  return s;
}
std::string records_npy(int n, int shape_rows = -1) {
  return npy(fmt::format("{{'descr': [('t_s', '<f8'), ('rate', '<f4'), ('count', '<i2')], 'fortran_order': False, "
                         "'shape': ({},), }}",
                         shape_rows < 0 ? n : shape_rows),
             records(n));
}
// The bytes in log-uniform random chunks of 1 B .. 64 kB with random pauses of 0..3 ms.
std::vector<std::pair<std::string, double>> random_chunks(const std::string& bytes, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> log_size(0.0, std::log(65536.0)), pause(0.0, 0.003);
  std::vector<std::pair<std::string, double>> steps;
  for (std::size_t at = 0; at < bytes.size();) {
    const auto m = static_cast<std::size_t>(std::exp(log_size(rng)));
    steps.emplace_back(bytes.substr(at, m), pause(rng));
    at += m;
  }
  return steps;
}
// Every record of a log, all three columns; the source's kind and last record number.
std::vector<std::array<double, 3>> all_records(ColumnSource& src) {
  std::vector<std::array<double, 3>> out;
  std::array<double, 3> v{};
  const std::size_t c[3] = {0, 1, 2};
  while (src.next(c, v)) out.push_back(v);
  return out;
}
void expect_records(const std::vector<std::array<double, 3>>& r, int n) {
  ASSERT_EQ(r.size(), static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    // The values as written, exactly: f64 as is, f32 and i16 widened to double without rounding.
    ASSERT_EQ(r[i][0], 0.1 * i) << "record " << i + 1;
    ASSERT_EQ(r[i][1], static_cast<double>(static_cast<float>(1e-5 * (i % 7)))) << "record " << i + 1;
    ASSERT_EQ(r[i][2], i - 300.0) << "record " << i + 1;
  }
}
LogFormat binary_format(bool follow, FollowOptions opt = {}) {
  LogFormat f;
  f.binary_layout = kLayout;
  f.follow = std::move(opt);
  f.follow.enabled = follow;
  return f;
}

}  // namespace

TEST(FollowMode, BinaryAndNpyRecordsSplitAcrossRandomReadsAreReassembled) {
  const int n = 20000;  // 280 kB: several pipe buffers
  for (const bool follow : {true, false}) {
    SCOPED_TRACE(follow ? "follow" : "pipe, batch");
    {
      ScriptedPipe pipe(random_chunks(records(n), 3));
      auto src = open_log(pipe.path(), binary_format(follow));
      EXPECT_EQ(src->kind(), "binary");
      EXPECT_EQ(src->columns(), (std::vector<std::string>{"t_s", "rate", "count"}));
      expect_records(all_records(*src), n);
      EXPECT_EQ(src->line(), n);  // rows are record numbers
    }
    {
      ScriptedPipe pipe(random_chunks(records_npy(n), 4));
      LogFormat f;
      f.follow.enabled = follow;
      auto src = open_log(pipe.path(), f);  // auto: the npy magic
      EXPECT_EQ(src->kind(), "npy");
      EXPECT_EQ(src->columns(), (std::vector<std::string>{"t_s", "rate", "count"}));
      expect_records(all_records(*src), n);
    }
  }
  // One byte per read(2): the npy header and every record arrive a byte at a time.
  ScriptedPipe pipe({{records_npy(300), 0.0}}, /*one_byte_reads=*/true);
  LogFormat f;
  f.follow.enabled = true;
  auto src = open_log(pipe.path(), f);
  expect_records(all_records(*src), 300);
}

TEST(FollowMode, ALateNpyHeaderAndAGrowingBinaryFileAreWaitedFor) {
  // The magic, then the rest of the header 0.3 s later, then the records in two pieces.
  const std::string bytes = records_npy(50);
  ScriptedPipe pipe({{bytes.substr(0, 7), 0.0},
                     {bytes.substr(7, 100), 0.3},
                     {bytes.substr(107, 333), 0.1},
                     {bytes.substr(440), 0.1}});
  LogFormat f;
  f.follow.enabled = true;
  const double t0 = now_s();
  auto src = open_log(pipe.path(), f);
  EXPECT_GE(now_s() - t0, 0.25);  // the open waited for the whole header
  EXPECT_EQ(src->columns(), (std::vector<std::string>{"t_s", "rate", "count"}));
  expect_records(all_records(*src), 50);
  // A regular file, empty at the open, appended to in 20 pieces 50 ms apart (records cut anywhere),
  // followed to the idle timeout.
  const std::string data = records(400);
  const std::string p = write("growing.bin", "");
  std::thread appender([&] {
    std::ofstream out(p, std::ios::binary | std::ios::app);
    const std::size_t step = data.size() / 20 + 1;
    for (std::size_t at = 0; at < data.size(); at += step) {
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
      out << data.substr(at, step) << std::flush;
    }
  });
  auto grown = open_log(p, binary_format(true, {true, 1.0, {}}));
  const auto r = all_records(*grown);
  appender.join();
  expect_records(r, 400);
  EXPECT_TRUE(grown->ended_by_wait());
}

TEST(FollowMode, TheIdleTimeoutInsideARecordEndsBeforeIt) {
  // 10 records and 5 bytes of the 11th; the writer then stays silent with the pipe open.
  int fd[2];
  ASSERT_EQ(::pipe(fd), 0);
  const std::string bytes = records(11).substr(0, 10 * 14 + 5);
  ASSERT_EQ(::write(fd[1], bytes.data(), bytes.size()), static_cast<ssize_t>(bytes.size()));
  const double t0 = now_s();
  auto src = open_log(fmt::format("/dev/fd/{}", fd[0]), binary_format(true, {true, 0.4, {}}));
  const auto r = all_records(*src);
  const double waited = now_s() - t0;
  expect_records(r, 10);  // the cut record is not data yet, nor an error
  EXPECT_TRUE(src->ended_by_wait());
  EXPECT_GE(waited, 0.4);
  EXPECT_LT(waited, 3.0);
  ::close(fd[0]);
  ::close(fd[1]);
}

TEST(FollowMode, TheEndInsideARecordNamesIt) {
  // The writer closes the pipe 5 bytes into record 11: a truncated log, with the record number.
  {
    ScriptedPipe pipe({{records(11).substr(0, 10 * 14 + 5), 0.0}});
    auto src = open_log(pipe.path(), binary_format(true));
    int got = 0;
    const std::string e = error_of([&] {
      std::array<double, 3> v{};
      const std::size_t c[3] = {0, 1, 2};
      while (src->next(c, v)) ++got;
    });
    EXPECT_EQ(got, 10);
    EXPECT_NE(e.find(": record 11: the input ends inside this record (5 of its 14 bytes): truncated log?"),
              std::string::npos)
        << e;
  }
  // An .npy whose records stop short of its shape, or go beyond it; a header cut short.
  auto npy_error = [](const std::string& bytes) {
    ScriptedPipe pipe({{bytes, 0.0}});
    LogFormat f;
    f.follow.enabled = true;
    return error_of([&] {
      auto src = open_log(pipe.path(), f);
      all_records(*src);
    });
  };
  EXPECT_NE(npy_error(records_npy(30, 40)).find("the .npy data end after 30 records, the header's shape has 40"),
            std::string::npos);
  EXPECT_NE(npy_error(records_npy(30, 20)).find(": record 21: more records than the .npy header's shape holds (20)"),
            std::string::npos);
  EXPECT_NE(npy_error(records_npy(30).substr(0, 60)).find("the input ends after 60 bytes, inside the .npy header"),
            std::string::npos);
  // A value that is not finite names its record and column, as in a file.
  std::string bad = records(5);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  bad.replace(3 * 14, 8, reinterpret_cast<const char*>(&nan), 8);
  ScriptedPipe pipe({{bad, 0.0}});
  auto src = open_log(pipe.path(), binary_format(false));
  EXPECT_NE(error_of([&] { all_records(*src); }).find(": record 4: column 't_s': not a finite number"),
            std::string::npos);
}

// Standard input is one reader per process (open_log): this runs in a child of its own, so that
// the test of text on standard input (below) gets a fresh one. "" when all is as expected.
std::string stdin_records_check() {
  // Records whose first two bytes are the gzip magic (1f 8b) are read as they are, not inflated.
  std::string data = records(3000);
  const std::uint16_t magic = 0x8b1f;
  data.replace(0, 2, reinterpret_cast<const char*>(&magic), 2);  // the low bytes of record 1's time
  ScriptedPipe pipe(random_chunks(data, 5));
  if (::dup2(pipe.fd[0], 0) != 0) return "dup2";
  std::vector<std::string> names;
  {
    auto look = open_log("-", binary_format(true));  // a solve's look at the header first
    names = look->columns();
  }
  if (names != std::vector<std::string>{"t_s", "rate", "count"}) return "columns";
  auto src = open_log("-", binary_format(true));
  const auto r = all_records(*src);
  if (r.size() != 3000u) return fmt::format("{} records, expected 3000 (none lost to the first open)", r.size());
  double t1;
  std::memcpy(&t1, data.data(), 8);
  if (std::memcmp(&r[0][0], &t1, 8) != 0) return "record 1 was not read as it is";
  for (int i = 1; i < 3000; ++i)
    if (r[i][0] != 0.1 * i) return fmt::format("record {}: time {}", i + 1, r[i][0]);
  if (src->kind() != "binary") return "kind " + src->kind();
  if (src->where(5).find("<stdin>: record 5") == std::string::npos) return "where: " + src->where(5);
  return "";
}

TEST(StandardInput, BinaryRecordsAreReadAndEveryOpenSharesThem) {
  EXPECT_EXIT(
      {
        const std::string e = stdin_records_check();
        std::fprintf(stderr, "%s", e.empty() ? "ok" : e.c_str());
        std::_Exit(e.empty() ? 0 : 1);
      },
      ::testing::ExitedWithCode(0), "ok");
}

TEST(RecordLogs, ARegularFileNotFollowedIsStillMapped) {
  // Mapped: the whole file is checked at the open (a trailing part record is refused before any
  // row), where a stream finds it at its end.
  const std::string p = write("part.bin", records(10) + "abc");
  EXPECT_NE(error_of([&] { open_log(p, binary_format(false)); }).find("not a whole number of 14-byte records"),
            std::string::npos);
  const std::string q = write("whole.npy", records_npy(100));
  auto src = open_log(q, {});
  std::vector<std::vector<double>> cols;
  const std::size_t c[3] = {0, 1, 2};
  EXPECT_TRUE(src->read_all(c, cols, 0));  // the block reader of a mapped file
  ASSERT_EQ(cols.at(0).size(), 100u);
  EXPECT_EQ(cols[2][99], 99 - 300.0);
}

TEST(StandardInput, DashIsStandardInputAndEveryOpenSharesIt) {
  // A solve opens the log twice: a look at the header (the time column), then the rows.
  ScriptedPipe pipe({{rates(3000), 0.0}});
  const int saved = ::dup(0);
  ASSERT_EQ(::dup2(pipe.fd[0], 0), 0);
  std::vector<std::string> names;
  {
    auto look = open_log("-", {});
    names = look->columns();
    EXPECT_EQ(look->path(), "<stdin>");
  }
  EXPECT_EQ(names, (std::vector<std::string>{"time_s", "rate_rad_s"}));
  auto src = open_log("-", {});
  std::vector<double> v(1), t;
  const std::size_t c[1] = {0};
  while (src->next(c, v)) t.push_back(v[0]);
  ::dup2(saved, 0);
  ::close(saved);
  expect_times(t, 3000);  // no row lost to the first open
  EXPECT_NE(src->where(5).find("<stdin>:5"), std::string::npos);
}

void rows_delivered_as_they_arrive(bool follow);

TEST(FollowMode, EachRowIsDeliveredWhenItArrives) {
  // The writer sends the next row only once the reader has the previous one: a reader that waits
  // for a full buffer (or the end) before handing out rows would stall until the writer gives up.
  // Also without follow mode (standard input read while it is written).
  for (const bool follow : {true, false}) {
    SCOPED_TRACE(follow ? "follow" : "batch");
    rows_delivered_as_they_arrive(follow);
  }
}

void rows_delivered_as_they_arrive(bool follow) {
  int fd[2];
  ASSERT_EQ(::pipe(fd), 0);
  std::atomic<int> rows_seen{0};
  std::atomic<bool> gave_up{false};
  std::thread writer([&] {
    const std::string head = "time_s,rate_rad_s\n";
    ASSERT_EQ(::write(fd[1], head.data(), head.size()), static_cast<ssize_t>(head.size()));
    for (int k = 0; k < 5; ++k) {
      const std::string row = fmt::format("{}.0,{}e-5\n", k, k + 1);
      ASSERT_EQ(::write(fd[1], row.data(), row.size()), static_cast<ssize_t>(row.size()));
      const double t0 = now_s();
      while (rows_seen.load() <= k && !gave_up) {
        if (now_s() - t0 > 5) gave_up = true;
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
      }
    }
    ::close(fd[1]);
  });
  LogFormat f;
  f.follow.enabled = follow;
  auto src = open_log(fmt::format("/dev/fd/{}", fd[0]), f);
  std::vector<double> v(1);
  const std::size_t c[1] = {1};
  while (src->next(c, v)) {
    EXPECT_DOUBLE_EQ(v[0], (rows_seen.load() + 1) * 1e-5);
    ++rows_seen;
  }
  writer.join();
  ::close(fd[0]);
  EXPECT_EQ(rows_seen.load(), 5);
  EXPECT_FALSE(gave_up) << "a row was held back until more input came";
}

namespace {
// n random finite doubles as logs write them, over the whole range (shortest, 17-digit and 6-digit
// text) and at an IMU increment's size (shortest, 16-digit scientific and 9-digit fixed text).
std::vector<std::string> random_number_texts(int n) {
  std::mt19937_64 rng(11);
  std::uniform_int_distribution<std::uint64_t> bits;
  std::vector<std::string> texts;
  for (int i = 0; i < n; ++i) {
    double v;
    const std::uint64_t b = bits(rng);
    std::memcpy(&v, &b, 8);
    if (!std::isfinite(v)) continue;
    texts.push_back(fmt::format("{}", v));
    texts.push_back(fmt::format("{:.17g}", v));
    texts.push_back(fmt::format("{:.6e}", v));
    const double small = std::ldexp(static_cast<double>(b >> 11), -80);
    texts.push_back(fmt::format("{}", small));
    texts.push_back(fmt::format("{:.16e}", -small));
    texts.push_back(fmt::format("{:.9f}", small * 1e12));
  }
  return texts;
}
}  // namespace

TEST(TextNumbers, ParsedExactlyAsStdFromCharsParsesThem) {
  // The reference is std::from_chars (correctly rounded, C++17 [charconv]): every text gives the
  // same double, bit for bit, and the same texts are refused. Random doubles over the whole range
  // as shortest, 17-digit, 6-digit and fixed text, and the edge cases of the syntax.
  std::vector<std::string> texts = {"0",
                                    "-0",
                                    "1.",
                                    ".5",
                                    "-.5",
                                    "5e",
                                    "1e+",
                                    "1e-400",
                                    "2e-324",
                                    "4.9e-324",
                                    "1e400",
                                    "1.7976931348623159e308",
                                    "inf",
                                    "nan",
                                    "0x10",
                                    "1d5",
                                    "1E5",
                                    "-+1",
                                    "--1",
                                    "",
                                    "e5",
                                    ".",
                                    "00012.5000",
                                    "1e-5",
                                    "9007199254740993",
                                    "123456789012345678901234567890"};
  for (std::string& t : random_number_texts(20000)) texts.push_back(std::move(t));
  int accepted = 0;
  for (const std::string& t : texts) {
    double ours = -7, ref = -7;
    const bool ok = parse_finite_double(t, ours);
    const auto r = std::from_chars(t.data(), t.data() + t.size(), ref);
    const bool ref_ok = r.ec == std::errc() && r.ptr == t.data() + t.size() && std::isfinite(ref);
    ASSERT_EQ(ok, ref_ok) << "'" << t << "'";
    if (ok) {
      ++accepted;
      ASSERT_EQ(std::memcmp(&ours, &ref, 8), 0) << "'" << t << "': " << ours << " vs " << ref;
    }
  }
  EXPECT_GT(accepted, 90000);
}

TEST(TextNumbers, RowsParsedInPlaceGiveWhatStdFromCharsGives) {
  // The row reader parses a plain row in place (its fast path) and leaves anything else to the
  // per-field path. Either way each field must be std::from_chars's double, bit for bit, and a
  // field it refuses must be an error naming its line. One text a row, between two plain fields,
  // as CSV and as blank-separated text.
  std::vector<std::string> texts = {"0",
                                    "-0",
                                    "+1.5",
                                    "+-1",
                                    "1.",
                                    ".5",
                                    "-.5",
                                    "5e",
                                    "1e-400",
                                    "2e-324",
                                    "1e400",
                                    "inf",
                                    "nan",
                                    "0x10",
                                    "1E5",
                                    "--1",
                                    "e5",
                                    ".",
                                    "1e-5",
                                    "1e-22",
                                    "1e-23",
                                    "1e22",
                                    "1e23",
                                    "9007199254740993",
                                    "-4.273608410699486e-08",
                                    "1234567890123456789e-40",
                                    "12345678901234567890",
                                    "0.000000000000000000001",
                                    "4.9e-324",
                                    "2.2250738585072011e-308"};
  for (std::string& t : random_number_texts(3000)) texts.push_back(std::move(t));
  for (const char delim : {',', ' '}) {
    SCOPED_TRACE(std::string("delimiter '") + delim + "'");
    std::string file = fmt::format("a{}x{}b\n", delim, delim);
    for (const auto& t : texts) file += fmt::format("7{}{}{}-2.5\n", delim, t, delim);
    const std::string path = write("rows_in_place.txt", file);
    TextTableReader reader(path);
    const std::size_t cols[3] = {0, 1, 2};
    std::vector<double> v(3);
    for (std::size_t i = 0; i < texts.size(); ++i) {
      const std::string& t = texts[i];
      double ref = 0;
      // The per-field rule: one leading '+' is taken, then std::from_chars, the whole field, finite.
      const std::string_view body = t.front() == '+' ? std::string_view(t).substr(1) : std::string_view(t);
      const auto rb = std::from_chars(body.data(), body.data() + body.size(), ref);
      const bool ok = rb.ec == std::errc() && rb.ptr == body.data() + body.size() && std::isfinite(ref);
      const long line = static_cast<long>(i) + 2;
      if (!ok) {
        const std::string e = error_of([&] { reader.next(cols, v); });
        EXPECT_NE(e.find(fmt::format(":{}: column 'x'", line)), std::string::npos) << "'" << t << "': " << e;
        continue;
      }
      ASSERT_TRUE(reader.next(cols, v)) << t;
      EXPECT_EQ(reader.line(), line);
      ASSERT_EQ(std::memcmp(&v[1], &ref, 8), 0) << "'" << t << "': " << v[1] << " vs " << ref;
      ASSERT_EQ(v[0], 7.0);
      ASSERT_EQ(v[2], -2.5);
    }
  }
}

TEST(TextTable, RowsThatAreNotPlainAreReadOrRefusedAsBefore) {
  // Lines the in-place parse must leave to the per-field path, each with what that path does:
  // blanks around CSV fields and a CR before the newline are trimmed, comments and blank lines
  // skipped, a column asked for twice filled twice; a field count or a field that is wrong is an
  // error naming the line.
  const std::string path = write("not_plain.csv",
                                 "t,a,b\n"
                                 " 1 , 2\t, 3 \r\n"
                                 "# a comment\n"
                                 "\n"
                                 "   \n"
                                 "2,+3,-0\n"
                                 "  # an indented comment\n"
                                 "3,4,5\n"
                                 "4,5\n"
                                 "5,6,7,8\n"
                                 "6,,7\n"
                                 "7,1 2,3\n"
                                 "8,1x,3\n"
                                 "9,1,3,\n");
  // In place ({2, 0, 1}), and by the per-field path (a column asked for twice).
  for (const std::vector<std::size_t>& cols :
       {std::vector<std::size_t>{2, 0, 1}, std::vector<std::size_t>{2, 0, 1, 2}}) {
    SCOPED_TRACE(cols.size());
    TextTableReader reader(path);
    std::vector<double> v(cols.size());
    auto row = [&](std::vector<double> want) {
      want.resize(cols.size(), want[0]);  // the fourth is the first column again
      return want;
    };
    ASSERT_TRUE(reader.next(cols, v));
    EXPECT_EQ(v, row({3, 1, 2}));
    ASSERT_TRUE(reader.next(cols, v));
    EXPECT_EQ(reader.line(), 6);
    EXPECT_EQ(v, row({-0.0, 2, 3}));
    EXPECT_TRUE(std::signbit(v[0]));
    ASSERT_TRUE(reader.next(cols, v));
    EXPECT_EQ(reader.line(), 8);
    EXPECT_EQ(v, row({5, 3, 4}));
    EXPECT_NE(error_of([&] { reader.next(cols, v); }).find(":9: expected 3 fields, found 2"), std::string::npos);
    EXPECT_NE(error_of([&] { reader.next(cols, v); }).find(":10: expected 3 fields, found 4"), std::string::npos);
    EXPECT_NE(error_of([&] { reader.next(cols, v); }).find(":11: column 'a': empty field"), std::string::npos);
    EXPECT_NE(error_of([&] { reader.next(cols, v); }).find(":12: column 'a'"), std::string::npos);
    EXPECT_NE(error_of([&] { reader.next(cols, v); }).find(":13: column 'a'"), std::string::npos);
    EXPECT_NE(error_of([&] { reader.next(cols, v); }).find(":14: expected 3 fields, found 4"), std::string::npos);
    EXPECT_FALSE(reader.next(cols, v));
  }

  // Blank-separated: runs of blanks and tabs, leading blanks; a comma is not a separator.
  const std::string ws = write("not_plain.txt", "1 2 3\n  4\t\t5   6  \n7,8 9 10\n");
  TextTableReader wr(ws);
  const std::size_t all[3] = {0, 1, 2};
  std::vector<double> w(3);
  ASSERT_TRUE(wr.next(all, w));
  ASSERT_TRUE(wr.next(all, w));
  EXPECT_EQ(w, (std::vector<double>{4, 5, 6}));
  EXPECT_NE(error_of([&] { wr.next(all, w); }).find(":3: column '1'"), std::string::npos);
}

namespace {
LogColumns rate_columns() {
  LogColumns c;
  c.time = "time_s";
  c.gyro = {"rate_rad_s"};
  return c;
}
bool same_sample(const LogSample& a, const LogSample& b) {
  return a.t_s == b.t_s && a.t_mid_s == b.t_mid_s && a.dt_s == b.dt_s && a.gyro_rad_s == b.gyro_rad_s &&
         a.line == b.line;
}
}  // namespace

TEST(ReadAhead, GivesTheReadersSamplesAndItsErrorInPlace) {
  // 5000 rows (far more than a block), a comment among them, then a row that steps back in time:
  // the log reader reading ahead gives every sample the plain one gives, with the same rows_read()
  // and line() after each, and then the same error, once, at the same place.
  std::string text = rates(5000);
  text.insert(text.find("100.0,"), "# a comment\n");
  text += "1.0,0\n2.0,0\n";
  const std::string path = write("ahead.csv", text);
  LogReader direct(path, LogFormat{}, rate_columns());
  LogReader ahead(path, LogFormat{}, rate_columns());
  ahead.read_ahead(std::make_shared<std::atomic<bool>>(false));
  LogSample a, b;
  long n = 0;
  std::string error;
  for (;; ++n) {
    bool more1 = false, more2 = false;
    error = error_of([&] { more1 = direct.next(a); });
    ASSERT_EQ(error_of([&] { more2 = ahead.next(b); }), error) << "sample " << n;
    if (error != "(no error)") break;
    ASSERT_TRUE(more1 && more2);
    ASSERT_TRUE(same_sample(a, b)) << "sample " << n;
    ASSERT_EQ(direct.rows_read(), ahead.rows_read());
    ASSERT_EQ(direct.line(), ahead.line());
  }
  EXPECT_EQ(n, 5000);
  EXPECT_NE(error.find(":5003: time 1 s steps back"), std::string::npos) << error;
  EXPECT_EQ(ahead.line(), direct.line());
  EXPECT_EQ(ahead.rows_read(), direct.rows_read());
}

TEST(ReadAhead, ASourcesErrorComesAfterItsRows) {
  // A text field in row 3001: the rows before it, then the source's own error naming the line and
  // column, and the line() at the error, as read directly.
  std::string text = rates(3000) + "300.0,oops\n";
  const std::string path = write("ahead_bad.csv", text);
  auto direct = open_log(path, LogFormat{});
  auto ahead = read_ahead(open_log(path, LogFormat{}), std::make_shared<std::atomic<bool>>(false));
  const std::vector<std::size_t> cols{0, 1};
  std::vector<double> v1(2), v2(2);
  long n = 0;
  for (;; ++n) {
    bool more1 = false, more2 = false;
    const std::string e1 = error_of([&] { more1 = direct->next(cols, v1); });
    const std::string e2 = error_of([&] { more2 = ahead->next(cols, v2); });
    ASSERT_EQ(e1, e2) << "row " << n;
    ASSERT_EQ(direct->line(), ahead->line()) << "row " << n;
    if (e1 != "(no error)") {
      EXPECT_NE(e1.find(":3002: column 'rate_rad_s'"), std::string::npos) << e1;
      break;
    }
    ASSERT_TRUE(more1 && more2);
    ASSERT_EQ(v1, v2);
  }
  EXPECT_EQ(n, 3000);
  EXPECT_EQ(ahead->columns(), direct->columns());
  EXPECT_EQ(ahead->kind(), direct->kind());
}

TEST(ReadAhead, EachSampleIsHandedOverWhenItArrives) {
  // The writer sends the next row only once the caller has the previous one, with a comment line
  // between: a read-ahead that held rows until its block filled (or until a batch of blocks woke
  // the reader) would stall until the writer gave up.
  int fd[2];
  ASSERT_EQ(::pipe(fd), 0);
  std::atomic<int> seen{0};
  std::atomic<bool> gave_up{false};
  std::thread writer([&] {
    auto send = [&](const std::string& s) {
      ASSERT_EQ(::write(fd[1], s.data(), s.size()), static_cast<ssize_t>(s.size()));
    };
    send("time_s,rate_rad_s\n");
    for (int k = 0; k < 6; ++k) {
      send(fmt::format("{}.0,{}e-5\n", k, k + 1));
      if (k == 2) send("# between rows\n");
      const double t0 = now_s();
      while (seen.load() < k && !gave_up) {  // the first sample needs two rows (the interval)
        if (now_s() - t0 > 5) gave_up = true;
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
      }
    }
    ::close(fd[1]);
  });
  LogFormat f;
  f.follow.enabled = true;
  auto cancel = std::make_shared<std::atomic<bool>>(false);
  f.follow.stop = [cancel] { return cancel->load(); };
  {
    LogReader reader(fmt::format("/dev/fd/{}", fd[0]), f, rate_columns());
    reader.read_ahead(cancel);
    LogSample s;
    while (reader.next(s)) {
      EXPECT_DOUBLE_EQ(s.gyro_rad_s[0], (seen.load() + 1) * 1e-5);
      ++seen;
    }
  }
  writer.join();
  ::close(fd[0]);
  EXPECT_EQ(seen.load(), 6);
  EXPECT_FALSE(gave_up) << "a sample was held back until more input came";
}

TEST(ReadAhead, EndingEarlyEndsTheReadersWait) {
  // A pipe whose writer stays silent: the reading thread waits for input; destroying the reader
  // sets the cancel flag of its stop predicate, and the wait ends at its next step, in follow
  // mode and without it (standard input read as it is written).
  for (const bool follow : {true, false}) {
    SCOPED_TRACE(follow ? "follow" : "batch");
    int fd[2];
    ASSERT_EQ(::pipe(fd), 0);
    const std::string head = "time_s,rate_rad_s\n0.0,1\n0.1,2\n0.2,3\n";
    ASSERT_EQ(::write(fd[1], head.data(), head.size()), static_cast<ssize_t>(head.size()));
    LogFormat f;
    f.follow.enabled = follow;
    auto cancel = std::make_shared<std::atomic<bool>>(false);
    f.follow.stop = [cancel] { return cancel->load(); };
    auto reader = std::make_unique<LogReader>(fmt::format("/dev/fd/{}", fd[0]), f, rate_columns());
    reader->read_ahead(cancel);
    LogSample s;
    ASSERT_TRUE(reader->next(s));
    ASSERT_TRUE(reader->next(s));
    EXPECT_EQ(s.gyro_rad_s[0], 2.0);
    const double t0 = now_s();
    reader.reset();
    EXPECT_LT(now_s() - t0, 2.0) << "the thread was not joined promptly";
    EXPECT_TRUE(cancel->load());
    ::close(fd[1]);
    ::close(fd[0]);
  }
}
