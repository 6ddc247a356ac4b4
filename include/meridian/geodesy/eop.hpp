#pragma once
/// \file eop.hpp
/// IERS Earth orientation parameters: polar motion x_p, y_p and UT1-UTC, read from the IERS files and
/// interpolated to any UTC epoch.
///
/// Files (the kind is detected from the content, not the name):
///  - IERS EOP 14 C04 (e.g. eopc04_IAU2000.62-now): header lines, then 16 numeric fields per row,
///    FORMAT(3(I4),I7,2(F11.6),2(F12.7),2(F11.6),2(F11.6),2(F11.7),2(F12.6)), daily at 0h UTC.
///  - IERS EOP 20 C04 (eopc04.1962-now, astropy-iers-data ReadMe.eopc04): '#' header lines naming
///    "20 C04", then 21 numeric fields per row: YR MM DD HH MJD x y UT1-UTC dX dY xrt yrt LOD and the
///    eight errors, format(4(i4),f10.2,2(f12.6),f12.7,...).
///  - finals2000A (.all/.data/.daily; IERS Rapid Service/Prediction Center): fixed columns (bytes in
///    ReadMe.finals2000A; blank fields are "not available", so never split on whitespace), Bulletin A
///    values with I (IERS) / P (prediction) flags, and Bulletin B values (final, no flags).
/// Every row is checked: numeric fields, the calendar date against the MJD (eraCal2jd), MJD strictly
/// increasing. A malformed row is an error naming file and line.
///
/// Interpolation (choice stated): linear in time between the two bracketing daily rows, for x_p, y_p
/// and their errors; for UT1 the interpolated quantity is UT1-TAI = (UT1-UTC) - (TAI-UTC), which is
/// continuous across leap seconds, and UT1-UTC is rebuilt with TAI-UTC at the epoch (eraDat). Linear
/// interpolation of the daily series is accurate to ~1e-5" for polar motion (the Chandler/annual
/// wobble's curvature, h^2 |x''| / 8 with h = 1 d); sub-daily tidal terms (IERS Conventions 2010,
/// sec. 5.5.1 and 8.1, up to ~0.5 mas in x_p, y_p and ~0.1 ms in UT1) are not added. IERS Gazette 13
/// recommends Lagrange 4-point interpolation plus those tides for sub-mas work: not needed for azimuth.
///
/// Span: an epoch before the first or after the last row that carries values is an error naming the
/// file and the span. A result that uses a predicted (P) row is flagged `predicted`.

#include <string>
#include <string_view>
#include <vector>

#include "meridian/core/error.hpp"
#include "meridian/geodesy/utc_epoch.hpp"

namespace meridian::inline geodesy {

enum class EopKind { C04_14, C04_20, Finals2000A };
/// "IERS EOP 14 C04", "IERS EOP 20 C04", "IERS finals2000A".
std::string_view eop_kind_name(EopKind kind);
/// Short machine name: "c04_14", "c04_20", "finals2000A".
std::string_view eop_kind_key(EopKind kind);

/// Which finals2000A columns to use (ignored for C04 files).
enum class EopBulletin { A, B };

/// One daily row, SI inside (rad, s); a NaN error means "not given in the file".
struct EopRow {
  double mjd_utc = 0.0;
  double xp_rad = 0.0, yp_rad = 0.0;
  double ut1_utc_s = 0.0;
  double tai_minus_utc_s = 0.0;  ///< TAI-UTC at 0h of the row's day (eraDat); UT1-TAI = UT1-UTC - this
  double xp_sigma_rad = 0.0, yp_sigma_rad = 0.0, ut1_sigma_s = 0.0;
  bool pm_predicted = false, ut1_predicted = false;
  int line = 0;  ///< 1-based line in the file
};

/// EOP interpolated to one epoch.
struct EopSample {
  double mjd_utc = 0.0;
  double xp_rad = 0.0, yp_rad = 0.0, ut1_utc_s = 0.0;
  double xp_sigma_rad = 0.0, yp_sigma_rad = 0.0, ut1_sigma_s = 0.0;  ///< interpolated file errors (NaN: none)
  double tai_minus_utc_s = 0.0;
  bool pm_predicted = false, ut1_predicted = false;
  bool predicted() const { return pm_predicted || ut1_predicted; }
  bool dubious_leap_seconds = false;  ///< the epoch is beyond ERFA's leap-second table
  double row_mjd[2] = {0.0, 0.0};     ///< the bracketing rows (equal if the epoch is on a row)
  int row_line[2] = {0, 0};
  double row_gap_days = 0.0;  ///< days between the bracketing rows (warned above kEopWarnGapDays)
};

/// Interpolation across missing rows: a gap above kEopWarnGapDays between the two rows that bracket
/// the epoch is reported (cli: a warning), one above kEopRefuseGapDays is an error.
inline constexpr double kEopWarnGapDays = 2.0;
inline constexpr double kEopRefuseGapDays = 31.0;

class EopTable {
 public:
  /// Reads an EOP file by path; the kind is detected. Throws meridian::Error if it cannot be opened,
  /// is not an EOP file of a known kind, or has a malformed row.
  static EopTable load(const std::string& path, EopBulletin bulletin = EopBulletin::A);
  /// Parses EOP text; `file` names the source in messages.
  static EopTable parse(std::string_view text, const std::string& file, EopBulletin bulletin = EopBulletin::A);
  /// Detects the kind of `text` (first lines); throws naming file and line if it is none of them.
  static EopKind detect(std::string_view text, const std::string& file);

  /// Interpolated EOP at a UTC epoch; throws if the epoch is outside the span of rows with values.
  EopSample at(const UtcEpoch& epoch) const;

  EopKind kind() const { return kind_; }
  EopBulletin bulletin() const { return bulletin_; }
  const std::string& source() const { return source_; }
  const std::vector<EopRow>& rows() const { return rows_; }
  double first_mjd() const { return rows_.front().mjd_utc; }
  double last_mjd() const { return rows_.back().mjd_utc; }

 private:
  EopKind kind_ = EopKind::C04_14;
  EopBulletin bulletin_ = EopBulletin::A;
  std::string source_;
  std::vector<EopRow> rows_;
};

/// Path of the EOP extract shipped with Meridian (finals2000A, 2018-01-01 .. 2027-08-22, Bulletin A
/// with predictions from 2026-08-14): `<data dir>/eop/finals2000A.2018-2027`, where the data dir is
/// $MERIDIAN_DATA_DIR if set, else the compiled-in source or install location. See data/eop/SOURCE.md.
std::string builtin_eop_path();
/// The shipped EOP 14 C04 extract (2019-01-01 .. 2022-11-29), same folder.
std::string builtin_c04_path();

/// Resolves an `eop_file` value: "builtin" -> builtin_eop_path(); a relative path -> against
/// `base_dir` (the folder of the file that named it; empty = current directory).
std::string resolve_eop_path(const std::string& value, const std::string& base_dir);

/// The warnings to show when a predicted value was used or a gap of more than kEopWarnGapDays was
/// interpolated across (empty if neither): "FILE: ..." each (the CLI adds its warning prefix).
std::vector<std::string> eop_warnings(const EopTable& table, const EopSample& s);

}  // namespace meridian::inline geodesy
