// Static strapdown gyrocompassing (strapdown.hpp; docs/solve.md).
#include "meridian/solve/strapdown.hpp"

#include <array>
#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <vector>

#include "meridian/model/earth.hpp"
#include "meridian/core/error.hpp"
#include "meridian/core/statistics.hpp"
#include "solve/detail/disturbance.hpp"
#include "solve/detail/window_accumulator.hpp"

namespace meridian::inline solve {

namespace u = units;

namespace {

// Window sums, all FRD, time relative to the origin, weighted by the sample interval. Each sum is
// an unevaluated pair hi + lo of doubles, grown by Knuth's TwoSum (Ogita, Rump & Oishi 2005,
// "Accurate sum and dot product", Algorithm 4.4 Sum2): the result is as if summed in twice the
// double precision, the same on every platform, and the twelve sums of a sample vectorise. (A
// long double sum in memory cost about 30 ns a sample in x87 loads and stores, a sixth of a text
// record's solve; on aarch64 it is a software quad.) The finish reads them as long double.
struct Window {
  enum Sum { kT, kSt, kStt, kDth, kDv = kDth + 3, kTdv = kDv + 3, kSums = kTdv + 3 };
  long n = 0;
  std::array<double, kSums> hi{}, lo{};
  double t_first = 0, t_last = 0;
  long line_first = 0, line_last = 0;
  // TwoSum (Knuth, TAOCP vol. 2, 4.2.2): s + e == hi + x exactly, whatever their magnitudes.
  void add(const std::array<double, kSums>& x) {
    for (int i = 0; i < kSums; ++i) {
      const double s = hi[i] + x[i], z = s - hi[i];
      lo[i] += (hi[i] - (s - z)) + (x[i] - z);
      hi[i] = s;
    }
  }
  void merge(const Window& o) {
    if (o.n == 0) return;
    if (n == 0) {
      *this = o;
      return;
    }
    n += o.n;
    add(o.hi);
    for (int i = 0; i < kSums; ++i) lo[i] += o.lo[i];
    t_last = o.t_last;
    line_last = o.line_last;
  }
  long double sum(int i) const { return static_cast<long double>(hi[i]) + lo[i]; }
  long double T() const { return sum(kT); }
  Vec3 rate() const {
    const long double t = T();
    return Vec3(double(sum(kDth) / t), double(sum(kDth + 1) / t), double(sum(kDth + 2) / t));
  }
  Vec3 force() const {
    const long double t = T();
    return Vec3(double(sum(kDv) / t), double(sum(kDv + 1) / t), double(sum(kDv + 2) / t));
  }
  Vec3 force_slope() const {
    const long double t = T(), St = sum(kSt), den = sum(kStt) - St * St / t;
    Vec3 s;
    for (int k = 0; k < 3; ++k) s(k) = den > 0 ? double((sum(kTdv + k) - St * sum(kDv + k) / t) / den) : 0.0;
    return s;
  }
};

}  // namespace

struct StrapdownSolver::Impl {
  StrapdownConfig cfg;
  std::string source;
  Mat3 T_fb;
  bool started = false;
  double t_origin = 0, dt = 0;
  detail::WindowAccumulator<Window> windows;  // from the origin
  // Per channel (gyro xyz, accel xyz, FRD): the smallest non-zero step between consecutive
  // readings, the quantum of a quantised record (infinite for a continuous one).
  std::array<double, 6> quantum{INFINITY, INFINITY, INFINITY, INFINITY, INFINITY, INFINITY};
  std::array<double, 6> prev{NAN, NAN, NAN, NAN, NAN, NAN};
  Impl(StrapdownConfig c, std::string s) : cfg(std::move(c)), source(std::move(s)), T_fb(frd_R_body(cfg.axes)) {
    if (!(std::abs(cfg.latitude_rad) < kMaxLatitudeDeg * u::deg))
      throw Error(
          fmt::format("latitude {} deg: |latitude| must be < {} deg", cfg.latitude_rad / u::deg, kMaxLatitudeDeg));
  }
  bool has_gyro_model() const { return cfg.gyro_noise_model && !cfg.gyro_noise_model->empty(); }
  double gyro_arw() const { return has_gyro_model() ? cfg.gyro_noise_model->arw_rad_sqrt_s : 0.0; }
  // Variance of a T-second mean of the model's Gauss-Markov terms taken as stationary (for the
  // detection threshold; noise_model.hpp): sigma^2 2 (x + e^-x - 1) / x^2, x = T / k, per term.
  double gyro_gm_mean_var(double T) const {
    double v = 0;
    if (has_gyro_model())
      for (const auto& g : cfg.gyro_noise_model->gauss_markov)
        v += stationary_gauss_markov_mean_covariance(g, 0, T, 0, T);
    return v;
  }
  void add(const LogSample& s) {
    if (!started) {
      started = true;
      t_origin = s.t_mid_s - 0.5 * s.dt_s;
      dt = s.dt_s;
    }
    const double t = s.t_mid_s - t_origin;
    if (!windows.started()) {
      windows.start(std::max(cfg.window_s, dt));
      windows.reserve_bound();
    }
    Window& w = windows.at(t);
    if (w.n == 0) {
      w.t_first = t;
      w.line_first = s.line;
    }
    w.t_last = t;
    w.line_last = s.line;
    ++w.n;
    const Vec3 wr = T_fb * Vec3(s.gyro_rad_s[0], s.gyro_rad_s[1], s.gyro_rad_s[2]);
    const Vec3 fr = T_fb * Vec3(s.accel_m_s2[0], s.accel_m_s2[1], s.accel_m_s2[2]);
    for (int k = 0; k < 6; ++k) {
      const double x = k < 3 ? wr(k) : fr(k - 3);
      if (const double step = std::abs(x - prev[k]); step > 0 && step < quantum[k]) quantum[k] = step;
      prev[k] = x;
    }
    const double h = s.dt_s, ht = h * t;
    w.add({h, ht, ht * t, h * wr(0), h * wr(1), h * wr(2), h * fr(0), h * fr(1), h * fr(2), ht * fr(0), ht * fr(1),
           ht * fr(2)});
  }
};

StrapdownSolver::StrapdownSolver(StrapdownConfig config, std::string source)
    : impl_(std::make_unique<Impl>(std::move(config), std::move(source))) {}
StrapdownSolver::~StrapdownSolver() = default;
StrapdownSolver::StrapdownSolver(const StrapdownSolver& other) : impl_(std::make_unique<Impl>(*other.impl_)) {}
void StrapdownSolver::add(const LogSample& s) { impl_->add(s); }

namespace {

using Impl = StrapdownSolver::Impl;

// Step 1, disturbances: window means of the three gyro and three accelerometer axes (FRD); the
// per-window sigma is the robust scatter scaled to the window's length, never below the noise
// model's (white, plus the stationary Gauss–Markov terms for the gyros).
std::vector<char> flag_windows(const Impl& I, const std::vector<Window>& ws, AzimuthSolution& sol) {
  std::vector<char> bad(ws.size(), 0);
  if (!I.cfg.detect_disturbance || ws.size() < 3) return bad;
  for (int ch = 0; ch < 6; ++ch) {
    std::vector<double> v, sig;
    for (const auto& w : ws) v.push_back(ch < 3 ? w.rate()(ch) : w.force()(ch - 3));
    const double model = ch < 3 ? I.gyro_arw() : I.cfg.vrw_m_s_sqrt_s;
    const double mad = detail::mad_sigma(v);
    for (std::size_t i = 0; i < ws.size(); ++i) {
      double s = mad * std::sqrt(double(ws.front().T() / ws[i].T()));  // robust floor, as in the single-axis test
      if (model > 0) s = std::max(s, model / std::sqrt(double(ws[i].T())));
      // Quantisation: each reading rounded to the quantum q (variance q^2/12) bounds the noise
      // of a window mean below, also where the readings sit on one level (zero scatter).
      if (std::isfinite(I.quantum[ch])) s = std::max(s, I.quantum[ch] / std::sqrt(12.0 * double(ws[i].n)));
      if (ch < 3) s = std::hypot(s, std::sqrt(I.gyro_gm_mean_var(double(ws[i].T()))));
      sig.push_back(s);
    }
    double ref = 0;
    std::vector<double> dev;
    for (int k : detail::outlying(v, sig, I.cfg.threshold_sigma, ref, &dev)) {
      if (!bad[k]) {
        DisturbedSegment seg;
        seg.t_start_s = ws[k].t_first + I.t_origin;
        seg.t_end_s = ws[k].t_last + I.t_origin;
        seg.line_first = ws[k].line_first;
        seg.line_last = ws[k].line_last;
        seg.deviation_sigma = dev[k];
        seg.excluded = I.cfg.exclude_disturbed;
        seg.channel = std::string(ch < 3 ? "gyro " : "accel ") + "xyz"[ch % 3] + " (FRD)";
        sol.disturbances.push_back(seg);
      }
      bad[k] = 1;
    }
  }
  return bad;
}

// Before the heading: a still base reads a mean rate |w| near the Earth rate W (plus biases) and a
// mean specific force |f| near g. Far from either, the units are wrong: refuse with the factor.
void check_units(const Impl& I, const Window& tot, long last_line) {
  const double W = I.cfg.earth_rate_rad_s, g = I.cfg.gravity_m_s2;
  const double rw = tot.rate().norm() / W, rf = tot.force().norm() / g;
  const char* hint = "a factor of 3600 is deg/s against deg/h, 57.3 rad against deg, 9.81 m/s^2 against g";
  if (!(rf > 0.5 && rf < 2.0))
    throw Error(
        fmt::format("{}:{}: the mean specific force is {:.4g} m/s^2 = {:.4g} g; a still base reads 1 g: check "
                    "accel_unit (m/s^2, g; m/s for increments) and accel_scale_m_s ({})",
                    I.source, last_line, rf * g, rf, hint));
  if (!(rw > 0.05 && rw < 100.0))
    throw Error(
        fmt::format("{}:{}: the mean angular rate is {:.4g} rad/s = {:.4g} times the Earth rate; a still base "
                    "reads about 1 (plus the gyro biases): check gyro_unit (rad/s, deg/s, deg/h; rad, deg for "
                    "increments) and gyro_scale_rad ({})",
                    I.source, last_line, rw * W, rw, hint));
}

// Step 2, level and heading from the record's sums (docs/solve.md, "Strapdown"): pitch, roll
// (Z-Y-X), L_R_b = Ry(pitch) Rx(roll); psi = atan2(-w_Ly, w_Lx), with the tilt rate removed.
struct Heading {
  Mat3 L_R_b;
  Vec3 wL, tilt_rate_L = Vec3::Zero();
  double pitch = 0, roll = 0, psi = 0;
};

Heading level_and_heading(const Impl& I, const Window& tot, AzimuthSolution& sol) {
  const double g = I.cfg.gravity_m_s2;
  const Vec3 f = tot.force(), w = tot.rate();
  Heading h;
  const StaticAttitude a = static_attitude(w, f);
  h.pitch = a.pitch_rad;
  h.roll = a.roll_rad;
  h.L_R_b = a.L_R_b;
  h.wL = h.L_R_b * w;
  if (I.cfg.compensate_tilt_rate) {
    const Vec3 fdot_L = h.L_R_b * tot.force_slope();
    h.tilt_rate_L = Vec3(-fdot_L.y() / g, fdot_L.x() / g, 0.0);  // df_L/dt = (g w_y, -g w_x, 0)
    h.wL -= h.tilt_rate_L;
    sol.tilt_rate_b_rad_s = h.L_R_b.transpose() * h.tilt_rate_L;
  }
  h.psi = std::atan2(-h.wL.y(), h.wL.x());
  sol.azimuth_rad = wrap_2pi(h.psi);
  sol.reductions.azimuth_astronomic_instantaneous_rad = sol.azimuth_rad;
  sol.pitch_rad = h.pitch;
  sol.roll_rad = h.roll;
  sol.implied_latitude_rad = std::atan2(-h.wL.z(), std::hypot(h.wL.x(), h.wL.y()));
  sol.mean_rate_b_rad_s = w;
  sol.mean_force_b_m_s2 = f;
  sol.horizontal_rate_ratio = std::hypot(h.wL.x(), h.wL.y()) / (I.cfg.earth_rate_rad_s * std::cos(I.cfg.latitude_rad));
  sol.parameter_names = {"azimuth_rad", "pitch_rad", "roll_rad"};
  sol.parameters = Eigen::Vector3d(sol.azimuth_rad, h.pitch, h.roll);
  return h;
}

// Step 3, 1 sigma from the residuals: the linear heading perturbation of each window (its own
// rates and level against the whole record's), dpsi = (w_y dw_x - w_x dw_y)/H^2 + tan L (c dx - s dy);
// sigma = sd(dpsi_w) / sqrt(M) for M equal-length windows.
void residual_sigma(const Impl& I, const Heading& h, const std::vector<Window>& ws, const std::vector<Window>& used,
                    const std::vector<char>& bad, double Ttot, AzimuthSolution& sol) {
  const double L = I.cfg.latitude_rad, H = I.cfg.earth_rate_rad_s * std::cos(L);
  const double cpsi = std::cos(h.psi), spsi = std::sin(h.psi);
  auto perturbation = [&](const Window& wi) {
    const Vec3 fw = wi.force();
    const double pw = std::atan2(fw.x(), std::hypot(fw.y(), fw.z()));
    const double rw = std::atan2(-fw.y(), -fw.z());
    const Vec3 dw = h.L_R_b * wi.rate() - h.tilt_rate_L - h.wL;
    const double dpsi_g = (h.wL.y() * dw.x() - h.wL.x() * dw.y()) / (H * H);
    const double dpsi_t = std::tan(L) * (cpsi * (rw - h.roll) - spsi * (pw - h.pitch));
    return dpsi_g + dpsi_t;
  };
  for (std::size_t i = 0; i < ws.size(); ++i) {
    WindowPoint p;
    p.t_mid_s = 0.5 * (ws[i].t_first + ws[i].t_last) + I.t_origin;
    p.rate_frd_rad_s = ws[i].rate();
    p.force_frd_m_s2 = ws[i].force();
    p.heading_perturbation_rad = perturbation(ws[i]);
    p.disturbed = bad[i];
    sol.windows.push_back(p);
  }
  if (used.size() < 2) {
    sol.sigma_residual_rad = std::numeric_limits<double>::quiet_NaN();
    sol.warnings.push_back(
        "the record is shorter than two windows: no sigma from the residuals (use a shorter window_s)");
    return;
  }
  // Batch means of unequal length (the last window is partial; merged windows differ): window w's
  // perturbation has variance s^2 / T_w for white noise, so with weights T_w the weighted mean is the
  // record's and sum T_w (d_w - m)^2 / (M - 1) estimates s^2 without bias; sigma^2 = s^2 / T. (Weighting
  // every window as the first one let a one-sample last window inflate sigma 20-fold.)
  std::vector<double> d, Tw;
  double sum_T = 0, m = 0;
  for (const auto& wi : used) {
    d.push_back(perturbation(wi));
    Tw.push_back(double(wi.T()));
    sum_T += Tw.back();
    m += Tw.back() * d.back();
  }
  m /= sum_T;
  double v = 0;
  for (std::size_t k = 0; k < d.size(); ++k) v += Tw[k] * (d[k] - m) * (d[k] - m);
  v /= double(d.size() - 1);
  sol.sigma_residual_rad = std::sqrt(v / Ttot);
}

// Step 4, 1 sigma from the noise model: sigma_psi^2 = var(gyro mean)/H^2 + tan^2 L VRW^2/(g^2 T)
// [+ 12 VRW^2/(g^2 T^3)/H^2 with tilt-rate compensation], var(gyro mean) = interval_mean_covariance
// over the record; and the unseparable constant biases, (sigma_bg/H)^2 + (tan L sigma_ba/g)^2
// (isotropic in the horizontal plane, so the same for every heading).
void model_sigma(const Impl& I, double Ttot, std::size_t windows, AzimuthSolution& sol) {
  const double L = I.cfg.latitude_rad, H = I.cfg.earth_rate_rad_s * std::cos(L), g = I.cfg.gravity_m_s2;
  if (I.has_gyro_model() || I.cfg.vrw_m_s_sqrt_s > 0) {
    double var_g = 0;
    if (I.has_gyro_model()) {
      const std::vector<double> a{0.0}, b{Ttot};
      var_g = interval_mean_covariance(*I.cfg.gyro_noise_model, a, b)(0, 0);
    }
    const double V2 = I.cfg.vrw_m_s_sqrt_s * I.cfg.vrw_m_s_sqrt_s;
    const double var_tilt = V2 / Ttot / (g * g);
    double var = var_g / (H * H) + std::pow(std::tan(L), 2) * var_tilt;
    if (I.cfg.compensate_tilt_rate) var += 12.0 * V2 / (g * g * Ttot * Ttot * Ttot) / (H * H);
    sol.sigma_model_rad = std::sqrt(var);
    sol.crb_rad = sol.sigma_model_rad;
  }
  // The data must not show more than the model: when the windows' scatter rejects the model's sigma
  // (chi-square with M - 1 dof, p < 0.01), the stated sigma is the residuals' (docs/alignment.md).
  if (sol.sigma_model_rad && *sol.sigma_model_rad > 0 && std::isfinite(sol.sigma_residual_rad) && windows >= 2) {
    const double ratio2 = std::pow(sol.sigma_residual_rad / *sol.sigma_model_rad, 2), dof = double(windows - 1);
    if (dof * ratio2 > chi_square_quantile(0.99, dof)) {
      sol.sigma_inflation = std::sqrt(ratio2);
      sol.sigma_inflation_basis =
          fmt::format("the scatter of {} windows rejects the noise model (chi-square {:.3g} on {:g} dof, p < 0.01)",
                      windows, dof * ratio2, dof);
    }
  }
  const double sbg = I.cfg.gyro_bias_sigma_rad_s, sba = I.cfg.accel_bias_sigma_m_s2;
  if (sbg > 0 || sba > 0) sol.sigma_bias_rad = std::hypot(sbg / H, std::tan(L) * sba / g);
  sol.covariance = Eigen::MatrixXd::Zero(3, 3);
  const double sig = total_sigma(sol);
  sol.covariance(0, 0) = sig * sig;
  sol.covariance(1, 1) = sol.covariance(2, 2) =
      I.cfg.vrw_m_s_sqrt_s * I.cfg.vrw_m_s_sqrt_s / Ttot / (g * g) + sba * sba / (g * g);
}

// Step 5, diagnostics: disturbances, the pole, gimbal lock, |f| against g, the implied latitude,
// and the sensitivities to constant biases not given.
void add_diagnostics(const Impl& I, const Heading& h, AzimuthSolution& sol) {
  const double L = I.cfg.latitude_rad, H = I.cfg.earth_rate_rad_s * std::cos(L), g = I.cfg.gravity_m_s2;
  if (!sol.disturbances.empty())
    sol.warnings.push_back(fmt::format(
        "{} disturbed window(s) detected (window mean beyond {:g} sigma){}", sol.disturbances.size(),
        I.cfg.threshold_sigma, I.cfg.exclude_disturbed ? "; excluded" : "; not excluded (use exclude_disturbed)"));
  if (std::abs(L) > 80 * u::deg)
    sol.warnings.push_back(fmt::format("latitude {:.3f} deg is near a pole: azimuth errors grow as sec L", L / u::deg));
  if (std::abs(h.pitch) > 80 * u::deg)
    sol.warnings.push_back("pitch beyond 80 deg: roll and heading are ill-defined (gimbal lock of the Z-Y-X angles)");
  const double fmag = sol.mean_force_b_m_s2->norm();
  if (std::abs(fmag - g) > 0.01 * g)
    sol.warnings.push_back(
        fmt::format("mean specific force {:.4f} m/s^2 differs from gravity {:.4f} m/s^2 by more than 1%: "
                    "check the accelerometer unit or scale",
                    fmag, g));
  if (std::abs(*sol.implied_latitude_rad - L) > std::max(1.0 * u::deg, 5 * total_sigma(sol)))
    sol.warnings.push_back(
        fmt::format("implied latitude {:.3f} deg differs from the site latitude {:.3f} deg: check the "
                    "gyro unit, axes, or the site",
                    *sol.implied_latitude_rad / u::deg, L / u::deg));
  if (!(I.cfg.gyro_bias_sigma_rad_s > 0))
    sol.warnings.push_back(
        fmt::format("a constant gyro bias is not separable in a static record: each 0.01 deg/h of "
                    "horizontal bias errs the azimuth by {:.3f} deg (give its 1 sigma to include it)",
                    0.01 * u::deg_per_h / H / u::deg));
  if (!(I.cfg.accel_bias_sigma_m_s2 > 0))
    sol.warnings.push_back(
        fmt::format("a constant accelerometer bias is not separable from the level: each 100 ug of "
                    "horizontal bias errs the azimuth by {:.4f} deg (give its 1 sigma to include it)",
                    std::abs(std::tan(L)) * 100e-6 * u::g0 / g / u::deg));
}

}  // namespace

AzimuthSolution StrapdownSolver::finish(long rows_read, long last_line) const {
  const Impl& I = *impl_;
  AzimuthSolution sol;
  sol.method = "strapdown";
  sol.rows_read = rows_read;
  // The windows that hold samples, and those used: the store itself where nothing is left out (no
  // copy: a live estimate calls this every update).
  const std::vector<Window>& all = I.windows.windows();
  const bool gaps = std::any_of(all.begin(), all.end(), [](const Window& w) { return w.n == 0; });
  std::vector<Window> nonempty;
  if (gaps)
    for (const auto& w : all)
      if (w.n > 0) nonempty.push_back(w);
  const std::vector<Window>& ws = gaps ? nonempty : all;
  if (ws.empty()) throw Error(fmt::format("{}:{}: no samples in the chosen window", I.source, last_line));
  const std::vector<char> bad = flag_windows(I, ws, sol);
  const bool leave_out = I.cfg.exclude_disturbed && std::any_of(bad.begin(), bad.end(), [](char b) { return b != 0; });
  Window tot;
  std::vector<Window> kept;
  for (std::size_t i = 0; i < ws.size(); ++i) {
    if (bad[i] && I.cfg.exclude_disturbed) continue;
    tot.merge(ws[i]);
    if (leave_out) kept.push_back(ws[i]);
  }
  const std::vector<Window>& used = leave_out ? kept : ws;
  if (tot.n == 0) throw Error(fmt::format("{}: every window is disturbed; nothing left to solve", I.source));
  const double Ttot = double(tot.T());
  check_units(I, tot, last_line);
  const Heading h = level_and_heading(I, tot, sol);
  sol.samples_used = tot.n;
  sol.sample_interval_s = I.dt;
  sol.t_first_s = used.front().t_first + I.t_origin - 0.5 * I.dt;
  sol.t_last_s = used.back().t_last + I.t_origin + 0.5 * I.dt;
  sol.epoch_s = 0.5 * (sol.t_first_s + sol.t_last_s);
  residual_sigma(I, h, ws, used, bad, Ttot, sol);
  model_sigma(I, Ttot, used.size(), sol);
  add_diagnostics(I, h, sol);
  sol.dof = 0;
  sol.chi2_basis = "n/a (strapdown)";
  return sol;
}

StaticAttitude static_attitude(const Vec3& w, const Vec3& f) {
  StaticAttitude a;
  a.pitch_rad = std::atan2(f.x(), std::hypot(f.y(), f.z()));
  a.roll_rad = std::atan2(-f.y(), -f.z());
  a.L_R_b = Ry(a.pitch_rad) * Rx(a.roll_rad);
  const Vec3 wL = a.L_R_b * w;
  a.heading_rad = std::atan2(-wL.y(), wL.x());
  return a;
}

AzimuthSolution solve_strapdown(LogReader& reader, const StrapdownConfig& config) {
  StrapdownSolver solver(config, reader.path());
  LogSample s;
  while (reader.next(s)) solver.add(s);
  return solver.finish(reader.rows_read(), reader.line());
}

}  // namespace meridian::inline solve
