// Alignment on a base that moves: streaming pre-integration, the inertial-frame (optimisation-based)
// fit and its exact linearised sigma, the checks, and the entry point (solve/alignment.hpp;
// docs/alignment.md).
#include "meridian/solve/alignment.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <limits>

#include "solve/detail/alignment_detail.hpp"
#include "meridian/model/earth.hpp"
#include "meridian/core/error.hpp"
#include "meridian/core/statistics.hpp"
#include "meridian/core/units.hpp"
#include "solve/detail/disturbance.hpp"
#include "solve/detail/solve_detail.hpp"

namespace meridian::inline solve {

namespace u = units;
using namespace alignment_detail;

AlignmentMethod parse_alignment_method(std::string_view name) {
  if (name == "static") return AlignmentMethod::static_base;
  if (name == "inertial") return AlignmentMethod::inertial;
  if (name == "kalman") return AlignmentMethod::kalman;
  throw Error(fmt::format("--method '{}': expected static, inertial or kalman", name));
}
const char* alignment_method_name(AlignmentMethod m) {
  switch (m) {
    case AlignmentMethod::static_base:
      return "static";
    case AlignmentMethod::inertial:
      return "inertial";
    case AlignmentMethod::kalman:
      return "kalman";
  }
  return "?";
}

namespace alignment_detail {
Mat3 n_R_n0(const Vec3& w, double t) {
  const double W = w.norm();
  if (W == 0.0) return Mat3::Identity();
  return Eigen::AngleAxisd(-W * t, w / W).toRotationMatrix();
}
Vec3 alpha_n0(const Vec3& w, double g, double t) {
  const Vec3 f0(0, 0, -g);
  const double W = w.norm();
  if (W == 0.0) return f0 * t;
  const Vec3 a = w / W;
  const Vec3 par = a * a.dot(f0), perp = f0 - par;
  // n0_R_n(tau) v = v_par + cos(W tau) v_perp + sin(W tau) a x v; integrated over [0, t].
  return par * t + perp * (std::sin(W * t) / W) + a.cross(f0) * ((1.0 - std::cos(W * t)) / W);
}
Vec3 heading_gradient(const Mat3& C) {
  // psi = atan2(C10, C00); dC = [phi x] C: dC10 = phi_D C00 - phi_N C20, dC00 = phi_E C20 - phi_D C10.
  const double rho = C(0, 0) * C(0, 0) + C(1, 0) * C(1, 0);
  return Vec3(-C(2, 0) * C(0, 0) / rho, -C(2, 0) * C(1, 0) / rho, 1.0);
}
}  // namespace alignment_detail

namespace {

// Exponential map of a rotation vector as a quaternion; a series below 0.05 rad (error < 1e-17).
Eigen::Quaterniond quat_exp(const Vec3& v) {
  const double x2 = v.squaredNorm();
  double c, s;  // cos(x/2), sin(x/2)/x
  if (x2 < 0.0025) {
    c = 1.0 - x2 / 8.0 + x2 * x2 / 384.0 - x2 * x2 * x2 / 46080.0;
    s = 0.5 - x2 / 48.0 + x2 * x2 / 3840.0 - x2 * x2 * x2 / 645120.0;
  } else {
    const double x = std::sqrt(x2);
    c = std::cos(0.5 * x);
    s = std::sin(0.5 * x) / x;
  }
  return Eigen::Quaterniond(c, s * v.x(), s * v.y(), s * v.z());
}

// Wahba's problem by SVD (Markley 1988): C = argmax tr(C' B), B = sum alpha beta'.
Mat3 wahba(const Mat3& B) {
  const Eigen::JacobiSVD<Mat3> svd(B, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const double d = (svd.matrixU() * svd.matrixV().transpose()).determinant() > 0 ? 1.0 : -1.0;
  return svd.matrixU() * Eigen::Vector3d(1, 1, d).asDiagonal() * svd.matrixV().transpose();
}
double wahba_gain(const Mat3& B) {  // max tr(C' B) over rotations
  const Eigen::JacobiSVD<Mat3> svd(B, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const double d = (svd.matrixU() * svd.matrixV().transpose()).determinant() > 0 ? 1.0 : -1.0;
  const Vec3& s = svd.singularValues();
  return s(0) + s(1) + d * s(2);
}

// Response of the fitted rotation to a perturbation dB of B (linearised optimality condition
// skew(C' B) = 0): dphi = C0 ((tr M) I - M)^-1 (X21 - X12, X02 - X20, X10 - X01), X = C0' dB, M = C0' B.
struct FitResponse {
  Mat3 C0, Minv;
  Vec3 operator()(const Mat3& dB) const {
    const Mat3 X = C0.transpose() * dB;
    return C0 * (Minv * Vec3(X(2, 1) - X(1, 2), X(0, 2) - X(2, 0), X(1, 0) - X(0, 1)));
  }
};

double robust_sd(std::vector<double> v) {
  if (v.empty()) return 0.0;
  const double med = detail::median(v);
  for (double& x : v) x = std::abs(x - med);
  return 1.4826 * detail::median(v);
}

std::string span_text(double a, double b) { return fmt::format("t = {:.2f} … {:.2f} s", a, b); }

}  // namespace

struct AlignmentSolver::Impl {
  StrapdownConfig cfg;
  AlignmentOptions opt;
  std::string source;
  Mat3 T_fb;
  bool need_kf;
  bool started = false;
  double t_origin = 0, dt0 = 0, T = 0;
  long n = 0, per = 1, in_interval = 0, line_first = 0, line_last = 0;
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
  Vec3 beta = Vec3::Zero(), dth_prev = Vec3::Zero(), dv_prev = Vec3::Zero();
  Mat3 J = Mat3::Zero(), M = Mat3::Zero();
  std::vector<Epoch> epochs;
  double sum_fmag = 0;
  Vec3 sum_dth = Vec3::Zero(), sum_dv = Vec3::Zero();
  // Stuck or saturated channels: runs of identical raw values (written axes, gyro x y z, accel x y z).
  struct Run {
    double value = std::numeric_limits<double>::quiet_NaN(), t0 = 0, t1 = 0;
    long n = 0, line0 = 0;
  };
  std::array<Run, 6> run;
  std::vector<DisturbedSegment> stuck;
  std::array<bool, 6> whole_record_constant{true, true, true, true, true, true};
  bool watched = false;  // raw values seen (the log path)

  Impl(StrapdownConfig c, AlignmentOptions o, std::string s)
      : cfg(std::move(c)),
        opt(o),
        source(std::move(s)),
        T_fb(frd_R_body(cfg.axes)),
        need_kf(o.method == AlignmentMethod::kalman) {
    if (!(std::abs(cfg.latitude_rad) < 89.9 * u::deg))
      throw Error(
          fmt::format("latitude {} deg: |latitude| must be < 89.9 deg (the heading is unobservable at the poles)",
                      cfg.latitude_rad / u::deg));
    if (!(opt.update_interval_s > 0) || !(opt.heading_interval_s > 0) || !(opt.min_duration_s >= 0))
      throw Error("alignment: update and heading intervals must be > 0");
  }

  void close_run(int ch) {
    Run& r = run[ch];
    if (r.n > 1 && r.t1 - r.t0 >= opt.stuck_run_s) {
      DisturbedSegment seg;
      seg.t_start_s = r.t0;
      seg.t_end_s = r.t1;
      seg.line_first = r.line0;
      seg.line_last = line_last;
      seg.channel = std::string(ch < 3 ? "gyro " : "accel ") + "xyz"[ch % 3] + " stuck or saturated";
      seg.deviation_sigma = 0;
      stuck.push_back(seg);
    }
  }
  void watch(const LogSample& s) {
    watched = true;
    for (int ch = 0; ch < 6; ++ch) {
      const double v = ch < 3 ? s.gyro_rad_s[ch] : s.accel_m_s2[ch - 3];
      Run& r = run[ch];
      if (v == r.value) {
        ++r.n;
        r.t1 = s.t_mid_s + 0.5 * s.dt_s;
      } else {
        if (r.n > 0) whole_record_constant[ch] = false;
        close_run(ch);
        r.value = v;
        r.n = 1;
        r.t0 = s.t_mid_s - 0.5 * s.dt_s;
        r.t1 = s.t_mid_s + 0.5 * s.dt_s;
        r.line0 = s.line;
      }
    }
  }

  void add(double t_end, double dt, const Vec3& dth, const Vec3& dv, long line) {
    if (!started) {
      started = true;
      t_origin = t_end - dt;
      dt0 = dt;
      per = std::max(1L, std::lround(opt.update_interval_s / dt));
      epochs.reserve(4096);
      Epoch e0;
      e0.line = line - 1;
      epochs.push_back(e0);
      line_first = line;
    } else if (std::abs(dt - dt0) > opt.rate_tolerance * dt0) {
      throw Error(fmt::format(
          "{}:{}: the sample interval changes from {:.6g} s to {:.6g} s at t = {:.6f} s: the alignment needs a "
          "constant sample rate (resample the record, or cut it with --from/--to)",
          source, line, dt0, dt, t_end));
    }
    line_last = line;
    ++n;
    // Savage (1998): previous-sample coning and sculling corrections, rotation compensation.
    const Vec3 phi = dth + dth_prev.cross(dth) / 12.0;
    const Vec3 dvb = dv + 0.5 * dth.cross(dv) + (dth_prev.cross(dv) + dv_prev.cross(dth)) / 12.0;
    const Mat3 C = q.toRotationMatrix();
    const Vec3 dbeta = C * dvb;
    if (need_kf) {
      const Mat3 Cdt = (C + 0.5 * C * skew(dth)) * dt;  // int b0_R_b over the sample, to first order
      M.noalias() += skew(dbeta) * (J + 0.5 * Cdt);
      J += Cdt;
    }
    beta += dbeta;
    q = q * quat_exp(phi);
    q.normalize();
    dth_prev = dth;
    dv_prev = dv;
    sum_fmag += dv.norm();
    sum_dth += dth;
    sum_dv += dv;
    T += dt;
    if (++in_interval == per) {
      epochs.push_back(Epoch{t_end - t_origin, line, q, beta, J, M});
      J.setZero();
      M.setZero();
      in_interval = 0;
    }
  }

  AlignmentSolution finish(long rows_read, long last_line);
  void inertial_sigma(const std::vector<Vec3>& alpha, const Mat3& C0, const Mat3& B, const Vec3& w_ie, double sigma_v,
                      std::vector<double>& sigma) const;
};

AlignmentSolver::AlignmentSolver(StrapdownConfig config, AlignmentOptions options, std::string source)
    : impl_(std::make_unique<Impl>(std::move(config), options, std::move(source))) {}
AlignmentSolver::~AlignmentSolver() = default;
void AlignmentSolver::add(const LogSample& s) {
  impl_->watch(s);
  const Vec3 w = impl_->T_fb * Vec3(s.gyro_rad_s[0], s.gyro_rad_s[1], s.gyro_rad_s[2]);
  const Vec3 f = impl_->T_fb * Vec3(s.accel_m_s2[0], s.accel_m_s2[1], s.accel_m_s2[2]);
  impl_->add(s.t_mid_s + 0.5 * s.dt_s, s.dt_s, w * s.dt_s, f * s.dt_s, s.line);
}
void AlignmentSolver::add_increments(double t_end_s, double dt_s, const Vec3& dth, const Vec3& dv, long line) {
  impl_->add(t_end_s, dt_s, dth, dv, line);
}
AlignmentSolution AlignmentSolver::finish(long rows_read, long last_line) {
  return impl_->finish(rows_read, last_line);
}

// The inertial fit's heading sigma at every epoch: the exact linear response of the fit (FitResponse)
// and of the attitude propagation to a gyro or accelerometer impulse in each interval j, on each body
// axis, and to the velocity noise of each epoch; white noise sums the squares, a constant bias the
// squared sum. Prefix and suffix sums make it O(N).
void AlignmentSolver::Impl::inertial_sigma(const std::vector<Vec3>& alpha, const Mat3& C0, const Mat3& B,
                                           const Vec3& w_ie, double sigma_v, std::vector<double>& sigma) const {
  const std::size_t N = epochs.size() - 1;
  const Mat3 Msym = C0.transpose() * B;
  const FitResponse resp{C0, (Msym.trace() * Mat3::Identity() - Msym).inverse()};
  // Suffix sums over k > j of alpha_k beta_k' and alpha_k.
  std::vector<Mat3> S(N + 1, Mat3::Zero());
  std::vector<Vec3> A(N + 1, Vec3::Zero());
  for (std::size_t k = N; k-- > 0;) {
    S[k] = S[k + 1] + alpha[k + 1] * epochs[k + 1].beta.transpose();
    A[k] = A[k + 1] + alpha[k + 1];
  }
  Mat3 Q1g = Mat3::Zero(), Q1a = Mat3::Zero(), Q1v = Mat3::Zero(), V1g = Mat3::Zero(), V1a = Mat3::Zero();
  std::vector<Mat3> Q2(N + 1, Mat3::Zero()), SumR(N + 1, Mat3::Zero());  // prefixes over j < r
  for (std::size_t j = 0; j < N; ++j) {
    const Mat3 Rj = epochs[j].q.toRotationMatrix();
    Mat3 G, Ac;
    for (int a = 0; a < 3; ++a) {
      const Vec3 r = Rj.col(a);
      G.col(a) = resp(-(S[j] - A[j] * epochs[j].beta.transpose()) * skew(r));  // gyro impulse on axis a
      Ac.col(a) = resp(A[j] * r.transpose());                                  // accelerometer impulse
    }
    Q1g += G * G.transpose();
    Q1a += Ac * Ac.transpose();
    V1g += G;
    V1a += Ac;
    Q2[j + 1] = Q2[j] + G * (C0 * Rj).transpose();
    SumR[j + 1] = SumR[j] + Rj;
  }
  for (std::size_t k = 1; k <= N; ++k)
    for (int a = 0; a < 3; ++a) {
      const Vec3 V = resp(alpha[k] * C0.row(a));  // velocity noise along n0 axis a at epoch k
      Q1v += V * V.transpose();
    }
  const double h = epochs[1].t - epochs[0].t;
  const double arw = cfg.gyro_noise_model ? cfg.gyro_noise_model->arw_rad_sqrt_s : 0.0;
  const double vrw = cfg.vrw_m_s_sqrt_s;
  double sbg2 = cfg.gyro_bias_sigma_rad_s * cfg.gyro_bias_sigma_rad_s;
  if (cfg.gyro_noise_model)
    for (const auto& gm : cfg.gyro_noise_model->gauss_markov)
      sbg2 += 0.5 * gm.psd_rad2_s3 * gm.correlation_time_s;  // N k / 2
  const double sba2 = cfg.accel_bias_sigma_m_s2 * cfg.accel_bias_sigma_m_s2;
  sigma.assign(N + 1, 0.0);
  for (std::size_t r = 0; r <= N; ++r) {
    const Mat3 C = n_R_n0(w_ie, epochs[r].t) * C0 * epochs[r].q.toRotationMatrix();
    const Vec3 P = n_R_n0(w_ie, epochs[r].t).transpose() * heading_gradient(C);
    const double white_g = P.dot((Q1g + Q2[r] + Q2[r].transpose() + double(r) * Mat3::Identity()) * P);
    const double bias_g = ((V1g + C0 * SumR[r]).transpose() * P).squaredNorm();
    const double var = arw * arw * h * white_g + sbg2 * h * h * bias_g + vrw * vrw * h * P.dot(Q1a * P) +
                       sba2 * h * h * (V1a.transpose() * P).squaredNorm() + sigma_v * sigma_v * P.dot(Q1v * P);
    sigma[r] = std::sqrt(var);
  }
}

AlignmentSolution AlignmentSolver::Impl::finish(long rows_read, long last_line) {
  if (!started) throw Error(fmt::format("{}:{}: no samples in the chosen window", source, last_line));
  for (int ch = 0; ch < 6; ++ch) close_run(ch);
  const double t_end = t_origin + T;
  const std::size_t N = epochs.size() - 1;
  if (T < opt.min_duration_s || N < 10)
    throw Error(
        fmt::format("{}: the record {} is {:.1f} s long: the alignment needs at least {:g} s and 10 update intervals "
                    "of {:g} s",
                    source, span_text(t_origin, t_end), T, opt.min_duration_s, opt.update_interval_s));
  for (int ch = 0; ch < 6 && watched; ++ch)
    if (whole_record_constant[ch])
      throw Error(
          fmt::format("{}: {} {} is constant over the whole record ({}): a dead, disconnected or saturated channel",
                      source, ch < 3 ? "gyro" : "accelerometer", "xyz"[ch % 3], span_text(t_origin, t_end)));
  const double g = cfg.gravity_m_s2, L = cfg.latitude_rad;
  const double fmag = sum_fmag / T;
  if (std::abs(fmag - g) > 0.05 * g)
    throw Error(
        fmt::format("{}: the mean specific force {:.5g} m/s^2 over {} is not gravity ({:.5g} m/s^2): check the "
                    "accelerometer unit and columns (gyro and accelerometer swapped?)",
                    source, fmag, span_text(t_origin, t_end), g));
  const Vec3 w_ie = meridian::w_ie_n(L, 0.0, EarthRotation{cfg.earth_rate_rad_s, 0, 0});

  // Inertial-frame fit: alpha_k = n0_R_b0 beta_k.
  auto fit = [&](double scale, std::vector<Vec3>* alpha_out, Mat3* B_out) {
    Mat3 B = Mat3::Zero();
    double aa = 0;
    for (std::size_t k = 1; k <= N; ++k) {
      const Vec3 a = alpha_n0(scale * w_ie, g, epochs[k].t);
      B.noalias() += a * epochs[k].beta.transpose();
      aa += a.squaredNorm();
      if (alpha_out) (*alpha_out)[k] = a;
    }
    if (B_out) *B_out = B;
    return aa - 2.0 * wahba_gain(B);  // the fit's cost, up to sum |beta|^2
  };
  std::vector<Vec3> alpha(N + 1, Vec3::Zero());
  Mat3 B;
  fit(1.0, &alpha, &B);
  const Mat3 C0 = wahba(B);
  // The Earth rate the record implies: the scale of w_ie that fits best (golden section on [0, 3]).
  double lo = 0.0, hi = 3.0;
  const double gr = 0.5 * (std::sqrt(5.0) - 1.0);
  double x1 = hi - gr * (hi - lo), x2 = lo + gr * (hi - lo), f1 = fit(x1, nullptr, nullptr),
         f2 = fit(x2, nullptr, nullptr);
  for (int it = 0; it < 40; ++it) {
    if (f1 < f2) {
      hi = x2, x2 = x1, f2 = f1, x1 = hi - gr * (hi - lo), f1 = fit(x1, nullptr, nullptr);
    } else {
      lo = x1, x1 = x2, f1 = f2, x2 = lo + gr * (hi - lo), f2 = fit(x2, nullptr, nullptr);
    }
  }
  const double rate_ratio = 0.5 * (lo + hi);

  AlignmentSolution out;
  out.method = opt.method;
  out.n0_R_b0 = C0;
  AzimuthSolution& sol = out.azimuth;
  sol.method = std::string("strapdown-") + alignment_method_name(opt.method);
  sol.rows_read = rows_read;
  if (rate_ratio < 0.5 || rate_ratio > 2.0)
    throw Error(fmt::format(
        "{}: the gyros do not see the Earth rate over {} (best-fitting rate {:.3g} x {:.6g} rad/s): check the gyro "
        "unit, scale and axes; the heading is unobservable from this record",
        source, span_text(t_origin, t_end), rate_ratio, cfg.earth_rate_rad_s));
  sol.horizontal_rate_ratio = rate_ratio;

  // Velocity residual u_k = C0 beta_k - alpha_k (n0): its step scatter gives the base-velocity sigma;
  // after a cubic trend (the fit's own slowly growing error) its windows test for base motion.
  std::vector<Vec3> uk(N + 1);
  for (std::size_t k = 0; k <= N; ++k) uk[k] = C0 * epochs[k].beta - alpha[k];
  const double h = epochs[1].t - epochs[0].t;
  const double vrw = cfg.vrw_m_s_sqrt_s;
  std::vector<double> steps;
  steps.reserve(3 * N);
  for (std::size_t k = 1; k <= N; ++k)
    for (int a = 0; a < 3; ++a) steps.push_back(uk[k](a) - uk[k - 1](a));
  const double sd_step = robust_sd(steps);
  double sigma_v = opt.velocity_sigma_m_s;
  if (!(sigma_v > 0))
    sigma_v =
        std::sqrt(std::max(opt.velocity_floor_m_s * opt.velocity_floor_m_s, 0.5 * (sd_step * sd_step - vrw * vrw * h)));
  out.velocity_sigma_m_s = sigma_v;
  {
    // Window m: velocity change a_m and displacement d_m, each against a robust line through its
    // six neighbours: the fit's own slowly growing error cancels, a
    // sway or vibration stays within its swing, a start, stop or drive does not.
    const long w = std::max(1L, std::lround(opt.motion_window_s / h));
    const double vel_bound = std::max(opt.motion_velocity_m_s, 8.0 * sd_step);  // above the sway's own velocity swings
    std::vector<std::size_t> start;
    for (std::size_t a = 0; a + static_cast<std::size_t>(w) <= N; a += static_cast<std::size_t>(w)) start.push_back(a);
    const std::size_t W = start.size();
    std::vector<Vec3> av(W), dv(W);
    for (std::size_t m = 0; m < W; ++m) {
      const std::size_t a = start[m], b = a + static_cast<std::size_t>(w);
      av[m] = uk[b] - uk[a];
      dv[m].setZero();
      for (std::size_t k = a + 1; k <= b; ++k) dv[m] += 0.5 * h * (uk[k] + uk[k - 1]);
    }
    // Robust local reference: the Theil–Sen line through the (up to) six neighbours, at m.
    auto ref = [&](const std::vector<Vec3>& v, std::size_t m) {
      Vec3 r;
      std::vector<std::size_t> nb;
      for (std::size_t j = (m >= 3 ? m - 3 : 0); j <= std::min(W - 1, m + 3); ++j)
        if (j != m) nb.push_back(j);
      for (int c = 0; c < 3; ++c) {
        if (nb.size() < 2) {
          r(c) = nb.empty() ? 0.0 : v[nb[0]](c);
          continue;
        }
        std::vector<double> slopes, icpt;
        for (std::size_t x = 0; x < nb.size(); ++x)
          for (std::size_t y = x + 1; y < nb.size(); ++y)
            slopes.push_back((v[nb[y]](c) - v[nb[x]](c)) / double(nb[y] - nb[x]));
        const double sl = detail::median(slopes);
        for (std::size_t j : nb) icpt.push_back(v[j](c) - sl * double(j));
        r(c) = detail::median(icpt) + sl * double(m);
      }
      return r;
    };
    std::size_t flagged = 0;
    const std::size_t windows = W;
    for (std::size_t m = 0; m < W; ++m) {
      const double dvel = (av[m] - ref(av, m)).norm(), disp = (dv[m] - ref(dv, m)).norm();
      if (dvel > vel_bound || disp > opt.motion_displacement_m) {
        ++flagged;
        const double ta = t_origin + epochs[start[m]].t,
                     tb = t_origin + epochs[start[m] + static_cast<std::size_t>(w)].t;
        if (!sol.disturbances.empty() && sol.disturbances.back().channel == "base motion" &&
            std::abs(sol.disturbances.back().t_end_s - ta) < 1e-9) {
          sol.disturbances.back().t_end_s = tb;
          sol.disturbances.back().line_last = epochs[start[m] + static_cast<std::size_t>(w)].line;
          sol.disturbances.back().deviation_sigma = std::max(sol.disturbances.back().deviation_sigma, dvel / sigma_v);
        } else {
          DisturbedSegment seg;
          seg.t_start_s = ta;
          seg.t_end_s = tb;
          seg.line_first = epochs[start[m]].line + 1;
          seg.line_last = epochs[start[m] + static_cast<std::size_t>(w)].line;
          seg.channel = "base motion";
          seg.deviation_sigma = dvel / sigma_v;
          sol.disturbances.push_back(seg);
        }
        sol.warnings.push_back(
            fmt::format("the base moved at {}: velocity change {:.3g} m/s, displacement {:.3g} m over the window "
                        "(bounds {:.3g} m/s, {:g} m); the heading is not reliable there",
                        span_text(ta, tb), dvel, disp, vel_bound, opt.motion_displacement_m));
      }
    }
    if (flagged > 0) out.base_moved = true;
    if (2 * flagged > windows)
      throw Error(fmt::format(
          "{}: the record {} is not consistent with a base at rest on the rotating Earth ({} of {} windows of {:g} s "
          "moved): the base drove away, or the gyro unit or axes are wrong",
          source, span_text(t_origin, t_end), flagged, windows, opt.motion_window_s));
    if (flagged > 0) {
      double ms = 0;
      for (double s : steps) ms += s * s;
      ms /= steps.size();
      out.sigma_inflation = std::max(1.0, std::sqrt(ms / std::max(sd_step * sd_step, 1e-300)));
    }
  }
  for (const auto& s : stuck) {
    sol.disturbances.push_back(s);
    sol.warnings.push_back(
        fmt::format("{}: {} identical values over {}", source, s.channel, span_text(s.t_start_s, s.t_end_s)));
  }

  // Attitude and sigma at every epoch.
  const double arw = cfg.gyro_noise_model ? cfg.gyro_noise_model->arw_rad_sqrt_s : 0.0;
  if (!(arw > 0) || !(vrw > 0))
    throw Error(
        "--method inertial|kalman needs the sensor noise: give --arw-dpsh and --vrw-m-s-sqrt-h (or a scenario "
        "[gyro.noise]) "
        "so that the stated sigma means something");
  std::vector<double> head(N + 1), sig(N + 1);
  std::vector<Mat3> Cbn(N + 1);
  if (opt.method == AlignmentMethod::inertial) {
    for (std::size_t k = 0; k <= N; ++k) {
      Cbn[k] = n_R_n0(w_ie, epochs[k].t) * C0 * epochs[k].q.toRotationMatrix();
      head[k] = heading_of(Cbn[k]);
    }
    inertial_sigma(alpha, C0, B, w_ie, sigma_v, sig);
    sol.chi2_basis = "n/a (inertial fit)";
  } else {
    KalmanModel km;
    km.arw = arw;
    km.vrw = vrw;
    double sbg2 = cfg.gyro_bias_sigma_rad_s * cfg.gyro_bias_sigma_rad_s;
    if (cfg.gyro_noise_model)
      for (const auto& gm : cfg.gyro_noise_model->gauss_markov)
        sbg2 += 0.5 * gm.psd_rad2_s3 * gm.correlation_time_s;              // N k / 2
    km.sigma_bg = std::max(std::sqrt(sbg2), 1e-6 * cfg.earth_rate_rad_s);  // floors keep the smoother's solve regular
    km.sigma_ba = std::max(cfg.accel_bias_sigma_m_s2, 1e-7 * g);
    km.sigma_v = sigma_v;
    // Prior about the inertial fit: ten times its own sigma (so it adds ~1 % of that information),
    // at least initial_attitude_sigma_rad. The filter is relinearised about its smoothed initial
    // attitude until the correction is below 1e-4 rad, and, when the velocity sigma comes from the
    // data, R is matched to the innovations (sigma_v^2 scaled by median NIS / its chi-square median
    // while that exceeds 1.05; innovation-based adaptive estimation, Mehra 1970): a sway seen through a lever arm is a
    // correlated velocity that the step scatter underestimates. At most six passes.
    std::vector<double> sig_i;
    inertial_sigma(alpha, C0, B, w_ie, sigma_v, sig_i);
    km.sigma_att0 = std::clamp(10.0 * sig_i[0], opt.initial_attitude_sigma_rad, 30.0 * u::deg);
    const bool adapt = !(opt.velocity_sigma_m_s > 0);
    Mat3 C0k = C0;
    KalmanOutput ko;
    std::vector<Vec3> uu(N + 1);
    for (int pass = 0; pass < 6; ++pass) {
      for (std::size_t k = 0; k <= N; ++k) uu[k] = C0k * epochs[k].beta - alpha[k];
      ko = kalman_rts(epochs, uu, alpha, C0k, km);
      const double c = ko.phi[0].norm();
      // Median NIS against the chi-square(3) median: robust to a bump or a drive in part of the
      // record, which the NIS test below is to catch rather than absorb.
      const double nis =
          detail::median(std::vector<double>(ko.nis.begin() + 1, ko.nis.end())) / chi_square_quantile(0.5, 3.0);
      const bool relinearise = c >= 1e-4, rescale = adapt && nis > 1.05;
      if ((!relinearise && !rescale) || pass == 5) break;
      if (relinearise) C0k = Eigen::AngleAxisd(-c, ko.phi[0] / c).toRotationMatrix() * C0k;
      if (rescale) km.sigma_v *= std::sqrt(nis);
    }
    out.velocity_sigma_m_s = km.sigma_v;
    out.n0_R_b0 = C0k;
    out.stored_bytes += ko.stored_bytes;
    for (std::size_t k = 0; k <= N; ++k) {
      const Mat3 Cn0 =
          Eigen::AngleAxisd(-ko.phi[k].norm(), ko.phi[k].norm() > 0 ? Vec3(ko.phi[k].normalized()) : Vec3::UnitZ())
              .toRotationMatrix() *
          C0k * epochs[k].q.toRotationMatrix();
      Cbn[k] = n_R_n0(w_ie, epochs[k].t) * Cn0;
      head[k] = heading_of(Cbn[k]);
      const Vec3 P = n_R_n0(w_ie, epochs[k].t).transpose() * heading_gradient(Cbn[k]);
      sig[k] = std::sqrt(std::max(0.0, P.dot(ko.P_phi[k] * P)));
    }
    out.nis_mean = ko.nis_sum / ko.nis_dof;
    sol.chi2 = ko.nis_sum;
    sol.dof = ko.nis_dof;
    sol.chi2_basis = "sum of normalised innovations squared (zero-velocity updates)";
    // NIS windows: name the spans where the model is rejected (p < 0.001).
    const long w = std::max(1L, std::lround(opt.nis_window_s / h));
    for (std::size_t a = 1; a <= N; a += static_cast<std::size_t>(w)) {
      const std::size_t b = std::min(N, a + static_cast<std::size_t>(w) - 1);
      double s = 0;
      for (std::size_t k = a; k <= b; ++k) s += ko.nis[k];
      const double dof = 3.0 * double(b - a + 1);
      if (s > chi_square_quantile(0.999, dof)) {
        DisturbedSegment seg;
        seg.t_start_s = t_origin + epochs[a - 1].t;
        seg.t_end_s = t_origin + epochs[b].t;
        seg.line_first = epochs[a - 1].line + 1;
        seg.line_last = epochs[b].line;
        seg.channel = "kalman innovations";
        seg.deviation_sigma = s / dof;
        sol.disturbances.push_back(seg);
        sol.warnings.push_back(
            fmt::format("the zero-velocity model is rejected at {} (NIS {:.3g} per degree of freedom)",
                        span_text(seg.t_start_s, seg.t_end_s), s / dof));
      }
    }
    if (ko.nis_sum > chi_square_quantile(0.999, ko.nis_dof)) {
      out.model_rejected = true;
      out.sigma_inflation = std::max(out.sigma_inflation, std::sqrt(out.nis_mean));
      sol.warnings.push_back(
          fmt::format("the filter's model is rejected over the record (mean NIS {:.3g}, p < 0.001): the stated "
                      "sigma is inflated by {:.3g}",
                      out.nis_mean, out.sigma_inflation));
    }
  }
  if (out.base_moved && out.sigma_inflation > 1.0)
    sol.warnings.push_back(
        fmt::format("the stated sigma is inflated by {:.3g} for the base motion", out.sigma_inflation));

  // The solution at the middle epoch; the history every heading_interval_s.
  const std::size_t mid = N / 2;
  sol.azimuth_rad = wrap_2pi(head[mid]);
  sol.reductions.azimuth_astronomic_instantaneous_rad = sol.azimuth_rad;
  sol.sigma_model_rad = sig[mid] * out.sigma_inflation;
  sol.crb_rad = std::nullopt;
  sol.sigma_residual_rad = std::numeric_limits<double>::quiet_NaN();
  sol.pitch_rad = std::asin(std::clamp(-Cbn[mid](2, 0), -1.0, 1.0));
  sol.roll_rad = std::atan2(Cbn[mid](2, 1), Cbn[mid](2, 2));
  sol.mean_rate_b_rad_s = Vec3(sum_dth / T);
  sol.mean_force_b_m_s2 = Vec3(sum_dv / T);
  sol.samples_used = n;
  sol.sample_interval_s = dt0;
  sol.t_first_s = t_origin;
  sol.t_last_s = t_origin + epochs[N].t;
  sol.epoch_s = t_origin + epochs[mid].t;
  sol.parameter_names = {"azimuth_rad", "pitch_rad", "roll_rad"};
  sol.parameters = Eigen::Vector3d(sol.azimuth_rad, *sol.pitch_rad, *sol.roll_rad);
  sol.covariance = Eigen::MatrixXd::Zero(3, 3);
  sol.covariance(0, 0) = std::pow(*sol.sigma_model_rad, 2);
  const long stride = std::max(1L, std::lround(opt.heading_interval_s / h));
  out.heading.interval_s = stride * h;
  for (std::size_t k = 0; k <= N; k += static_cast<std::size_t>(stride)) {
    out.heading.t_s.push_back(t_origin + epochs[k].t);
    out.heading.heading_rad.push_back(wrap_2pi(head[k]));
    out.heading.heading_sigma_rad.push_back(sig[k] * out.sigma_inflation);
  }
  out.stored_bytes += epochs.capacity() * sizeof(Epoch);

  // Warnings as the static solver gives them, for what no record can separate.
  const double H = cfg.earth_rate_rad_s * std::cos(L);
  if (std::abs(L) > 80 * u::deg)
    sol.warnings.push_back(fmt::format("latitude {:.3f} deg is near a pole: azimuth errors grow as sec L", L / u::deg));
  if (*sol.sigma_model_rad > 5 * u::deg)
    sol.warnings.push_back(
        fmt::format("the heading is barely observable: 1 sigma {:.3g} deg", *sol.sigma_model_rad / u::deg));
  if (!(cfg.gyro_bias_sigma_rad_s > 0))
    sol.warnings.push_back(
        fmt::format("no gyro bias 1 sigma given (--gyro-bias-sigma-dph): a constant bias is not separable on a "
                    "quasi-static base; each 0.01 deg/h of horizontal bias errs the azimuth by {:.3f} deg",
                    0.01 * u::deg_per_h / H / u::deg));
  if (!(cfg.accel_bias_sigma_m_s2 > 0))
    sol.warnings.push_back(
        fmt::format("no accelerometer bias 1 sigma given (--accel-bias-sigma-ug): each 100 ug of horizontal bias "
                    "errs the azimuth by {:.4f} deg",
                    std::abs(std::tan(L)) * 100e-6 * u::g0 / g / u::deg));
  if (cfg.gyro_noise_model && !cfg.gyro_noise_model->gauss_markov.empty())
    sol.warnings.push_back(
        "the Gauss-Markov gyro drift is modelled as a constant bias of the same 1 sigma (conservative for "
        "correlation times longer than the record)");
  if (cfg.gyro_noise_model && cfg.gyro_noise_model->rrw_rad_s32 > 0)
    sol.warnings.push_back("the rate random walk of the gyro noise model does not enter the alignment sigma");
  sol.covariance(1, 1) = sol.covariance(2, 2) = vrw * vrw / T / (g * g) + std::pow(cfg.accel_bias_sigma_m_s2 / g, 2);
  return out;
}

AlignmentSolution align_record(const ImuRecord& rec, const StrapdownConfig& config, const AlignmentOptions& options) {
  const Mat3 T_fb = frd_R_body(config.axes);  // the declared axes, as for a log
  if (options.method == AlignmentMethod::static_base) {
    StrapdownSolver s(config, "record");
    LogSample ls;
    long i = 0;
    for (const auto& r : rec.increments) {
      ls.dt_s = rec.dt_s;
      ls.t_mid_s = rec.t0_s + (i + 0.5) * rec.dt_s;
      ls.t_s = ls.t_mid_s + 0.5 * rec.dt_s;
      for (int k = 0; k < 3; ++k) {
        ls.gyro_rad_s[k] = r[k] / rec.dt_s;
        ls.accel_m_s2[k] = r[3 + k] / rec.dt_s;
      }
      ls.line = ++i;
      s.add(ls);
    }
    AlignmentSolution out;
    out.azimuth = s.finish(i, i);
    out.heading.interval_s = 0;
    out.heading.t_s = {out.azimuth.epoch_s};
    out.heading.heading_rad = {out.azimuth.azimuth_rad};
    out.heading.heading_sigma_rad = {total_sigma(out.azimuth)};
    return out;
  }
  AlignmentSolver s(config, options, "record");
  long i = 0;
  for (const auto& r : rec.increments) {
    ++i;
    s.add_increments(rec.t0_s + i * rec.dt_s, rec.dt_s, T_fb * Vec3(r[0], r[1], r[2]), T_fb * Vec3(r[3], r[4], r[5]),
                     i);
  }
  return s.finish(i, i);
}

AlignmentSolution solve_alignment(LogReader& reader, const StrapdownConfig& config, const AlignmentOptions& options) {
  LogSample s;
  if (options.method == AlignmentMethod::static_base) {
    AlignmentSolution out;
    out.azimuth = solve_strapdown(reader, config);
    out.heading.t_s = {out.azimuth.epoch_s};
    out.heading.heading_rad = {out.azimuth.azimuth_rad};
    out.heading.heading_sigma_rad = {total_sigma(out.azimuth)};
    if (!out.azimuth.disturbances.empty())
      out.azimuth.warnings.push_back(
          "the static solver assumes a still base: on a base that moves use --method kalman (docs/alignment.md)");
    return out;
  }
  AlignmentSolver solver(config, options, reader.path());
  while (reader.next(s)) {
    solver.add(s);
  }
  return solver.finish(reader.rows_read(), reader.line());
}

}  // namespace meridian::inline solve
