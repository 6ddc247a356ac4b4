// Alignment on a base that moves: streaming pre-integration, the inertial-frame (optimisation-based)
// fit and its exact linearised sigma, the checks, and the entry point (solve/alignment.hpp;
// docs/alignment.md).
#include "meridian/solve/alignment.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <limits>
#include <optional>

#include "solve/detail/alignment_detail.hpp"
#include "solve/detail/white_floor.hpp"
#include "meridian/model/earth.hpp"
#include "meridian/core/enum_names.hpp"
#include "meridian/core/error.hpp"
#include "meridian/core/statistics.hpp"
#include "meridian/core/units.hpp"
#include "solve/detail/disturbance.hpp"
#include "solve/detail/solve_detail.hpp"
#include "meridian/solve/strapdown.hpp"

namespace meridian::inline solve {

namespace u = units;
using namespace alignment_detail;

namespace {
constexpr EnumName<AlignmentMethod> kMethodNames[] = {{AlignmentMethod::automatic, "auto"},
                                                      {AlignmentMethod::static_base, "static"},
                                                      {AlignmentMethod::inertial, "inertial"},
                                                      {AlignmentMethod::kalman, "kalman"}};
}  // namespace

AlignmentMethod parse_alignment_method(std::string_view name) { return parse_enum(kMethodNames, name, "method"); }
const char* alignment_method_name(AlignmentMethod m) { return enum_name(kMethodNames, m).data(); }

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
// Wahba's problem by SVD (Markley 1988): C = argmax tr(C' B), B = sum alpha beta'.
Mat3 wahba(const Mat3& B) {
  const Eigen::JacobiSVD<Mat3> svd(B, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const double d = (svd.matrixU() * svd.matrixV().transpose()).determinant() > 0 ? 1.0 : -1.0;
  return svd.matrixU() * Eigen::Vector3d(1, 1, d).asDiagonal() * svd.matrixV().transpose();
}
}  // namespace alignment_detail

namespace {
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

// Noise levels in SI: white gyro (rad/sqrt(s)) and accelerometer (m/s/sqrt(s)) noise, constant
// biases (rad/s, m/s^2; 1 sigma per axis) and the white velocity noise of u (m/s).
struct NoiseLevels {
  double arw = 0, vrw = 0, sbg = 0, sba = 0, sigma_v = 0;
};

// The inertial fit's heading variance at every epoch r, by source: with h the epoch interval,
//   var_r = arw^2 h gw[r] + sbg^2 h^2 gb[r] + vrw^2 h aw[r] + sba^2 h^2 ab[r] + sigma_v^2 v[r]
// (docs/alignment.md "Its sigma"). White noise sums the squares of the responses to an impulse in
// each interval, a constant bias the square of their sum; prefix and suffix sums make it O(N).
struct SigmaParts {
  double h = 0;
  std::vector<double> gw, gb, aw, ab, v;
  double var(std::size_t r, const NoiseLevels& n) const {
    return n.arw * n.arw * h * gw[r] + n.sbg * n.sbg * h * h * gb[r] + n.vrw * n.vrw * h * aw[r] +
           n.sba * n.sba * h * h * ab[r] + n.sigma_v * n.sigma_v * v[r];
  }
  double var_white(std::size_t r, const NoiseLevels& n) const {  // without the constant biases
    return n.arw * n.arw * h * gw[r] + n.vrw * n.vrw * h * aw[r] + n.sigma_v * n.sigma_v * v[r];
  }
};

SigmaParts inertial_sigma_parts(const std::vector<Epoch>& ep, const std::vector<Vec3>& alpha, const Mat3& C0,
                                const Mat3& B, const Vec3& w_ie) {
  const std::size_t N = ep.size() - 1;
  const Mat3 Msym = C0.transpose() * B;
  const FitResponse resp{C0, (Msym.trace() * Mat3::Identity() - Msym).inverse()};
  // Suffix sums over k > j of alpha_k beta_k' and alpha_k.
  std::vector<Mat3> S(N + 1, Mat3::Zero());
  std::vector<Vec3> A(N + 1, Vec3::Zero());
  for (std::size_t k = N; k-- > 0;) {
    S[k] = S[k + 1] + alpha[k + 1] * ep[k + 1].beta.transpose();
    A[k] = A[k + 1] + alpha[k + 1];
  }
  Mat3 Q1g = Mat3::Zero(), Q1a = Mat3::Zero(), Q1v = Mat3::Zero(), V1g = Mat3::Zero(), V1a = Mat3::Zero();
  std::vector<Mat3> Q2(N + 1, Mat3::Zero()), SumR(N + 1, Mat3::Zero());  // prefixes over j < r
  for (std::size_t j = 0; j < N; ++j) {
    const Mat3 Rj = ep[j].q.toRotationMatrix();
    Mat3 G, Ac;
    for (int a = 0; a < 3; ++a) {
      const Vec3 r = Rj.col(a);
      G.col(a) = resp(-(S[j] - A[j] * ep[j].beta.transpose()) * skew(r));  // gyro impulse on axis a
      Ac.col(a) = resp(A[j] * r.transpose());                              // accelerometer impulse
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
  SigmaParts p;
  p.h = ep[1].t - ep[0].t;
  for (auto* v : {&p.gw, &p.gb, &p.aw, &p.ab, &p.v}) v->assign(N + 1, 0.0);
  for (std::size_t r = 0; r <= N; ++r) {
    const Mat3 C = n_R_n0(w_ie, ep[r].t) * C0 * ep[r].q.toRotationMatrix();
    const Vec3 P = n_R_n0(w_ie, ep[r].t).transpose() * heading_gradient(C);
    p.gw[r] = P.dot((Q1g + Q2[r] + Q2[r].transpose() + double(r) * Mat3::Identity()) * P);
    p.gb[r] = ((V1g + C0 * SumR[r]).transpose() * P).squaredNorm();
    p.aw[r] = P.dot(Q1a * P);
    p.ab[r] = (V1a.transpose() * P).squaredNorm();
    p.v[r] = P.dot(Q1v * P);
  }
  return p;
}

// The Student-t quantile t_nu(0.8413): a sigma estimated on nu dof, times this, gives a +-1 sigma
// interval that holds 68.27 % (error / estimated sigma is t-distributed). The Cornish–Fisher series
// in 1/nu about the normal quantile z = 1 (Abramowitz & Stegun 26.7.5), within 2e-4 for nu >= 5.
double student_one_sigma_factor(double nu) {
  const double z = 1.0, z3 = z * z * z, z5 = z3 * z * z, z7 = z5 * z * z;
  return z + (z3 + z) / (4 * nu) + (5 * z5 + 16 * z3 + 3 * z) / (96 * nu * nu) +
         (3 * z7 + 19 * z5 + 17 * z3 - 15 * z) / (384 * nu * nu * nu);
}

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
  // The still-base test (auto): per-epoch sums of the FRD increments, and the sums of squared
  // sample-to-sample differences (the white-noise level, blind to slow motion).
  std::vector<std::array<double, 6>> epoch_sum{std::array<double, 6>{}};
  std::array<double, 6> cur_sum{}, cur_sq{}, within{}, diff2{}, prev_inc{}, prev_inc2{}, cur_d2{};
  std::vector<std::array<double, 6>> epoch_d2;  // per epoch: sum of squared second differences
  long cur_nd2 = 0;
  long ndiff = 0;
  // The white-noise floor of each channel over frequency (detail/white_floor.hpp): the sensor's
  // noise under a vibration, which the second differences read as noise. Only without a noise model.
  std::unique_ptr<detail::WhiteFloor<6>> floor;
  bool want_floor = false;
  // auto: the static solver, fed the same samples.
  std::unique_ptr<StrapdownSolver> still;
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
        need_kf(o.method == AlignmentMethod::kalman || o.method == AlignmentMethod::automatic) {
    if (!(std::abs(cfg.latitude_rad) < 89.9 * u::deg))
      throw Error(
          fmt::format("latitude {} deg: |latitude| must be < 89.9 deg (the heading is unobservable at the poles)",
                      cfg.latitude_rad / u::deg));
    if (!(opt.update_interval_s > 0) || !(opt.heading_interval_s > 0) || !(opt.min_duration_s >= 0))
      throw Error("alignment: update and heading intervals must be > 0");
    if (opt.method == AlignmentMethod::automatic) still = std::make_unique<StrapdownSolver>(cfg, source);
    const bool gyro_model = cfg.gyro_noise_model && cfg.gyro_noise_model->arw_rad_sqrt_s > 0;
    if (!gyro_model || !(cfg.vrw_m_s_sqrt_s > 0)) want_floor = true;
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
      // Floor groups of about 40 s (32 degrees of freedom a bin at 100 Hz), at least 8 segments.
      if (want_floor)
        floor = std::make_unique<detail::WhiteFloor<6>>(
            std::max(8, int(std::ceil(40.0 / (detail::WhiteFloor<6>::kSegment * dt)))));
      epochs.reserve(4096);
      Epoch e0;
      e0.line = line - 1;
      epochs.push_back(e0);
      line_first = line;
    } else if (std::abs(dt - dt0) > opt.rate_tolerance * dt0) {
      throw Error(fmt::format(
          "{}:{}: the sample interval changes from {:.6g} s to {:.6g} s at t = {:.6f} s: the alignment needs a "
          "constant sample rate (resample the record, or cut it with from_s/to_s)",
          source, line, dt0, dt, t_end));
    }
    line_last = line;
    // Savage (1998): previous-sample coning and sculling corrections, rotation compensation. (The
    // 1/12 is a multiply: six divisions a sample held up the divider, and the corrections are some
    // 1e-8 of the increments they are added to, so the rounding of 1/12 does not reach the sums.)
    constexpr double k12 = 1.0 / 12.0;
    const Vec3 phi = dth + dth_prev.cross(dth) * k12;
    const Vec3 dvb = dv + 0.5 * dth.cross(dv) + (dth_prev.cross(dv) + dv_prev.cross(dth)) * k12;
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
    for (int c = 0; c < 6; ++c) {
      const double x = c < 3 ? dth(c) : dv(c - 3);
      // Second differences: white noise gives 6 sigma^2, a motion slow against the sample rate ~0.
      if (n > 1) {
        const double d2 = (x - 2.0 * prev_inc[c] + prev_inc2[c]) * (x - 2.0 * prev_inc[c] + prev_inc2[c]);
        diff2[c] += d2;
        cur_d2[c] += d2;
      }
      prev_inc2[c] = prev_inc[c];
      prev_inc[c] = x;
      cur_sum[c] += x;
      cur_sq[c] += x * x;
    }
    if (n > 1) ++ndiff, ++cur_nd2;
    if (floor) floor->add({dth(0), dth(1), dth(2), dv(0), dv(1), dv(2)});
    ++n;
    dth_prev = dth;
    dv_prev = dv;
    sum_fmag += dv.norm();
    sum_dth += dth;
    sum_dv += dv;
    T += dt;
    if (++in_interval == per) {
      epochs.push_back(Epoch{t_end - t_origin, line, q, beta, J, M});
      epoch_sum.push_back(cur_sum);
      if (cur_nd2 > 0) {
        for (double& v : cur_d2) v /= double(cur_nd2);
        epoch_d2.push_back(cur_d2);
      }
      cur_d2.fill(0.0);
      cur_nd2 = 0;
      for (int c = 0; c < 6; ++c) within[c] += cur_sq[c] - cur_sum[c] * cur_sum[c] / double(per);
      cur_sum.fill(0.0);
      cur_sq.fill(0.0);
      J.setZero();
      M.setZero();
      in_interval = 0;
    }
  }

  // The steps of finish(), in order.
  struct Fit {
    Vec3 w_ie;
    std::vector<Vec3> alpha;
    Mat3 B, C0;
  };
  struct Residuals {
    std::vector<Vec3> u;        ///< u_k = C0 beta_k - alpha_k (n0)
    std::vector<double> steps;  ///< its per-axis steps
    double sd_step = 0;         ///< their robust scatter
  };
  struct SubwindowScatter {
    int K = 0;
    double v_obs = 0;               ///< scatter of the sub-window headings about their mean, K - 1 dof
    std::vector<double> gw, aw, v;  ///< each sub-window's white variance parts at its middle epoch
    double predicted(const NoiseLevels& n, double h) const {  // E[v_obs] = sum var_w / K
      double s = 0;
      for (int w = 0; w < K; ++w)
        s += n.arw * n.arw * h * gw[w] + n.vrw * n.vrw * h * aw[w] + n.sigma_v * n.sigma_v * v[w];
      return s / K;
    }
  };

  // White noise of one channel group (rad/sqrt(s) for the gyros c0 = 0, m/s/sqrt(s) for the
  // accelerometers c0 = 3): the smaller of two upper bounds, each blind to a motion slow against the
  // sample rate.
  //  - The second differences: the median over the epochs of each epoch's mean squared second
  //    difference (a bump or a spike in a few epochs does not move it); for white noise 6 sigma^2
  //    times the median of chi-square(k)/k, k = per, (1 - 2/(9k))^3 (Wilson & Hilferty 1931). A
  //    vibration near the sample rate adds to it.
  //  - The periodogram's floor (detail/white_floor.hpp, from 4 segments on): the median over
  //    frequency, which a vibration in less than half the band does not move.
  double white_from_differences(int c0) const {
    if (epoch_d2.empty()) return 0.0;
    double v = 0;
    std::vector<double> m(epoch_d2.size());
    for (int c = c0; c < c0 + 3; ++c) {
      for (std::size_t e = 0; e < epoch_d2.size(); ++e) m[e] = epoch_d2[e][c];
      v += detail::median(m) / (6.0 * std::pow(1.0 - 2.0 / (9.0 * double(per)), 3));
    }
    if (floor && floor->segments() >= 4) {
      double vf = 0;
      for (int c = c0; c < c0 + 3; ++c) vf += floor->variance(c);
      v = std::min(v, vf);
    }
    return std::sqrt(v / 3.0 / dt0);
  }
  void check_record() const;
  Fit inertial_fit() const;
  double earth_rate_ratio(const Fit& f) const;
  Residuals velocity_residuals(const Fit& f) const;
  void base_motion_test(const Residuals& r, double sigma_v, AlignmentSolution& out) const;
  bool still_test(AlignmentSolution& out, double& bound) const;
  SubwindowScatter subwindow_scatter(const Fit& f, std::size_t mid) const;
  NoiseLevels given_noise(double sigma_v) const;
  AlignmentSolution finish(long rows_read, long last_line);
  // The attitude and its sigma at every epoch (smoothed, and forward where the estimator has one).
  struct History {
    explicit History(std::size_t N) : head(N + 1), sig(N + 1), Cbn(N + 1) {}
    std::vector<double> head, sig, fwd_head, fwd_sig;
    std::vector<Mat3> Cbn;
  };
  NoiseLevels velocity_noise(const Residuals& res, const NoiseLevels& given, double h) const;
  std::optional<AlignmentSolution> still_base(long rows_read, long last_line, const NoiseLevels& given,
                                              const NoiseLevels& used, AlignmentSolution& out);
  std::string data_sigma(const Fit& fit, std::size_t mid, bool model, const NoiseLevels& given, NoiseLevels& used,
                         double& t_factor, AlignmentSolution& out) const;
  void inertial_history(const Fit& fit, const SigmaParts& parts, const NoiseLevels& used, History& hist,
                        AlignmentSolution& out) const;
  void kalman_history(const Fit& fit, const SigmaParts& parts, const NoiseLevels& used, History& hist,
                      AlignmentSolution& out) const;
  AlignmentSolution finish_static(long rows_read, long last_line, const AlignmentSolution& moving);
  void nis_spans(const KalmanOutput& ko, AlignmentSolution& out) const;
  void summarise(const std::vector<double>& head, const std::vector<double>& sig, const std::vector<Mat3>& Cbn,
                 const std::vector<double>* fwd_head, const std::vector<double>* fwd_sig, AlignmentSolution& out) const;
  void add_warnings(AlignmentSolution& out) const;
};

AlignmentSolver::AlignmentSolver(StrapdownConfig config, AlignmentOptions options, std::string source)
    : impl_(std::make_unique<Impl>(std::move(config), options, std::move(source))) {}
AlignmentSolver::~AlignmentSolver() = default;
void AlignmentSolver::add(const LogSample& s) {
  impl_->watch(s);
  if (impl_->still) impl_->still->add(s);
  const Vec3 w = impl_->T_fb * Vec3(s.gyro_rad_s[0], s.gyro_rad_s[1], s.gyro_rad_s[2]);
  const Vec3 f = impl_->T_fb * Vec3(s.accel_m_s2[0], s.accel_m_s2[1], s.accel_m_s2[2]);
  impl_->add(s.t_mid_s + 0.5 * s.dt_s, s.dt_s, w * s.dt_s, f * s.dt_s, s.line);
}
void AlignmentSolver::add_increments(double t_end_s, double dt_s, const Vec3& dth, const Vec3& dv, long line) {
  if (impl_->still) {  // the static solver reads the declared axes, as from a log
    LogSample ls;
    ls.dt_s = dt_s;
    ls.t_mid_s = t_end_s - 0.5 * dt_s;
    ls.t_s = t_end_s;
    const Vec3 w = impl_->T_fb.transpose() * dth / dt_s, f = impl_->T_fb.transpose() * dv / dt_s;
    for (int k = 0; k < 3; ++k) {
      ls.gyro_rad_s[k] = w(k);
      ls.accel_m_s2[k] = f(k);
    }
    ls.line = line;
    impl_->still->add(ls);
  }
  impl_->add(t_end_s, dt_s, dth, dv, line);
}
AlignmentSolution AlignmentSolver::finish(long rows_read, long last_line) {
  return impl_->finish(rows_read, last_line);
}
const std::vector<Epoch>& AlignmentSolver::epochs() const { return impl_->epochs; }
std::array<double, 6> AlignmentSolver::mean_second_differences() const {
  std::array<double, 6> m{};
  if (impl_->ndiff > 0)
    for (int c = 0; c < 6; ++c) m[c] = impl_->diff2[c] / double(impl_->ndiff);
  return m;
}
double AlignmentSolver::sample_interval_s() const { return impl_->dt0; }

// Step 1: enough record, no dead channel, the specific force is gravity.
void AlignmentSolver::Impl::check_record() const {
  const double t_end = t_origin + T;
  const std::size_t N = epochs.size() - 1;
  if (T < opt.min_duration_s - 0.5 * dt0 || N < 10)  // half a sample: the sum of the intervals rounds
    throw Error(
        fmt::format("{}: the record {} is {:.1f} s long: the alignment needs at least {:g} s and 10 update intervals "
                    "of {:g} s",
                    source, span_text(t_origin, t_end), T, opt.min_duration_s, opt.update_interval_s));
  // auto leaves a constant channel to the static solver (a noise-free or coarsely quantised one is
  // constant on a still base); the moving-base estimators refuse it.
  for (int ch = 0; ch < 6 && watched && opt.method != AlignmentMethod::automatic; ++ch)
    if (whole_record_constant[ch])
      throw Error(
          fmt::format("{}: {} {} is constant over the whole record ({}): a dead, disconnected or saturated channel",
                      source, ch < 3 ? "gyro" : "accelerometer", "xyz"[ch % 3], span_text(t_origin, t_end)));
  const double g = cfg.gravity_m_s2, fmag = sum_fmag / T;
  if (std::abs(fmag - g) > 0.05 * g)
    throw Error(
        fmt::format("{}: the mean specific force {:.5g} m/s^2 over {} is not gravity ({:.5g} m/s^2): check the "
                    "accelerometer unit and columns (gyro and accelerometer swapped?)",
                    source, fmag, span_text(t_origin, t_end), g));
}

// Step 2, the inertial-frame fit alpha_k = n0_R_b0 beta_k (Wahba, SVD).
AlignmentSolver::Impl::Fit AlignmentSolver::Impl::inertial_fit() const {
  Fit f;
  f.w_ie = meridian::w_ie_n(cfg.latitude_rad, 0.0, EarthRotation{cfg.earth_rate_rad_s, 0, 0});
  const std::size_t N = epochs.size() - 1;
  f.alpha.assign(N + 1, Vec3::Zero());
  f.B.setZero();
  for (std::size_t k = 1; k <= N; ++k) {
    f.alpha[k] = alpha_n0(f.w_ie, cfg.gravity_m_s2, epochs[k].t);
    f.B.noalias() += f.alpha[k] * epochs[k].beta.transpose();
  }
  f.C0 = wahba(f.B);
  return f;
}

// Step 3, the Earth rate the record implies: the scale s of w_ie whose fit costs least. The cost
// oscillates in s with a period ~ 2 pi / (Omega T) (the turns of the Earth over the record), so a
// grid of a quarter of that step (at most 0.1) over [0, 3] brackets the minimum, then a golden
// section refines it.
double AlignmentSolver::Impl::earth_rate_ratio(const Fit& f) const {
  const std::size_t N = epochs.size() - 1;
  auto cost = [&](double scale) {
    Mat3 B = Mat3::Zero();
    double aa = 0;
    for (std::size_t k = 1; k <= N; ++k) {
      const Vec3 a = alpha_n0(scale * f.w_ie, cfg.gravity_m_s2, epochs[k].t);
      B.noalias() += a * epochs[k].beta.transpose();
      aa += a.squaredNorm();
    }
    return aa - 2.0 * wahba_gain(B);  // the fit's cost, up to sum |beta|^2
  };
  const double period = 2.0 * M_PI / (cfg.earth_rate_rad_s * std::max(T, 1.0));
  const double step = std::max(3.0 / 2000.0, std::min(0.1, period / 4.0));
  double best = 0, fbest = std::numeric_limits<double>::infinity();
  for (double s = 0; s <= 3.0 + 1e-12; s += step) {
    const double c = cost(s);
    if (c < fbest) fbest = c, best = s;
  }
  double lo = std::max(0.0, best - step), hi = std::min(3.0, best + step);
  const double gr = 0.5 * (std::sqrt(5.0) - 1.0);
  double x1 = hi - gr * (hi - lo), x2 = lo + gr * (hi - lo), f1 = cost(x1), f2 = cost(x2);
  for (int it = 0; it < 40; ++it) {
    if (f1 < f2) {
      hi = x2, x2 = x1, f2 = f1, x1 = hi - gr * (hi - lo), f1 = cost(x1);
    } else {
      lo = x1, x1 = x2, f1 = f2, x2 = lo + gr * (hi - lo), f2 = cost(x2);
    }
  }
  return 0.5 * (lo + hi);
}

// Step 4, the velocity residual u_k = C0 beta_k - alpha_k and the robust scatter of its steps.
AlignmentSolver::Impl::Residuals AlignmentSolver::Impl::velocity_residuals(const Fit& f) const {
  const std::size_t N = epochs.size() - 1;
  Residuals r;
  r.u.resize(N + 1);
  for (std::size_t k = 0; k <= N; ++k) r.u[k] = f.C0 * epochs[k].beta - f.alpha[k];
  r.steps.reserve(3 * N);
  for (std::size_t k = 1; k <= N; ++k)
    for (int a = 0; a < 3; ++a) r.steps.push_back(r.u[k](a) - r.u[k - 1](a));
  r.sd_step = robust_sd(r.steps);
  return r;
}

// Step 5, the base-motion test: windows whose velocity change or displacement of u leaves a robust
// (Theil–Sen) line through their six neighbours; the fit's own slowly growing error cancels, a sway
// or vibration stays within its swing, a start, stop or drive does not.
void AlignmentSolver::Impl::base_motion_test(const Residuals& res, double sigma_v, AlignmentSolution& out) const {
  AzimuthSolution& sol = out.azimuth;
  const std::size_t N = epochs.size() - 1;
  const std::vector<Vec3>& uk = res.u;
  const double h = epochs[1].t - epochs[0].t;
  const long w = std::max(1L, std::lround(opt.motion_window_s / h));
  // Above the sway's own swings, and above the wander of u that the gyros' white noise drives (the
  // attitude random walk tilts gravity: a velocity g ARW w^1.5 and a displacement g ARW w^2.5 over a
  // window of w seconds, with ARW from the sample-to-sample differences).
  const double ws = double(w) * h, g_arw = cfg.gravity_m_s2 * white_from_differences(0);
  const double vel_bound = std::max({opt.motion_velocity_m_s, 8.0 * res.sd_step, 8.0 * g_arw * std::pow(ws, 1.5)});
  const double disp_bound = std::max(opt.motion_displacement_m, 8.0 * g_arw * std::pow(ws, 2.5));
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
  for (std::size_t m = 0; m < W; ++m) {
    const double dvel = (av[m] - ref(av, m)).norm(), disp = (dv[m] - ref(dv, m)).norm();
    if (!(dvel > vel_bound || disp > disp_bound)) continue;
    ++flagged;
    const std::size_t e = start[m] + static_cast<std::size_t>(w);
    const double ta = t_origin + epochs[start[m]].t, tb = t_origin + epochs[e].t;
    auto& ds = sol.disturbances;
    if (!ds.empty() && ds.back().channel == "base motion" && std::abs(ds.back().t_end_s - ta) < 1e-9) {
      ds.back().t_end_s = tb;
      ds.back().line_last = epochs[e].line;
      ds.back().deviation_sigma = std::max(ds.back().deviation_sigma, dvel / sigma_v);
    } else {
      DisturbedSegment seg;
      seg.t_start_s = ta;
      seg.t_end_s = tb;
      seg.line_first = epochs[start[m]].line + 1;
      seg.line_last = epochs[e].line;
      seg.channel = "base motion";
      seg.deviation_sigma = dvel / sigma_v;
      ds.push_back(seg);
    }
  }
  for (const auto& d : sol.disturbances)
    if (d.channel == "base motion")
      sol.warnings.push_back(
          fmt::format("the base moved at {} (velocity change or displacement of the velocity residual beyond {:.3g} "
                      "m/s or {:.3g} m "
                      "over a {:g}-s window); the heading is not reliable there",
                      span_text(d.t_start_s, d.t_end_s), vel_bound, disp_bound, opt.motion_window_s));
  if (flagged > 0) out.base_moved = true;
  if (2 * flagged > W)
    throw Error(fmt::format(
        "{}: the record {} is not consistent with a base at rest on the rotating Earth ({} of {} windows of {:g} s "
        "moved): the base drove away, or the gyro unit or axes are wrong",
        source, span_text(t_origin, t_origin + T), flagged, W, opt.motion_window_s));
  if (flagged > 0) {
    double ms = 0;
    for (double s : res.steps) ms += s * s;
    ms /= double(res.steps.size());
    out.sigma_inflation = std::max(1.0, std::sqrt(ms / std::max(res.sd_step * res.sd_step, 1e-300)));
  }
}

// Step 6 (auto), is the base still? Under the static model every channel is a constant plus white
// noise, so the variance of its block sums over an update interval of `per` samples is per times
// the variance of one sample, which a sixth of the mean squared second difference of consecutive
// samples measures without the slow part of any motion. Base motion (sway, tilt, bumps, a drift of the level) puts
// power at the block scale: the ratio of the two then exceeds max(still_ratio_bound,
// chi-square 0.999 quantile / dof) on some channel.
bool AlignmentSolver::Impl::still_test(AlignmentSolution& out, double& bound) const {
  const std::size_t E = epoch_sum.size() - 1;  // full epochs (epoch_sum[0] is the empty start)
  const double dof = double(E - 1);
  bound = std::max(opt.still_ratio_bound, chi_square_quantile(0.999, dof) / dof);
  double worst = 0;
  int worst_ch = 0;
  const char* worst_scale = "block means";
  for (int c = 0; c < 6; ++c) {
    double m = 0;
    for (std::size_t e = 1; e <= E; ++e) m += epoch_sum[e][c];
    m /= double(E);
    double vb = 0;
    for (std::size_t e = 1; e <= E; ++e) vb += (epoch_sum[e][c] - m) * (epoch_sum[e][c] - m);
    vb /= dof;
    const double white1 = diff2[c] / (6.0 * double(std::max(1L, ndiff)));  // one sample's white variance
    const double white = double(per) * white1;
    // A record without noise and without motion: every block the same to rounding.
    const double ratio = vb <= 1e-24 * m * m ? 0.0 : (white > 0 ? vb / white : std::numeric_limits<double>::infinity());
    if (ratio > worst) worst = ratio, worst_ch = c, worst_scale = "block means";
    // Within the blocks: the samples' scatter about their block mean against the same white level.
    // White noise gives 1; a vibration or sway, correlated from sample to sample, much more.
    if (per >= 4 && white1 > 0) {
      const double r2 = within[c] / (double(E) * double(per - 1)) / white1;
      if (r2 > worst) worst = r2, worst_ch = c, worst_scale = "samples about their block means";
    }
  }
  out.still_ratio = worst;
  const std::string ch = std::string(worst_ch < 3 ? "gyro " : "accelerometer ") + "xyz"[worst_ch % 3];
  if (worst > bound) {
    out.azimuth.method_reason = fmt::format(
        "base motion: the {} of {} ({:g}-s blocks) scatter {:.3g} times its white-noise level (still-base bound "
        "{:.3g})",
        worst_scale, ch, opt.update_interval_s, worst, bound);
    return false;
  }
  if (out.base_moved) {
    out.azimuth.method_reason = "base motion: the velocity residual shows the base moving (see the disturbances)";
    return false;
  }
  out.azimuth.method_reason = fmt::format(
      "still base: the {:g}-s block means of every channel scatter as white noise (largest ratio {:.3g}, {}; bound "
      "{:.3g})",
      opt.update_interval_s, worst, ch, bound);
  return true;
}

// Step 7, sigma from the data (docs/alignment.md "Sigma from the data"): the record is cut into K
// contiguous sub-windows; each is fitted alone (Wahba on the differences of alpha and beta over
// the window: the gyro errors before the window rotate all its beta alike and cancel in the
// heading), its heading referred to the record's middle epoch through the gyro attitude, and its
// variance parts computed at its own middle as for a record of its own.
AlignmentSolver::Impl::SubwindowScatter AlignmentSolver::Impl::subwindow_scatter(const Fit& f, std::size_t mid) const {
  const std::size_t N = epochs.size() - 1;
  const double h = epochs[1].t - epochs[0].t;
  const std::size_t min_len = 10, len = std::max<std::size_t>(min_len, std::lround(opt.subwindow_target_s / h));
  const std::size_t k_pref = std::max(N / len, std::min<std::size_t>(6, N / min_len));
  const int K = static_cast<int>(std::min<std::size_t>(k_pref, static_cast<std::size_t>(opt.max_subwindows)));
  SubwindowScatter sc;
  if (K < 6) return sc;  // too short: K = 0
  sc.K = K;
  std::vector<double> psi(K);
  const Mat3 q_mid = epochs[mid].q.toRotationMatrix();
  for (int w = 0; w < K; ++w) {
    const std::size_t a = N * w / K, b = N * (w + 1) / K;
    const Mat3 Ra = epochs[a].q.toRotationMatrix(), na_R_n0 = n_R_n0(f.w_ie, epochs[a].t);
    std::vector<Epoch> ep(b - a + 1);
    std::vector<Vec3> al(b - a + 1, Vec3::Zero());
    Mat3 B = Mat3::Zero(), Bl = Mat3::Zero();
    for (std::size_t k = a; k <= b; ++k) {
      Epoch& e = ep[k - a];
      e.t = epochs[k].t - epochs[a].t;
      e.q = epochs[a].q.conjugate() * epochs[k].q;
      e.beta = Ra.transpose() * (epochs[k].beta - epochs[a].beta);
      al[k - a] = na_R_n0 * (f.alpha[k] - f.alpha[a]);
      B.noalias() += (f.alpha[k] - f.alpha[a]) * (epochs[k].beta - epochs[a].beta).transpose();
      Bl.noalias() += al[k - a] * e.beta.transpose();
    }
    const Mat3 Cw = wahba(B);  // n0_R_b0 from this window alone
    psi[w] = heading_of(n_R_n0(f.w_ie, epochs[mid].t) * Cw * q_mid);
    const SigmaParts p = inertial_sigma_parts(ep, al, wahba(Bl), Bl, f.w_ie);
    const std::size_t r = (b - a) / 2;
    sc.gw.push_back(p.gw[r]);
    sc.aw.push_back(p.aw[r]);
    sc.v.push_back(p.v[r]);
  }
  // Unwrapped about the first, then the scatter about the mean.
  double m = 0;
  for (double& x : psi) {
    x = psi[0] + wrap_pi(x - psi[0]);
    m += x;
  }
  m /= K;
  for (double x : psi) sc.v_obs += (x - m) * (x - m);
  sc.v_obs /= (K - 1);
  return sc;
}

NoiseLevels AlignmentSolver::Impl::given_noise(double sigma_v) const {
  NoiseLevels n;
  n.arw = cfg.gyro_noise_model ? cfg.gyro_noise_model->arw_rad_sqrt_s : 0.0;
  n.vrw = cfg.vrw_m_s_sqrt_s;
  double sbg2 = cfg.gyro_bias_sigma_rad_s * cfg.gyro_bias_sigma_rad_s;
  if (cfg.gyro_noise_model)
    for (const auto& gm : cfg.gyro_noise_model->gauss_markov) sbg2 += 0.5 * gm.psd_rad2_s3 * gm.correlation_time_s;
  n.sbg = std::sqrt(sbg2);  // a Gauss-Markov drift as a bias of its stationary sigma (N k / 2)
  n.sba = cfg.accel_bias_sigma_m_s2;
  n.sigma_v = sigma_v;
  return n;
}

// Kalman NIS test: 60-s windows beyond the chi-square 0.999 quantile are disturbances; consecutive
// ones are one span and one warning.
void AlignmentSolver::Impl::nis_spans(const KalmanOutput& ko, AlignmentSolution& out) const {
  AzimuthSolution& sol = out.azimuth;
  const std::size_t N = epochs.size() - 1;
  const double h = epochs[1].t - epochs[0].t;
  const long w = std::max(1L, std::lround(opt.nis_window_s / h));
  struct Span {
    double t0, t1, nis_first, nis_last, nis_max;
  };
  std::vector<Span> spans;
  for (std::size_t a = 1; a <= N; a += static_cast<std::size_t>(w)) {
    const std::size_t b = std::min(N, a + static_cast<std::size_t>(w) - 1);
    double s = 0;
    for (std::size_t k = a; k <= b; ++k) s += ko.nis[k];
    const double dof = 3.0 * double(b - a + 1);
    if (!(s > chi_square_quantile(0.999, dof))) continue;
    const double t0 = t_origin + epochs[a - 1].t, t1 = t_origin + epochs[b].t, per_dof = s / dof;
    if (!spans.empty() && std::abs(spans.back().t1 - t0) < 1e-9 && !sol.disturbances.empty()) {
      spans.back().t1 = t1;
      spans.back().nis_last = per_dof;
      spans.back().nis_max = std::max(spans.back().nis_max, per_dof);
      sol.disturbances.back().t_end_s = t1;
      sol.disturbances.back().line_last = epochs[b].line;
      sol.disturbances.back().deviation_sigma = spans.back().nis_max;
      continue;
    }
    spans.push_back({t0, t1, per_dof, per_dof, per_dof});
    DisturbedSegment seg;
    seg.t_start_s = t0;
    seg.t_end_s = t1;
    seg.line_first = epochs[a - 1].line + 1;
    seg.line_last = epochs[b].line;
    seg.channel = "kalman innovations";
    seg.deviation_sigma = per_dof;
    sol.disturbances.push_back(seg);
  }
  for (const auto& s : spans)
    sol.warnings.push_back(
        s.nis_first == s.nis_last
            ? fmt::format(
                  "the zero-velocity model is rejected from {:.0f} to {:.0f} s (NIS {:.3g} per degree of freedom)",
                  s.t0, s.t1, s.nis_first)
            : fmt::format("the zero-velocity model is rejected from {:.0f} to {:.0f} s, NIS {} {:.3g} → {:.3g} per "
                          "degree of freedom (at most {:.3g})",
                          s.t0, s.t1, s.nis_last > s.nis_first ? "rising" : "falling", s.nis_first, s.nis_last,
                          s.nis_max));
}

// The solution at the middle epoch; the history every heading_interval_s; time to the target.
void AlignmentSolver::Impl::summarise(const std::vector<double>& head, const std::vector<double>& sig,
                                      const std::vector<Mat3>& Cbn, const std::vector<double>* fwd_head,
                                      const std::vector<double>* fwd_sig, AlignmentSolution& out) const {
  AzimuthSolution& sol = out.azimuth;
  const std::size_t N = epochs.size() - 1, mid = N / 2;
  const double h = epochs[1].t - epochs[0].t, g = cfg.gravity_m_s2;
  sol.azimuth_rad = wrap_2pi(head[mid]);
  sol.reductions.azimuth_astronomic_instantaneous_rad = sol.azimuth_rad;
  sol.crb_rad = std::nullopt;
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
  const double stated = total_sigma(sol), scale = sig[mid] > 0 ? stated / sig[mid] : 1.0;
  sol.covariance(0, 0) = stated * stated;
  sol.covariance(1, 1) = sol.covariance(2, 2) =
      cfg.vrw_m_s_sqrt_s * cfg.vrw_m_s_sqrt_s / T / (g * g) + std::pow(cfg.accel_bias_sigma_m_s2 / g, 2);
  const long stride = std::max(1L, std::lround(opt.heading_interval_s / h));
  HeadingHistory& hh = out.heading;
  hh.interval_s = double(stride) * h;
  hh.target_sigma_rad = opt.target_sigma_rad;
  for (std::size_t k = 0; k <= N; k += static_cast<std::size_t>(stride)) {
    hh.t_s.push_back(t_origin + epochs[k].t);
    hh.heading_rad.push_back(wrap_2pi(head[k]));
    hh.heading_sigma_rad.push_back(sig[k] * scale);  // the stated sigma's basis and inflation at every epoch
    if (fwd_head) {
      hh.forward_heading_rad.push_back(wrap_2pi((*fwd_head)[k]));
      hh.forward_sigma_rad.push_back((*fwd_sig)[k] * scale);
    }
  }
  if (fwd_sig && opt.target_sigma_rad > 0)
    for (std::size_t k = 1; k <= N; ++k)
      if ((*fwd_sig)[k] * scale <= opt.target_sigma_rad) {
        hh.time_to_target_s = epochs[k].t;
        break;
      }
}

// Warnings as the static solver gives them, for what no record can separate.
void AlignmentSolver::Impl::add_warnings(AlignmentSolution& out) const {
  AzimuthSolution& sol = out.azimuth;
  const double L = cfg.latitude_rad, g = cfg.gravity_m_s2, H = cfg.earth_rate_rad_s * std::cos(L);
  if (out.base_moved && out.sigma_inflation > 1.0)
    sol.warnings.push_back(
        fmt::format("the stated sigma is inflated by {:.3g} for the base motion", out.sigma_inflation));
  if (std::abs(L) > 80 * u::deg)
    sol.warnings.push_back(fmt::format("latitude {:.3f} deg is near a pole: azimuth errors grow as sec L", L / u::deg));
  if (total_sigma(sol) > 5 * u::deg)
    sol.warnings.push_back(
        fmt::format("the heading is barely observable: 1 sigma {:.3g} deg", total_sigma(sol) / u::deg));
  if (!(cfg.gyro_bias_sigma_rad_s > 0))
    sol.warnings.push_back(
        fmt::format("no gyro bias 1 sigma given (gyro_bias_sigma_dph): a constant bias is not separable on a "
                    "quasi-static base; each 0.01 deg/h of horizontal bias errs the azimuth by {:.3f} deg",
                    0.01 * u::deg_per_h / H / u::deg));
  if (!(cfg.accel_bias_sigma_m_s2 > 0))
    sol.warnings.push_back(
        fmt::format("no accelerometer bias 1 sigma given (accel_bias_sigma_ug): each 100 ug of horizontal bias "
                    "errs the azimuth by {:.4f} deg",
                    std::abs(std::tan(L)) * 100e-6 * u::g0 / g / u::deg));
  if (cfg.gyro_noise_model && !cfg.gyro_noise_model->gauss_markov.empty())
    sol.warnings.push_back(
        "the Gauss-Markov gyro drift is modelled as a constant bias of the same 1 sigma (conservative for "
        "correlation times longer than the record)");
  if (cfg.gyro_noise_model && cfg.gyro_noise_model->rrw_rad_s32 > 0)
    sol.warnings.push_back("the rate random walk of the gyro noise model does not enter the alignment sigma");
}

// auto on a still base: the static solver's answer, with the reason and the forward history from
// the running means of the epochs (the static heading of the samples up to t, its sigma scaled as
// 1/sqrt(t) from the stated one: the white-noise law of a mean).
AlignmentSolution AlignmentSolver::Impl::finish_static(long rows_read, long last_line,
                                                       const AlignmentSolution& moving) {
  AlignmentSolution out;
  out.method = AlignmentMethod::static_base;
  out.azimuth = still->finish(rows_read, last_line);
  out.azimuth.method_reason = moving.azimuth.method_reason;
  out.still_ratio = moving.still_ratio;
  for (const auto& s : stuck) {
    out.azimuth.disturbances.push_back(s);
    out.azimuth.warnings.push_back(
        fmt::format("{}: {} identical values over {}", source, s.channel, span_text(s.t_start_s, s.t_end_s)));
  }
  const double stated = total_sigma(out.azimuth), Tuse = out.azimuth.t_last_s - out.azimuth.t_first_s;
  const double random =
      out.azimuth.sigma_model_rad.value_or(out.azimuth.sigma_residual_rad) * out.azimuth.sigma_inflation;
  const double bias = std::sqrt(std::max(0.0, stated * stated - random * random));
  const std::size_t N = epochs.size() - 1;
  const double h = epochs[1].t - epochs[0].t;
  const long stride = std::max(1L, std::lround(opt.heading_interval_s / h));
  HeadingHistory& hh = out.heading;
  hh.interval_s = double(stride) * h;
  hh.target_sigma_rad = opt.target_sigma_rad;
  std::array<double, 6> run_sum{};
  double t_used = 0;
  for (std::size_t k = 0; k <= N; ++k) {
    if (k > 0) {
      for (int c = 0; c < 6; ++c) run_sum[c] += epoch_sum[k][c];
      t_used = epochs[k].t;
    }
    if (k == 0 || k % static_cast<std::size_t>(stride) != 0 || !std::isfinite(random)) continue;
    const Vec3 w(run_sum[0], run_sum[1], run_sum[2]), f(run_sum[3], run_sum[4], run_sum[5]);
    const double fs = std::hypot(random * std::sqrt(Tuse / t_used), bias);
    hh.t_s.push_back(t_origin + epochs[k].t);
    hh.heading_rad.push_back(out.azimuth.azimuth_rad);  // the static solution is one number
    hh.heading_sigma_rad.push_back(stated);
    hh.forward_heading_rad.push_back(wrap_2pi(static_attitude(w / t_used, f / t_used).heading_rad));
    hh.forward_sigma_rad.push_back(fs);
    if (!hh.time_to_target_s && opt.target_sigma_rad > 0 && fs <= opt.target_sigma_rad) hh.time_to_target_s = t_used;
  }
  return out;
}

// finish(), by step: the record's checks, the inertial fit and its Earth-rate check, the noise
// levels and the base-motion test, auto's still-base decision, the sigma from the data, the
// attitude and its sigma at every epoch (inertial fit or filter and smoother), the summary.
AlignmentSolution AlignmentSolver::Impl::finish(long rows_read, long last_line) {
  if (!started) throw Error(fmt::format("{}:{}: no samples in the chosen window", source, last_line));
  for (int ch = 0; ch < 6; ++ch) close_run(ch);
  check_record();
  const std::size_t N = epochs.size() - 1, mid = N / 2;
  const double h = epochs[1].t - epochs[0].t;
  const Fit fit = inertial_fit();

  AlignmentSolution out;
  out.method = opt.method;
  out.n0_R_b0 = fit.C0;
  AzimuthSolution& sol = out.azimuth;
  sol.rows_read = rows_read;
  const double rate_ratio = earth_rate_ratio(fit);
  if (rate_ratio < 0.5 || rate_ratio > 2.0)
    throw Error(fmt::format(
        "{}: the gyros do not see the Earth rate over {} (best-fitting rate {:.3g} x {:.6g} rad/s): check the gyro "
        "unit, scale and axes; the heading is unobservable from this record",
        source, span_text(t_origin, t_origin + T), rate_ratio, cfg.earth_rate_rad_s));
  sol.horizontal_rate_ratio = rate_ratio;

  const Residuals res = velocity_residuals(fit);
  const NoiseLevels given = given_noise(0.0);
  const bool model = given.arw > 0;
  NoiseLevels used = velocity_noise(res, given, h);
  out.velocity_sigma_m_s = used.sigma_v;
  base_motion_test(res, used.sigma_v, out);
  if (opt.method == AlignmentMethod::automatic) {
    std::optional<AlignmentSolution> st = still_base(rows_read, last_line, given, used, out);
    if (st) return std::move(*st);
  }
  const AlignmentMethod method =
      opt.method == AlignmentMethod::inertial ? AlignmentMethod::inertial : AlignmentMethod::kalman;
  out.method = method;
  sol.method = std::string("strapdown-") + alignment_method_name(method);
  for (const auto& s : stuck) {
    sol.disturbances.push_back(s);
    sol.warnings.push_back(
        fmt::format("{}: {} identical values over {}", source, s.channel, span_text(s.t_start_s, s.t_end_s)));
  }
  double t_factor = 1.0;
  const std::string basis = data_sigma(fit, mid, model, given, used, t_factor, out);

  History hist(N);
  const SigmaParts parts = inertial_sigma_parts(epochs, fit.alpha, fit.C0, fit.B, fit.w_ie);
  if (method == AlignmentMethod::inertial)
    inertial_history(fit, parts, used, hist, out);
  else
    kalman_history(fit, parts, used, hist, out);
  // The stated sigma: the random part (model or data) times the inflation and the Student-t factor.
  const double random_mid = hist.sig[mid];
  if (model)
    sol.sigma_model_rad = random_mid;
  else
    sol.sigma_residual_rad = random_mid;
  sol.sigma_inflation = out.sigma_inflation * t_factor;
  if (sol.sigma_inflation > 1.0 && sol.sigma_inflation_basis.empty()) sol.sigma_inflation_basis = "base motion";
  sol.sigma_basis = basis;
  if (opt.method == AlignmentMethod::automatic && cfg.exclude_disturbed)
    sol.warnings.push_back(
        "exclude_disturbed applies to the static solver; on this moving base the filter tracks the motion and uses "
        "every sample");
  summarise(hist.head, hist.sig, hist.Cbn, hist.fwd_head.empty() ? nullptr : &hist.fwd_head,
            hist.fwd_sig.empty() ? nullptr : &hist.fwd_sig, out);
  out.stored_bytes +=
      epochs.capacity() * sizeof(Epoch) + (epoch_sum.capacity() + epoch_d2.capacity()) * sizeof(epoch_sum[0]);
  add_warnings(out);
  return out;
}

// Step 3, the noise levels not given: VRW and the base's velocity sigma from the velocity steps.
NoiseLevels AlignmentSolver::Impl::velocity_noise(const Residuals& res, const NoiseLevels& given, double h) const {
  // Without a given VRW, the steps d_k of u are split into the accelerometer's random walk (steps
  // uncorrelated, variance VRW^2 h) and the base's white velocity noise (e_k - e_{k-1}: lag-1
  // covariance -sigma_v^2) by their moments: sigma_v^2 = -cov(d_k, d_{k-1}), VRW^2 h = var d - 2 sigma_v^2.
  NoiseLevels used = given;
  double sv2_floor = opt.velocity_floor_m_s * opt.velocity_floor_m_s;
  if (!(given.vrw > 0)) {
    double c0 = 0, c1 = 0;
    const std::size_t m = res.steps.size() / 3;
    for (std::size_t k = 0; k < m; ++k)
      for (int a = 0; a < 3; ++a) {
        const double d = res.steps[3 * k + a];
        c0 += d * d;
        if (k > 0) c1 += d * res.steps[3 * (k - 1) + a];
      }
    c0 /= double(3 * m);
    c1 /= double(3 * (m - 1));
    const double sv2 = std::max(sv2_floor, -c1);
    // The smaller of two upper bounds: the steps' random-walk part (which a base velocity correlated
    // over several epochs, a lever-arm sway, still inflates) and the accelerometers' own white level.
    used.vrw = std::min(std::sqrt(std::max(c0 - 2.0 * sv2, 0.25 * c0) / h), white_from_differences(3));
  }
  used.sigma_v = opt.velocity_sigma_m_s > 0
                     ? opt.velocity_sigma_m_s
                     : std::sqrt(std::max(sv2_floor, 0.5 * (res.sd_step * res.sd_step - used.vrw * used.vrw * h)));
  return used;
}

// Step 6 (auto): the still-base tests and the static solver's view; the static solution when the
// record is still, else nothing (and method_reason says why not).
std::optional<AlignmentSolution> AlignmentSolver::Impl::still_base(long rows_read, long last_line,
                                                                   const NoiseLevels& given, const NoiseLevels& used,
                                                                   AlignmentSolution& out) {
  double bound = 0;
  if (still_test(out, bound)) {
    // The static solver's own view of the same record: disturbed windows, or windows that scatter
    // beyond what the white noise gives the static heading (strapdown.hpp: sigma^2 = ARW^2 / (T H^2)
    // + tan^2 L VRW^2 / (g^2 T); chi-square on M - 1 dof, p < 0.01) also mean motion.
    AlignmentSolution st = finish_static(rows_read, last_line, out);
    const AzimuthSolution& a = st.azimuth;
    std::size_t disturbed = 0, M = 0;
    for (const auto& d : a.disturbances) disturbed += d.channel.find("stuck") == std::string::npos;
    for (const auto& w : a.windows) M += !w.disturbed;
    const double L = cfg.latitude_rad, H = cfg.earth_rate_rad_s * std::cos(L), Tu = a.t_last_s - a.t_first_s;
    const double arw = given.arw > 0 ? given.arw : white_from_differences(0);
    const double pred =
        std::sqrt(arw * arw / (Tu * H * H) + std::pow(std::tan(L) * used.vrw / cfg.gravity_m_s2, 2) / Tu);
    const double chi2 = M >= 2 && pred > 0 ? double(M - 1) * std::pow(a.sigma_residual_rad / pred, 2) : 0.0;
    if (disturbed == 0 && !(chi2 > chi_square_quantile(0.99, double(M) - 1.0))) return st;
    out.azimuth.method_reason =
        disturbed > 0 ? fmt::format("base motion: the static solver flags {} disturbed window(s)", disturbed)
                      : fmt::format(
                            "base motion: the static solver's {} windows scatter {:.3g} times what the white noise "
                            "gives (chi-square {:.3g} on {} dof, p < 0.01)",
                            M, a.sigma_residual_rad / pred, chi2, M - 1);
  }
  return std::nullopt;
}

// Step 7, the sigma from the data and the test of the model by the sub-window scatter; returns the
// sigma basis.
std::string AlignmentSolver::Impl::data_sigma(const Fit& fit, std::size_t mid, bool model, const NoiseLevels& given,
                                              NoiseLevels& used, double& t_factor, AlignmentSolution& out) const {
  AzimuthSolution& sol = out.azimuth;
  const std::size_t N = epochs.size() - 1;
  const double h = epochs[1].t - epochs[0].t;
  // Sigma from the data. Without a noise model the working one is measured on the record: the
  // gyros' and accelerometers' white noise from the samples' second differences and the
  // periodogram's floor (white_from_differences: upper bounds, blind to a motion slow against the
  // sample rate; the floor also to a vibration in less than half the band), VRW the
  // smaller of that and the velocity steps' random-walk part. Either model is then tested against
  // the scatter of the sub-window fits (chi-square, K - 1 dof, p < 0.01): beyond it the stated sigma
  // is inflated by the ratio and by the Student-t factor of those K - 1 dof.
  const SubwindowScatter sc = subwindow_scatter(fit, mid);
  if (!model) {
    // A vibration over more than half the band still inflates both measures above the sensor's
    // white noise; the sub-windows bound it from above: the ARW whose predicted scatter matches the
    // observed one's one-sided 84 % upper confidence limit (s^2 (K - 1) / chi-square_0.1587(K - 1)).
    used.arw = white_from_differences(0);
    if (sc.K > 0) {
      NoiseLevels accel_only = used;
      accel_only.arw = 0;
      double gsum = 0;
      for (double x : sc.gw) gsum += x;
      const double v_up = sc.v_obs * (sc.K - 1) / chi_square_quantile(0.1587, sc.K - 1);
      // The gyro's share: the bound less the other parts' prediction, or, where those already
      // explain it (they are upper bounds too), the whole bound.
      const double a2_fit = (sc.K * v_up - sc.K * sc.predicted(accel_only, h)) / (h * gsum);
      const double a2 = a2_fit > 0 ? a2_fit : sc.K * v_up / (h * gsum);
      used.arw = std::min(used.arw, std::sqrt(a2));
    }
  }
  std::string basis = model ? "noise model"
                            : fmt::format(
                                  "data: white noise measured on the record (ARW {:.3g} deg/sqrt(h) from the "
                                  "samples' second differences and the periodogram floor, at most the "
                                  "sub-windows' 84 % bound; VRW {:.3g} m/s/sqrt(h) {})",
                                  used.arw / u::deg_per_sqrt_h, used.vrw * 60.0,
                                  given.vrw > 0 ? "given"
                                                : "from the second differences, the periodogram floor and the "
                                                  "velocity steps");
  if (sc.K == 0) {
    if (!model)
      throw Error(fmt::format(
          "{}: the record {} has {} update intervals: a sigma from the data needs at least 60 (6 sub-windows of "
          "10); give the sensor noise (arw_dpsh, vrw_m_s_sqrt_h or an IMU grade) or a longer record",
          source, span_text(t_origin, t_origin + T), N));
    sol.warnings.push_back(
        "the record is too short to test the noise model against the data (fewer than 6 sub-windows)");
    basis += " (not tested: record too short for sub-windows)";
  } else {
    const double s_ratio = std::sqrt(sc.v_obs / std::max(sc.predicted(used, h), 1e-300));
    const double chi2 = (sc.K - 1) * s_ratio * s_ratio;
    if (chi2 > chi_square_quantile(0.99, sc.K - 1)) {
      t_factor = student_one_sigma_factor(sc.K - 1);
      out.sigma_inflation = std::max(out.sigma_inflation, s_ratio);
      sol.sigma_inflation_basis = fmt::format(
          "the scatter of {} sub-window fits rejects the {}: chi-square {:.3g} on {} dof, p < 0.01; Student-t factor "
          "{:.3g}",
          sc.K, model ? "noise model" : "measured white noise", chi2, sc.K - 1, t_factor);
    } else {
      basis += fmt::format(", tested by the scatter of {} sub-window fits: ratio {:.3g}, chi-square {:.3g} on {} dof",
                           sc.K, s_ratio, chi2, sc.K - 1);
    }
  }

  return basis;
}

// Step 8, inertial: the attitude of every epoch from the fit, its sigma from the fit's response.
void AlignmentSolver::Impl::inertial_history(const Fit& fit, const SigmaParts& parts, const NoiseLevels& used,
                                             History& hist, AlignmentSolution& out) const {
  for (std::size_t k = 0; k < hist.head.size(); ++k) {
    hist.Cbn[k] = n_R_n0(fit.w_ie, epochs[k].t) * fit.C0 * epochs[k].q.toRotationMatrix();
    hist.head[k] = heading_of(hist.Cbn[k]);
    hist.sig[k] = std::sqrt(parts.var(k, used));
  }
  out.azimuth.chi2_basis = "n/a (inertial fit)";
}

// Step 8, kalman: the filter and smoother about the inertial fit, relinearised and with R matched to
// the innovations; the smoothed and the forward attitude of every epoch with their sigmas; the NIS test.
void AlignmentSolver::Impl::kalman_history(const Fit& fit, const SigmaParts& parts, const NoiseLevels& used,
                                           History& hist, AlignmentSolution& out) const {
  const std::size_t N = epochs.size() - 1;
  hist.fwd_head.resize(N + 1);
  hist.fwd_sig.resize(N + 1);
  KalmanModel km;
  km.arw = used.arw;
  km.vrw = used.vrw;
  km.sigma_bg = std::max(used.sbg, 1e-6 * cfg.earth_rate_rad_s);  // floors keep the smoother's solve regular
  km.sigma_ba = std::max(used.sba, 1e-7 * cfg.gravity_m_s2);
  km.sigma_v = used.sigma_v;
  // Prior about the inertial fit: ten times its own sigma (so it adds ~1 % of that information),
  // at least initial_attitude_sigma_rad. The filter is relinearised about its smoothed initial
  // attitude until the correction is below 1e-4 rad, and, when the velocity sigma comes from the
  // data, R is matched to the innovations (sigma_v^2 scaled by median NIS / its chi-square median
  // while that exceeds 1.05; Mehra 1970): a sway seen through a lever arm is a correlated velocity
  // that the step scatter underestimates. At most six passes.
  km.sigma_att0 = std::clamp(10.0 * std::sqrt(parts.var(0, used)), opt.initial_attitude_sigma_rad, 30.0 * u::deg);
  const bool adapt = !(opt.velocity_sigma_m_s > 0);
  Mat3 C0k = fit.C0;
  KalmanOutput ko;
  std::vector<Vec3> uu(N + 1);
  for (int pass = 0; pass < 6; ++pass) {
    for (std::size_t k = 0; k <= N; ++k) uu[k] = C0k * epochs[k].beta - fit.alpha[k];
    ko = kalman_rts(epochs, uu, fit.alpha, C0k, km);
    const double c = ko.phi[0].norm();
    // Median NIS against the chi-square(3) median: robust to a bump or a drive in part of the
    // record, which the NIS test is to catch rather than absorb.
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
  auto attitude = [&](const Vec3& phi, std::size_t k) {
    const double a = phi.norm();
    return Mat3(n_R_n0(fit.w_ie, epochs[k].t) *
                Eigen::AngleAxisd(-a, a > 0 ? Vec3(phi / a) : Vec3::UnitZ()).toRotationMatrix() * C0k *
                epochs[k].q.toRotationMatrix());
  };
  for (std::size_t k = 0; k <= N; ++k) {
    hist.Cbn[k] = attitude(ko.phi[k], k);
    hist.head[k] = heading_of(hist.Cbn[k]);
    const Vec3 P = n_R_n0(fit.w_ie, epochs[k].t).transpose() * heading_gradient(hist.Cbn[k]);
    hist.sig[k] = std::sqrt(std::max(0.0, P.dot(ko.P_phi[k] * P)));
    const Mat3 Cf = attitude(ko.phi_forward[k], k);
    hist.fwd_head[k] = heading_of(Cf);
    const Vec3 Pf = n_R_n0(fit.w_ie, epochs[k].t).transpose() * heading_gradient(Cf);
    hist.fwd_sig[k] = std::sqrt(std::max(0.0, Pf.dot(ko.P_phi_forward[k] * Pf)));
  }
  out.nis_mean = ko.nis_sum / ko.nis_dof;
  out.azimuth.chi2 = ko.nis_sum;
  out.azimuth.dof = ko.nis_dof;
  out.azimuth.chi2_basis = "sum of normalised innovations squared (zero-velocity updates)";
  nis_spans(ko, out);
  if (ko.nis_sum > chi_square_quantile(0.999, ko.nis_dof)) {
    out.model_rejected = true;
    const double before = out.sigma_inflation;
    out.sigma_inflation = std::max(out.sigma_inflation, std::sqrt(out.nis_mean));
    out.azimuth.warnings.push_back(fmt::format(
        "the filter's model is rejected over the record (mean NIS {:.3g}, p < 0.001): the stated sigma is inflated "
        "by {:.3g}",
        out.nis_mean, out.sigma_inflation));
    if (out.sigma_inflation > before)
      out.azimuth.sigma_inflation_basis = fmt::format("mean NIS {:.3g} of the zero-velocity updates", out.nis_mean);
  }
}

AlignmentSolution align_record(const ImuRecord& rec, const StrapdownConfig& config, const AlignmentOptions& options) {
  const Mat3 T_fb = frd_R_body(config.axes);  // the declared axes, as for a log
  if (options.method == AlignmentMethod::static_base) {
    StrapdownSolver s(config, "record");
    const long n = static_cast<long>(rec.increments.size());
    for (std::size_t i = 0; i < rec.increments.size(); ++i) s.add(imu_record_sample(rec, i));
    AlignmentSolution out;
    out.azimuth = s.finish(n, n);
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

AlignmentSolution alignment_detail::static_alignment_solution(AzimuthSolution azimuth) {
  AlignmentSolution out;
  out.azimuth = std::move(azimuth);
  out.heading.t_s = {out.azimuth.epoch_s};
  out.heading.heading_rad = {out.azimuth.azimuth_rad};
  out.heading.heading_sigma_rad = {total_sigma(out.azimuth)};
  if (!out.azimuth.disturbances.empty())
    out.azimuth.warnings.push_back(
        "the static solver assumes a still base: on a base that moves use the auto or kalman method "
        "(docs/alignment.md)");
  return out;
}

AlignmentSolution solve_alignment(LogReader& reader, const StrapdownConfig& config, const AlignmentOptions& options) {
  LogSample s;
  if (options.method == AlignmentMethod::static_base) return static_alignment_solution(solve_strapdown(reader, config));
  AlignmentSolver solver(config, options, reader.path());
  while (reader.next(s)) {
    solver.add(s);
  }
  return solver.finish(reader.rows_read(), reader.line());
}

}  // namespace meridian::inline solve
