// Tables, JSON and gnuplot output for `meridian allan`.
#include "meridian/report/allan_report.hpp"
#include "meridian/report/output.hpp"

#include <fmt/format.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <algorithm>
#include <functional>

#include "meridian/core/error.hpp"
#include "meridian/io/atomic_file.hpp"
#include "meridian/core/units.hpp"
#include "meridian/report/plot.hpp"
#include "report/detail/json.hpp"

namespace meridian::inline report {

namespace {
using allan::Estimator;

double scale_for(Estimator e, const AllanUnits& u) { return allan::is_angle_statistic(e) ? u.angle : u.rate; }
std::string unit_for(Estimator e, const AllanUnits& u) {
  return allan::is_angle_statistic(e) ? u.angle_name : u.rate_name;
}
// Curve tau (Theo1's differ from the grid), tolerant of a curve built without its own.
double tau_of(const allan::AllanAnalysis& a, const allan::EstimatorCurve& c, std::size_t k) {
  return c.tau_s.size() == a.tau_s.size() ? c.tau_s[k] : a.tau_s[k];
}

nlohmann::json opt_array(const std::vector<std::optional<double>>& v, double scale) {
  nlohmann::json a = nlohmann::json::array();
  for (const auto& x : v) a.push_back(x ? nlohmann::json(*x / scale) : nlohmann::json(nullptr));
  return a;
}

nlohmann::json fit_json(const allan::GyroNoiseFit& f) {
  namespace un = units;
  nlohmann::json g;
  g["method"] = "IEEE Std 952-1997 Annex C, non-negative weighted least squares on the OADEV variances";
  g["arw_dpsh"] = f.arw_rad_sqrt_s / un::deg_per_sqrt_h;
  g["bias_instability_dph"] = f.bias_instability_rad_s / un::deg_per_h;
  g["rrw_dph_per_sqrt_h"] = f.rrw_rad_s32 / un::deg_per_h_sqrt_h;
  g["quantization_q_arcsec"] = f.quantization_rad / un::arcsec;
  g["rate_ramp_dph_per_h"] = f.rate_ramp_rad_s2 / (un::deg_per_h / un::hour);
  g["gauss_markov"] = nlohmann::json::array();
  for (const auto& t : f.gauss_markov)
    g["gauss_markov"].push_back(
        {{"psd_arcmin2_per_h3", t.psd_rad2_s3 / un::arcmin2_per_h3}, {"correlation_time_s", t.correlation_time_s}});
  g["tau_min_s"] = f.tau_min_s;
  g["tau_max_s"] = f.tau_max_s;
  g["n_points"] = f.n_points;
  g["chi2_per_dof"] = f.chi2_per_dof;
  return g;
}
}  // namespace

namespace detail {
json allan_json_value(const allan::AllanAnalysis& a, const AllanUnits& u, const allan::GyroNoiseFit* fit) {
  nlohmann::json j;
  j["tau0_s"] = a.tau0_s;
  j["n_phase_points"] = a.n_phase;
  j["confidence"] = a.confidence;
  j["deviation_unit"] = u.rate_name;
  j["tdev_unit"] = u.angle_name;
  j["tau_s"] = a.tau_s;
  j["m"] = a.m;
  nlohmann::json alpha = nlohmann::json::array(), type = nlohmann::json::array(), method = nlohmann::json::array();
  for (const auto& n : a.noise) {
    alpha.push_back(n.alpha);
    type.push_back(allan::noise_name(n.alpha));
    method.push_back(std::string(allan::noise_id_method_name(n.method)));
  }
  j["noise_alpha"] = alpha;
  j["noise_type"] = type;
  j["noise_id_method"] = method;
  j["n_terms"] = j["edf"] = j["confidence_bounds"] = j["estimator_tau_s"] = nlohmann::json::object();
  for (const auto& c : a.curves) {
    const std::string name(allan::estimator_name(c.estimator));
    const double s = scale_for(c.estimator, u);
    j[name] = opt_array(c.deviation, s);
    j["n_terms"][name] = c.n_terms;
    j["edf"][name] = opt_array(c.edf, 1.0);
    j["confidence_bounds"][name] = {{"lo", opt_array(c.lo, s)}, {"hi", opt_array(c.hi, s)}};
    if (c.estimator == Estimator::theo1) {  // its own tau: 0.75 m tau0 near each tau_s
      nlohmann::json t = nlohmann::json::array();
      for (std::size_t k = 0; k < a.m.size(); ++k)
        t.push_back(c.deviation[k] ? nlohmann::json(tau_of(a, c, k)) : nlohmann::json(nullptr));
      j["estimator_tau_s"][name] = t;
    }
  }
  j["gyro"] = fit ? fit_json(*fit) : nlohmann::json(nullptr);
  return j;
}
}  // namespace detail

std::string allan_json(const allan::AllanAnalysis& a, const AllanUnits& u, const allan::GyroNoiseFit* fit) {
  return detail::document(detail::allan_json_value(a, u, fit), 1);
}

std::string allan_table(const allan::AllanAnalysis& a, const AllanUnits& u, const allan::GyroNoiseFit* fit) {
  std::string out =
      fmt::format("tau0 = {:.6g} s, {} phase points, confidence {:.3g}\n", a.tau0_s, a.n_phase, a.confidence);
  for (const auto& c : a.curves) {
    const double s = scale_for(c.estimator, u);
    out += fmt::format("\n{} ({})\n{:>14} {:>10} {:>10} {:>13} {:>13} {:>13} {:>9}  {}\n",
                       allan::estimator_name(c.estimator), unit_for(c.estimator, u), "tau_s", "m", "n_terms",
                       "deviation", "lo", "hi", "edf", "noise");
    for (std::size_t k = 0; k < a.m.size(); ++k) {
      if (!c.deviation[k]) continue;
      auto opt = [&](const std::optional<double>& v, double scale, const char* f) {
        return v ? fmt::format(fmt::runtime(f), *v / scale) : std::string("-");
      };
      const std::size_t m = c.factor.size() == a.m.size() ? c.factor[k] : a.m[k];
      out += fmt::format("{:>14.6g} {:>10} {:>10} {:>13.6e} {:>13} {:>13} {:>9}  {}\n", tau_of(a, c, k), m,
                         c.n_terms[k], *c.deviation[k] / s, opt(c.lo[k], s, "{:.6e}"), opt(c.hi[k], s, "{:.6e}"),
                         opt(c.edf[k], 1.0, "{:.4g}"), allan::noise_name(a.noise[k].alpha));
    }
  }
  if (fit) {
    namespace un = units;
    out += fmt::format(
        "\nGyro noise (IEEE Std 952 Annex C fit to OADEV, {} points, {:.3g} s .. {:.3g} s, chi2/dof {:.3g}):\n"
        "  angle random walk  N = {:.6g} deg/sqrt(h)\n  bias instability   B = {:.6g} deg/h (floor 0.664 B)\n"
        "  rate random walk   K = {:.6g} deg/h/sqrt(h)\n  quantization       Q = {:.6g} arcsec\n"
        "  rate ramp          R = {:.6g} deg/h^2\n",
        fit->n_points, fit->tau_min_s, fit->tau_max_s, fit->chi2_per_dof, fit->arw_rad_sqrt_s / un::deg_per_sqrt_h,
        fit->bias_instability_rad_s / un::deg_per_h, fit->rrw_rad_s32 / un::deg_per_h_sqrt_h,
        fit->quantization_rad / un::arcsec, fit->rate_ramp_rad_s2 / (un::deg_per_h / un::hour));
    for (const auto& g : fit->gauss_markov)
      out += fmt::format("  Gauss-Markov       q = {:.6g} arcmin^2/h^3, k = {:.6g} s\n",
                         g.psd_rad2_s3 / un::arcmin2_per_h3, g.correlation_time_s);
  }
  return checked_text(out);
}

namespace {

// ---- plot ----

// A rate unit as angle / time (deg/h = deg per h; m/s^2 = m/s per s), so that each IEEE Std 952
// coefficient is labelled in the units a data sheet uses: N angle/√time, B rate, K rate/√time,
// R rate/time, Q angle (arcsec for gyros, as in the table).
struct RateUnitParts {
  std::string rate, angle, time;
  double time_s = 1.0;
  bool accelerometer = false;
};

RateUnitParts rate_unit_parts(const std::string& rate_name) {
  static const struct {
    const char *name, *canonical, *angle, *time;
    double time_s;
    bool accel;
  } known[] = {{"rad/s", "rad/s", "rad", "s", 1, false},
               {"rad_s", "rad/s", "rad", "s", 1, false},
               {"deg/h", "deg/h", "deg", "h", 3600, false},
               {"deg_h", "deg/h", "deg", "h", 3600, false},
               {"dph", "deg/h", "deg", "h", 3600, false},
               {"deg/s", "deg/s", "deg", "s", 1, false},
               {"arcsec/s", "arcsec/s", "arcsec", "s", 1, false},
               {"arcsec/h", "arcsec/h", "arcsec", "h", 3600, false},
               {"m/s^2", "m/s^2", "m/s", "s", 1, true},
               {"m_s2", "m/s^2", "m/s", "s", 1, true},
               {"mps2", "m/s^2", "m/s", "s", 1, true},
               {"m/s²", "m/s^2", "m/s", "s", 1, true}};
  for (const auto& k : known)
    if (rate_name == k.name) return {k.canonical, k.angle, k.time, k.time_s, k.accel};
  const auto slash = rate_name.rfind('/');
  if (slash != std::string::npos && (rate_name.substr(slash) == "/s" || rate_name.substr(slash) == "/h"))
    return {rate_name, rate_name.substr(0, slash), rate_name.substr(slash + 1), rate_name.back() == 'h' ? 3600.0 : 1.0,
            false};
  const bool accel = rate_name == "g" || rate_name == "mg" || rate_name == "ug";
  return {rate_name, rate_name + "·s", "s", 1.0, accel};  // a unit without a time: its integral over seconds
}

// "rate/time" written as one power where the rate ends in that time: deg/h per h = deg/h².
std::string per_time(const RateUnitParts& p) {
  const std::string t = "/" + p.time;
  if (p.rate.size() > t.size() && p.rate.compare(p.rate.size() - t.size(), t.size(), t) == 0) return p.rate + "^2";
  if (p.rate.size() > 4 && p.rate.compare(p.rate.size() - 4, 4, "/s^2") == 0)
    return p.rate.substr(0, p.rate.size() - 1) + "3";
  return p.rate + t;
}

std::string value3(double v) { return fmt::format("{:#.3g}", v); }

// One fitted IEEE Std 952 term: its key label with value and unit, its Allan variance (SI), and
// its own colour and dash type (the same term looks the same in every plot).
struct FitTerm {
  std::string label;
  std::function<double(double)> avar;
  PlotColour colour;
  const char* dash;  ///< gnuplot dashtype
};

std::vector<FitTerm> fit_terms(const allan::GyroNoiseFit& f, const AllanUnits& u) {
  namespace un = units;
  const RateUnitParts p = rate_unit_parts(u.rate_name);
  const double r = u.rate, t = p.time_s, sqrt_t = std::sqrt(t);
  const bool gyro = !p.accelerometer;
  std::vector<FitTerm> out;
  if (f.quantization_rad > 0) {
    const double q = f.quantization_rad;
    const std::string value = gyro && un::unit_factor(un::UnitKind::angle, p.angle)
                                  ? value3(q / un::arcsec) + " arcsec"
                                  : value3(q / (r * t)) + " " + unit_label(p.angle);
    out.push_back(
        {"quantisation Q = " + value, [q](double tau) { return 3 * q * q / (tau * tau); }, PlotColour::sky, "3"});
  }
  if (f.arw_rad_sqrt_s > 0) {
    const double n = f.arw_rad_sqrt_s;
    out.push_back({fmt::format("{} random walk N = {} {}/√{}", gyro ? "angle" : "velocity", value3(n / (r * sqrt_t)),
                               unit_label(p.angle), p.time),
                   [n](double tau) { return n * n / tau; }, PlotColour::vermillion, "2"});
  }
  if (f.bias_instability_rad_s > 0) {
    const double b = f.bias_instability_rad_s;
    out.push_back({fmt::format("bias instability B = {} {}", value3(b / r), unit_label(p.rate)),
                   [b](double) { return 2 * std::numbers::ln2 / std::numbers::pi * b * b; }, PlotColour::green, "4"});
  }
  if (f.rrw_rad_s32 > 0) {
    const double k = f.rrw_rad_s32;
    out.push_back({fmt::format("{} random walk K = {} {}/√{}", gyro ? "rate" : "acceleration", value3(k / r * sqrt_t),
                               unit_label(p.rate), p.time),
                   [k](double tau) { return k * k * tau / 3; }, PlotColour::purple, "5"});
  }
  if (f.rate_ramp_rad_s2 > 0) {
    const double rr = f.rate_ramp_rad_s2;
    out.push_back(
        {fmt::format("{} ramp R = {} {}", gyro ? "rate" : "acceleration", value3(rr / r * t), unit_label(per_time(p))),
         [rr](double tau) { return rr * rr * tau * tau / 2; }, PlotColour::orange, "(14,6)"});
  }
  for (const auto& g : f.gauss_markov) {
    const double q = g.psd_rad2_s3, k = g.correlation_time_s;
    // Stationary sigma of a first-order Gauss-Markov process driven by white noise of PSD q: sqrt(q k / 2).
    out.push_back({fmt::format("Gauss–Markov σ = {} {}, correlation time {} s", value3(std::sqrt(q * k / 2) / r),
                               unit_label(p.rate), value3(k)),
                   [q, k](double tau) { return allan::gauss_markov_avar(tau, q, k); }, PlotColour::sky, "3"});
  }
  return out;
}

// A term is worth a line when it carries 1 % of the fitted variance somewhere in the fit's range.
bool significant(const FitTerm& term, const allan::GyroNoiseFit& f) {
  const double lo = std::log10(f.tau_min_s), hi = std::log10(std::max(f.tau_max_s, f.tau_min_s));
  for (int i = 0; i <= 60; ++i) {
    const double tau = std::pow(10.0, lo + (hi - lo) * i / 60.0);
    const double total = f.avar(tau);
    if (total > 0 && term.avar(tau) >= 0.01 * total) return true;
  }
  return false;
}

struct DrawnPoint {
  double tau, dev, lo, hi;
};

// The points of one curve in plot units, thinned to at most `per_decade` per decade (a point is
// kept when it lies at least 1/per_decade decade beyond the last kept one; the last always).
std::vector<DrawnPoint> curve_points(const allan::AllanAnalysis& a, const allan::EstimatorCurve& c, double unit,
                                     std::size_t per_decade, std::size_t& total) {
  std::vector<DrawnPoint> all;
  for (std::size_t k = 0; k < a.m.size(); ++k)
    if (c.deviation[k] && std::isfinite(*c.deviation[k])) {
      const double d = *c.deviation[k] / unit;  // no interval (no EDF): a bar of zero length
      const double lo = c.lo[k] && std::isfinite(*c.lo[k]) ? *c.lo[k] / unit : d;
      const double hi = c.hi[k] && std::isfinite(*c.hi[k]) ? *c.hi[k] / unit : d;
      all.push_back({tau_of(a, c, k), d, lo, hi});
    }
  total = all.size();
  if (per_decade == 0 || all.size() < 3) return all;
  const double step = 1.0 / static_cast<double>(per_decade);
  std::vector<DrawnPoint> kept{all.front()};
  for (std::size_t k = 1; k + 1 < all.size(); ++k)
    if (std::log10(all[k].tau / kept.back().tau) >= step * (1 - 1e-9)) kept.push_back(all[k]);
  kept.push_back(all.back());
  return kept;
}

// The axis' name from the families of the rate curves drawn (the estimator table, allan.hpp).
std::string deviation_name(const std::vector<AllanPlotChannel>& channels) {
  using Family = allan::EstimatorFamily;
  bool all_allan = true, all_modified = true, all_hadamard = true;
  for (const auto& ch : channels)
    for (const auto& c : ch.analysis.curves) {
      if (allan::is_angle_statistic(c.estimator)) continue;
      const Family family = allan::estimator_info(c.estimator).family;
      all_allan &= family == Family::allan;
      all_modified &= family == Family::modified;
      all_hadamard &= family == Family::hadamard;
    }
  return all_allan      ? "Allan deviation"
         : all_modified ? "modified Allan deviation"
         : all_hadamard ? "Hadamard deviation"
                        : "deviation";
}

std::string thousands(std::size_t n) {
  const std::string digits = std::to_string(n);
  std::string s;
  for (std::size_t i = 0; i < digits.size(); ++i) {
    if (i > 0 && (digits.size() - i) % 3 == 0) s += ' ';  // a space before each group of three from the right
    s += digits[i];
  }
  return s;
}

// The gnuplot script of an Allan plot as it is built: inline data blocks ($d0, $f1, ...), the
// plot commands, the range of the data drawn and what the notes under the graph say.
struct AllanPlotScript {
  std::string data, plots;
  int block = 0;
  double ymin = 1e300, ymax = 0, xmin = 1e300, xmax = 0;
  std::size_t drawn = 0, total = 0;
  std::vector<std::string> on_top;  ///< the data again, over the fit lines
  std::vector<std::string> hidden;  ///< fit terms below 1 % of the fitted variance
  bool band_shown = false;          ///< a shared key entry for the bands of several channels
  void add(const std::string& p) { plots += (plots.empty() ? "" : ", ") + p; }
};

// A triad: x, y, z in three colours, point types and dash types.
constexpr const char* kChannelDash[] = {"1", "2", "4", "5", "3", "(14,6)"};
constexpr int kChannelPoint[] = {7, 5, 9, 13, 11, 15};

// At most 6 channels, all with one rate unit (they share the axis).
void check_plot_channels(const std::string& path, const std::vector<AllanPlotChannel>& channels) {
  if (channels.empty()) throw Error(path + ": nothing to plot (no channel)");
  if (channels.size() > 6) throw Error(fmt::format("{}: {} channels on one plot; at most 6", path, channels.size()));
  const std::string unit = channels.front().units.rate_name;
  for (const auto& ch : channels)
    if (rate_unit_parts(ch.units.rate_name).rate != rate_unit_parts(unit).rate)
      throw Error(fmt::format("{}: channels in {} and {} cannot share an axis", path, unit, ch.units.rate_name));
}

// One channel: its estimators in the colours its drawn fit terms leave free (black is the sum).
std::vector<PlotColour> estimator_colours(const std::vector<AllanPlotChannel>& channels,
                                          const AllanPlotOptions& options) {
  std::vector<PlotColour> out;
  for (PlotColour c : {PlotColour::blue, PlotColour::sky, PlotColour::orange, PlotColour::purple, PlotColour::green,
                       PlotColour::vermillion}) {
    bool taken = false;
    if (channels.size() == 1 && channels.front().fit && options.fit_lines == AllanPlotOptions::FitLines::terms)
      for (const FitTerm& t : fit_terms(*channels.front().fit, channels.front().units))
        taken |= t.colour == c && significant(t, *channels.front().fit);
    if (!taken) out.push_back(c);
  }
  return out;
}

// The rate curves of every channel (angle statistics are not on the rate axis): data blocks,
// error bars or a shaded band, a key entry each.
void add_deviation_curves(AllanPlotScript& g, const std::string& path, const std::vector<AllanPlotChannel>& channels,
                          const AllanPlotOptions& options) {
  const bool multi = channels.size() > 1;
  const std::vector<PlotColour> estimator_colour = estimator_colours(channels, options);
  for (std::size_t ci = 0; ci < channels.size(); ++ci) {
    const AllanPlotChannel& ch = channels[ci];
    std::size_t ei = 0, n_rate = 0;
    for (const auto& c : ch.analysis.curves) n_rate += !allan::is_angle_statistic(c.estimator);
    if (n_rate == 0)
      throw Error(fmt::format("{}: nothing to plot{} (TDEV, TTOT, MTIE and TIE rms are angles; add a rate estimator)",
                              path, ch.label.empty() ? "" : " for " + ch.label));
    for (const auto& c : ch.analysis.curves) {
      if (allan::is_angle_statistic(c.estimator)) continue;  // an angle, not on the rate axis
      std::size_t n_all = 0;
      const std::vector<DrawnPoint> pts = curve_points(ch.analysis, c, ch.units.rate, options.tau_per_decade, n_all);
      g.drawn += pts.size();
      g.total += n_all;
      if (pts.empty()) continue;
      g.data += fmt::format("$d{} << EOD\n", g.block);
      for (const auto& p : pts) {
        g.data += fmt::format("{:.9g} {:.9g} {:.9g} {:.9g}\n", p.tau, p.dev, p.lo, p.hi);
        g.ymin = std::min(g.ymin, p.lo);
        g.ymax = std::max(g.ymax, p.hi);
        g.xmin = std::min(g.xmin, p.tau);
        g.xmax = std::max(g.xmax, p.tau);
      }
      g.data += "EOD\n";
      const std::string name(allan::estimator_name(c.estimator));
      const std::string key = multi ? ch.label + (n_rate > 1 ? " " + name : "") : name;
      const std::string colour = gp_colour(multi ? series_colour(ci) : estimator_colour[ei % estimator_colour.size()]);
      const char* dash = multi ? kChannelDash[ci] : "1";
      const int point = multi ? kChannelPoint[ci] : kChannelPoint[ei % 6];
      const bool band = pts.size() > 40 || multi;
      const std::string interval = fmt::format("{:.3g} % interval", 100 * ch.analysis.confidence);
      if (band) {  // one band per curve; a triad's bands share one key entry (below)
        g.add(fmt::format("$d{} using 1:3:4 with filledcurves fc {} fs transparent solid 0.2 noborder {}", g.block,
                          colour, multi ? "notitle" : "title " + gp_text(key + ", " + interval)));
        if (multi)
          g.add(fmt::format("$d{} using 1:2 with linespoints lw 2 lc {} dt {} pt {} ps 0.9 pi {} title {}", g.block,
                            colour, dash, point, std::max<std::size_t>(1, pts.size() / 12), gp_text(key)));
        else
          g.add(fmt::format("$d{} using 1:2 with lines lw 2 lc {} title {}", g.block, colour, gp_text(key)));
        g.on_top.push_back(fmt::format("$d{} using 1:2 with lines lw 2 lc {} dt {} notitle", g.block, colour, dash));
        g.band_shown = multi;
      } else {
        g.add(
            fmt::format("$d{0} using 1:2:3:4 with yerrorbars lw 1.5 lc {1} pt {2} ps 0.8 title {3}, $d{0} using 1:2 "
                        "with lines lw 2 lc {1} dt {4} notitle",
                        g.block, colour, point, gp_text(key + " (" + interval + ")"), dash));
      }
      ++g.block;
      ++ei;
    }
  }
  if (g.plots.empty()) throw Error(path + ": nothing to plot (no deviation has a value)");
  if (g.band_shown)
    g.add(fmt::format(
        "keyentry with filledcurves fc rgb '#999999' fs transparent solid 0.35 noborder title {}",
        gp_text(fmt::format("shaded: {:.3g} % confidence interval", 100 * channels.front().analysis.confidence))));
}

// The fitted IEEE 952 lines, sampled 50 per decade over the plotted tau (they do not set the y
// range): each significant term (FitLines::terms) and the sum, per channel.
void add_fit_lines(AllanPlotScript& g, const std::vector<AllanPlotChannel>& channels, const AllanPlotOptions& options) {
  using FitLines = AllanPlotOptions::FitLines;
  const bool multi = channels.size() > 1;
  const double lx0 = std::log10(g.xmin / 1.5), lx1 = std::log10(g.xmax * 1.5);
  const int n_fit = std::max(2, static_cast<int>(std::ceil((lx1 - lx0) * 50)));
  auto fit_block = [&](const std::function<double(double)>& avar, double unit_rate) {
    g.data += fmt::format("$f{} << EOD\n", g.block);
    for (int i = 0; i <= n_fit; ++i) {
      const double tau = std::pow(10.0, lx0 + (lx1 - lx0) * i / n_fit), v = avar(tau);
      if (v > 0 && std::isfinite(v)) g.data += fmt::format("{:.9g} {:.9g}\n", tau, std::sqrt(v) / unit_rate);
    }
    g.data += "EOD\n";
    return fmt::format("$f{}", g.block++);
  };
  for (std::size_t ci = 0; ci < channels.size() && options.fit_lines != FitLines::none; ++ci) {
    const AllanPlotChannel& ch = channels[ci];
    if (!ch.fit) continue;
    const allan::GyroNoiseFit& f = *ch.fit;
    const std::string prefix = multi ? ch.label + " " : "";
    if (options.fit_lines == FitLines::terms)
      for (const FitTerm& t : fit_terms(f, ch.units)) {
        if (!significant(t, f)) {
          g.hidden.push_back(prefix + t.label);
          continue;
        }
        const std::string colour = gp_colour(multi ? series_colour(ci) : t.colour);
        g.add(fmt::format("{} using 1:2 with lines lw 2 lc {} dt {} title {}", fit_block(t.avar, ch.units.rate), colour,
                          t.dash, gp_text(prefix + t.label)));
      }
    const std::string model = fit_block([&f](double tau) { return f.avar(tau); }, ch.units.rate);
    const std::string fit_key = fmt::format("{}IEEE 952 fit{} (τ {:.4g} s – {:.4g} s)", prefix,
                                            multi ? "" : ": sum of the terms", f.tau_min_s, f.tau_max_s);
    if (multi)
      g.add(fmt::format("{} using 1:2 with lines lw 1.2 lc {} dt 3 title {}", model, gp_colour(series_colour(ci)),
                        gp_text(fit_key)));
    else
      g.add(fmt::format("{} using 1:2 with lines lw 2.5 lc {} title {}", model, gp_colour(PlotColour::black),
                        gp_text(fit_key)));
  }
  for (const auto& p : g.on_top) g.add(p);  // the data again, over the fit lines that hide it where they agree
}

// The notes under the graph: how many tau were drawn, which fit terms were not.
std::string plot_notes(const AllanPlotScript& g, const AllanPlotOptions& options) {
  std::string notes;
  if (g.drawn < g.total)
    notes += fmt::format("τ drawn: {} of {} (at most {} per decade, log-spaced); the table and the JSON hold every τ",
                         thousands(g.drawn), thousands(g.total), options.tau_per_decade);
  if (!g.hidden.empty()) {
    std::string h;
    for (const auto& x : g.hidden) h += (h.empty() ? "" : "; ") + x;
    notes += std::string(notes.empty() ? "" : "\n") + "not drawn (below 1 % of the fitted variance): " + h;
  }
  return notes;
}

// Axes, key, labels and ranges.
std::string plot_settings(const AllanPlotScript& g, const std::vector<AllanPlotChannel>& channels,
                          const std::string& title, const std::string& notes) {
  const std::string pretty_unit = unit_label(rate_unit_parts(channels.front().units.rate_name).rate);
  std::string s =
      "set logscale xy\nset format x '10^{%T}'\nset format y '10^{%T}'\nset grid xtics ytics mxtics mytics\n";
  // The key outside on the right, where no curve runs; the graph keeps a fixed width.
  s += "set key at screen 0.67, screen 0.93 left top Left reverse spacing 1.25\nset lmargin at screen 0.08\n"
       "set rmargin at screen 0.64\n";
  s += "set xlabel " + gp_text("averaging time τ (s)") + "\n";
  s += "set ylabel " + gp_text(fmt::format("{} ({})", deviation_name(channels), pretty_unit)) + "\n";
  s += "set title " + gp_text(title) + "\n";
  s += fmt::format("set xrange [{:.6g}:{:.6g}]\n", g.xmin / 1.5, g.xmax * 1.5);
  if (g.ymax > 0) s += fmt::format("set yrange [{:.6g}:{:.6g}]\n", g.ymin / 3, g.ymax * 3);
  if (!notes.empty())
    s += "set bmargin 5\nset label 100 " + gp_text(notes) + " at screen 0.01, screen 0.03 font ',10'\n";
  return s;
}

}  // namespace

void allan_plot_channels(const std::string& path, const std::vector<AllanPlotChannel>& channels,
                         const std::string& title, const AllanPlotOptions& options) {
  check_plot_channels(path, channels);
  AllanPlotScript g;
  add_deviation_curves(g, path, channels, options);
  add_fit_lines(g, channels, options);
  const std::string script =
      g.data + plot_settings(g, channels, title, plot_notes(g, options)) + "plot " + g.plots + "\n";
  run_gnuplot(path, {1250, 720}, script);
}

void allan_plot(const std::string& path, const allan::AllanAnalysis& a, const AllanUnits& u,
                const allan::GyroNoiseFit* fit, const std::string& title) {
  AllanPlotOptions o;
  o.fit_lines = AllanPlotOptions::FitLines::terms;
  allan_plot_channels(path, {{"", a, u, fit}}, title, o);
}

}  // namespace meridian::inline report
