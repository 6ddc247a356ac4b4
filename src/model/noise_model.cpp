// Noise model: presets, components, and the exact interval-mean covariance (noise_model.hpp).
#include "meridian/model/noise_model.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>

#include "meridian/core/error.hpp"
#include "meridian/core/units.hpp"
#include "meridian/model/detail/noise_math.hpp"

namespace meridian::inline model {

namespace u = units;

bool NoiseModel::empty() const {
  bool any_gm = false;
  for (const auto& g : gauss_markov) any_gm = any_gm || g.psd_rad2_s3 > 0.0;
  return arw_rad_sqrt_s == 0.0 && !any_gm && rrw_rad_s32 == 0.0 && quantization_rad == 0.0 &&
         turn_on_bias_rad_s == 0.0 && scale_factor_sigma == 0.0;
}

GaussMarkovTerm gauss_markov_preset(const std::string& name) {
  // Rhoades (1972) p. 8: drift-rate PSD N of the three gyro classes, correlation time k = 24 h.
  double n_arcmin2_per_h3 = 0.0;
  if (name == "production")
    n_arcmin2_per_h3 = 0.0735;
  else if (name == "state_of_the_art")
    n_arcmin2_per_h3 = 0.0368;
  else if (name == "future")
    n_arcmin2_per_h3 = 0.00735;
  else
    throw Error("unknown Gauss-Markov preset '" + name + "'; valid presets: production, state_of_the_art, future");
  GaussMarkovTerm t;
  t.psd_rad2_s3 = n_arcmin2_per_h3 * u::arcmin2_per_h3;
  t.correlation_time_s = 24.0 * u::hour;
  t.start = GaussMarkovStart::stationary;
  t.preset = name;
  t.label = "gauss_markov";
  return t;
}

std::vector<GaussMarkovTerm> bias_instability_terms(const BiasInstability& b) {
  if (!(b.b_rad_s > 0) || !(b.tau_min_s > 0) || !(b.tau_max_s > b.tau_min_s) || b.terms_per_decade < 1)
    throw Error("bias instability needs B > 0, 0 < tau_min < tau_max and terms_per_decade >= 1");
  const double decades = std::log10(b.tau_max_s / b.tau_min_s);
  const int n = std::max(1, static_cast<int>(std::ceil(decades * b.terms_per_decade - 1e-9))) + 1;
  const double ln_rho = std::log(b.tau_max_s / b.tau_min_s) / (n - 1 > 0 ? n - 1 : 1);
  // Each term: variance B^2 ln(rho)/pi (file comment of noise_model.hpp), i.e. PSD N = 2 var / k.
  const double var = b.b_rad_s * b.b_rad_s * ln_rho / u::pi;
  std::vector<GaussMarkovTerm> out;
  for (int m = 0; m < n; ++m) {
    GaussMarkovTerm t;
    t.correlation_time_s = b.tau_min_s * std::exp(ln_rho * m);
    t.psd_rad2_s3 = 2.0 * var / t.correlation_time_s;
    t.start = GaussMarkovStart::stationary;
    out.push_back(t);
  }
  return out;
}

std::vector<NoiseComponent> additive_components(const NoiseModel& m) {
  std::vector<NoiseComponent> out;
  if (m.arw_rad_sqrt_s > 0) {
    NoiseModel c;
    c.arw_rad_sqrt_s = m.arw_rad_sqrt_s;
    out.push_back({"white", c});
  }
  for (const auto& g : m.gauss_markov) {
    if (!(g.psd_rad2_s3 > 0)) continue;
    NoiseModel c;
    c.gauss_markov.push_back(g);
    out.push_back({g.label, c});
  }
  if (m.rrw_rad_s32 > 0) {
    NoiseModel c;
    c.rrw_rad_s32 = m.rrw_rad_s32;
    out.push_back({"rate_random_walk", c});
  }
  if (m.quantization_rad > 0) {
    NoiseModel c;
    c.quantization_rad = m.quantization_rad;
    out.push_back({"quantization", c});
  }
  if (m.turn_on_bias_rad_s > 0) {
    NoiseModel c;
    c.turn_on_bias_rad_s = m.turn_on_bias_rad_s;
    out.push_back({"turn_on_bias", c});
  }
  return out;
}

namespace {

bool same_instant(double a, double b) { return std::abs(a - b) <= 1e-9 * std::max(1.0, std::abs(a)); }

// Integral of min(u, v) over [0, x] x [0, y] (rate random walk autocovariance / K^2).
double min_integral(double x, double y) {
  const double s = std::min(x, y), l = std::max(x, y);
  return 0.5 * s * s * l - s * s * s / 6.0;
}

// Integral of e^{-|u-v|/k} over [a,b] x [c,d]: G(b-c) + G(a-d) - G(a-c) - G(b-d) with
// G(x) = k^2 h(|x|/k), h(y) = y - 1 + e^{-y} (G'' = e^{-|x|/k}; the constant k^2 is dropped).
double exp_kernel_integral(double a, double b, double c, double d, double k) {
  auto G = [k](double x) { return k * k * noise_math::h1(std::abs(x) / k); };
  return G(b - c) + G(a - d) - G(a - c) - G(b - d);
}

// (1/T) integral of e^{-u/k} over [a, b].
double exp_mean(double a, double b, double k) { return k * std::exp(-a / k) * (-std::expm1(-(b - a) / k)) / (b - a); }

// The components' covariances of the means over [a, b] and [c, d] (times from the start of the
// sequence), each divided by Ti Tj = (b - a)(d - c).

// White rate noise: E[n(u) n(v)] = arw^2 delta(u - v) -> arw^2 |overlap| / (Ti Tj).
double white_mean_covariance(double arw2, double a, double b, double c, double d) {
  return arw2 * std::max(0.0, std::min(b, d) - std::max(a, c)) / ((b - a) * (d - c));
}

// Gauss-Markov: R(u, v) = (N k/2) (e^{-|u-v|/k} - [zero start] e^{-(u+v)/k}).
double gauss_markov_mean_covariance(const GaussMarkovTerm& g, double a, double b, double c, double d) {
  double c_ij = stationary_gauss_markov_mean_covariance(g, a, b, c, d);
  if (g.start == GaussMarkovStart::zero) {
    const double k = g.correlation_time_s;
    c_ij -= g.stationary_variance() * exp_mean(a, b, k) * exp_mean(c, d, k);
  }
  return c_ij;
}

// Rate random walk: R(u, v) = K^2 min(u, v), started at t = 0.
double rrw_mean_covariance(double K2, double a, double b, double c, double d) {
  return K2 * (min_integral(b, d) - min_integral(a, d) - min_integral(b, c) + min_integral(a, c)) / ((b - a) * (d - c));
}

// Quantisation: mean error (e(t0) - e(t1)) / T, independent read-out errors of variance q^2/12.
double quantization_mean_covariance(double q2_12, double a, double b, double c, double d) {
  const double shared = same_instant(a, c) - same_instant(a, d) - same_instant(b, c) + same_instant(b, d);
  return q2_12 * shared / ((b - a) * (d - c));
}

}  // namespace

double stationary_gauss_markov_mean_covariance(const GaussMarkovTerm& g, double a, double b, double c, double d) {
  if (!(g.psd_rad2_s3 > 0)) return 0.0;
  return g.stationary_variance() * exp_kernel_integral(a, b, c, d, g.correlation_time_s) / ((b - a) * (d - c));
}

Eigen::MatrixXd interval_mean_covariance(const NoiseModel& m, std::span<const double> t0_s,
                                         std::span<const double> t1_s, std::span<const int> position) {
  const std::size_t n = t0_s.size();
  if (t1_s.size() != n || position.size() != n)
    throw Error(
        fmt::format("interval_mean_covariance: {} starts, {} ends and {} positions", n, t1_s.size(), position.size()));
  for (std::size_t i = 0; i < n; ++i)
    if (!(t0_s[i] >= 0) || !(t1_s[i] > t0_s[i]))
      throw Error(
          fmt::format("interval_mean_covariance: interval {} is [{}, {}] s; need 0 <= t0 < t1", i, t0_s[i], t1_s[i]));
  Eigen::MatrixXd S = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(n));
  const double arw2 = m.arw_rad_sqrt_s * m.arw_rad_sqrt_s;
  const double K2 = m.rrw_rad_s32 * m.rrw_rad_s32;
  const double q2_12 = m.quantization_rad * m.quantization_rad / 12.0;
  const double b2 = m.turn_on_bias_rad_s * m.turn_on_bias_rad_s;
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = 0; j <= i; ++j) {
      const double a = t0_s[i], b = t1_s[i], c = t0_s[j], d = t1_s[j];
      double s = 0.0;
      if (arw2 > 0) s += white_mean_covariance(arw2, a, b, c, d);
      for (const auto& g : m.gauss_markov)
        if (g.psd_rad2_s3 > 0) s += gauss_markov_mean_covariance(g, a, b, c, d);
      if (K2 > 0) s += rrw_mean_covariance(K2, a, b, c, d);
      if (q2_12 > 0) s += quantization_mean_covariance(q2_12, a, b, c, d);
      if (b2 > 0 && position[i] == position[j]) s += b2;
      S(i, j) = S(j, i) = s;
    }
  }
  return S;
}

SampledMeanCovariance sampled_mean_covariance_terms(const NoiseModel& m, double dt) {
  if (!(dt > 0) || !std::isfinite(dt))
    throw Error(fmt::format("sampled_mean_covariance_terms: sample interval {} s; need a finite dt > 0", dt));
  // The first two sample intervals [0, dt], [dt, 2 dt]: lag 0 is (0, 0), lag 1 is (0, 1).
  const double a = 0.0, b = dt, c = dt, d = 2.0 * dt;
  SampledMeanCovariance out;
  const double arw2 = m.arw_rad_sqrt_s * m.arw_rad_sqrt_s;
  const double q2_12 = m.quantization_rad * m.quantization_rad / 12.0;
  if (arw2 > 0) out.lag0_rad2_s2 += white_mean_covariance(arw2, a, b, a, b);
  if (q2_12 > 0) {
    out.lag0_rad2_s2 += quantization_mean_covariance(q2_12, a, b, a, b);
    out.lag1_rad2_s2 += quantization_mean_covariance(q2_12, a, b, c, d);
  }
  for (const auto& g : m.gauss_markov) {
    SampledMeanCovariance::GaussMarkovLags l;
    if (g.psd_rad2_s3 > 0) {
      l.c0_rad2_s2 = stationary_gauss_markov_mean_covariance(g, a, b, a, b);
      l.c1_rad2_s2 = stationary_gauss_markov_mean_covariance(g, a, b, c, d);
      l.q = std::exp(-dt / g.correlation_time_s);
    }
    out.gauss_markov.push_back(l);
  }
  if (const double K2 = m.rrw_rad_s32 * m.rrw_rad_s32; K2 > 0) {
    // Disjoint intervals: K^2 times the earlier one's mid-time (dt/2 here); the same interval: K^2
    // (tau - dt/6). The slope is K^2 itself; the diagonal's excess is lag 0 less lag 1.
    out.rrw_slope_rad2_s3 = K2;
    out.rrw_lag0_rad2_s2 = rrw_mean_covariance(K2, a, b, a, b) - rrw_mean_covariance(K2, a, b, c, d);
  }
  out.turn_on_bias_rad2_s2 = m.turn_on_bias_rad_s * m.turn_on_bias_rad_s;
  return out;
}

Eigen::MatrixXd interval_mean_covariance(const NoiseModel& m, std::span<const double> t0_s,
                                         std::span<const double> t1_s) {
  std::vector<int> pos(t0_s.size());
  for (std::size_t i = 0; i < pos.size(); ++i) pos[i] = static_cast<int>(i);
  return interval_mean_covariance(m, t0_s, t1_s, pos);
}

Eigen::MatrixXd sampled_mean_covariance(const NoiseModel& m, const Schedule& sched) {
  sched.validate();
  std::vector<double> t0, t1;
  for (std::size_t k = 0; k < sched.size(); ++k) {
    t0.push_back(sched.start_s(k));
    t1.push_back(sched.end_s(k));
  }
  // The n_k sample intervals [t_j - dt/2, t_j + dt/2] tile [start_k, end_k] exactly, so the mean of
  // the sample means is the continuous mean over the dwell (for every component, quantisation too:
  // its increments telescope).
  return interval_mean_covariance(m, t0, t1);
}

NoiseModel white_gauss_markov_rrw_model(double arw, double gm_sigma, double gm_tau, double rrw) {
  auto ok = [](double v) { return std::isfinite(v) && v >= 0.0; };
  if (!ok(arw) || !ok(gm_sigma) || !ok(gm_tau) || !ok(rrw))
    throw Error(
        fmt::format("noise model: every parameter must be finite and >= 0 (ARW {}, GM sigma {}, tau {}, RRW {})", arw,
                    gm_sigma, gm_tau, rrw));
  if (gm_sigma > 0 && !(gm_tau > 0)) throw Error("noise model: a Gauss-Markov drift needs a correlation time > 0 s");
  NoiseModel m;
  m.arw_rad_sqrt_s = arw;
  if (gm_sigma > 0) {
    GaussMarkovTerm gm;
    gm.correlation_time_s = gm_tau;
    gm.psd_rad2_s3 = 2.0 * gm_sigma * gm_sigma / gm_tau;  // stationary sigma^2 = N k / 2
    gm.start = GaussMarkovStart::stationary;
    gm.label = "gauss_markov";
    m.gauss_markov.push_back(gm);
  }
  m.rrw_rad_s32 = rrw;
  return m;
}

}  // namespace meridian::inline model
