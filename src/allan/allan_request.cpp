// A gyro log to its Allan analysis and noise fit (allan_request.hpp; docs/allan.md).
#include "meridian/allan/allan_request.hpp"

#include <algorithm>
#include <cctype>
#include <atomic>
#include <cmath>
#include <exception>
#include <limits>
#include <mutex>
#include <thread>
#include <fmt/format.h>

#include "meridian/core/error.hpp"
#include "meridian/core/units.hpp"
#include "meridian/io/input_file.hpp"
#include "meridian/io/text_list.hpp"
#include "meridian/io/column_load.hpp"
#include "meridian/io/log.hpp"
#include "meridian/io/text_table.hpp"

namespace meridian::allan {

namespace u = units;

AllanUnits allan_units(const std::string& input, const std::string& units) {
  if (input != "rate" && input != "angle")
    throw Error::about("input", fmt::format("input: expected rate or angle, got '{}'", input));
  const bool rate = input == "rate";
  const std::string name = units.empty() ? (rate ? "rad/s" : "rad") : units;
  AllanUnits out;
  if (rate) {
    const auto f = u::unit_factor(u::UnitKind::rate, name);
    if (!f) throw Error(fmt::format("units '{}': rate data take {}", name, u::unit_names(u::UnitKind::rate)));
    out.rate_name = name;
    out.rate = *f;
    out.angle_name = std::string(u::integrated_angle_unit(name));  // TDEV of rate data is an angle
    out.angle = *u::unit_factor(u::UnitKind::angle, out.angle_name);
  } else {
    const auto f = u::unit_factor(u::UnitKind::angle, name);
    if (!f) throw Error(fmt::format("units '{}': angle data take {}", name, u::unit_names(u::UnitKind::angle)));
    out.angle_name = name;
    out.angle = *f;
    out.rate_name = name + "/s";
    out.rate = *f;
  }
  return out;
}

namespace {

bool is_ros_bookkeeping(const std::string& c) {
  return c.find("field.") == 0 && c.find("angular_velocity") == std::string::npos &&
         c.find("linear_acceleration") == std::string::npos;
}

// A unit with an optional count size: "rad*2.5e-7" → ("rad", 2.5e-7).
std::pair<std::string, double> split_count_size(const std::string& unit) {
  const auto star = unit.find('*');
  if (star == std::string::npos) return {unit, 1.0};
  double size = 0;
  if (!parse_finite_double(std::string_view(unit).substr(star + 1), size) || !(size > 0))
    throw Error(fmt::format("unit '{}': the count size after '*' must be a number > 0", unit));
  return {unit.substr(0, star), size};
}

struct ChannelPlan {
  std::size_t index = 0;
  AllanChannel out;
  double to_si = 1.0;  // file value to SI (rad/s, rad, m/s^2 or m/s)
};

// The channel's unit, sensor and report units.
ChannelPlan plan_channel(const AllanRequest& q, const std::string& column, std::size_t index, bool rate_input) {
  ChannelPlan p;
  p.index = index;
  p.out.column = column;
  std::string unit;
  if (const auto given = unit_setting(q.log.units, column)) {
    unit = *given;
    p.out.unit_from = "given";
  } else if (unit = unit_from_name(column); !unit.empty() && unit != "urad") {
    p.out.unit_from = "column name";
  } else {
    unit = rate_input ? "rad/s" : "rad";
    p.out.unit_from = "default";
  }
  const auto [name, size] = split_count_size(unit);
  p.out.unit = unit;
  const std::string_view sensor = sensor_of_unit(name);
  if (sensor.empty())
    throw Error(
        fmt::format("unit '{}' of column '{}': expected a gyro unit ({}; increments {}) or an accelerometer "
                    "unit ({}; velocity increments {})",
                    unit, column, u::unit_names(u::UnitKind::rate), u::unit_names(u::UnitKind::angle),
                    u::unit_names(u::UnitKind::accel), u::unit_names(u::UnitKind::velocity)));
  p.out.sensor = std::string(sensor);
  if (!rate_input) {
    if (sensor != "gyro" || !u::unit_factor(u::UnitKind::angle, name))
      throw Error(fmt::format("units '{}': angle data take {}", unit, u::unit_names(u::UnitKind::angle)));
    p.out.units = allan_units("angle", name);
    p.to_si = p.out.units.angle * size;
    return p;
  }
  if (sensor == "gyro") {
    if (const auto f = u::unit_factor(u::UnitKind::rate, name)) {
      p.out.units = allan_units("rate", name);
      p.to_si = *f * size;
    } else {  // increments: deviations in the matching rate unit
      p.out.increments = true;
      p.to_si = *u::unit_factor(u::UnitKind::angle, name) * size;
      const std::string rate = name == "rad"      ? "rad/s"
                               : name == "deg"    ? "deg/h"
                               : name == "arcsec" ? "arcsec/s"
                                                  : "rad/s";
      p.out.units = allan_units("rate", rate);
    }
  } else {
    // Accelerometers: deviations of specific force in m/s^2 (or g family as given), the angle-like
    // integral (TDEV) in m/s.
    AllanUnits au;
    if (const auto f = u::unit_factor(u::UnitKind::accel, name)) {
      p.to_si = *f * size;
      au.rate_name = name;
      au.rate = *f;
    } else {
      p.out.increments = true;
      p.to_si = *u::unit_factor(u::UnitKind::velocity, name) * size;
      au.rate_name = "m/s^2";
    }
    au.angle_name = "m/s";
    p.out.units = au;
  }
  return p;
}

std::vector<std::string> channel_columns(const AllanRequest& q, const ColumnSource& src, const std::string& time) {
  std::vector<std::string> cols = split_comma_list(q.log.columns);
  const bool all = cols.size() == 1 && (cols[0] == "ALL" || cols[0] == "all");
  if (!cols.empty() && !all) return cols;
  std::vector<std::string> out;
  const bool ros = std::any_of(src.columns().begin(), src.columns().end(),
                               [](const std::string& c) { return c.rfind("field.", 0) == 0; });
  for (const auto& c : src.columns())
    if (c != time && !(ros && is_ros_bookkeeping(c))) out.push_back(c);
  if (out.empty())
    throw Error(fmt::format("{}: no channel to analyse: the log has no column besides the time column '{}'", q.file,
                            quote_input(time)));
  if (all || out.size() == 1) return out;
  std::string names;
  for (const auto& n : src.columns()) names += (names.empty() ? "" : ", ") + n;
  throw Error(fmt::format("{}: {} columns ({}): choose the channels (columns NAME,... or ALL)", q.file,
                          src.columns().size(), names));
}

// The time column to use: as given ("none": a fixed rate), else a usual name, else none.
std::string time_column(const AllanRequest& q, const ColumnSource& src) {
  // Given: by the name the log keeps (a ROS "%time" is "time", a number its column's name), so that
  // the channels leave it out.
  if (q.log.time_column) return *q.log.time_column == "none" ? "" : src.columns()[src.column_index(*q.log.time_column)];
  if (q.log.sample_rate_hz) return "";
  for (const char* n : {"time_s", "t_s", "time", "timestamp", "field.header.stamp"})
    if (src.has_column(n)) return n;
  return "";
}

// The record's time base: tau0 from uniform stamps (gaps and jitter are errors naming the line)
// or the fixed rate, and the time of the first row.
struct TimeBase {
  double tau0_s = 0, t_first_s = 0;
  std::string description, note;
};

TimeBase time_base(const AllanRequest& q, const std::string& time, const ColumnLoad& load, const TextTableReader* text,
                   long data_line) {
  TimeBase tb;
  if (time.empty()) {
    tb.tau0_s = 1.0 / *q.log.sample_rate_hz;
    tb.description = fmt::format("fixed rate {:g} Hz", *q.log.sample_rate_hz);
  } else {
    const UniformSteps& us = load.uniform;
    const TimeUnit tu = resolve_time_unit(q.log.time_unit.value_or("auto"), time, us.first, us.second - us.first);
    tb.note = tu.note;
    if (!(us.second > us.first))
      throw Error(fmt::format("{}: column '{}': time must increase (first {}, then {})",
                              text ? fmt::format("{}:{}", q.file, data_line + 1) : q.file + ": data row 2", time,
                              us.first, us.second));
    if (us.bad_row != static_cast<std::size_t>(-1)) {
      const bool exact = load.parallel || !text;
      const std::string where = text && exact ? fmt::format("{}:{}", q.file, data_line + static_cast<long>(us.bad_row))
                                              : fmt::format("{}: data row {}", q.file, us.bad_row + 1);
      throw Error(
          fmt::format("{}: column '{}': sampling is not uniform: the time steps by {:.9g} s here after {:.9g} s "
                      "between the first rows; gaps and jitter are not supported",
                      where, time, (us.bad_value - us.bad_prev) * tu.to_s, (us.second - us.first) * tu.to_s));
    }
    tb.tau0_s = (us.last - us.first) / static_cast<double>(load.rows - 1) * tu.to_s;
    tb.t_first_s = us.first * tu.to_s;
    tb.description = fmt::format("column '{}' ({})", time, tu.name);
  }
  if (!(tb.tau0_s > 0) || !std::isfinite(tb.tau0_s))
    throw Error(fmt::format("sample interval {} s is not positive", tb.tau0_s));
  return tb;
}

// The rows [lo, hi) inside the window from_s .. to_s (all rows without one). Uniform stamps: row i
// is at t_first + i tau0 (the middle of its interval at a fixed rate).
std::pair<std::size_t, std::size_t> window_rows(const AllanRequest& q, bool fixed_rate, const TimeBase& tb,
                                                std::size_t rows) {
  std::size_t lo_i = 0, hi_i = rows;
  if (!q.log.from_s && !q.log.to_s) return {lo_i, hi_i};
  const double from = q.log.from_s.value_or(-1e300), to = q.log.to_s.value_or(1e300);
  auto t_at = [&](std::size_t i) {
    return fixed_rate ? (static_cast<double>(i) + 0.5) * tb.tau0_s : tb.t_first_s + static_cast<double>(i) * tb.tau0_s;
  };
  while (lo_i < hi_i && t_at(lo_i) < from) ++lo_i;
  while (hi_i > lo_i && t_at(hi_i - 1) > to) --hi_i;
  if (hi_i - lo_i < 3)
    throw Error::about(
        "from_s",
        fmt::format("the window from_s {} s to to_s {} s holds {} rows: at least 3 are needed", from, to, hi_i - lo_i),
        {"to_s"});
  return {lo_i, hi_i};
}

// One channel: its rows of the window scaled to SI, integrated in place (rate) or detrended
// (angle), analysed and fitted (IEEE 952 at the request's confidence).
AllanChannel analyse_channel(const AllanRequest& q, ChannelPlan& p, std::vector<double> v, std::size_t lo_i,
                             std::size_t hi_i, double tau0_s, const std::vector<Estimator>& estimators,
                             const TauSet& taus, const std::function<void(double)>& progress) {
  const bool rate_input = q.input == "rate";
  if (lo_i > 0 || hi_i < v.size()) {
    v.erase(v.begin() + static_cast<std::ptrdiff_t>(hi_i), v.end());
    v.erase(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(lo_i));
  }
  const double f = p.out.increments ? p.to_si / tau0_s : p.to_si;
  if (!rate_input)
    for (double& x : v) x *= f;
  const PhaseRecord x = rate_input ? phase_from_rate(std::move(v), tau0_s, f) : phase_from_angle(std::move(v), tau0_s);
  p.out.analysis = analyse(x, estimators, taus, q.confidence, progress);
  GyroFitOptions fo;
  fo.gauss_markov_terms = q.gm_terms;
  fo.confidence = q.confidence;
  p.out.fit = fit_gyro_noise(x, p.out.analysis, fo);
  return std::move(p.out);
}

}  // namespace

AllanResult run_allan(const AllanRequest& q) {
  AllanResult out;
  if (!q.plot_unit.empty()) {  // checked before the analysis runs
    if (!units::unit_factor(units::UnitKind::rate, q.plot_unit))
      throw Error::about("plot_unit", fmt::format("plot_unit '{}': expected {}", q.plot_unit,
                                                  units::unit_names(units::UnitKind::rate)));
    out.plot_units = allan_units("rate", q.plot_unit);
  }
  const bool rate_input = q.input == "rate";
  if (q.input != "rate" && q.input != "angle")
    throw Error::about("input", fmt::format("input: expected rate or angle, got '{}'", q.input));
  const auto estimators = parse_estimator_list(q.estimators);
  const TauSet taus = parse_tau_set(q.taus);
  if (q.log.sample_rate_hz && q.log.time_column && *q.log.time_column != "none")
    throw Error::about("sample_rate_hz", "give either sample_rate_hz or time_column, not both", {"time_column"});
  if (!(q.confidence > 0 && q.confidence < 1))
    throw Error::about("confidence", fmt::format("confidence must be in (0, 1), got {}", q.confidence));

  // The channels, their units and the columns to read.
  std::unique_ptr<ColumnSource> src = open_log(q.file, log_format(q.log));
  out.format = src->kind();
  check_unit_columns(q.log.units, *src);
  const std::string time = time_column(q, *src);
  if (time.empty() && !(q.log.sample_rate_hz && *q.log.sample_rate_hz > 0))
    throw Error::about("sample_rate_hz", "the sample interval is unknown: give sample_rate_hz F or time_column NAME",
                       {"time_column"});
  std::vector<ChannelPlan> plans;
  std::vector<std::size_t> cols;
  for (const std::string& c : channel_columns(q, *src, time)) {
    plans.push_back(plan_channel(q, c, plans.size(), rate_input));
    cols.push_back(src->column_index(c));
    if (plans.back().out.unit_from != "given")
      out.notes.push_back(fmt::format("column '{}' read in {} ({}{})", c, plans.back().out.unit,
                                      plans.back().out.unit_from == "default" ? "the default; " : "from its name; ",
                                      "give unit to say otherwise"));
  }
  if (!rate_input && plans.size() != 1) throw Error::about("input", "input angle: analyse one column at a time");
  if (!time.empty()) cols.push_back(src->column_index(time));

  // Read every column at once (the time column checked for uniform steps as it is read, not kept).
  ColumnLoadOptions lo;
  lo.spare = 1;
  lo.threads = q.threads;
  lo.progress = q.read_progress;
  if (!time.empty()) lo.uniform_column = cols.size() - 1;
  const auto* text = dynamic_cast<const TextTableReader*>(src.get());
  const long data_line = text ? text->data_line() : 1;
  ColumnLoad load = load_columns(*src, cols, lo);
  if (load.rows < 3) throw Error(fmt::format("{}: {} data rows: at least 3 are needed", q.file, load.rows));
  const TimeBase tb = time_base(q, time, load, text, data_line);
  if (!tb.note.empty()) out.notes.push_back(tb.note);
  if (!time.empty()) load.values.pop_back();
  out.tau0_s = tb.tau0_s;
  out.time = tb.description;
  const auto rows_window = window_rows(q, time.empty(), tb, load.rows);   // not a structured binding: the
  const std::size_t lo_i = rows_window.first, hi_i = rows_window.second;  // lambda below captures them (clang 14)
  out.samples = hi_i - lo_i;

  // Channels in parallel.
  out.channels.resize(plans.size());
  std::vector<std::exception_ptr> errors(plans.size());
  std::atomic<std::size_t> next{0};
  std::mutex progress_mutex;
  std::vector<double> done(plans.size(), 0.0);
  auto work = [&] {
    for (std::size_t k; (k = next++) < plans.size();) {
      try {
        std::function<void(double)> progress;
        if (q.analysis_progress)
          progress = [&, k](double fr) {
            std::lock_guard lock(progress_mutex);
            done[k] = fr;
            double s = 0;
            for (double d : done) s += d;
            q.analysis_progress(s / static_cast<double>(done.size()));
          };
        out.channels[k] =
            analyse_channel(q, plans[k], std::move(load.values[k]), lo_i, hi_i, out.tau0_s, estimators, taus, progress);
      } catch (const Error& e) {  // the analysis does not know the file or the column: name them
        errors[k] = std::make_exception_ptr(
            Error(fmt::format("{}: column '{}': {}", q.file, quote_input(plans[k].out.column), e.what())));
      } catch (...) {
        errors[k] = std::current_exception();
      }
    }
  };
  const unsigned hw = q.threads ? q.threads : std::max(1u, std::thread::hardware_concurrency());
  const unsigned n_threads = static_cast<unsigned>(std::min<std::size_t>(hw, plans.size()));
  {
    std::vector<std::thread> pool;
    for (unsigned i = 1; i < n_threads; ++i) pool.emplace_back(work);
    work();
    for (auto& th : pool) th.join();
  }
  for (auto& e : errors)
    if (e) std::rethrow_exception(e);
  return out;
}

namespace {

// The axis a column names: its last x, y or z before the unit suffix (gx_dph, dtheta_x_rad,
// field.angular_velocity.y), else its position in the triad.
std::string axis_of(const std::string& column, std::size_t position) {
  std::size_t suffix = 0;
  unit_from_name(column, &suffix);
  std::string_view stem(column);
  stem.remove_suffix(suffix);
  if (!stem.empty()) {
    const char last = static_cast<char>(std::tolower(static_cast<unsigned char>(stem.back())));
    if (last == 'x' || last == 'y' || last == 'z') return std::string(1, last);
  }
  return std::string(1, "xyz"[position % 3]);
}

}  // namespace

std::string allan_noise_block(const AllanResult& r, const std::string& source) {
  std::string out;
  std::size_t fitted = 0;
  const bool several = r.channels.size() > 1;
  std::size_t n_gyro = 0, n_accel = 0;
  for (const auto& c : r.channels) {
    if (!c.fit) continue;
    ++fitted;
    const bool accel = c.sensor == "accel";
    const std::size_t pos = accel ? n_accel++ : n_gyro++;
    // Built piece by piece: `"." + std::string` here trips a GCC 12 -Wrestrict false positive.
    std::string table = accel ? "accel.noise" : "gyro.noise";
    if (several) {
      table += '.';
      table += axis_of(c.column, pos);
    }
    const std::string header = fmt::format(
        "{} noise identified by Meridian's Allan analysis (allan_noise_block) from {} column '{}' ({} samples, tau0 = "
        "{:.6g} s)\n"
        "IEEE Std 952-1997 Annex C fit to OADEV over {:.4g} s .. {:.4g} s, chi2/dof = {:.3g}{}",
        accel ? "Accelerometer" : "Gyro", source, c.column, r.samples, r.tau0_s, c.fit->tau_min_s, c.fit->tau_max_s,
        c.fit->chi2_per_dof,
        several ? "" : "\nPaste into a scenario file; the budget and Monte Carlo requests read it as is.");
    if (!out.empty()) out += '\n';
    out += noise_block_toml(*c.fit, header, table, accel);
  }
  if (fitted == 0) throw Error::about("noise_block", "noise_block: too few tau for a noise fit");
  return out;
}

std::string allan_kalibr_yaml(const AllanResult& r, const std::string& source) {
  // The largest value over each triad's axes (Kalibr takes one number per sensor). A random walk
  // left out as not significant is written as its upper bound.
  struct Worst {
    double density = 0, walk = 0;
    bool walk_bound = false, any = false;
  } gyro, accel;
  for (const auto& c : r.channels) {
    if (!c.fit) continue;
    Worst& w = c.sensor == "accel" ? accel : gyro;
    w.any = true;
    w.density = std::max(w.density, c.fit->arw_rad_sqrt_s);
    for (const auto& p : c.fit->parameters)
      if (p.name == "rate_random_walk") {
        const double v = p.fitted ? p.value : p.upper_bound;
        if (v > w.walk) {
          w.walk = v;
          w.walk_bound = !p.fitted;
        }
      }
  }
  if (!gyro.any && !accel.any) throw Error("yaml: no channel has a noise fit");
  std::string out = fmt::format(
      "# IMU noise for Kalibr / imu_utils, identified by Meridian's Allan analysis (allan_kalibr_yaml) from {} ({} "
      "samples)\n"
      "# noise density = IEEE 952 N (white noise), random walk = IEEE 952 K (the +1/2 slope), the largest over the "
      "axes\n",
      source, r.samples);
  auto put = [&](const char* sensor, const Worst& w, const char* d_unit, const char* w_unit) {
    if (!w.any) return;
    out += fmt::format("{}_noise_density: {:.6e}  # {}\n", sensor, w.density, d_unit);
    out += fmt::format("{}_random_walk: {:.6e}  # {}{}\n", sensor, w.walk, w_unit,
                       w.walk_bound ? "; not resolved by the record: an upper bound" : "");
  };
  put("gyroscope", gyro, "rad/s/sqrt(Hz)", "rad/s^2/sqrt(Hz)");
  put("accelerometer", accel, "m/s^2/sqrt(Hz)", "m/s^3/sqrt(Hz)");
  out += fmt::format("update_rate: {:.6g}  # Hz\n", 1.0 / r.tau0_s);
  return out;
}

}  // namespace meridian::allan
