// Tables, JSON and gnuplot output for `meridian allan`.
#include "meridian/report/allan_report.hpp"

#include <fmt/format.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numbers>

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

const char* method_name(allan::NoiseId::Method m) {
  switch (m) {
    case allan::NoiseId::Method::lag1_acf:
      return "lag1_acf";
    case allan::NoiseId::Method::b1_ratio:
      return "b1_ratio";
    case allan::NoiseId::Method::inherited:
      return "inherited";
  }
  return "?";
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

std::string allan_json(const allan::AllanAnalysis& a, const AllanUnits& u, const allan::GyroNoiseFit* fit) {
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
    method.push_back(method_name(n.method));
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
  return detail::document(std::move(j), 1);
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
  return out;
}

void allan_plot(const std::string& path, const allan::AllanAnalysis& a, const AllanUnits& u,
                const allan::GyroNoiseFit* fit, const std::string& title) {
  std::string s;
  s += "set logscale xy\nset format x '10^{%T}'\nset format y '10^{%T}'\nset grid xtics ytics mxtics mytics\n";
  s += "set key outside right top\nset xlabel 'averaging time τ (s)'\n";
  s += fmt::format("set ylabel {} noenhanced\n", gp_quote(fmt::format("deviation ({})", u.rate_name)));
  s += fmt::format("set title {} noenhanced\n", gp_quote(title));
  // y range from the plotted points and their intervals, so that the noise lines do not stretch it.
  double ymin = 1e300, ymax = 0;
  for (const auto& c : a.curves)
    if (!allan::is_angle_statistic(c.estimator))
      for (std::size_t k = 0; k < a.m.size(); ++k)
        if (c.deviation[k]) {
          ymin = std::min(ymin, (c.lo[k] && std::isfinite(*c.lo[k]) ? *c.lo[k] : *c.deviation[k]) / u.rate);
          ymax = std::max(ymax, (c.hi[k] && std::isfinite(*c.hi[k]) ? *c.hi[k] : *c.deviation[k]) / u.rate);
        }
  if (ymax > 0) s += fmt::format("set yrange [{:.6g}:{:.6g}]\n", ymin / 3, ymax * 3);
  std::string plots;
  int idx = 0;
  for (const auto& c : a.curves) {
    if (allan::is_angle_statistic(c.estimator)) continue;  // an angle, not on the rate axis
    s += fmt::format("$d{} << EOD\n", idx);
    for (std::size_t k = 0; k < a.m.size(); ++k)
      if (c.deviation[k]) {
        const double d = *c.deviation[k] / u.rate;  // no interval (no EDF): a bar of zero length
        s += fmt::format("{:.9g} {:.9g} {:.9g} {:.9g}\n", tau_of(a, c, k), d, c.lo[k] ? *c.lo[k] / u.rate : d,
                         c.hi[k] ? *c.hi[k] / u.rate : d);
      }
    s += "EOD\n";
    const std::string name(allan::estimator_name(c.estimator));
    plots += fmt::format(
        "{0}$d{1} using 1:2:3:4 with yerrorbars pt 7 ps 0.5 lc {3} title {2}, $d{1} using 1:2 with lines notitle lc "
        "{3}",
        plots.empty() ? "" : ", ", idx, gp_quote(name), idx + 1);
    ++idx;
  }
  if (plots.empty())  // before the fit lines, which would otherwise start the list with a comma
    throw Error("--plot: nothing to plot (TDEV, TTOT, MTIE and TIE rms are angles; add a rate estimator)");
  if (fit) {
    const double r = u.rate;
    auto line = [&](const std::string& expr, const std::string& label) {
      plots += fmt::format(", {} with lines dt 2 lw 1.5 title '{}'", expr, label);
    };
    if (fit->quantization_rad > 0) line(fmt::format("sqrt(3)*{:.9g}/x", fit->quantization_rad / r), "quantization");
    if (fit->arw_rad_sqrt_s > 0) line(fmt::format("{:.9g}/sqrt(x)", fit->arw_rad_sqrt_s / r), "angle random walk");
    if (fit->bias_instability_rad_s > 0)
      line(fmt::format("{:.9g}", std::sqrt(2 * std::numbers::ln2 / std::numbers::pi) * fit->bias_instability_rad_s / r),
           "bias instability");
    if (fit->rrw_rad_s32 > 0) line(fmt::format("{:.9g}*sqrt(x/3)", fit->rrw_rad_s32 / r), "rate random walk");
    if (fit->rate_ramp_rad_s2 > 0) line(fmt::format("{:.9g}*x/sqrt(2)", fit->rate_ramp_rad_s2 / r), "rate ramp");
    int g = 0;
    for (const auto& t : fit->gauss_markov) {
      // Gauss-Markov Allan deviation, as in gyro_allan.cpp (closed form; fine at plotted tau).
      const double q = t.psd_rad2_s3 / (r * r), k = t.correlation_time_s;
      line(fmt::format("sqrt({0:.9g}*{1:.9g}**2/x*(1-{1:.9g}/(2*x)*(3-4*exp(-x/{1:.9g})+exp(-2*x/{1:.9g}))))", q, k),
           fmt::format("Gauss-Markov {}", ++g));
    }
    // Total model: sample the fitted Allan variance on the analysis tau.
    s += "$model << EOD\n";
    for (double tau : a.tau_s) s += fmt::format("{:.9g} {:.9g}\n", tau, std::sqrt(fit->avar(tau)) / r);
    s += "EOD\n";
    plots += ", $model using 1:2 with lines lw 2 lc rgb 'black' title 'fitted model'";
  }
  s += "plot " + plots + "\n";
  run_gnuplot(path, "size 1000,700 enhanced font 'sans,11'", s);
}

}  // namespace meridian::inline report
