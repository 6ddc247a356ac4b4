// The scenario loader: the embedded default, units at the edges, and located errors for bad input.
#include <gtest/gtest.h>

#include "meridian/core/error.hpp"
#include "meridian/model/scenario.hpp"
#include "meridian/core/units.hpp"

using namespace meridian;
namespace u = meridian::units;

namespace {
const char* kMinimal = R"([site]
latitude_deg = 45.0
longitude_deg = 10.0
[schedule]
positions = "four-position"
dwell_s = 150
sample_rate_hz = 100
)";

std::string scenario_error_of(const std::string& text) {
  try {
    parse_scenario(text, "case.toml");
  } catch (const Error& e) {
    return e.what();
  }
  return "(no error)";
}

// Replace one line of the minimal scenario (by its key) or append a line to a table.
std::string with(const std::string& from, const std::string& to) {
  std::string s = kMinimal;
  const auto p = s.find(from);
  EXPECT_NE(p, std::string::npos) << from;
  return s.replace(p, from.size(), to);
}
}  // namespace

TEST(Scenario, DefaultIsTheReportsFourPositionAt45Degrees) {
  const Scenario sc = default_scenario();
  EXPECT_DOUBLE_EQ(sc.site.latitude_rad, 45.0 * u::deg);
  EXPECT_TRUE(sc.schedule.is_report_four_position());
  EXPECT_EQ(sc.schedule.size(), 4u);
  EXPECT_DOUBLE_EQ(sc.schedule.total_s(), 600.0);
  EXPECT_NEAR(sc.platform.rate.eps_E / (u::arcsec / u::day), 4.0, 1e-12);
}

TEST(Scenario, UnitsAreConvertedAtTheEdge) {
  const Scenario sc = parse_scenario(std::string(kMinimal) + R"(
[platform]
azimuth_deg = 0.5
tilt_north_arcsec = 3
tilt_rate_east_meru = 2
[gyro]
bias_dph = 0.1
pendulosity_sra_meru_per_g = 10
[earth]
polar_motion_x_arcsec = 0.2
)",
                                     "t.toml");
  EXPECT_DOUBLE_EQ(sc.platform.attitude_mid.eps_D, 0.5 * u::deg);
  EXPECT_DOUBLE_EQ(sc.platform.attitude_mid.eps_N, 3 * u::arcsec);
  EXPECT_DOUBLE_EQ(sc.platform.rate.eps_E, 2 * u::meru);
  EXPECT_DOUBLE_EQ(sc.gyro.bias_rad_s, 0.1 * u::deg / 3600.0);
  EXPECT_DOUBLE_EQ(sc.gyro.k_sra, 10 * u::meru / u::g0);
  EXPECT_DOUBLE_EQ(sc.earth.xp_rad, 0.2 * u::arcsec);
  EXPECT_DOUBLE_EQ(sc.site.latitude_used_rad, sc.site.latitude_rad);
  EXPECT_NEAR(sc.site.gravity_m_s2, 9.80620, 1e-4);  // WGS84 normal gravity at 45 deg
}

TEST(Scenario, CustomTriadsAndUnequalDwells) {
  const Scenario sc = parse_scenario(
      with("positions = \"four-position\"\ndwell_s = 150",
           "positions = [\"+E +D +N\", [\"-E\", \"-D\", \"+N\"], \"+N -D +E\"]\ndwell_s = [100, 50, 25]\nslew_s = 10"),
      "t.toml");
  EXPECT_EQ(sc.schedule.preset, "custom");
  EXPECT_DOUBLE_EQ(sc.schedule.start_s(2), 100 + 10 + 50 + 10);
  EXPECT_DOUBLE_EQ(sc.schedule.total_s(), 195);
  EXPECT_EQ(sc.schedule.samples_in(2), 2500);
}

TEST(Scenario, UnknownKeyListsTheValidOnes) {
  const std::string e = scenario_error_of(with("longitude_deg = 10.0", "longitude_deg = 10.0\nlatitud_deg = 3"));
  EXPECT_NE(
      e.find("case.toml:4: key 'site.latitud_deg': unknown key in [site]; valid keys are: latitude_deg, longitude_deg"),
      std::string::npos)
      << e;
  const std::string top = scenario_error_of(std::string(kMinimal) + "[gyros]\nbias_dph = 1\n");
  EXPECT_NE(top.find("key 'gyros': unknown key (top-level table)"), std::string::npos) << top;
}

TEST(Scenario, MissingAndWronglyTypedKeys) {
  EXPECT_NE(
      scenario_error_of(with("longitude_deg = 10.0\n", "")).find("key 'site.longitude_deg': missing required key"),
      std::string::npos);
  EXPECT_NE(
      scenario_error_of(with("sample_rate_hz = 100\n", "")).find("key 'schedule.sample_rate_hz': missing required key"),
      std::string::npos);
  EXPECT_NE(scenario_error_of(with("latitude_deg = 45.0", "latitude_deg = \"45\""))
                .find("case.toml:2: key 'site.latitude_deg': expected a number"),
            std::string::npos);
  EXPECT_NE(scenario_error_of("[schedule]\npositions=\"four-position\"\ndwell_s=1\nsample_rate_hz=1\n")
                .find("missing required table [site]"),
            std::string::npos);
  EXPECT_NE(
      scenario_error_of(with("latitude_deg = 45.0", "latitude_deg = 45.0 x")).find("case.toml:2: TOML syntax error"),
      std::string::npos);
}

TEST(Scenario, PhysicallyInvalidValues) {
  EXPECT_NE(scenario_error_of(with("latitude_deg = 45.0", "latitude_deg = 89.9")).find("|latitude| < 89.9 deg"),
            std::string::npos);
  EXPECT_NE(scenario_error_of(with("latitude_deg = 45.0", "latitude_deg = -90")).find("unobservable"),
            std::string::npos);
  EXPECT_NE(scenario_error_of(with("latitude_deg = 45.0", "latitude_deg = nan")).find("expected a finite number"),
            std::string::npos);
  EXPECT_NE(scenario_error_of(with("longitude_deg = 10.0", "longitude_deg = inf")).find("expected a finite number"),
            std::string::npos);
  EXPECT_NE(
      scenario_error_of(with("dwell_s = 150", "dwell_s = 0")).find("key 'schedule.dwell_s': expected a dwell > 0 s"),
      std::string::npos);
  EXPECT_NE(scenario_error_of(with("dwell_s = 150", "dwell_s = -5")).find("dwell > 0"), std::string::npos);
  EXPECT_NE(scenario_error_of(with("sample_rate_hz = 100", "sample_rate_hz = 0")).find("sample rate > 0"),
            std::string::npos);
  EXPECT_NE(scenario_error_of(with("dwell_s = 150", "dwell_s = 150.005")).find("whole number"), std::string::npos);
  EXPECT_NE(
      scenario_error_of(with("positions = \"four-position\"", "positions = \"three-position\"")).find("unknown preset"),
      std::string::npos);
  EXPECT_NE(
      scenario_error_of(with("positions = \"four-position\"", "positions = [\"+E +D -N\"]")).find("not right-handed"),
      std::string::npos);
  EXPECT_NE(scenario_error_of(std::string(kMinimal) + "[platform]\nazimuth_deg = 1\nazimuth_arcsec = 3\n")
                .find("give only one of"),
            std::string::npos);
}

TEST(Scenario, MisspelledRequiredKeyIsNamed) {
  const std::string e = scenario_error_of(with("longitude_deg = 10.0", "longitud_deg = 10.0"));
  EXPECT_NE(e.find("missing required key (a number); the table has unknown key(s) longitud_deg — misspelled?"),
            std::string::npos)
      << e;
  const std::string d = scenario_error_of(with("dwell_s = 150", "dwel_s = 150"));
  EXPECT_NE(d.find("unknown key(s) dwel_s"), std::string::npos) << d;
}

// The hint lists only the keys that are not valid in the table, not the valid ones read later.
TEST(Scenario, MissingKeyHintListsOnlyUnknownKeys) {
  const std::string e = scenario_error_of(with("latitude_deg = 45.0", "latitude_degs = 45.0\nheight_m = 100\nfoo = 1"));
  EXPECT_NE(e.find("key 'site.latitude_deg': missing required key (a number); the table has unknown key(s) foo, "
                   "latitude_degs — misspelled?"),
            std::string::npos)
      << e;
  EXPECT_EQ(e.find("height_m"), std::string::npos) << e;
  EXPECT_EQ(e.find("longitude_deg"), std::string::npos) << e;
  const std::string d = scenario_error_of(with("dwell_s = 150", "dwells_s = 150\nslew_s = 2"));
  EXPECT_NE(d.find("unknown key(s) dwells_s — misspelled?"), std::string::npos) << d;
  EXPECT_EQ(d.find("sample_rate_hz"), std::string::npos) << d;
  const std::string t = scenario_error_of(with("[site]", "[sites]"));
  EXPECT_NE(t.find("missing required table [site]; the table has unknown key(s) sites — misspelled?"),
            std::string::npos)
      << t;
  EXPECT_EQ(t.find("schedule"), std::string::npos) << t;
}

TEST(Scenario, LogTableForSolve) {
  // [log]: the solve flags as keys; every one is read (column lists as a string or an array).
  const Scenario sc = parse_scenario(std::string(kMinimal) + R"([log]
time_column = "t"
time_unit = "ms"
gyro_column = ["gx", "gy", "gz"]
accel_column = "ax"
gyro_unit = "counts"
gyro_scale_rad = 1e-7
accel_unit = "m/s"
skip_lines = 3
comment_prefix = ["#", ";"]
delimiter = "space"
window_s = 20
unit = ["gx=deg/h", "g"]
from_s = 600
to_s = 1800.5
strapdown = true
axes = "FRD"
vrw_m_s_sqrt_h = 0.01
gyro_bias_sigma_dph = 0.003
accel_bias_sigma_ug = 60
)",
                                     "case.toml");
  const LogSettings& l = sc.log;
  EXPECT_FALSE(l.empty());
  EXPECT_EQ(*l.time_column, "t");
  EXPECT_EQ(*l.time_unit, "ms");
  EXPECT_DOUBLE_EQ(*l.window_s, 20.0);
  EXPECT_EQ(l.units, (std::vector<std::string>{"gx=deg/h", "g"}));
  EXPECT_EQ(l.gyro_columns, (std::vector<std::string>{"gx", "gy", "gz"}));
  EXPECT_EQ(l.accel_columns, (std::vector<std::string>{"ax"}));
  EXPECT_EQ(*l.gyro_unit, "counts");
  EXPECT_DOUBLE_EQ(*l.gyro_scale_rad, 1e-7);
  EXPECT_EQ(*l.skip_lines, 3);
  EXPECT_EQ(l.comment_prefixes.size(), 2u);
  EXPECT_EQ(*l.delimiter, "space");
  EXPECT_DOUBLE_EQ(*l.to_s, 1800.5);
  EXPECT_TRUE(*l.strapdown);
  EXPECT_EQ(*l.axes, "FRD");
  EXPECT_DOUBLE_EQ(*l.accel_bias_sigma_ug, 60.0);
  EXPECT_TRUE(parse_scenario(kMinimal, "case.toml").log.empty());
  // Located errors: unknown key (with the valid ones listed), a key renamed to its flag's name,
  // wrong type, bad values.
  const std::string unknown = scenario_error_of(std::string(kMinimal) + "[log]\ngyro_colum = \"g\"\n");
  EXPECT_NE(unknown.find("case.toml:9"), std::string::npos) << unknown;
  EXPECT_NE(unknown.find("log.gyro_colum"), std::string::npos) << unknown;
  EXPECT_NE(unknown.find("gyro_column"), std::string::npos) << unknown;
  const std::string renamed = scenario_error_of(std::string(kMinimal) + "[log]\ngyro_columns = \"g\"\n");
  EXPECT_NE(renamed.find("the key is now 'gyro_column'"), std::string::npos) << renamed;
  EXPECT_NE(scenario_error_of(std::string(kMinimal) + "[log]\nskip_lines = \"three\"\n").find("log.skip_lines"),
            std::string::npos);
  EXPECT_NE(scenario_error_of(std::string(kMinimal) + "[log]\ngyro_column = [1, 2]\n").find("array of strings"),
            std::string::npos);
  EXPECT_NE(scenario_error_of(std::string(kMinimal) + "[log]\ndelimiter = \"pipe\"\n")
                .find("\"comma\", \"space\" or \"tab\""),
            std::string::npos);
  EXPECT_NE(scenario_error_of(std::string(kMinimal) + "[log]\naccel_bias_sigma_ug = -1\n").find(">= 0"),
            std::string::npos);
}

// Bounded input and plausible values (docs/reliability.md): refused before anything is allocated,
// naming the key and the limit.
TEST(ScenarioLimits, CountsAreCheckedBeforeAllocation) {
  EXPECT_NE(scenario_error_of(with("sample_rate_hz = 100", "sample_rate_hz = 1e308")).find("schedule.sample_rate_hz"),
            std::string::npos);
  EXPECT_NE(scenario_error_of(with("sample_rate_hz = 100", "sample_rate_hz = 1e12")).find("(0, 1e+06] Hz"),
            std::string::npos);
  const std::string dwell = scenario_error_of(with("dwell_s = 150", "dwell_s = 1e15"));
  EXPECT_NE(dwell.find("schedule.dwell_s"), std::string::npos) << dwell;
  const std::string samples = scenario_error_of(with("sample_rate_hz = 100", "sample_rate_hz = 1e5"));
  EXPECT_NE(samples.find("1.5e+07 samples in position 1; at most 1e+07 samples per dwell"), std::string::npos)
      << samples;
  EXPECT_NE(scenario_error_of(with("dwell_s = 150", "dwell_s = 150\nslew_s = 1e308")).find("schedule.slew_s"),
            std::string::npos);
  std::string angles;
  for (int i = 0; i < 5000; ++i) angles += (i ? ", " : "") + std::to_string(i * 0.01);
  const std::string table = scenario_error_of(
      with("positions = \"four-position\"", "positions = \"table\"\ntable_angles_deg = [" + angles + "]"));
  EXPECT_NE(table.find("key 'schedule.table_angles_deg': 5000 positions; at most 4096"), std::string::npos)
      << table.substr(0, 200);
}

TEST(ScenarioLimits, ImplausibleValuesNameTheirRange) {
  EXPECT_NE(scenario_error_of(with("longitude_deg = 10.0", "longitude_deg = 10.0\n[platform]\ntilt_north_deg = 1e10"))
                .find("key 'platform.tilt_north_deg': expected a value in [-90, 90], got 1e+10"),
            std::string::npos);
  EXPECT_NE(
      scenario_error_of(with("longitude_deg = 10.0", "longitude_deg = 10.0\n[gyro]\nscale_factor_error_ppm = 1e12"))
          .find("gyro.scale_factor_error_ppm"),
      std::string::npos);
  EXPECT_NE(scenario_error_of(std::string(kMinimal) + "[gyro.noise.white]\narw_dpsh = 1e300\n")
                .find("gyro.noise.white.arw_dpsh"),
            std::string::npos);
  const std::string bi = scenario_error_of(
      std::string(kMinimal) +
      "[gyro.noise.bias_instability]\nbias_instability_dph = 0.01\ntau_min_s = 1e-300\ntau_max_h = 1e300\n");
  EXPECT_NE(bi.find("gyro.noise.bias_instability.tau_min_s"), std::string::npos) << bi;
}

TEST(ScenarioLimits, DeepTomlIsRefusedBeforeParsing) {
  std::string dotted = "a";
  for (int i = 0; i < 50000; ++i) dotted += ".a";
  EXPECT_NE(scenario_error_of(dotted + " = 1\n").find("more than 32 dotted parts"), std::string::npos);
  EXPECT_NE(scenario_error_of("x = " + std::string(50000, '[') + std::string(50000, ']') + "\n")
                .find("nested more than 32 deep"),
            std::string::npos);
  EXPECT_NE(scenario_error_of(std::string(5000, 'k') + " = 1\n").find("a key longer than 1024 bytes"),
            std::string::npos);
  EXPECT_NE(scenario_error_of(std::string("[site]\0x", 8)).find("binary data at byte 6"), std::string::npos);
  // Ordinary nesting still parses: inline tables, arrays of arrays, floats with dots, dotted keys.
  EXPECT_EQ(scenario_error_of(std::string(kMinimal) + "[log]\ngyro_column = [\"a\", \"b\"]\n"), "(no error)");
}
