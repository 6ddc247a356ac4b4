#include "meridian/io/log.hpp"

#include <cctype>
#include <cmath>
#include <fmt/format.h>

#include "meridian/core/error.hpp"
#include "meridian/core/units.hpp"
#include "meridian/io/input_file.hpp"
#include "meridian/io/read_ahead.hpp"

namespace meridian::inline io {

namespace u = units;

ChannelUnit parse_gyro_unit(std::string_view unit, double counts_scale_rad) {
  const std::string s(unit);
  if (const auto f = u::unit_factor(u::UnitKind::rate, s)) return {*f, false, s};
  if (const auto f = u::unit_factor(u::UnitKind::angle, s)) return {*f, true, s};
  if (s == "counts") {
    if (!(counts_scale_rad > 0 && std::isfinite(counts_scale_rad)))
      throw Error("gyro unit 'counts' needs a scale factor > 0 in rad per count (gyro_scale_rad)");
    return {counts_scale_rad, true, s};
  }
  throw Error(fmt::format("unknown gyro unit '{}'; valid: {} (rates); {}, counts (increments per sample)", s,
                          u::unit_names(u::UnitKind::rate), u::unit_names(u::UnitKind::angle)));
}

ChannelUnit parse_accel_unit(std::string_view unit, double counts_scale_m_s) {
  const std::string s(unit);
  if (const auto f = u::unit_factor(u::UnitKind::accel, s)) return {*f, false, s};
  if (const auto f = u::unit_factor(u::UnitKind::velocity, s)) return {*f, true, s};
  if (s == "counts") {
    if (!(counts_scale_m_s > 0 && std::isfinite(counts_scale_m_s)))
      throw Error("accelerometer unit 'counts' needs a scale factor > 0 in m/s per count (accel_scale_m_s)");
    return {counts_scale_m_s, true, s};
  }
  throw Error(
      fmt::format("unknown accelerometer unit '{}'; valid: {} (specific force); {}, counts (velocity increments)", s,
                  u::unit_names(u::UnitKind::accel), u::unit_names(u::UnitKind::velocity)));
}

double parse_angle_unit(std::string_view unit) {
  if (const auto f = u::unit_factor(u::UnitKind::angle, unit)) return *f;
  throw Error(fmt::format("unknown angle unit '{}'; valid: {}, urad", unit, u::unit_names(u::UnitKind::angle)));
}

namespace {
bool ends_with(std::string_view s, std::string_view x) {
  return s.size() >= x.size() && s.substr(s.size() - x.size()) == x;
}
}  // namespace

std::string unit_from_name(std::string_view column, std::size_t* suffix_length) {
  if (suffix_length) *suffix_length = 0;
  std::string lower(column);
  for (auto& c : lower) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  const std::string_view s = lower;
  // The ROS sensor_msgs/Imu fields are SI by definition (REP 103).
  if (s.find("angular_velocity") != std::string_view::npos) return "rad/s";
  if (s.find("linear_acceleration") != std::string_view::npos) return "m/s^2";
  static const std::pair<std::string_view, std::string_view> suffixes[] = {
      {"_rad_s", "rad/s"}, {"_dps", "deg/s"},         {"_deg_s", "deg/s"}, {"_dph", "deg/h"},
      {"_deg_h", "deg/h"}, {"_arcsec_s", "arcsec/s"}, {"_meru", "meru"},   {"_m_s2", "m/s^2"},
      {"_mps2", "m/s^2"},  {"_m_s", "m/s"},           {"_urad", "urad"},   {"_rad", "rad"},
      {"_deg", "deg"},     {"_arcsec", "arcsec"},     {"_ug", "ug"},       {"_mg", "mg"},
      {"_g", "g"}};
  for (const auto& [suffix, unit] : suffixes)
    if (ends_with(s, suffix)) {
      if (suffix_length) *suffix_length = suffix.size();
      return std::string(unit);
    }
  return "";
}

std::string_view sensor_of_unit(std::string_view unit) {
  const std::string s(unit);
  if (u::unit_factor(u::UnitKind::rate, s) || u::unit_factor(u::UnitKind::angle, s)) return "gyro";
  if (u::unit_factor(u::UnitKind::accel, s) || u::unit_factor(u::UnitKind::velocity, s)) return "accel";
  return "";
}

std::string unit_from_column_name(std::string_view column, bool accel) {
  std::string unit = unit_from_name(column);
  if (unit == "urad") return "";  // a tilt unit, not a gyro increment
  return sensor_of_unit(unit) == (accel ? "accel" : "gyro") ? unit : "";
}

TimeUnit resolve_time_unit(std::string_view unit, std::string_view column, double t0, double dt) {
  auto named = [](std::string_view n, TimeUnit& out) {
    static const std::pair<std::string_view, double> units[] = {
        {"s", 1.0}, {"ms", 1e-3}, {"us", 1e-6}, {"µs", 1e-6}, {"ns", 1e-9}};
    for (const auto& [name, f] : units)
      if (n == name) {
        out.to_s = f;
        out.name = name == "µs" ? "us" : std::string(name);
        return true;
      }
    return false;
  };
  TimeUnit out;
  if (unit != "auto") {
    if (!named(unit, out))
      throw Error(fmt::format("time_unit: expected s, ms, us, ns or auto, got '{}'", quote_input(unit)));
    return out;
  }
  std::string lower(column);
  for (auto& c : lower) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (lower == "field.header.stamp") {  // ROS CSV exports: a stamp in ns (their %time too, by its size)
    named("ns", out);
    out.note = fmt::format("time column '{}' read in ns (a ROS CSV export); give time_unit to say otherwise",
                           quote_input(column));
    return out;
  }
  for (std::string_view s : {"_ns", "_us", "_ms", "_s"})
    if (ends_with(lower, s)) {
      named(s.substr(1), out);
      return out;
    }
  const double a = std::abs(t0);
  if (a > 1e11) {
    named(a < 1e14 ? "ms" : a < 1e17 ? "us" : "ns", out);
    out.note = fmt::format(
        "time column '{}' read in {} (first stamp {:.6g}: an epoch in {}; in seconds it would be {:.0f} years); "
        "give time_unit to say otherwise",
        quote_input(column), out.name, t0, out.name, a / 3.15576e7);
    return out;
  }
  if (dt >= 1000.0)
    throw Error(fmt::format(
        "time_unit: the time column '{}' steps by {:.6g} between its first rows: that is not a sample interval in "
        "seconds; give time_unit ms, us or ns",
        quote_input(column), dt));
  return out;
}

LogReader::LogReader(const std::string& path, const LogFormat& format, LogColumns columns)
    : LogReader(open_log(path, format), std::move(columns)) {}

LogReader::LogReader(std::unique_ptr<ColumnSource> source, LogColumns columns)
    : table_(std::move(source)), col_(std::move(columns)) {
  const std::string& path = table_->path();
  auto add = [&](const std::string& name) {
    idx_.push_back(table_->column_index(name));
    return static_cast<int>(idx_.size() - 1);
  };
  if (col_.gyro.size() != 1 && col_.gyro.size() != 3)
    throw Error(fmt::format("{}: give one gyro column (single-axis) or three (strapdown x, y, z), got {}", path,
                            col_.gyro.size()));
  if (!col_.accel.empty() && col_.accel.size() != 3)
    throw Error(fmt::format("{}: give three accelerometer columns (x, y, z), got {}", path, col_.accel.size()));
  if (col_.time.empty()) {
    if (!(col_.sample_rate_hz > 0 && std::isfinite(col_.sample_rate_hz)))
      throw Error(path + ": no time column: give one (time_column) or a fixed sample rate > 0 Hz (sample_rate_hz)");
  } else {
    i_time_ = add(col_.time);
    if (col_.time_unit != "auto") {
      time_unit_ = resolve_time_unit(col_.time_unit, col_.time, 0, 0);
      time_unit_known_ = true;
    }
  }
  i_gyro_ = add(col_.gyro[0]);
  for (std::size_t k = 1; k < col_.gyro.size(); ++k) add(col_.gyro[k]);
  if (!col_.accel.empty()) {
    i_accel_ = add(col_.accel[0]);
    add(col_.accel[1]);
    add(col_.accel[2]);
  }
  if (!col_.position.empty()) i_pos_ = add(col_.position);
  if (!col_.table_angle.empty()) i_angle_ = add(col_.table_angle);
  if (!col_.tilt_north.empty()) i_tn_ = add(col_.tilt_north);
  if (!col_.tilt_east.empty()) i_te_ = add(col_.tilt_east);
  vals_.resize(idx_.size());
  if (!(col_.max_gap_factor > 1.0)) throw Error("max_gap_factor must be > 1");
  if (col_.from_s > col_.to_s)
    throw Error(fmt::format("window from_s {} s is after to_s {} s", col_.from_s, col_.to_s));
}

void LogReader::fail(long line, const std::string& message) const {
  throw Error(fmt::format("{}: {}", table_->where(line), message));
}

void LogReader::read_ahead(std::shared_ptr<std::atomic<bool>> cancel) {
  table_ = io::read_ahead(std::move(table_), std::move(cancel));
}

bool LogReader::read_raw(LogSample& s) {
  if (!table_->next(idx_, vals_)) return false;
  s = LogSample{};
  s.line = table_->line();
  if (i_time_ >= 0) {
    // Raw until the unit is known (next() rescales). An epoch stamp counts from the first row: in
    // seconds since 1970 a double resolves only 0.24 us.
    s.t_s = time_ready_ ? (vals_[i_time_] - time_origin_raw_) * time_unit_.to_s : vals_[i_time_];
  } else {
    const double i = static_cast<double>(rows_);
    s.t_s = (col_.gyro_unit.increment ? i + 1.0 : i + 0.5) / col_.sample_rate_hz;
  }
  for (std::size_t k = 0; k < col_.gyro.size(); ++k) s.gyro_rad_s[k] = vals_[i_gyro_ + k] * col_.gyro_unit.to_si;
  if (i_accel_ >= 0)
    for (int k = 0; k < 3; ++k) s.accel_m_s2[k] = vals_[i_accel_ + k] * col_.accel_unit.to_si;
  if (i_pos_ >= 0) {
    s.position = vals_[i_pos_];
    // 4096 is the schedule module's limit on positions (docs/reliability.md).
    if (s.position != std::floor(s.position) || s.position < 1 || s.position > 4096)
      table_->fail_column(idx_[i_pos_],
                          fmt::format("position index must be a whole number from 1 to 4096, got {:.17g}", s.position));
  }
  if (i_angle_ >= 0) s.table_angle_rad = vals_[i_angle_] * col_.table_angle_to_rad;
  if (i_tn_ >= 0) s.tilt_north_rad = vals_[i_tn_] * col_.tilt_to_rad;
  if (i_te_ >= 0) s.tilt_east_rad = vals_[i_te_] * col_.tilt_to_rad;
  ++rows_;
  return true;
}

bool LogReader::next(LogSample& s) {
  if (done_) return false;
  for (;;) {
    if (have_pending_) {
      s = pending_;
      have_pending_ = false;
    } else if (!read_raw(s)) {
      done_ = true;
      return false;
    }
    double dt = 0.0;
    if (!have_prev_) {
      if (i_time_ < 0) {
        nominal_dt_ = 1.0 / col_.sample_rate_hz;
      } else {
        // The first interval sets the nominal sample spacing: look one row ahead.
        if (!read_raw(pending_))
          fail(s.line, "the log has a single data row; at least two are needed to know the sample interval");
        have_pending_ = true;
        if (!time_unit_known_) {
          time_unit_ = resolve_time_unit("auto", col_.time, s.t_s, pending_.t_s - s.t_s);
          time_unit_known_ = true;
        }
        if (time_unit_.name != "s" && std::abs(s.t_s * time_unit_.to_s) > 1e6) {
          time_origin_raw_ = s.t_s;
          time_unit_.note += fmt::format("{}log time counts from the first stamp ({:.17g} {})",
                                         time_unit_.note.empty() ? "" : "; ", s.t_s, time_unit_.name);
        }
        s.t_s = (s.t_s - time_origin_raw_) * time_unit_.to_s;
        pending_.t_s = (pending_.t_s - time_origin_raw_) * time_unit_.to_s;
        time_ready_ = true;
        nominal_dt_ = pending_.t_s - s.t_s;
        if (!(nominal_dt_ > 0))
          fail(pending_.line, fmt::format("time {} s does not increase (previous row, line {}, has {} s)", pending_.t_s,
                                          s.line, s.t_s));
      }
      dt = nominal_dt_;
    } else {
      dt = s.t_s - prev_.t_s;
      if (!(dt > 0)) {
        fail(s.line, fmt::format("time {} s {} (previous row, line {}, has {} s); time must increase strictly", s.t_s,
                                 dt == 0 ? "repeats" : "steps back", prev_.line, prev_.t_s));
      }
      if (dt > col_.max_gap_factor * nominal_dt_) {
        const bool moved = (i_pos_ >= 0 && s.position != prev_.position) ||
                           (i_pos_ < 0 && i_angle_ >= 0 && s.table_angle_rad != prev_.table_angle_rad);
        const bool slew = col_.gaps_allowed_at_position_change && moved;
        if (!slew)
          fail(s.line,
               fmt::format("gap in time: {} s after the previous row (line {}, t = {} s), {:.3g} times the sample "
                           "interval {} s; samples are missing",
                           dt, prev_.line, prev_.t_s, dt / nominal_dt_, nominal_dt_));
        if (!col_.gyro_unit.increment) dt = nominal_dt_;  // a rate sample's interval is not the slew
      }
    }
    prev_ = {s.t_s, s.position, s.table_angle_rad, s.line};
    have_prev_ = true;
    s.dt_s = dt;
    if (col_.gyro_unit.increment)
      for (std::size_t k = 0; k < col_.gyro.size(); ++k) s.gyro_rad_s[k] /= dt;
    if (col_.accel_unit.increment)
      for (auto& a : s.accel_m_s2) a /= dt;
    const bool end_stamped = col_.gyro_unit.increment;
    s.t_mid_s = end_stamped ? s.t_s - 0.5 * dt : s.t_s;
    const double start = end_stamped ? s.t_s - dt : s.t_s;
    const double tol = 1e-6 * dt;
    if (start < col_.from_s - tol) continue;
    if (s.t_s > col_.to_s + tol) {
      done_ = true;
      return false;
    }
    return true;
  }
}

}  // namespace meridian::inline io
