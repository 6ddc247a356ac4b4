#pragma once
/// \file log.hpp
/// Recorded instrument logs: which column holds what, in which unit, and a streaming reader that
/// turns each row into SI (rad/s, m/s^2, rad, s) with every check a real file needs.
///
/// Schema (docs/solve.md, "Log formats"):
///  - time: a column in seconds, or a fixed sample rate (then t = (i + 1/2)/rate for rates and
///    t = (i + 1)/rate for increments, i = 0, 1, ...);
///  - gyro: one channel (single-axis) or three (strapdown x, y, z), as a rate (rad/s, deg/h) or as
///    increments per sample (rad, arcsec, or counts times a scale in rad per count); an increment
///    is divided by its sample interval to give the mean rate over that interval;
///  - accelerometers (strapdown): three channels, specific force (m/s^2) or velocity increments
///    (m/s, or counts times a scale in m/s per count);
///  - single-axis position: a 1-based index column, or an indexing-table angle column (deg or rad);
///  - tiltmeter: tilt about North and/or about East (arcsec, urad, rad, deg).
/// Time stamps: a rate row is stamped at the middle of its interval; an increment row at the end
/// of the interval it covers (the usual IMU convention).
///
/// Checks (each an error naming file and line, meridian::Error): time must increase strictly (no
/// repeats, no steps back); a gap (an interval longer than max_gap_factor times the first one) is an
/// error except where the position index (or, without one, the table angle) changes — a slew — if
/// gaps_allowed_at_position_change (set it false for carouseling and strapdown); text,
/// NaN/Inf, empty fields and truncated lines come from the format's reader (io/column_source.hpp:
/// text, gzip, npy, binary). Memory is constant.

#include <array>
#include <atomic>
#include <limits>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "meridian/io/column_source.hpp"

namespace meridian::inline io {

/// How a channel's numbers become SI: value * to_si, and whether it is an increment per sample
/// (then divided by the sample interval).
struct ChannelUnit {
  double to_si = 1.0;
  bool increment = false;
  std::string name = "rad/s";  ///< as given, for messages
};

/// Gyro units (names from core/units.hpp): rates to rad/s (rad/s, deg/h, deg/s, arcsec/s,
/// arcsec/h; aliases rad_s, deg_h, dph); increments per sample to rad (rad, deg, arcsec, urad);
/// "counts" with counts_scale_rad > 0 rad per count. Throws meridian::Error naming the valid units.
ChannelUnit parse_gyro_unit(std::string_view unit, double counts_scale_rad = 0.0);
/// Accelerometer units: specific force to m/s^2 ("m/s^2", m_s2, mps2; "g" = 9.80665 m/s^2);
/// velocity increments to m/s ("m/s", m_s); "counts" with counts_scale_m_s > 0 m/s per count.
ChannelUnit parse_accel_unit(std::string_view unit, double counts_scale_m_s = 0.0);
/// Angle units for table angle and tilt, to rad: "rad", "deg", "arcsec", "urad".
double parse_angle_unit(std::string_view unit);
/// A column's unit from its name (docs/logs.md, "Units"): the suffix _rad_s, _dps or _deg_s,
/// _dph or _deg_h, _arcsec_s, _meru (rates); _rad, _deg, _arcsec, _urad (increments per sample);
/// _m_s2 or _mps2, _g, _mg, _ug (specific force); _m_s (velocity increments); and the ROS message
/// fields angular_velocity (rad/s) and linear_acceleration (m/s^2). "" when the name says nothing.
/// suffix_length (if given) receives the length of the matched suffix (0 for none or a ROS field).
std::string unit_from_name(std::string_view column, std::size_t* suffix_length = nullptr);
/// The same, restricted to gyro units (accel = false) or accelerometer units (accel = true).
std::string unit_from_column_name(std::string_view column, bool accel);
/// What a unit measures: "gyro" (a rate or an angle increment), "accel" (specific force or a
/// velocity increment), or "" (not a sensor unit).
std::string_view sensor_of_unit(std::string_view unit);

/// A time column's unit: to_s seconds per unit, its name, and a note when it was inferred.
struct TimeUnit {
  double to_s = 1.0;
  std::string name = "s";
  std::string note;  ///< e.g. "time column 'stamp' read in ns (values near 1.7e+18: ...)"; "" when given
};
/// Resolves a time-column unit: "s", "ms", "us" (or "µs"), "ns" as given; "auto" from the column
/// name (suffix _s, _ms, _us, _ns; ROS "field.header.stamp" is ns) or else from the
/// values: a first stamp beyond 1e11 is an epoch in ms (< 1e14), us (< 1e17) or ns, stated in
/// the note; a first interval of 1000 or more in seconds is refused (say the unit).
/// t0_raw and dt_raw are the first stamp and interval as read. Throws naming time_unit.
TimeUnit resolve_time_unit(std::string_view unit, std::string_view column, double t0_raw, double dt_raw);

struct LogColumns {
  std::string time;                ///< time column; empty = fixed sample rate
  std::string time_unit = "auto";  ///< resolve_time_unit
  double sample_rate_hz = 0.0;     ///< used when time is empty
  std::vector<std::string> gyro;   ///< 1 (single-axis) or 3 (x, y, z) column names or 1-based numbers
  ChannelUnit gyro_unit;
  std::vector<std::string> accel;  ///< 0 or 3
  ChannelUnit accel_unit{1.0, false, "m/s^2"};
  std::string position;     ///< 1-based position index column (single-axis)
  std::string table_angle;  ///< indexing/carousel table angle column (single-axis)
  double table_angle_to_rad = 1.0;
  std::string tilt_north, tilt_east;  ///< tiltmeter channels (single-axis)
  double tilt_to_rad = 1.0;
  double from_s = -std::numeric_limits<double>::infinity();  ///< window start (s)
  double to_s = std::numeric_limits<double>::infinity();     ///< window end (s)
  double max_gap_factor = 1.5;
  bool gaps_allowed_at_position_change = true;
};

struct LogSample {
  double t_s = 0;                      ///< time stamp as in the file (s; an epoch in ms/us/ns from its first stamp)
  double t_mid_s = 0;                  ///< middle of the sample's interval (s)
  double dt_s = 0;                     ///< the sample's interval (s)
  std::array<double, 3> gyro_rad_s{};  ///< mean rate over the interval (only [0] for single-axis)
  std::array<double, 3> accel_m_s2{};  ///< mean specific force over the interval
  double position = 0;                 ///< index (when a position column is given)
  double table_angle_rad = 0;
  double tilt_north_rad = 0, tilt_east_rad = 0;
  long line = 0;  ///< 1-based line in the file
};

class LogReader {
 public:
  LogReader(const std::string& path, const LogFormat& format, LogColumns columns);
  /// The same over any column source (an in-memory table: open_arrays).
  LogReader(std::unique_ptr<ColumnSource> source, LogColumns columns);
  /// Next sample inside the window [from_s, to_s]; false at the end of the file or of the window.
  bool next(LogSample& s);
  const std::string& path() const { return table_->path(); }
  /// Line of the last row read (also beyond the window).
  long line() const { return table_->line(); }
  /// True when next() returned false because follow mode's idle timeout or stop predicate ended
  /// the input (ColumnSource::ended_by_wait).
  bool ended_by_wait() const { return table_->ended_by_wait(); }
  /// From here on, the log's rows are read and parsed on a thread of their own
  /// (io/read_ahead.hpp); `cancel` must be in the follow options' stop predicate.
  void read_ahead(std::shared_ptr<std::atomic<bool>> cancel);
  /// The time unit in use (resolved at the first rows; see resolve_time_unit).
  const TimeUnit& time_unit() const { return time_unit_; }
  /// What the file was read as ("text", "gzip text", "npy", "binary").
  std::string format() const { return table_->kind(); }
  const LogColumns& columns() const { return col_; }
  /// Number of rows read so far (all rows, in or out of the window).
  long rows_read() const { return rows_; }
  [[noreturn]] void fail(long line, const std::string& message) const;

 private:
  bool read_raw(LogSample& s);
  std::unique_ptr<ColumnSource> table_;
  TimeUnit time_unit_;
  bool time_unit_known_ = false;
  double time_origin_raw_ = 0.0;  // an epoch stamp's first value (raw units), else 0
  bool time_ready_ = false;       // unit and origin known: rows are converted as read
  LogColumns col_;
  std::vector<std::size_t> idx_;
  std::vector<double> vals_;
  int i_time_ = -1, i_gyro_ = -1, i_accel_ = -1, i_pos_ = -1, i_angle_ = -1, i_tn_ = -1, i_te_ = -1;
  long rows_ = 0;
  double nominal_dt_ = 0.0;
  bool have_prev_ = false;
  // What next() compares the next row with: the previous row's stamp, line, position index and
  // table angle (four scalars, not the whole sample: a copy of the sample just written reads it
  // back in 16-byte pieces that its 8-byte stores cannot forward, a stall on every row).
  struct Previous {
    double t_s = 0, position = 0, table_angle_rad = 0;
    long line = 0;
  } prev_;
  bool have_pending_ = false;
  LogSample pending_;
  bool done_ = false;
};

}  // namespace meridian::inline io
