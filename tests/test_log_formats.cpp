// One log reader for every format (io/column_source.hpp): gzip, ROS CSV, NumPy .npy, raw binary;
// the parallel column loader against the row reader; time units; `allan` on several channels,
// increments and the significance of the IEEE 952 terms.
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <unistd.h>
#include <zlib.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>

#include "meridian/allan/allan_request.hpp"
#include "meridian/core/error.hpp"
#include "meridian/core/units.hpp"
#include "meridian/io/column_load.hpp"
#include "meridian/io/column_source.hpp"
#include "meridian/io/log.hpp"
#include "meridian/io/text_table.hpp"

using namespace meridian;

namespace {

struct LogTempDir {
  std::filesystem::path path = std::filesystem::temp_directory_path() / ("meridian_lf." + std::to_string(::getpid()));
  LogTempDir() { std::filesystem::create_directories(path); }
  ~LogTempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path, ec);
  }
};
std::string temp(const std::string& name) {
  static LogTempDir d;
  return (d.path / name).string();
}
std::string write(const std::string& name, const std::string& bytes) {
  const std::string p = temp(name);
  std::ofstream(p, std::ios::binary) << bytes;
  return p;
}
std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "(no error)";
}
template <class T>
void put(std::string& s, T v) {
  s.append(reinterpret_cast<const char*>(&v), sizeof v);
}
// A .npy file (format 1.0): the header dict padded so that the data start at a multiple of 64.
std::string npy(const std::string& dict, const std::string& data) {
  std::string h = dict;
  while ((10 + h.size() + 1) % 64 != 0) h += ' ';
  h += '\n';
  std::string out("\x93NUMPY\x01\x00", 8);
  put<std::uint16_t>(out, static_cast<std::uint16_t>(h.size()));
  return out + h + data;
}
std::vector<std::vector<double>> read_all(const std::string& path, const LogFormat& f, std::vector<std::string> names,
                                          bool* parallel = nullptr) {
  auto src = open_log(path, f);
  std::vector<std::size_t> cols;
  for (const auto& n : names) cols.push_back(src->column_index(n));
  ColumnLoad l = load_columns(*src, cols);
  if (parallel) *parallel = l.parallel;
  return l.values;
}

// A CSV of n rows: time, a, b (b = -2 a), numbers with up to 17 significant digits.
std::string csv(std::size_t n, unsigned seed, const std::string& header = "time_s,a,b\n") {
  std::mt19937_64 g(seed);
  std::normal_distribution<double> z;
  std::string s = header;
  char buf[96];
  for (std::size_t i = 0; i < n; ++i) {
    const double a = z(g);
    std::snprintf(buf, sizeof buf, "%.3f,%.17g,%.9g\n", 0.01 * static_cast<double>(i), a, -2 * a);
    s += buf;
  }
  return s;
}

// Reads the columns with the parallel loader (which must take the file) and checks every value,
// bit for bit, against the row reader; returns the parallel loader's columns.
std::vector<std::vector<double>> parallel_equals_row_reader(const std::string& path,
                                                            const std::vector<std::string>& names) {
  bool parallel = false;
  auto fast = read_all(path, {}, names, &parallel);
  EXPECT_TRUE(parallel);
  TextTableReader r(path);
  std::vector<std::size_t> cols;
  for (const auto& n : names) cols.push_back(r.column_index(n));
  std::vector<double> row(cols.size());
  std::size_t i = 0;
  while (r.next(cols, row)) {
    for (std::size_t k = 0; k < cols.size(); ++k) {
      EXPECT_EQ(fast[k][i], row[k]) << path << " row " << i << " column " << names[k];
      if (fast[k][i] != row[k]) return fast;
    }
    ++i;
  }
  for (const auto& c : fast) EXPECT_EQ(c.size(), i);
  return fast;
}

}  // namespace

TEST(LogFormats, ParallelLoaderEqualsTheRowReader) {
  // 300k rows (> 4 MiB, so two chunks): the parallel path gives bit-for-bit the row reader's values.
  const std::string text = csv(300000, 1);
  const std::string p = write("par.csv", text);
  bool parallel = false;
  const auto fast = read_all(p, {}, {"b", "a"}, &parallel);
  EXPECT_TRUE(parallel);
  TextTableReader r(p);
  const std::size_t ia = r.column_index("a"), ib = r.column_index("b");
  std::vector<std::size_t> cols{ib, ia};
  std::vector<double> row(2);
  std::size_t i = 0;
  while (r.next(cols, row)) {
    ASSERT_EQ(fast[0][i], row[0]) << i;
    ASSERT_EQ(fast[1][i], row[1]) << i;
    ++i;
  }
  EXPECT_EQ(i, 300000u);
  EXPECT_EQ(fast[0].size(), 300000u);
  // A comment in the middle sends the file through the row reader: the same numbers, one fewer row.
  std::string commented = text;
  commented.insert(commented.find('\n', text.size() / 2) + 1, "# a note from the logger\n");
  const auto slow = read_all(write("comment.csv", commented), {}, {"b", "a"}, &parallel);
  EXPECT_FALSE(parallel);
  EXPECT_EQ(slow[0], fast[0]);
  // Whitespace-separated with CRLF line ends: the parallel path, the same values.
  std::string ws = text;
  for (auto& c : ws)
    if (c == ',') c = ' ';
  std::string crlf;
  for (char c : ws) crlf += c == '\n' ? std::string("\r\n") : std::string(1, c);
  const auto spaced = read_all(write("ws.txt", crlf), {}, {"b", "a"}, &parallel);
  EXPECT_TRUE(parallel);
  EXPECT_EQ(spaced[1], fast[1]);
  // A bad number is reported by the row reader with its line.
  std::string bad = text;
  const std::size_t at = bad.find('\n', 200000 * 20);
  bad.insert(at + 1, "9.99,nan,1\n");
  const long line = static_cast<long>(std::count(bad.begin(), bad.begin() + static_cast<long>(at) + 1, '\n')) + 1;
  const std::string e = error_of([&] { read_all(write("bad.csv", bad), {}, {"a"}); });
  EXPECT_NE(e.find("bad.csv:" + std::to_string(line) + ": column 'a'"), std::string::npos) << e;
}

TEST(LogFormats, ParallelLoaderConvertsEveryDigitCountExactly) {
  // Runs of 1 to 19 digits before and after the point, with and without exponents, signs and
  // leading zeros (the fast path reads eight digits at a time): bit for bit the row reader's values.
  std::mt19937_64 g(11);
  std::uniform_real_distribution<double> u(-1, 1);
  std::uniform_int_distribution<int> digits(1, 19), scale(-12, 12);
  std::string text = "time_s,a,b,c\n";
  char buf[160];
  for (int i = 0; i < 200000; ++i) {
    const double x = u(g) * std::pow(10.0, scale(g));
    const int d = digits(g);
    std::snprintf(buf, sizeof buf, "%d,%.*e,%.*f,%+0*lld\n", i, d - 1, x, std::min(d, 16), u(g), d,
                  static_cast<long long>(u(g) * 1e18));
    text += buf;
  }
  const auto fast = parallel_equals_row_reader(write("digits.csv", text), {"a", "b", "c"});
  EXPECT_EQ(fast[0].size(), 200000u);
}

TEST(LogFormats, ParallelLoaderPlacesRowsByUniformStamps) {
  // With a uniform time column the rows are placed from the stamps, with no newline count; the
  // values are still the row reader's. Stamps that drift (every step inside the 1e-3 tolerance of
  // the first, 27 rows off by the end) or jump send the loader back to counting, and the first
  // bad step is still named at its exact row.
  auto load = [](const std::string& path, ColumnLoad& l) {
    auto src = open_log(path, {});
    const std::size_t cols[2] = {src->column_index("a"), src->column_index("time_s")};
    ColumnLoadOptions o;
    o.threads = 2;
    o.uniform_column = 1;
    l = load_columns(*src, cols, o);
  };
  const std::string text = csv(300000, 3);
  const std::string p = write("stamps.csv", text);
  ColumnLoad l;
  load(p, l);
  EXPECT_TRUE(l.parallel);
  EXPECT_TRUE(l.rows_from_stamps);
  ASSERT_EQ(l.rows, 300000u);
  EXPECT_EQ(l.uniform.bad_row, static_cast<std::size_t>(-1));
  EXPECT_DOUBLE_EQ(l.uniform.last, 2999.99);
  const auto rows = read_all(p, {}, {"a"});
  EXPECT_EQ(l.values[0], rows[0]);
  // Drift: the first step 0.01 s, every later one 0.0100009 s.
  std::string drift = "time_s,a,b\n";
  std::mt19937_64 g(5);
  std::normal_distribution<double> z;
  char buf[96];
  for (int i = 0; i < 300000; ++i) {
    const double t = i == 0 ? 0.0 : 0.01 + (i - 1) * 0.0100009;
    const double a = z(g);
    std::snprintf(buf, sizeof buf, "%.7f,%.17g,%.9g\n", t, a, -2 * a);
    drift += buf;
  }
  // Read by counting: still the parallel path, the row reader's values, the first bad step's row.
  auto counted = [&](const std::string& name, const std::string& body, std::size_t n, std::size_t bad_row) {
    const std::string path = write(name, body);
    load(path, l);
    EXPECT_TRUE(l.parallel) << name;
    EXPECT_FALSE(l.rows_from_stamps) << name;
    ASSERT_EQ(l.rows, n) << name;
    EXPECT_EQ(l.uniform.bad_row, bad_row) << name;
    EXPECT_EQ(l.values[0], read_all(path, {}, {"a"})[0]) << name;
  };
  counted("drift.csv", drift, 300000, static_cast<std::size_t>(-1));
  // A first step four times shorter than the rest: no guess (the stamps would claim four times the
  // rows, more than twice what the line lengths allow), counted, and the second step named as bad.
  std::string fast_start = text;
  fast_start.replace(fast_start.find("\n0.010,") + 1, 5, "0.0025");
  counted("fast_start.csv", fast_start, 300000, 2);
  // A gap of one missing row at row 200000 (second chunk): counted, named at its row.
  std::string gap = text;
  const std::size_t at = [&] {
    std::size_t q = 0;
    for (int i = 0; i < 200000; ++i) q = gap.find('\n', q) + 1;
    return q;
  }();
  gap.erase(at, gap.find('\n', at) + 1 - at);
  counted("gap.csv", gap, 299999, 199999);
}

TEST(LogFormats, ParallelLoaderReadsLinesLongerThanItsBlock) {
  // 14 rows of 9001 fields padded with blanks to 41 bytes (369 kB a line, longer than the loader's
  // 256 KiB read block; 5.2 MB, so two chunks): the same values as the row reader, in the parallel path.
  std::mt19937_64 g(7);
  std::normal_distribution<double> z;
  std::string text = "time_s";
  for (int c = 0; c < 9000; ++c) text += ",c" + std::to_string(c);
  text += '\n';
  char buf[64];
  for (int r = 0; r < 14; ++r) {
    text += std::to_string(r);
    for (int c = 0; c < 9000; ++c) {
      std::snprintf(buf, sizeof buf, ",%40.17e", z(g));
      text += buf;
    }
    text += '\n';
  }
  ASSERT_GT(text.size(), std::size_t{4} << 20);
  const auto fast = parallel_equals_row_reader(write("long.csv", text), {"c8999", "c0", "time_s"});
  ASSERT_EQ(fast[2].size(), 14u);
  EXPECT_EQ(fast[2][13], 13.0);
}

TEST(LogFormats, GzipBomAndRosHeader) {
  const std::string text = csv(1000, 2);
  const auto plain = read_all(write("plain.csv", text), {}, {"a"});
  {
    gzFile gz = gzopen(temp("log.csv.gz").c_str(), "wb");
    gzwrite(gz, text.data(), static_cast<unsigned>(text.size()));
    gzclose(gz);
  }
  auto src = open_log(temp("log.csv.gz"), {});
  EXPECT_EQ(src->kind(), "gzip text");
  EXPECT_EQ(read_all(temp("log.csv.gz"), {}, {"a"}), plain);
  // A byte-order mark before the header.
  EXPECT_EQ(read_all(write("bom.csv", "\xEF\xBB\xBF" + text), {}, {"a"}), plain);
  // A ROS CSV export: '%time' is the header (not a comment), the stamps are epoch ns.
  std::string ros = "%time,field.header.seq,field.header.frame_id,field.angular_velocity.x\n";
  for (int i = 0; i < 5; ++i)
    ros += std::to_string(1700000000000000000LL + i * 5000000LL) + "," + std::to_string(i) + ",imu,0.5\n";
  const std::string rp = write("ros.csv", ros);
  LogColumns c;
  c.time = "time";
  c.gyro = {"field.angular_velocity.x"};
  c.gyro_unit = parse_gyro_unit(unit_from_column_name(c.gyro[0], false));
  LogReader reader(rp, {}, c);
  LogSample s;
  ASSERT_TRUE(reader.next(s));
  EXPECT_EQ(reader.time_unit().name, "ns");
  EXPECT_NE(reader.time_unit().note.find("epoch in ns"), std::string::npos);
  ASSERT_TRUE(reader.next(s));
  // 5 ms, from stamps of 1.7e18 ns read as doubles (each rounded to 128 ns at most).
  EXPECT_NEAR(s.dt_s, 0.005, 2.6e-7);
  EXPECT_NEAR(s.t_s, 0.005, 2.6e-7);  // counted from the first stamp
  EXPECT_DOUBLE_EQ(s.gyro_rad_s[0], 0.5);
  // The time column by the header's spelling too: "%time" finds the column kept as "time".
  const auto ros_src = open_log(rp, {});
  EXPECT_EQ(ros_src->columns().front(), "time");
  EXPECT_TRUE(ros_src->has_column("%time"));
  EXPECT_EQ(ros_src->column_index("%time"), 0u);
  EXPECT_EQ(ros_src->column_index("time"), 0u);
  c.time = "%time";
  LogReader spelled(rp, {}, c);
  ASSERT_TRUE(spelled.next(s));
  ASSERT_TRUE(spelled.next(s));
  EXPECT_NEAR(s.dt_s, 0.005, 2.6e-7);
}

TEST(LogFormats, TimeUnits) {
  EXPECT_EQ(resolve_time_unit("auto", "stamp_ns", 0, 1e6).name, "ns");
  EXPECT_EQ(resolve_time_unit("auto", "t_us", 0, 1e4).to_s, 1e-6);
  EXPECT_EQ(resolve_time_unit("auto", "time_s", 0, 0.01).name, "s");
  EXPECT_EQ(resolve_time_unit("auto", "t", 1.7e12, 5).name, "ms");    // an epoch in ms
  EXPECT_EQ(resolve_time_unit("auto", "t", 1.7e15, 5e3).name, "us");  // in us
  EXPECT_EQ(resolve_time_unit("auto", "t", 1.7e18, 5e6).name, "ns");  // in ns
  EXPECT_TRUE(resolve_time_unit("ms", "t", 1.7e18, 5e6).note.empty());
  // Stamps from 0 stepping by 5e6: not seconds, and nothing says which unit: refused.
  EXPECT_NE(error_of([] { resolve_time_unit("auto", "t", 0, 5e6); }).find("give time_unit ms, us or ns"),
            std::string::npos);
  EXPECT_NE(error_of([] { resolve_time_unit("minutes", "t", 0, 1); }).find("time_unit: expected s, ms, us, ns"),
            std::string::npos);
}

TEST(LogFormats, UnitsFromColumnNames) {
  EXPECT_EQ(unit_from_name("dtheta_x_rad"), "rad");
  EXPECT_EQ(unit_from_name("gx_rad_s"), "rad/s");
  EXPECT_EQ(unit_from_name("GX_DPS"), "deg/s");
  EXPECT_EQ(unit_from_name("rate_dph"), "deg/h");
  EXPECT_EQ(unit_from_name("dv_z_m_s"), "m/s");
  EXPECT_EQ(unit_from_name("ax_m_s2"), "m/s^2");
  EXPECT_EQ(unit_from_name("ay_g"), "g");
  EXPECT_EQ(unit_from_name("az_ug"), "ug");
  EXPECT_EQ(unit_from_name("field.angular_velocity.x"), "rad/s");
  EXPECT_EQ(unit_from_name("field.linear_acceleration.z"), "m/s^2");
  EXPECT_EQ(unit_from_name("position"), "");
  EXPECT_EQ(sensor_of_unit("meru"), "gyro");
  EXPECT_EQ(sensor_of_unit("ug"), "accel");
}

TEST(LogFormats, NpyAndBinary) {
  // 2-D float64 (3 columns), structured (f8, f4, i2) and raw records with scales.
  std::string d2, ds, raw;
  for (int i = 0; i < 4; ++i) {
    put<double>(d2, i * 0.5);
    put<double>(d2, i + 10.0);
    put<double>(d2, -i * 1.0);
    put<double>(ds, i * 0.01);
    put<float>(ds, 0.25f * static_cast<float>(i));
    put<std::int16_t>(ds, static_cast<std::int16_t>(-100 * i));
    put<double>(raw, i * 0.01);
    put<std::int32_t>(raw, 7 * i);
  }
  const std::string a = write("a.npy", npy("{'descr': '<f8', 'fortran_order': False, 'shape': (4, 3), }", d2));
  EXPECT_EQ(open_log(a, {})->kind(), "npy");
  const auto v = read_all(a, {}, {"3", "2"});
  EXPECT_EQ(v[0], (std::vector<double>{0, -1, -2, -3}));
  EXPECT_EQ(v[1], (std::vector<double>{10, 11, 12, 13}));
  const std::string s = write(
      "s.npy",
      npy("{'descr': [('time_s', '<f8'), ('gx_dph', '<f4'), ('c', '<i2')], 'fortran_order': False, 'shape': (4,), }",
          ds));
  const auto w = read_all(s, {}, {"c", "gx_dph"});
  EXPECT_EQ(w[0], (std::vector<double>{0, -100, -200, -300}));
  EXPECT_EQ(w[1], (std::vector<double>{0, 0.25, 0.5, 0.75}));
  // Row by row too (the solve path).
  auto src = open_log(s, {});
  std::vector<std::size_t> cols{src->column_index("time_s")};
  std::vector<double> row(1);
  ASSERT_TRUE(src->next(cols, row));
  ASSERT_TRUE(src->next(cols, row));
  EXPECT_DOUBLE_EQ(row[0], 0.01);
  EXPECT_EQ(src->where(src->line()), s + ": record 2");
  // Truncated data and Fortran order are named.
  EXPECT_NE(error_of([&] {
              open_log(
                  write("t.npy", npy("{'descr': '<f8', 'fortran_order': False, 'shape': (4, 3), }", d2.substr(0, 50))),
                  {});
            }).find("truncated file?"),
            std::string::npos);
  EXPECT_NE(error_of([&] {
              open_log(write("f.npy", npy("{'descr': '<f8', 'fortran_order': True, 'shape': (4, 3), }", d2)), {});
            }).find("Fortran-order"),
            std::string::npos);
  // Raw binary: a layout with names and a scale (counts of 1e-3).
  LogFormat bf;
  bf.binary_layout = "t:f64,count:i32*1e-3";
  const std::string rp = write("r.bin", raw);
  EXPECT_EQ(read_all(rp, bf, {"count"})[0], (std::vector<double>{0, 7e-3, 14e-3, 21e-3}));
  bf.binary_layout = "t:f64,count:i16";  // 10-byte records: 48 bytes do not divide
  EXPECT_NE(error_of([&] { open_log(rp, bf); }).find("not a whole number of 10-byte records"), std::string::npos);
  bf.binary_layout = "t:f64,x:float";
  EXPECT_NE(error_of([&] { open_log(rp, bf); }).find("unknown type 'float'"), std::string::npos);
}

namespace {
// White rate noise of ARW N (rad/sqrt(s)) at tau0, as increments in rad, written as CSV with a
// second column holding the same as a rate in deg/h.
std::string white_log(const std::string& name, double N, double tau0, std::size_t n, unsigned seed) {
  std::mt19937_64 g(seed);
  std::normal_distribution<double> z;
  std::string s = "time_s,dtheta_rad,rate_dph\n";
  char buf[128];
  for (std::size_t i = 0; i < n; ++i) {
    const double w = N / std::sqrt(tau0) * z(g);
    std::snprintf(buf, sizeof buf, "%.4f,%.17g,%.17g\n", tau0 * static_cast<double>(i + 1), w * tau0,
                  w / units::deg_per_h);
    s += buf;
  }
  return write(name, s);
}
}  // namespace

TEST(AllanChannels, IncrementsAndRatesAgreeAndTheWhiteNoiseIsRecovered) {
  const double N = 0.005 * units::deg_per_sqrt_h, tau0 = 0.01;
  allan::AllanRequest q;
  q.file = white_log("white.csv", N, tau0, 100000, 7);
  q.log.columns = {"ALL"};
  q.confidence = 0.95;
  const allan::AllanResult r = allan::run_allan(q);
  ASSERT_EQ(r.channels.size(), 2u);
  EXPECT_NEAR(r.tau0_s, tau0, 1e-12);
  EXPECT_TRUE(r.channels[0].increments);
  EXPECT_EQ(r.channels[0].unit_from, "column name");
  EXPECT_EQ(r.channels[1].unit, "deg/h");
  ASSERT_TRUE(r.channels[0].fit && r.channels[1].fit);
  // The same record as increments (rad) and as a rate (deg/h): the same N to rounding.
  EXPECT_NEAR(r.channels[0].fit->arw_rad_sqrt_s, r.channels[1].fit->arw_rad_sqrt_s, 1e-9 * N);
  for (const auto& p : r.channels[0].fit->parameters)
    if (p.name == "angle_random_walk") {
      EXPECT_TRUE(p.fitted);
      EXPECT_LE(p.low, N);  // the 95 % interval holds the truth
      EXPECT_GE(p.high, N);
    }
  // Increments read as rates would be wrong by the factor tau0: the unit is stated.
  bool noted = false;
  for (const auto& n : r.notes) noted = noted || n.find("'dtheta_rad' read in rad (from its name") != std::string::npos;
  EXPECT_TRUE(noted);
}

TEST(AllanChannels, PlotUnitIsCheckedFirstAndScalesTheGyroPlot) {
  allan::AllanRequest q;
  q.file = white_log("white_plot_unit.csv", 1e-4, 0.1, 2000, 3);
  q.log.columns = {"rate_dph"};
  q.plot_unit = "arcsec/h";
  const allan::AllanResult r = allan::run_allan(q);
  ASSERT_TRUE(r.plot_units.has_value());
  EXPECT_EQ(r.plot_units->rate_name, "arcsec/h");
  EXPECT_DOUBLE_EQ(r.plot_units->rate, units::arcsec_per_h);  // rad/s per plotted unit
  q.plot_unit = "furlong/s";
  q.file = "/nonexistent/never-read.csv";  // the unit is refused before the file is opened
  try {
    allan::run_allan(q);
    ADD_FAILURE() << "furlong/s accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.field(), "plot_unit");
    EXPECT_NE(std::string(e.what()).find("plot_unit 'furlong/s'"), std::string::npos) << e.what();
  }
}

TEST(AllanChannels, PureWhiteNoiseFitsNoBiasInstability) {
  // 2e4 samples of white noise, 20 seeds: the IEEE 952 fit keeps only N; a bias instability is
  // reported (significant at 2 sigma) for at most 3 of 20 (a 5 % false-alarm rate gives > 3 with
  // probability 1.6 %), and every omitted term carries an upper bound (0 when even the upper end
  // of its coefficient's interval is negative).
  int spurious = 0;
  for (unsigned seed = 1; seed <= 20; ++seed) {
    allan::AllanRequest q;
    q.file = white_log(fmt::format("w{}.csv", seed), 1e-4, 0.1, 20000, 100 + seed);  // not "w" + ...: GCC 12 -Wrestrict
    q.log.columns = {"rate_dph"};
    const allan::AllanResult r = allan::run_allan(q);
    const auto& fit = *r.channels.at(0).fit;
    bool b = false;
    for (const auto& p : fit.parameters) {
      if (p.name == "bias_instability" && p.fitted) b = true;
      if (!p.fitted) {
        EXPECT_GE(p.upper_bound, 0) << p.name;
      }
    }
    spurious += b;
    EXPECT_NE(std::find(fit.omitted.begin(), fit.omitted.end(), "rate_random_walk"), fit.omitted.end());
  }
  EXPECT_LE(spurious, 3);
}
