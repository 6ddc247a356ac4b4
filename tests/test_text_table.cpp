// The streaming log reader: formats, header detection, and errors that name file, line and column;
// the display width of table cells (io/text_width.hpp).
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "meridian/core/error.hpp"
#include "meridian/io/text_table.hpp"
#include "meridian/io/text_width.hpp"
#include "meridian/report/output.hpp"

using namespace meridian;

namespace {
// One folder per process (ctest runs test cases in parallel processes), removed at exit.
struct TempDir {
  std::filesystem::path path = std::filesystem::temp_directory_path() / ("meridian_tt." + std::to_string(::getpid()));
  TempDir() { std::filesystem::create_directories(path); }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path, ec);
  }
};
const std::filesystem::path& temp_dir() {
  static TempDir d;
  return d.path;
}
std::string write_temp(const std::string& name, const std::string& text) {
  const auto p = temp_dir() / ("meridian_tt_" + name);
  std::ofstream(p, std::ios::binary) << text;
  return p.string();
}
std::string error_of(const std::string& path, std::vector<std::size_t> cols = {0, 1}) {
  try {
    TextTableReader r(path);
    std::vector<double> v(cols.size());
    while (r.next(cols, v)) {
    }
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(TextTable, CsvWithHeaderAndComments) {
  const auto p = write_temp("a.csv", "# a comment\n\ntime_s,rate\n0.5,1e-5\n1.5,-2.5E-5\n");
  TextTableReader r(p);
  ASSERT_EQ(r.columns().size(), 2u);
  EXPECT_EQ(r.column_index("rate"), 1u);
  EXPECT_EQ(r.column_index("2"), 1u);
  const std::size_t cols[] = {0, 1};
  double v[2];
  ASSERT_TRUE(r.next(cols, v));
  EXPECT_EQ(v[0], 0.5);
  EXPECT_EQ(v[1], 1e-5);
  EXPECT_EQ(r.line(), 4);
  ASSERT_TRUE(r.next(cols, v));
  EXPECT_EQ(v[1], -2.5e-5);
  EXPECT_FALSE(r.next(cols, v));
}

TEST(TextTable, WhitespaceWithoutHeaderKeepsFirstRow) {
  const auto p = write_temp("b.txt", "  1 2\t3\n4   5 6\n");
  TextTableReader r(p);
  ASSERT_EQ(r.columns().size(), 3u);
  const std::size_t cols[] = {2};
  double v[1];
  ASSERT_TRUE(r.next(cols, v));
  EXPECT_EQ(v[0], 3.0);
  ASSERT_TRUE(r.next(cols, v));
  EXPECT_EQ(v[0], 6.0);
  EXPECT_EQ(r.line(), 2);
  EXPECT_FALSE(r.next(cols, v));
}

TEST(TextTable, SkipLinesAndGivenNames) {
  const auto p = write_temp("c.txt", "INSTRUMENT X\nrecorded 2020\n1,2\n3,4\n");
  TextTableOptions o;
  o.skip_lines = 2;
  o.column_names = {"t", "w"};
  TextTableReader r(p, o);
  EXPECT_EQ(r.column_index("w"), 1u);
  const std::size_t cols[] = {1};
  double v[1];
  ASSERT_TRUE(r.next(cols, v));
  EXPECT_EQ(v[0], 2.0);
}

TEST(TextTable, LongFileAcrossBufferBoundaries) {
  std::string text = "i,x\n";
  for (int i = 0; i < 200000; ++i) text += std::to_string(i) + "," + std::to_string(0.25 * i) + "\n";
  const auto p = write_temp("d.csv", text);
  TextTableReader r(p);
  const std::size_t cols[] = {0, 1};
  double v[2];
  long n = 0;
  double sum = 0;
  while (r.next(cols, v)) {
    ASSERT_EQ(v[0], static_cast<double>(n));
    sum += v[1];
    ++n;
  }
  EXPECT_EQ(n, 200000);
  EXPECT_EQ(sum, 0.25 * 199999.0 * 200000.0 / 2.0);  // exact in binary
}

TEST(TextTable, ErrorsNameFileLineAndColumn) {
  EXPECT_NE(error_of(write_temp("e1.csv", "t,w\n1,2\n3\n")).find("meridian_tt_e1.csv:3: expected 2 fields, found 1"),
            std::string::npos);
  EXPECT_NE(
      error_of(write_temp("e2.csv", "t,w\n1,2\n3,abc\n")).find(":3: column 'w': expected a finite number, got 'abc'"),
      std::string::npos);
  EXPECT_NE(error_of(write_temp("e3.csv", "t,w\n1,nan\n")).find(":2: column 'w'"), std::string::npos);
  EXPECT_NE(error_of(write_temp("e4.csv", "t,w\n1,\n")).find("empty field"), std::string::npos);
  EXPECT_NE(error_of(write_temp("e5.csv", "# only\n")).find("no data"), std::string::npos);
  EXPECT_NE(error_of("/nonexistent/x.csv").find("cannot open"), std::string::npos);
  TextTableReader r(write_temp("e6.csv", "t,w\n1,2\n"));
  try {
    r.column_index("gyro");
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("no column 'gyro'; the log has: t, w"), std::string::npos);
  }
}

// Bounded input (docs/reliability.md).
TEST(TextTable, TruncatedLastLineIsRefusedWithItsLineNumber) {
  const std::string e = error_of(write_temp("trunc.csv", "t,w\n1,2\n2,3.14"));  // cut inside a field
  EXPECT_NE(e.find("meridian_tt_trunc.csv:3: the file ends inside this line"), std::string::npos) << e;
}

TEST(TextTable, LineLongerThanTheLimit) {
  const std::string e = error_of(write_temp("long.csv", "t,w\n1,2\n1," + std::string(1 << 21, '7') + "\n"));
  EXPECT_NE(e.find(":3: line longer than 1 MiB"), std::string::npos) << e;
  EXPECT_LT(e.size(), 400u);
}

TEST(TextTable, BinaryDataIsNamedWithItsOffset) {
  const std::string e = error_of(write_temp("bin.csv", std::string("t,w\n1,2\n3,\0\x01", 12)));
  EXPECT_NE(e.find("binary data at byte 10"), std::string::npos) << e;
}

TEST(TextTable, TooManyColumns) {
  std::string header = "c0";
  for (int i = 1; i < 20000; ++i) header += ",c" + std::to_string(i);
  const std::string e = error_of(write_temp("wide.csv", header + "\n"));
  EXPECT_NE(e.find("more than 10000 columns"), std::string::npos) << e.substr(0, 300);
  EXPECT_LT(e.size(), 400u);
}

TEST(TextTable, LongFieldIsNotEchoedWhole) {
  const std::string e = error_of(write_temp("field.csv", "t,w\n1," + std::string(500000, 'x') + "\n"));
  EXPECT_NE(e.find("expected a finite number, got 'xxx"), std::string::npos) << e.substr(0, 300);
  EXPECT_NE(e.find("(500000 bytes)"), std::string::npos) << e.substr(0, 300);
  EXPECT_LT(e.size(), 400u);
}

TEST(TextTable, DirectoriesAndDevicesAreRefusedByName) {
  EXPECT_NE(error_of(temp_dir().string()).find("is a directory"), std::string::npos);
  EXPECT_NE(error_of("/dev/zero").find("is a character device"), std::string::npos);
}

// Table cells are padded and truncated by display width, at whole code points.
TEST(TextWidth, CountsCodePointsNotBytes) {
  EXPECT_EQ(display_width("abc"), 3u);
  EXPECT_EQ(display_width("0.008333°"), 9u);  // ° is two bytes, one column
  EXPECT_EQ(display_width("ε̇_E"), 3u);        // ε + combining dot above: one column
  EXPECT_EQ(display_width("北"), 2u);         // wide
  EXPECT_EQ(display_width(std::string("a\xff"
                                      "b")),
            3u);  // a stray byte: one column, kept
}

// One code point at a time (RFC 3629): the values and lengths of the Unicode standard; what is not
// valid UTF-8 is U+FFFD for one byte, so that a reader always advances.
TEST(TextWidth, DecodesOneCodePoint) {
  const auto is = [](std::string_view s, std::size_t i, char32_t value, std::size_t bytes) {
    const CodePoint cp = decode_utf8(s, i);
    EXPECT_EQ(cp.value, value) << s << " at " << i;
    EXPECT_EQ(cp.bytes, bytes) << s << " at " << i;
  };
  is("a", 0, U'a', 1);
  is("x°", 1, 0xB0, 2);                   // DEGREE SIGN, C2 B0
  is("1″", 1, 0x2033, 3);                 // DOUBLE PRIME, E2 80 B3
  is("\xF0\x9F\x98\x80", 0, 0x1F600, 4);  // GRINNING FACE
  is("\xC3", 0, 0xFFFD, 1);               // truncated
  is("\xC0\xAF", 0, 0xFFFD, 1);           // overlong '/'
  is("\xED\xA0\x80", 0, 0xFFFD, 1);       // a surrogate, U+D800
  is("\xF4\x90\x80\x80", 0, 0xFFFD, 1);   // beyond U+10FFFF
  is("\x80", 0, 0xFFFD, 1);               // a continuation byte alone
}

TEST(TextWidth, TruncatesAtWholeCodePoints) {
  const std::string cause = "latitude error 0″ with azimuth 0.008333°";
  for (std::size_t w = 0; w <= display_width(cause) + 2; ++w) {
    const std::string t = truncate_to_width(cause, w);
    EXPECT_LE(display_width(t), w) << w;
    // valid UTF-8: every lead byte is followed by its continuation bytes
    for (std::size_t i = 0; i < t.size();) {
      const auto c = static_cast<unsigned char>(t[i]);
      const std::size_t n = c < 0x80 ? 1 : c >= 0xF0 ? 4 : c >= 0xE0 ? 3 : 2;
      ASSERT_LE(i + n, t.size()) << w << ": " << t;
      for (std::size_t k = 1; k < n; ++k) ASSERT_EQ(static_cast<unsigned char>(t[i + k]) & 0xC0, 0x80) << t;
      i += n;
    }
  }
  EXPECT_EQ(truncate_to_width(cause, 100), cause);
  EXPECT_EQ(truncate_to_width("0.008333°x", 9), "0.008333…");
  EXPECT_EQ(truncate_to_width("ε̇_E", 2), "ε̇…");  // the combining mark stays with its letter
  EXPECT_EQ(truncate_to_width("北京", 3), "北…");
}

TEST(TextWidth, PadsToExactWidth) {
  EXPECT_EQ(pad_right("1σ", 4), "1σ  ");
  EXPECT_EQ(pad_left("1σ", 4), "  1σ");
  EXPECT_EQ(display_width(pad_right("polar motion x_p 0.1″, y_p 0.3″ at longitude -71°", 20)), 20u);
  EXPECT_EQ(pad_right("abc", 0), "");
}

// The progress line (report/output.hpp): the ETA extrapolates the mean rate so far; counts in
// two significant digits from 1e5.
TEST(ProgressText, EtaAndCounts) {
  EXPECT_EQ(meridian::progress_counts(98304, 4200000, "samples"), " (98304 of 4.2e6 samples)");
  EXPECT_EQ(meridian::progress_counts(130000, 10000000, "trials"), " (1.3e5 of 1e7 trials)");
  // 25 % done in 10 s: 30 s to go; 4 % in 10 s: 240 s = 4 min 00 s; below 2 %: too early to tell.
  EXPECT_EQ(meridian::progress_text("simulate", 0.25, 10, ""), "simulate: 25 %, ETA 30 s");
  EXPECT_EQ(meridian::progress_text("x", 0.04, 10, " (4 of 100 trials)"), "x: 4 % (4 of 100 trials), ETA 4 min 00 s");
  EXPECT_EQ(meridian::progress_text("x", 0.01, 10, ""), "x: 1 %, ETA ?");
}

// Without a draw (not a terminal) a progress line gives empty callbacks, so that the library skips
// its progress work (allan's analysis sums every channel's fraction under a lock); with one, both
// callbacks are set, and within the first second (quiet: a short job shows none) they draw nothing,
// negative fractions (rows read) included.
TEST(ProgressLine, CallbacksOnlyWithADraw) {
  meridian::ProgressLine quiet("x", nullptr);
  EXPECT_FALSE(quiet.callback());
  EXPECT_FALSE(quiet.fraction_callback());
  int draws = 0;
  meridian::ProgressLine line("x", [&draws](const std::string&) { ++draws; });
  const std::function<void(double)> fraction = line.fraction_callback();
  ASSERT_TRUE(fraction);
  EXPECT_TRUE(line.callback());
  fraction(-1000.0);
  fraction(0.5);
  EXPECT_EQ(draws, 0);
}
