// IERS EOP readers and interpolation (include/meridian/geodesy/eop.hpp, utc_epoch.hpp).
// Reference values are the files' own rows, typed here from the verbatim IERS files and from
// tests/data/eop/SOURCE.iers.md's "Sample rows checked by eye" (not produced by the code under test).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>

#include "meridian/geodesy/eop.hpp"
#include "meridian/geodesy/reduction_request.hpp"
#include "meridian/core/error.hpp"
#include "meridian/core/units.hpp"

namespace meridian {
namespace {

namespace u = units;

// The full IERS files ship in tests/data/eop (provenance: tests/data/eop/SOURCE.md), so every
// test runs on a fresh clone.
const std::string kTestEop = std::string(MERIDIAN_TEST_DATA_DIR) + "/eop/";
const std::string kFullEop = kTestEop;  // the full files, as fetched from the IERS

UtcEpoch at(const char* iso) { return parse_utc_epoch(iso, {"test", 0, "epoch"}); }

// Values parsed from decimal text and scaled to rad and back: a few ulp of 1" (1e-15").
constexpr double kRowTol = 1e-12;

void expect_row(const EopSample& s, double xp, double yp, double ut1) {
  EXPECT_NEAR(s.xp_rad / u::arcsec, xp, kRowTol);
  EXPECT_NEAR(s.yp_rad / u::arcsec, yp, kRowTol);
  EXPECT_NEAR(s.ut1_utc_s, ut1, kRowTol);
}

TEST(Eop, C04FullFileSampleRows) {
  const EopTable t = EopTable::load(kFullEop + "eopc04_IAU2000.62-now");
  EXPECT_EQ(t.kind(), EopKind::C04_14);
  EXPECT_EQ(t.rows().size(), 22248u);  // SOURCE.md: 22248 data rows, MJD 37665..59912
  EXPECT_EQ(t.first_mjd(), 37665.0);
  EXPECT_EQ(t.last_mjd(), 59912.0);
  expect_row(t.at(at("1962-01-01T00:00:00Z")), -0.012700, 0.213000, 0.0326338);
  expect_row(t.at(at("2000-01-01T00:00:00Z")), 0.043282, 0.377909, 0.3553880);
  expect_row(t.at(at("2020-01-01T00:00:00Z")), 0.076609, 0.282358, -0.1771222);
  EXPECT_FALSE(t.at(at("2020-01-01T00:00:00Z")).predicted());
}

TEST(Eop, FinalsFullFileSampleRowsAndFlags) {
  const EopTable a = EopTable::load(kFullEop + "finals2000A.all");
  EXPECT_EQ(a.kind(), EopKind::Finals2000A);
  expect_row(a.at(at("1973-01-02T00:00:00Z")), 0.120733, 0.136966, 0.8084178);
  expect_row(a.at(at("2000-01-01T00:00:00Z")), 0.043301, 0.377867, 0.3554779);
  expect_row(a.at(at("2020-01-01T00:00:00Z")), 0.076577, 0.282336, -0.1771554);
  const EopSample p = a.at(at("2026-08-14T00:00:00Z"));  // first P row, MJD 61266
  expect_row(p, 0.223112, 0.355486, 0.0104492);
  EXPECT_TRUE(p.predicted());
  EXPECT_TRUE(p.pm_predicted);
  EXPECT_FALSE(a.at(at("2026-08-13T00:00:00Z")).predicted());  // last I row, MJD 61265
  EXPECT_TRUE(a.at(at("2026-08-13T12:00:00Z")).predicted());   // between I and P rows: uses a prediction
  EXPECT_EQ(a.last_mjd(), 61638.0);                            // the last 50 lines carry only the date
  // Bulletin B columns: 2022-11-27 equals 14 C04 exactly (SOURCE.md); B ends at MJD 61222.
  const EopTable b = EopTable::load(kFullEop + "finals2000A.all", EopBulletin::B);
  expect_row(b.at(at("2022-11-27T00:00:00Z")), 0.156985, 0.190819, -0.0195486);
  EXPECT_EQ(b.last_mjd(), 61222.0);
  EXPECT_FALSE(b.at(at("2022-11-27T00:00:00Z")).predicted());
}

TEST(Eop, ShippedExtractEqualsTheFullFiles) {
  const EopTable f = EopTable::load(builtin_eop_path());
  const EopTable c = EopTable::load(builtin_c04_path());
  EXPECT_EQ(f.kind(), EopKind::Finals2000A);
  EXPECT_EQ(c.kind(), EopKind::C04_14);
  EXPECT_EQ(f.first_mjd(), 58119.0);  // 2018-01-01 (scripts/make_eop_extract.sh)
  EXPECT_EQ(c.first_mjd(), 58484.0);  // 2019-01-01
  EXPECT_EQ(c.last_mjd(), 59912.0);
  expect_row(f.at(at("2020-01-01T00:00:00Z")), 0.076577, 0.282336, -0.1771554);
  expect_row(c.at(at("2020-01-01T00:00:00Z")), 0.076609, 0.282358, -0.1771222);
  expect_row(f.at(at("2026-08-14T00:00:00Z")), 0.223112, 0.355486, 0.0104492);
}

TEST(Eop, LinearInterpolationBetweenRows) {
  // 14 C04 rows 2020-01-01 (0.076609, 0.282358, -0.1771222) and 2020-01-02 (0.074635, 0.282666,
  // -0.1775806); no leap second between, so UT1-UTC is interpolated directly. 06:00 UTC is w = 1/4.
  const EopTable c = EopTable::load(builtin_c04_path());
  const EopSample s = c.at(at("2020-01-01T06:00:00Z"));
  const double w = 0.25;
  EXPECT_NEAR(s.xp_rad / u::arcsec, 0.076609 + w * (0.074635 - 0.076609), 1e-12);
  EXPECT_NEAR(s.yp_rad / u::arcsec, 0.282358 + w * (0.282666 - 0.282358), 1e-12);
  EXPECT_NEAR(s.ut1_utc_s, -0.1771222 + w * (-0.1775806 + 0.1771222), 1e-12);
  EXPECT_EQ(s.row_mjd[0], 58849.0);
  EXPECT_EQ(s.row_mjd[1], 58850.0);
  // Fractional seconds: 2020-01-01T12:00:00.000Z is the midpoint.
  const EopSample m = c.at(at("2020-01-01T12:00:00.000Z"));
  EXPECT_NEAR(m.xp_rad / u::arcsec, 0.5 * (0.076609 + 0.074635), 1e-12);
}

TEST(Eop, Ut1AcrossTheEndOf2016LeapSecond) {
  // 14 C04: 2016-12-31 UT1-UTC = -0.4077492 s (TAI-UTC 36 s), 2017-01-01 +0.5912977 s (TAI-UTC 37 s).
  // UT1-TAI is smooth (-36.4077492, -36.4087023); 2016-12-31 has 86401 s, so 12:00:00 UTC is at
  // ERFA day fraction w = 43200/86401; UT1-UTC = UT1-TAI + 36 s there.
  const EopTable c = EopTable::load(kTestEop + "eopc04_IAU2000.leap2016");  // verbatim rows, tests/data/eop/SOURCE.md
  const double w = 43200.0 / 86401.0;
  const double ut1_tai = -36.4077492 + w * (-36.4087023 + 36.4077492);
  const EopSample s = c.at(at("2016-12-31T12:00:00Z"));
  EXPECT_DOUBLE_EQ(s.tai_minus_utc_s, 36.0);
  EXPECT_NEAR(s.ut1_utc_s, ut1_tai + 36.0, 1e-9);
  // Just before the leap second UT1-UTC is still near -0.41 s; a naive interpolation of UT1-UTC
  // would give +0.59 s there (1 s wrong).
  EXPECT_NEAR(c.at(at("2016-12-31T23:59:59Z")).ut1_utc_s, -0.4087, 2e-4);
  EXPECT_NEAR(c.at(at("2016-12-31T23:59:60.5Z")).ut1_utc_s, -0.4087, 2e-4);
  EXPECT_NEAR(c.at(at("2017-01-01T00:00:00Z")).ut1_utc_s, 0.5912977, 1e-12);
}

TEST(Eop, C04AgreesWithFinalsToAFewMilliarcseconds) {
  // finals Bull. B and Bull. A against 14 C04 over common days since 1980 (VLBI era): IERS series of
  // that era agree to a few mas (SOURCE.md: B - C04 rms 7.3/5.4 mas over all days incl. the 1970s;
  // measured here since 1980: B 3.2/2.0 mas, A 0.8/0.7 mas). Since 2019 (the shipped extract) they
  // agree to well under 0.1 mas (modern formal errors ~0.03 mas; 14 C04 vs ITRF2020-based B/A).
  const EopTable c04 = EopTable::load(kFullEop + "eopc04_IAU2000.62-now");
  for (EopBulletin bul : {EopBulletin::A, EopBulletin::B}) {
    const EopTable fin = EopTable::load(kFullEop + "finals2000A.all", bul);
    double sx = 0, sy = 0;
    int n = 0;
    for (const EopRow& r : fin.rows()) {
      if (r.mjd_utc < 44239 || r.mjd_utc > c04.last_mjd()) continue;  // 1980-01-01 ..
      const EopSample s = c04.at(utc_epoch_from_mjd(r.mjd_utc, {}));
      sx += std::pow((r.xp_rad - s.xp_rad) / u::mas, 2);
      sy += std::pow((r.yp_rad - s.yp_rad) / u::mas, 2);
      ++n;
    }
    EXPECT_GT(n, 15000);
    EXPECT_LT(std::sqrt(sx / n), 5.0) << "x_p rms, mas";
    EXPECT_LT(std::sqrt(sy / n), 5.0) << "y_p rms, mas";
  }
  const EopTable fx = EopTable::load(builtin_eop_path()), cx = EopTable::load(builtin_c04_path());
  double sx = 0;
  int n = 0;
  for (double mjd = cx.first_mjd(); mjd <= cx.last_mjd(); mjd += 1.0, ++n) {
    const UtcEpoch t = utc_epoch_from_mjd(mjd, {});
    sx += std::pow((fx.at(t).xp_rad - cx.at(t).xp_rad) / u::mas, 2) +
          std::pow((fx.at(t).yp_rad - cx.at(t).yp_rad) / u::mas, 2);
  }
  EXPECT_LT(std::sqrt(sx / (2 * n)), 0.1) << "extract, rms mas";
}

// EOP 20 C04: no file of it is in the project. These rows are written by hand in the documented 20 C04
// layout (astropy-iers-data ReadMe.eopc04 / the file's own '#' header: YR MM DD HH MJD x y UT1-UTC dX
// dY xrt yrt LOD and 8 errors) with the 14 C04 values of 2020-01-01/02 (rates and some errors 0).
constexpr const char* kC04_20 =
    "# EARTH ORIENTATION PARAMETER (EOP) PRODUCT CENTER CENTER (PARIS OBSERVATORY) - INTERNATIONAL EARTH ROTATION AND "
    "REFERENCE SYSTEMS SERVICE\n"
    "# EOP (IERS) 20 C04 TIME SERIES  consistent with ITRF 2020 - sampled at 0h UTC\n"
    "# Description: hand-written test rows (values from 14 C04)\n"
    "# Reference Precession-Nutation Model: IAU 2000\n"
    "# format(4(i4),f10.2,2(f12.6),f12.7,2(f12.6),2(f12.6),f12.7,2(f12.6),f12.7,2(f12.6),2(f12.6),f12.7)\n"
    "# YR  MM  DD  HH       MJD        x(\")        y(\")  UT1-UTC(s)       dX(\")       dY(\")  xrt(\"/day)  "
    "yrt(\"/day)      LOD(s)        x Er        y Er  UT1-UTC Er       dX Er       dY Er      xrt Er      yrt Er      "
    "LOD Er\n"
    "2020   1   1   0  58849.00    0.076609    0.282358  -0.1771222    0.000300   -0.000100    0.000000    0.000000   "
    "0.0004455    0.000057    0.000039   0.0000123    0.000000    0.000000    0.000000    0.000000   0.0000000\n"
    "2020   1   2   0  58850.00    0.074635    0.282666  -0.1775806    0.000300   -0.000100    0.000000    0.000000   "
    "0.0004667    0.000057    0.000039   0.0000123    0.000000    0.000000    0.000000    0.000000   0.0000000\n";

TEST(Eop, C04_20LayoutFromHandWrittenRows) {
  const EopTable t = EopTable::parse(kC04_20, "c04_20_test");
  EXPECT_EQ(t.kind(), EopKind::C04_20);
  ASSERT_EQ(t.rows().size(), 2u);
  expect_row(t.at(at("2020-01-01T00:00:00Z")), 0.076609, 0.282358, -0.1771222);
  EXPECT_NEAR(t.at(at("2020-01-01T00:00:00Z")).xp_sigma_rad / u::arcsec, 0.000057, 1e-12);
  EXPECT_NEAR(t.at(at("2020-01-01T18:00:00Z")).xp_rad / u::arcsec, 0.076609 + 0.75 * (0.074635 - 0.076609), 1e-12);
}

// ---- bad input: every message names the file and the line ---------------------------------------
std::string error_of(const std::string& text, const std::string& file = "bad.txt") {
  try {
    EopTable::parse(text, file);
  } catch (const Error& e) {
    return e.what();
  }
  return "(no error)";
}

const std::string kFinals1 =
    "20 1 1 58849.00 I  0.076577 0.000032  0.282336 0.000027  I-0.1771554 0.0000055  0.4479 0.0036  I     0.304    "
    "0.097    -0.098    0.098  0.076606  0.282327 -0.1771560     0.296    -0.064  \n";
const std::string kFinals2 =
    "20 1 2 58850.00 I  0.074635 0.000032  0.282712 0.000027  I-0.1776274 0.0000055  0.4766 0.0040  I     0.308    "
    "0.097    -0.100    0.098  0.074650  0.282678 -0.1776217     0.302    -0.064  \n";

TEST(Eop, FinalsHandRowsParse) {
  const EopTable t = EopTable::parse(kFinals1 + kFinals2, "f");
  expect_row(t.at(at("2020-01-02T00:00:00Z")), 0.074635, 0.282712, -0.1776274);
}

TEST(Eop, OutsideTheSpanIsAnError) {
  const EopTable t = EopTable::parse(kFinals1 + kFinals2, "two_rows.txt");
  for (const char* e : {"2019-12-31T23:59:59Z", "2020-01-02T00:00:01Z"}) {
    try {
      t.at(at(e));
      ADD_FAILURE() << "no error for " << e;
    } catch (const Error& err) {
      const std::string m = err.what();
      EXPECT_NE(m.find("two_rows.txt"), std::string::npos) << m;
      EXPECT_NE(m.find("outside"), std::string::npos) << m;
      EXPECT_NE(m.find("2020-01-01"), std::string::npos) << m;
    }
  }
}

TEST(Eop, MalformedRowsNameFileAndLine) {
  std::string bad_number = kFinals2;
  bad_number.replace(18, 9, " 0.07x635");
  EXPECT_NE(error_of(kFinals1 + bad_number).find("bad.txt:2:"), std::string::npos);
  EXPECT_NE(error_of(kFinals1 + bad_number).find("bytes 19-27"), std::string::npos);
  std::string bad_date = kFinals2;
  bad_date.replace(4, 2, " 3");  // 2020-01-03 with MJD 58850
  EXPECT_NE(error_of(kFinals1 + bad_date).find("bad.txt:2: malformed finals2000A row: MJD 58850 does not match"),
            std::string::npos)
      << error_of(kFinals1 + bad_date);
  std::string bad_flag = kFinals2;
  bad_flag[16] = 'X';
  EXPECT_NE(error_of(kFinals1 + bad_flag).find("bad.txt:2:"), std::string::npos);
  EXPECT_NE(error_of(kFinals2 + kFinals1).find("bad.txt:2:"), std::string::npos);  // not increasing
  EXPECT_NE(error_of(kFinals1 + kFinals2.substr(0, 40) + "\n").find("bad.txt:2:"),
            std::string::npos);  // y_p, UT1 missing
  // 14 C04 with a short row on line 16
  std::string c04 =
      "     EOP (IERS) 14 C04 TIME SERIES\n\n"
      "2020   1   1  58849   0.076609   0.282358  -0.1771222   0.0004455   0.000300  -0.000100   0.000057   0.000039  "
      "0.0000123  0.0000089    0.000060    0.000060\n"
      "2020   1   2  58850   0.074635   0.282666  -0.1775806\n";
  EXPECT_NE(error_of(c04).find("bad.txt:4: malformed EOP 14 C04 row: expected 16 fields"), std::string::npos)
      << error_of(c04);
  std::string c20 = kC04_20;
  c20.replace(c20.rfind("0.074635"), 8, "0.0746x5");
  EXPECT_NE(error_of(c20).find("bad.txt:8: malformed EOP 20 C04 row: field 6"), std::string::npos) << error_of(c20);
}

TEST(Eop, WrongKindOfFileIsRejected) {
  const std::string m = error_of("[site]\nlatitude_deg = 45.0\n", "scenario.toml");
  EXPECT_NE(m.find("scenario.toml:1: not an IERS Earth orientation file"), std::string::npos) << m;
  EXPECT_NE(error_of("\n\n").find("empty file"), std::string::npos);
  EXPECT_NE(error_of("MJD,x,y\n58849,0.07,0.28\n", "eop.csv").find("eop.csv:1:"), std::string::npos);
  try {
    EopTable::load("/nonexistent/eop.txt");
    ADD_FAILURE();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/eop.txt: cannot open"), std::string::npos);
  }
}

TEST(UtcEpoch, ParsesThroughErfaAndRejectsBadStrings) {
  const UtcEpoch t = at("2020-01-01T00:00:00Z");
  EXPECT_DOUBLE_EQ(t.mjd_utc(), 58849.0);
  EXPECT_DOUBLE_EQ(t.tai_minus_utc_s, 37.0);
  EXPECT_DOUBLE_EQ(at("2020-01-01").mjd_utc(), 58849.0);
  EXPECT_NEAR(at("2020-01-01T18:00Z").mjd_utc(), 58849.75, 1e-12);
  EXPECT_DOUBLE_EQ(at("1999-01-01T00:00:00Z").tai_minus_utc_s, 32.0);  // leap second of 1998-12-31
  EXPECT_EQ(at("2016-12-31T23:59:60Z").second, 60.0);                  // a real leap second
  for (const char* bad : {"2020-01-01T00:00:00", "2020-13-01", "2019-02-29", "2017-06-30T23:59:60Z",
                          "2020-01-01T24:00:00Z", "2020/01/01", "1950-01-01", "2020-01-01T00:00:00Zjunk", "2020-1-1"}) {
    try {
      parse_utc_epoch(bad, {"", 0, "--at"});
      ADD_FAILURE() << "accepted " << bad;
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("--at"), std::string::npos) << e.what();
    }
  }
}

// Interpolation across missing rows (docs/reliability.md): the extract holds 1962-01-02 and then
// 2016-12-25, 55 years later; an epoch between them is refused, naming both rows.
TEST(Eop, RefusesToInterpolateAcrossALongGap) {
  const EopTable c = EopTable::load(kTestEop + "eopc04_IAU2000.leap2016");
  try {
    (void)c.at(at("1990-01-01T00:00:00Z"));
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("gap of 20081 days"), std::string::npos) << e.what();
  }
  EXPECT_EQ(c.at(at("2016-12-31T00:00:00Z")).row_gap_days, 0.0);  // on a row
  EXPECT_EQ(c.at(at("2016-12-31T06:00:00Z")).row_gap_days, 1.0);
}

TEST(Eop, ReportsAShortGap) {
  // Three rows removed from a daily series: a 4-day gap is interpolated and reported (> 2 days).
  std::string text;
  const std::string full = R"(     EOP (IERS) 14 C04 TIME SERIES
2016  12  25  57747   0.093310   0.264487  -0.4025647   0.0010000   0.000000   0.000000   0.000000   0.000000   0.0000000   0.0000000   0.000000   0.000000
2016  12  29  57751   0.084557   0.264197  -0.4060978   0.0010000   0.000000   0.000000   0.000000   0.000000   0.0000000   0.0000000   0.000000   0.000000
2016  12  30  57752   0.082873   0.263556  -0.4069175   0.0010000   0.000000   0.000000   0.000000   0.000000   0.0000000   0.0000000   0.000000   0.000000
)";
  const EopTable c = EopTable::parse(full, "gap.txt");
  const EopSample s = c.at(at("2016-12-27T00:00:00Z"));
  EXPECT_EQ(s.row_gap_days, 4.0);
  EXPECT_GT(s.row_gap_days, kEopWarnGapDays);
  EXPECT_NEAR(s.xp_rad / u::arcsec, 0.5 * (0.093310 + 0.084557), 1e-12);
}

// lookup_eop (geodesy/reduction_request.hpp), `meridian eop`'s one call: the text epoch and bulletin
// give the table's own interpolation; its errors name the request fields.
TEST(Eop, LookupIsTheTablesInterpolation) {
  const std::string file = kFullEop + "finals2000A.all";
  const EopLookup e = lookup_eop(file, "2020-01-01T12:00:00Z", "B");
  const EopSample s = EopTable::load(file, EopBulletin::B).at(at("2020-01-01T12:00:00Z"));
  EXPECT_EQ(e.sample.xp_rad, s.xp_rad);
  EXPECT_EQ(e.sample.yp_rad, s.yp_rad);
  EXPECT_EQ(e.sample.ut1_utc_s, s.ut1_utc_s);
  EXPECT_TRUE(e.warnings.empty());  // bulletin B: final values, nothing predicted
  const auto field_of = [&](const std::string& epoch, const std::string& bulletin) -> std::string {
    try {
      lookup_eop(file, epoch, bulletin);
    } catch (const Error& err) {
      return err.field();
    }
    return "(no error)";
  };
  EXPECT_EQ(field_of("2020-13-01", "A"), "epoch_utc");
  EXPECT_EQ(field_of("2020-01-01", "C"), "bulletin");
}

}  // namespace
}  // namespace meridian
