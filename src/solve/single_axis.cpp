// Single-axis solve: indexed schedules and carouseling (solve.hpp; docs/solve.md).
#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <cmath>
#include <fmt/format.h>

#include "meridian/core/error.hpp"
#include "meridian/estimate/least_squares.hpp"
#include "meridian/model/earth.hpp"
#include "meridian/solve/solve.hpp"
#include "solve/detail/disturbance.hpp"
#include "solve/detail/solve_detail.hpp"
#include "solve/detail/window_accumulator.hpp"

namespace meridian::inline solve {

using detail::Moments;
namespace u = units;

struct SingleAxisSolver::Impl {
  SingleAxisConfig cfg;
  std::string source;
  bool started = false;
  double t_origin = 0, dt = 0;
  int nz = 0, i_d = -1, i_ks = -1, i_ki = -1, iy = 0;
  double Omega_s = 0, H = 0;
  long last_line = 0;

  struct Dwell {
    int index = 0;
    double angle = 0;
    Triad triad{Vec3::Zero(), Vec3::Zero(), Vec3::Zero(), ""};
    Moments m;
    detail::WindowAccumulator<Moments> windows;  // from the dwell's first sample
  };
  bool have_cur = false;
  Dwell cur;
  // TiltRate::integrated: the dwell's last sample so far, waiting for its right boundary tilt (the
  // mean of it and the next sample); left_* is its left boundary tilt (none for a dwell's first).
  struct PendingTilt {
    bool have = false, has_left = false;
    double t_dwell = 0, dt = 0, n = 0, e = 0, left_n = 0, left_e = 0;
  } pending;

  // A sample interval's tilt change / interval goes to the window that holds the sample.
  void add_tilt_change(double right_n, double right_e) {
    Moments& w = cur.windows.at(pending.t_dwell);
    w.Rn += (right_n - pending.left_n) / pending.dt;
    w.Re += (right_e - pending.left_e) / pending.dt;
  }
  void integrate_tilt(const LogSample& s, double t_dwell) {
    if (pending.have) {
      const double bn = 0.5 * (pending.n + s.tilt_north_rad), be = 0.5 * (pending.e + s.tilt_east_rad);
      if (!pending.has_left) {  // the dwell's first sample: its left boundary reflects bn through it
        pending.left_n = 2 * pending.n - bn;
        pending.left_e = 2 * pending.e - be;
      }
      add_tilt_change(bn, be);
      pending.has_left = true;
      pending.left_n = bn;
      pending.left_e = be;
    }
    pending.have = true;
    pending.t_dwell = t_dwell;
    pending.dt = s.dt_s;
    pending.n = s.tilt_north_rad;
    pending.e = s.tilt_east_rad;
  }
  // At the dwell's end: the last sample's right boundary is the reflection of its left one.
  void finish_tilt() {
    if (pending.have && pending.has_left)
      add_tilt_change(2 * pending.n - pending.left_n, 2 * pending.e - pending.left_e);
    pending = PendingTilt{};
  }
  std::vector<Dwell> dwells;
  std::vector<DisturbedSegment> disturbances;
  int dropped_dwells = 0;

  // carousel
  Eigen::Matrix<long double, Eigen::Dynamic, Eigen::Dynamic> Mc;
  long nc = 0;
  double tc_first = 0, tc_last = 0;
  static constexpr int kBins = 72;
  std::vector<Eigen::VectorXd> bins;  // per table-angle bin: sum of z (nz), count
  double prev_angle = 0, prev_t = 0;
  // Carousel under a correlated noise model: the ordinary least-squares estimate's exact variance
  // needs X' Sigma X over all sample pairs. Each component's sample covariance has a structure that
  // a running recursion sums exactly in one pass (docs/solve.md, "Carouseling"): per GM term
  // (stationary, interval means: lag-m covariance C1 q^(m-1)) r = sum_{j<i} q^(i-j-1) x_j and
  // A = sum_i (x_i r_i' + r_i x_i'); for the rate random walk (covariance K^2 (min(tau_i, tau_j) -
  // delta_ij dt/6), tau from the first sample's start) u = sum_{j<i} tau_j x_j and
  // R = sum_i (tau_i x_i x_i' + u_i x_i' + x_i u_i'); for quantisation (lag-1 covariance) the
  // products of neighbours. x is the regressor without the data.
  std::optional<NoiseModel> carousel_model;
  std::vector<double> gm_q;  // per GM term: e^{-dt/k}
  std::vector<Eigen::VectorXd> gm_r;
  std::vector<Eigen::MatrixXd> gm_A;
  Eigen::VectorXd rrw_u, x_prev;
  Eigen::MatrixXd rrw_R, quant_Q1;
  double tc_start = 0;

  void carousel_noise_add(const Eigen::VectorXd& x, double t) {
    if (!carousel_model) return;
    if (gm_r.empty() && gm_A.empty() && rrw_R.size() == 0) {  // first sample: set up
      tc_start = t - 0.5 * dt;
      for (const auto& g : carousel_model->gauss_markov) {
        gm_q.push_back(std::exp(-dt / g.correlation_time_s));
        gm_r.push_back(Eigen::VectorXd::Zero(nz));
        gm_A.push_back(Eigen::MatrixXd::Zero(nz, nz));
      }
      rrw_u = Eigen::VectorXd::Zero(nz);
      rrw_R = Eigen::MatrixXd::Zero(nz, nz);
      quant_Q1 = Eigen::MatrixXd::Zero(nz, nz);
      x_prev = Eigen::VectorXd::Zero(nz);
    }
    for (std::size_t g = 0; g < gm_q.size(); ++g) {
      gm_A[g].noalias() += x * gm_r[g].transpose() + gm_r[g] * x.transpose();
      gm_r[g] = gm_q[g] * gm_r[g] + x;
    }
    if (carousel_model->rrw_rad_s32 > 0) {
      const double tau = t - tc_start;
      rrw_R.noalias() += tau * x * x.transpose() + rrw_u * x.transpose() + x * rrw_u.transpose();
      rrw_u += tau * x;
    }
    if (carousel_model->quantization_rad > 0) {
      quant_Q1.noalias() += x * x_prev.transpose() + x_prev * x.transpose();
      x_prev = x;
    }
  }

  // X' Sigma X (nz x nz, data row and column zero) for the carousel's samples; Mreg = X'X.
  Eigen::MatrixXd carousel_noise_moment(const Eigen::MatrixXd& Mreg) const {
    const NoiseModel& m = *carousel_model;
    Eigen::MatrixXd G = (m.arw_rad_sqrt_s * m.arw_rad_sqrt_s / dt) * Mreg;
    for (std::size_t g = 0; g < gm_q.size(); ++g) {
      // Interval means of a stationary GM over equal, adjacent intervals (noise_model.hpp):
      // C0 = N k^2 (dt - k(1 - q)) / dt^2, C1 = N k^3 (1 - q)^2 / (2 dt^2).
      const double N = m.gauss_markov[g].psd_rad2_s3, k = m.gauss_markov[g].correlation_time_s;
      const double one_q = -std::expm1(-dt / k);
      const double c0 = N * k * k * (dt - k * one_q) / (dt * dt), c1 = N * k * k * k * one_q * one_q / (2 * dt * dt);
      G += c0 * Mreg + c1 * gm_A[g];
    }
    if (m.rrw_rad_s32 > 0) G += m.rrw_rad_s32 * m.rrw_rad_s32 * (rrw_R - (dt / 6.0) * Mreg);
    if (m.quantization_rad > 0) {
      const double e2 = m.quantization_rad * m.quantization_rad / 12.0 / (dt * dt);  // angle error var / dt^2
      G += e2 * (2.0 * Mreg - quant_Q1);
    }
    // Turn-on bias (one constant over the record) is absorbed by the bias parameter; a scale-factor
    // error scales the sinusoid without turning it. Neither changes the azimuth.
    return G;
  }

  bool has_model() const { return cfg.noise_model && !cfg.noise_model->empty(); }
  // Covariance of interval means under the configured model (times from the log origin, >= 0).
  Eigen::MatrixXd cov_means(const std::vector<double>& t0, const std::vector<double>& t1,
                            const std::vector<int>& pos) const {
    return interval_mean_covariance(*cfg.noise_model, t0, t1, pos);
  }

  Impl(SingleAxisConfig c, std::string s) : cfg(std::move(c)), source(std::move(s)) {
    int k = 3;
    if (cfg.fit_drift) i_d = k++;
    if (cfg.fit_g_sensitivity) {
      i_ks = k++;
      i_ki = k++;
    }
    iy = k++;
    nz = k;
    Omega_s = cfg.earth_rate_rad_s * std::sin(cfg.latitude_rad);
    H = cfg.earth_rate_rad_s * std::cos(cfg.latitude_rad);
    if (!(std::abs(cfg.latitude_rad) < kMaxLatitudeDeg * u::deg))
      throw Error(fmt::format("latitude {} deg: |latitude| must be < {} deg (azimuth is unobservable at the poles)",
                              cfg.latitude_rad / u::deg, kMaxLatitudeDeg));
    if (cfg.carousel && !cfg.table_mount) throw Error("carousel solve needs a table-angle column and a gyro mount");
    if (cfg.triads.empty() && !cfg.table_mount)
      throw Error("solve needs a schedule (triads per position) or a table mount");
    Mc = Eigen::Matrix<long double, Eigen::Dynamic, Eigen::Dynamic>::Zero(nz, nz);
    if (cfg.carousel && has_model()) carousel_model = *cfg.noise_model;
  }

  // Regressor z (without the data) at t (relative to the origin) and the offset c added to the rate.
  Eigen::VectorXd regressor(const Triad& tr, double t, double& offset) const {
    Eigen::VectorXd z = Eigen::VectorXd::Zero(nz);
    z(0) = tr.ira.x();
    z(1) = -tr.ira.y();
    z(2) = 1.0;
    if (i_d >= 0) z(i_d) = t;
    if (i_ks >= 0) {
      const double g = cfg.gravity_m_s2;
      z(i_ks) = -g * tr.ira.z();  // k_SRA f_IRA, f_p = (0, 0, -g)   (Eq. 1)
      z(i_ki) = g * tr.sra.z();   // -k_IRA f_SRA
    }
    offset = Omega_s * tr.ira.z();  // the known vertical Earth-rate term -Omega sin L z moved to the data
    return z;
  }

  const Triad& triad_of_index(double idx, long line) const {
    const std::size_t j = static_cast<std::size_t>(idx);
    if (j < 1 || j > cfg.triads.size())
      throw Error(fmt::format("{}:{}: position index {} but the schedule has {} positions", source, line, j,
                              cfg.triads.size()));
    return cfg.triads[j - 1];
  }

  // The disturbance test on a dwell's windows: sigma of a window mean is Var(window mean - dwell
  // mean) under the model (the dwell's turn-on bias and slow drift cancel), never below the pooled
  // white scatter / sqrt(n) seen in the data nor the robust scatter of the window means.
  std::vector<int> flag_windows(const std::vector<Moments>& ws, std::vector<int>& map, std::vector<double>& dev) const {
    std::vector<double> means, sig, vars;
    for (const auto& w : ws)
      if (w.n >= 2) vars.push_back(w.var_y());
    const double pooled = detail::median(vars);
    double t_lo = 1e300, t_hi = -1e300;
    for (const auto& w : ws)
      if (w.n > 0) {
        t_lo = std::min(t_lo, w.t_first);
        t_hi = std::max(t_hi, w.t_last);
      }
    for (std::size_t i = 0; i < ws.size(); ++i) {
      const auto& w = ws[i];
      if (w.n < 1) continue;
      double v = pooled / w.n;
      if (has_model()) {
        const std::vector<double> a{w.t_first - 0.5 * dt, t_lo - 0.5 * dt}, b{w.t_last + 0.5 * dt, t_hi + 0.5 * dt};
        const Eigen::MatrixXd Cw = cov_means(a, b, {0, 0});
        v = std::max(v, Cw(0, 0) - 2 * Cw(0, 1) + Cw(1, 1));
      }
      means.push_back(w.mean_y());
      sig.push_back(std::sqrt(v));
      map.push_back(static_cast<int>(i));
    }
    const double mad = detail::mad_sigma(means);
    for (double& x : sig) x = std::max(x, mad);
    double ref = 0;
    std::vector<int> flagged;
    for (int k : detail::outlying(means, sig, cfg.threshold_sigma, ref, &dev)) flagged.push_back(map[k]);
    return flagged;
  }

  // Consecutive flagged windows of a dwell as disturbed segments.
  void add_segments(const Dwell& d, const std::vector<Moments>& ws, const std::vector<int>& flagged,
                    const std::vector<int>& map, const std::vector<double>& dev) {
    for (std::size_t a = 0; a < flagged.size();) {
      std::size_t b = a;
      double worst = 0;
      while (b + 1 < flagged.size() && flagged[b + 1] == flagged[b] + 1) ++b;
      for (std::size_t k = a; k <= b; ++k)
        for (std::size_t q = 0; q < map.size(); ++q)
          if (map[q] == flagged[k]) worst = std::max(worst, dev[q]);
      DisturbedSegment seg;
      seg.t_start_s = ws[flagged[a]].t_first + t_origin;
      seg.t_end_s = ws[flagged[b]].t_last + t_origin;
      seg.line_first = ws[flagged[a]].line_first;
      seg.line_last = ws[flagged[b]].line_last;
      seg.deviation_sigma = worst;
      seg.excluded = cfg.exclude_disturbed;
      seg.channel = fmt::format("gyro (position {})", d.index);
      disturbances.push_back(seg);
      a = b + 1;
    }
  }

  // Ends the current dwell: detection, then its moments from the (kept) windows.
  void close_dwell() {
    if (!have_cur) return;
    finish_tilt();
    have_cur = false;
    Dwell d = std::move(cur);
    const std::vector<Moments> ws = d.windows.release();
    std::vector<int> flagged;
    if (cfg.detect_disturbance && ws.size() >= 3) {
      std::vector<int> map;
      std::vector<double> dev;
      flagged = flag_windows(ws, map, dev);
      add_segments(d, ws, flagged, map, dev);
    }
    d.m = Moments{};
    for (std::size_t i = 0; i < ws.size(); ++i) {
      const bool bad = std::find(flagged.begin(), flagged.end(), static_cast<int>(i)) != flagged.end();
      if (bad && cfg.exclude_disturbed) continue;
      d.m.merge(ws[i]);
    }
    if (d.m.n == 0) {
      ++dropped_dwells;
      return;
    }
    dwells.push_back(std::move(d));
  }

  void add(const LogSample& s) {
    if (!started) {
      started = true;
      t_origin = s.t_mid_s - 0.5 * s.dt_s;
      dt = s.dt_s;
      prev_angle = s.table_angle_rad;
      prev_t = s.t_mid_s;
    }
    last_line = s.line;
    const double t = s.t_mid_s - t_origin;
    if (cfg.carousel)
      add_carousel(s, t);
    else
      add_indexed(s, t);
  }

  // Carousel: every sample its own triad; the per-sample quadratic form, the noise recursions and
  // the table-angle bins.
  void add_carousel(const LogSample& s, double t) {
    const Triad tr = rotate_about_down(*cfg.table_mount, s.table_angle_rad);
    double off = 0;
    Eigen::VectorXd z = regressor(tr, t, off);
    // Table rate about Down seen by the IRA's vertical component (zero for a horizontal IRA).
    double rate = 0;
    if (s.t_mid_s > prev_t) rate = wrap_pi(s.table_angle_rad - prev_angle) / (s.t_mid_s - prev_t);
    prev_angle = s.table_angle_rad;
    prev_t = s.t_mid_s;
    if (carousel_model) {
      Eigen::VectorXd x = z;
      x(iy) = 0.0;
      carousel_noise_add(x, t);
    }
    z(iy) = s.gyro_rad_s[0] + off - tr.ira.z() * rate;
    const Eigen::Matrix<long double, Eigen::Dynamic, 1> zl = z.cast<long double>();
    Mc.selfadjointView<Eigen::Upper>().rankUpdate(zl);
    // Table-angle bins (5 deg) of the regressor and data: the model is linear in them, so the
    // bin-mean residual is exact (for the plot and the table).
    const int b = std::min(kBins - 1, static_cast<int>(wrap_2pi(s.table_angle_rad) / (2 * u::pi / kBins)));
    if (bins.empty()) bins.assign(kBins, Eigen::VectorXd::Zero(nz + 1));
    bins[b].head(nz) += z;
    bins[b](nz) += 1.0;
    if (nc == 0) tc_first = t;
    tc_last = t;
    ++nc;
  }

  // Indexed schedule: a new dwell where the position index (or the table angle) changes; the
  // sample goes to its detection window.
  void add_indexed(const LogSample& s, double t) {
    bool same = have_cur;
    int index = 0;
    double angle = 0;
    if (cfg.table_mount) {
      angle = s.table_angle_rad;
      same = same && std::abs(wrap_pi(angle - cur.angle)) <= cfg.table_angle_tolerance_rad;
    } else {
      index = static_cast<int>(s.position);
      same = same && index == cur.index;
    }
    if (!same) {
      close_dwell();
      cur = Dwell{};
      have_cur = true;
      cur.index = cfg.table_mount ? static_cast<int>(dwells.size() + dropped_dwells + 1) : index;
      cur.angle = angle;
      cur.triad = cfg.table_mount ? rotate_about_down(*cfg.table_mount, angle) : triad_of_index(index, s.line);
      cur.m.t_first = t;
    }
    if (!cur.windows.started()) cur.windows.start(std::max(cfg.window_s, dt));
    cur.windows.at(t - cur.m.t_first).add(t, s.gyro_rad_s[0], s.tilt_north_rad, s.tilt_east_rad, s.line);
    if (cfg.tilt_rate == TiltRate::integrated) integrate_tilt(s, t - cur.m.t_first);
  }

  // Tiltmeter correction of a dwell's mean rate (first order; docs/solve.md "Tiltmeter"): the tilt
  // eps_N (about platform x) and eps_E (about y) turn the vertical Earth rate into the platform's
  // horizontal axes, dw_p = (eps_E Omega sin L, -eps_N Omega sin L, 0), and the tilt rates add
  // w_np_p = (deps_N/dt, deps_E/dt, 0) (frames.hpp, first order).
  double tilt_correction(const Dwell& d) const {
    if (cfg.triads.empty() && !cfg.table_mount) return 0.0;
    const Moments& m = d.m;
    const double en = static_cast<double>(m.Sn / m.n), ee = static_cast<double>(m.Se / m.n);
    double rn = m.slope(m.Stn, m.Sn), re = m.slope(m.Ste, m.Se);
    if (cfg.tilt_rate == TiltRate::integrated) {  // the mean over the samples of their tilt change / interval
      rn = static_cast<double>(m.Rn / m.n);
      re = static_cast<double>(m.Re / m.n);
    }
    const Vec3 dw(ee * Omega_s + rn, -en * Omega_s + re, 0.0);
    return d.triad.ira.dot(dw);
  }
};

SingleAxisSolver::SingleAxisSolver(SingleAxisConfig config, std::string source)
    : impl_(std::make_unique<Impl>(std::move(config), std::move(source))) {}
SingleAxisSolver::~SingleAxisSolver() = default;
void SingleAxisSolver::add(const LogSample& s) { impl_->add(s); }

namespace {

using LMat = Eigen::Matrix<long double, Eigen::Dynamic, Eigen::Dynamic>;
using LVec = Eigen::Matrix<long double, Eigen::Dynamic, 1>;

std::vector<std::string> param_names(int nz, int i_d, int i_ks) {
  std::vector<std::string> v{"azimuth_rad", "bias_rad_s"};
  for (int k = 3; k < nz - 1; ++k) {
    if (k == i_d)
      v.push_back("drift_rad_s2");
    else if (k == i_ks)
      v.push_back("k_sra_rad_s_per_m_s2");
    else
      v.push_back("k_ira_rad_s_per_m_s2");
  }
  return v;
}

// Shift the time origin of the drift column to t_ref: z_d' = z_d - t_ref z_B.
Eigen::MatrixXd shift_time(const LMat& M, int i_d, double t_ref) {
  LMat T = LMat::Identity(M.rows(), M.cols());
  if (i_d >= 0) T(i_d, 2) = -static_cast<long double>(t_ref);
  return (T * M * T.transpose()).cast<double>();
}

}  // namespace

namespace {

// Step 1, assemble: the quadratic-form matrix M = sum z z' (origin-relative time) over the
// carousel's samples, or over the dwells from their moments (exact), and the data span.
struct Assembled {
  LMat M;
  long n = 0;
  double t_first = 0, t_last = 0;
  std::vector<double> tilt_corr;  // per dwell
};

Assembled assemble_carousel(const SingleAxisSolver::Impl& I, long last_line) {
  if (I.nc == 0) throw Error(fmt::format("{}:{}: no samples in the chosen window", I.source, last_line));
  Assembled a;
  a.M = I.Mc.selfadjointView<Eigen::Upper>();
  a.n = I.nc;
  a.t_first = I.tc_first;
  a.t_last = I.tc_last;
  return a;
}

Assembled assemble_dwells(SingleAxisSolver::Impl& I, long last_line) {
  I.close_dwell();
  if (I.dwells.empty()) throw Error(fmt::format("{}:{}: no samples in the chosen window", I.source, last_line));
  if (I.dwells.size() < 2) {
    const auto& d = I.dwells.front();
    throw Error(
        fmt::format("{}:{}: the log ends within its first position (position {}, lines {}-{}); a solve needs at "
                    "least two positions",
                    I.source, last_line, d.index, d.m.line_first, d.m.line_last));
  }
  const int nz = I.nz, iy = I.iy;
  Assembled a;
  a.M = LMat::Zero(nz, nz);
  a.t_first = I.dwells.front().m.t_first;
  a.t_last = I.dwells.back().m.t_last;
  for (const auto& d : I.dwells) {
    double off = 0;
    const Eigen::VectorXd zc = I.regressor(d.triad, 0.0, off);
    const double corr = I.tilt_correction(d);
    a.tilt_corr.push_back(corr);
    LVec v = zc.cast<long double>();
    v(iy) = static_cast<long double>(off) - corr;
    // rows of the dwell: z_i = v + t_i e_d + y_i e_y; sum z z' from the moments (exact).
    const Moments& m = d.m;
    const long double nn = m.n;
    LVec ed = LVec::Zero(nz), ey = LVec::Zero(nz);
    ey(iy) = 1;
    a.M += nn * v * v.transpose() + m.Sy * (v * ey.transpose() + ey * v.transpose()) + m.Syy * ey * ey.transpose();
    if (I.i_d >= 0) {
      ed(I.i_d) = 1;
      a.M += m.St * (v * ed.transpose() + ed * v.transpose()) + m.Stt * ed * ed.transpose() +
             m.Sty * (ed * ey.transpose() + ey * ed.transpose());
    }
    a.n += m.n;
  }
  return a;
}

// Step 2, observability: the linear parameters present (X, Y only if some input axis has them),
// each with a regressor, and separable by the positions; errors name them.
struct Observable {
  bool hasX = false, hasY = false;
  std::vector<int> cols;  // columns of M of the linear parameters
};

void check_separable(const SingleAxisSolver::Impl& I, const Eigen::MatrixXd& Mll, const Observable& o, double tiny,
                     long last_line) {
  const auto names = param_names(I.nz, I.i_d, I.i_ks);
  const int nl = static_cast<int>(o.cols.size());
  std::string zero;
  for (int a = 0; a < nl; ++a)
    if (!(Mll(a, a) > tiny)) zero += (zero.empty() ? "" : ", ") + names[o.cols[a] - 1];
  if (!zero.empty())
    throw Error(
        fmt::format("{}:{}: {} not observable with this schedule (its regressor is zero in every position: "
                    "g-sensitivity needs positions with a vertical IRA or SRA); drop the option",
                    I.source, last_line, zero));
  const Eigen::VectorXd s = Mll.diagonal().cwiseSqrt().cwiseInverse();
  const Eigen::MatrixXd Nn = s.asDiagonal() * Mll * s.asDiagonal();
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(Nn);
  if (es.eigenvalues()(0) >= 1e-11 * es.eigenvalues()(nl - 1)) return;
  std::string which;
  const Eigen::VectorXd ev = es.eigenvectors().col(0);
  for (int a = 0; a < nl; ++a) {
    if (std::abs(ev(a)) < 0.2) continue;
    const std::string nm = o.cols[a] == 0 ? "cos(azimuth)" : o.cols[a] == 1 ? "sin(azimuth)" : names[o.cols[a] - 1];
    which += (which.empty() ? "" : ", ") + nm;
  }
  throw Error(
      fmt::format("{}:{}: the log cannot separate {} ({} position(s) with data); use more positions or "
                  "fewer unknowns (fit_drift, fit_g_sensitivity)",
                  I.source, last_line, which, I.cfg.carousel ? 0 : I.dwells.size()));
}

// Step 3, start: the unconstrained linear fit, A0 = atan2(Y, X) (asin / acos when only one of
// them is sensed), then Gauss–Newton on c' M c with X^2 + Y^2 = H^2 (docs/solve.md, step 3).
detail::QfResult ordinary_fit(const SingleAxisSolver::Impl& I, const Eigen::MatrixXd& Md, long n, long last_line,
                              Observable& o, AzimuthSolution& sol) {
  const double tiny = 1e-20 * static_cast<double>(n);
  o.hasX = Md(0, 0) > tiny;
  o.hasY = Md(1, 1) > tiny;
  if (!o.hasX && !o.hasY)
    throw Error(
        fmt::format("{}: no position has a horizontal input axis; the schedule cannot sense azimuth", I.source));
  if (o.hasX) o.cols.push_back(0);
  if (o.hasY) o.cols.push_back(1);
  for (int k = 2; k < I.iy; ++k) o.cols.push_back(k);
  const int nl = static_cast<int>(o.cols.size());
  Eigen::MatrixXd Mll(nl, nl);
  Eigen::VectorXd mly(nl);
  for (int a = 0; a < nl; ++a) {
    mly(a) = Md(o.cols[a], I.iy);
    for (int b = 0; b < nl; ++b) Mll(a, b) = Md(o.cols[a], o.cols[b]);
  }
  check_separable(I, Mll, o, tiny, last_line);
  const Eigen::VectorXd theta = Mll.ldlt().solve(mly);
  double A0 = 0;
  int off = 1;
  if (o.hasX && o.hasY) {
    A0 = std::atan2(theta(1), theta(0));
    sol.horizontal_rate_ratio = std::hypot(theta(0), theta(1)) / I.H;
    off = 2;
  } else if (o.hasY) {
    A0 = std::asin(std::clamp(theta(0) / I.H, -1.0 + 1e-12, 1.0 - 1e-12));
  } else {
    A0 = std::acos(std::clamp(theta(0) / I.H, -1.0 + 1e-12, 1.0 - 1e-12));
    sol.warnings.push_back(
        "only the North component of the Earth rate is sensed: the sign of the azimuth is ambiguous "
        "(A and -A give the same rates); the value in [0, 180] deg is reported");
  }
  return detail::solve_quadratic_form(Md, I.H, A0, theta.tail(nl - off));
}

// The dwell means as regression rows (Z: regressor and data at the dwell's mean time) and their
// intervals, for the generalised least squares and the report's difference.
struct DwellMeans {
  std::vector<double> t0, t1, ybar;
  Eigen::MatrixXd Z;
};

DwellMeans dwell_means(const SingleAxisSolver::Impl& I, const std::vector<double>& tilt_corr, double t_ref) {
  const std::size_t nd = I.dwells.size();
  DwellMeans dm;
  dm.ybar.resize(nd);
  dm.Z.resize(static_cast<Eigen::Index>(nd), I.nz);
  for (std::size_t k = 0; k < nd; ++k) {
    const auto& d = I.dwells[k];
    double offk = 0;
    Eigen::VectorXd z = I.regressor(d.triad, d.m.mean_t() - t_ref, offk);
    dm.ybar[k] = d.m.mean_y() - tilt_corr[k];
    z(I.iy) = dm.ybar[k] + offk;
    dm.Z.row(static_cast<Eigen::Index>(k)) = z.transpose();
    dm.t0.push_back(d.m.t_first - 0.5 * I.dt);
    dm.t1.push_back(d.m.t_last + 0.5 * I.dt);
  }
  return dm;
}

Eigen::MatrixXd constraint_jacobian(double H, double A, int nz, int nb) {
  Eigen::MatrixXd D = Eigen::MatrixXd::Zero(nz, nb);
  D(0, 0) = -H * std::sin(A);
  D(1, 0) = H * std::cos(A);
  for (int j = 1; j < nb; ++j) D(j + 1, j) = 1.0;
  return D;
}

// Step 4a, carousel under a noise model: ordinary least squares over the samples (not weighted
// by the model); its exact variance is the sandwich N^-1 D' (X' Sigma X) D N^-1, N = D' X'X D.
Eigen::MatrixXd carousel_sandwich(const SingleAxisSolver::Impl& I, const detail::QfResult& ols, double t_ref,
                                  AzimuthSolution& sol) {
  const int nz = I.nz, nb = nz - 2;
  const LMat Mfull = I.Mc.selfadjointView<Eigen::Upper>();
  Eigen::MatrixXd Mreg = Mfull.cast<double>();
  Mreg.row(I.iy).setZero();
  Mreg.col(I.iy).setZero();
  const Eigen::MatrixXd G = shift_time(I.carousel_noise_moment(Mreg).cast<long double>(), I.i_d, t_ref);
  const Eigen::MatrixXd D = constraint_jacobian(I.H, ols.beta(0), nz, nb);
  const Eigen::MatrixXd Ninv = ols.normal.ldlt().solve(Eigen::MatrixXd::Identity(nb, nb));
  const Eigen::MatrixXd cov = Ninv * (D.transpose() * G * D) * Ninv;
  sol.sigma_model_rad = std::sqrt(std::max(0.0, cov(0, 0)));
  const NoiseModel& nm = *I.carousel_model;
  if (nm.gauss_markov.empty() && nm.rrw_rad_s32 == 0 && nm.quantization_rad == 0) {
    sol.crb_rad = sol.sigma_model_rad;  // white noise: OLS is the efficient estimator
  } else {
    sol.warnings.push_back(
        "carousel: ordinary least squares over the samples, not weighted by the correlated noise; "
        "its sigma under the noise model includes the correlated terms (exact sandwich variance)");
  }
  return cov;
}

// Step 4b, indexed schedule under a noise model: generalised least squares on the dwell means
// with their exact covariance C; Cov = (J' C^-1 J)^-1, the Cramér–Rao bound for Gaussian means.
detail::QfResult dwell_gls(const SingleAxisSolver::Impl& I, const detail::QfResult& ols, const DwellMeans& dm,
                           Eigen::MatrixXd& C, AzimuthSolution& sol) {
  const std::size_t nd = I.dwells.size();
  const int nb = I.nz - 2;
  std::vector<int> pos(nd);
  for (std::size_t k = 0; k < nd; ++k) pos[k] = static_cast<int>(k);
  C = I.cov_means(dm.t0, dm.t1, pos);
  const Eigen::LDLT<Eigen::MatrixXd> ldl(C);
  const Eigen::MatrixXd Mw = dm.Z.transpose() * ldl.solve(dm.Z);
  detail::QfResult gls = detail::solve_quadratic_form(Mw, I.H, ols.beta(0), ols.beta.tail(nb - 1));
  gls.normal = gls.normal.ldlt().solve(Eigen::MatrixXd::Identity(nb, nb));  // now the covariance
  sol.sigma_model_rad = std::sqrt(std::max(0.0, gls.normal(0, 0)));
  sol.crb_rad = sol.sigma_model_rad;  // Fisher information J' C^-1 J at the estimate
  sol.chi2 = gls.S;
  sol.dof = static_cast<int>(nd) - nb;
  sol.chi2_basis = "dwell-mean residuals against the noise model's covariance";
  sol.method = "generalised-least-squares";
  return gls;
}

bool moves_sinusoid(const NoiseModel& m) {
  return m.arw_rad_sqrt_s > 0 || !m.gauss_markov.empty() || m.rrw_rad_s32 > 0 || m.quantization_rad > 0;
}

// The fitted model's coefficient vector c (data entry 0): predicted rate = z' c - offset.
Eigen::VectorXd model_vector(double H, const Eigen::VectorXd& beta, int nz) {
  Eigen::VectorXd c(nz);
  c(0) = H * std::cos(beta(0));
  c(1) = H * std::sin(beta(0));
  for (int j = 1; j < nz - 2; ++j) c(j + 1) = beta(j);
  c(nz - 1) = 0;
  return c;
}

// Step 5, per-position summaries and the white-noise chi-square of the dwell-mean residuals.
void summarise_dwells(const SingleAxisSolver::Impl& I, const DwellMeans& dm, const std::vector<double>& tilt_corr,
                      const Eigen::VectorXd& c, double t_ref, AzimuthSolution& sol) {
  double pooled_num = 0, pooled_den = 0;
  for (const auto& d : I.dwells) {
    pooled_num += d.m.var_y() * (d.m.n - 1);
    pooled_den += d.m.n - 1;
  }
  const double pooled = pooled_den > 0 ? pooled_num / pooled_den : 0.0;
  double chi2_white = 0;
  for (std::size_t k = 0; k < I.dwells.size(); ++k) {
    const auto& d = I.dwells[k];
    DwellSummary s;
    s.index = d.index;
    s.table_angle_rad = d.angle;
    s.ira_p = d.triad.ira;
    s.n = d.m.n;
    s.t_first_s = d.m.t_first + I.t_origin;
    s.t_last_s = d.m.t_last + I.t_origin;
    s.t_mean_s = d.m.mean_t() + I.t_origin;
    s.line_first = d.m.line_first;
    s.line_last = d.m.line_last;
    s.tilt_correction_rad_s = tilt_corr[k];
    s.mean_rate_rad_s = dm.ybar[k];
    double offk = 0;
    const Eigen::VectorXd z = I.regressor(d.triad, d.m.mean_t() - t_ref, offk);
    s.predicted_rate_rad_s = z.dot(c) - offk;
    s.residual_rad_s = s.mean_rate_rad_s - s.predicted_rate_rad_s;
    s.sample_sigma_rad_s = std::sqrt(d.m.var_y());
    if (pooled > 0) chi2_white += s.residual_rad_s * s.residual_rad_s / (pooled / d.m.n);
    sol.dwells.push_back(s);
  }
  if (sol.chi2_basis.empty()) {
    sol.chi2 = chi2_white;
    sol.dof = static_cast<int>(I.dwells.size()) - (I.nz - 2);
    sol.chi2_basis = "dwell-mean residuals against white noise of the within-dwell sample scatter";
  }
}

// Step 5 (carousel): 5-degree table-angle bins of regressor and data; the model is linear in
// them, so the bin-mean residual is exact (for the plot and the table).
void summarise_bins(const SingleAxisSolver::Impl& I, const Eigen::VectorXd& c, double t_ref, AzimuthSolution& sol) {
  sol.chi2_basis = "n/a (carousel)";
  const int nz = I.nz;
  for (int b = 0; b < static_cast<int>(I.bins.size()); ++b) {
    const double cnt = I.bins[b](nz);
    if (cnt == 0) continue;
    Eigen::VectorXd zm = I.bins[b].head(nz) / cnt;
    if (I.i_d >= 0) zm(I.i_d) -= t_ref;  // the bins hold origin-relative t; the model term is d (t - t_ref)
    DwellSummary d;
    d.index = b + 1;
    d.table_angle_rad = (b + 0.5) * 2 * u::pi / SingleAxisSolver::Impl::kBins;
    d.n = static_cast<long>(cnt);
    d.mean_rate_rad_s = zm(I.iy);
    zm(I.iy) = 0;
    d.predicted_rate_rad_s = zm.dot(c);
    d.residual_rad_s = d.mean_rate_rad_s - d.predicted_rate_rad_s;
    d.t_first_s = d.t_last_s = d.t_mean_s = 0;
    sol.dwells.push_back(d);
  }
}

// The report's four-position difference, when the dwells are exactly its positions 1..4
// (Rhoades 1972 Eq. 5): A = asin(-W / H), and its exact sigma under the noise model.
void report_difference(const SingleAxisSolver::Impl& I, const DwellMeans& dm, const std::optional<Eigen::MatrixXd>& C,
                       AzimuthSolution& sol) {
  if (I.dwells.size() != 4) return;
  const auto ref = report_four_positions();
  for (std::size_t k = 0; k < 4; ++k)
    if ((I.dwells[k].triad.ira - ref[k].ira).norm() > 1e-12 || (I.dwells[k].triad.sra - ref[k].sra).norm() > 1e-12)
      return;
  const std::vector<double> w = report_difference_weights();  // estimate/least_squares.hpp
  double W = 0;
  for (std::size_t k = 0; k < 4; ++k) W += w[k] * dm.ybar[k];
  sol.report_difference_azimuth_rad = std::asin(std::clamp(-W / I.H, -1.0, 1.0));
  if (!C) return;
  sol.report_difference_sigma_rad =
      std::sqrt(sandwich_variance(w, *C)) / (I.H * std::cos(*sol.report_difference_azimuth_rad));
}

// Step 6, diagnostics: disturbances, the pole, short dwells, the +-E ambiguity, chi-square, and
// the unconstrained horizontal rate.
void add_diagnostics(const SingleAxisSolver::Impl& I, const Observable& o, const std::optional<Eigen::MatrixXd>& C,
                     AzimuthSolution& sol) {
  const double H = I.H;
  sol.disturbances = I.disturbances;
  if (!I.disturbances.empty())
    sol.warnings.push_back(
        fmt::format("{} disturbed segment(s) detected (window mean beyond {:g} sigma of the noise){}",
                    I.disturbances.size(), I.cfg.threshold_sigma,
                    I.cfg.exclude_disturbed ? "; excluded from the solve" : "; not excluded (use exclude_disturbed)"));
  if (I.dropped_dwells > 0)
    sol.warnings.push_back(fmt::format("{} position(s) entirely disturbed and dropped", I.dropped_dwells));
  if (std::abs(I.cfg.latitude_rad) > 80 * u::deg)
    sol.warnings.push_back(
        fmt::format("latitude {:.3f} deg is near a pole: the horizontal Earth rate is only {:.1f}% of "
                    "its equatorial value and azimuth errors grow as sec L",
                    I.cfg.latitude_rad / u::deg, 100 * std::cos(I.cfg.latitude_rad)));
  for (std::size_t k = 0; k < I.dwells.size(); ++k) {
    const double sd = C ? std::sqrt((*C)(k, k)) : sol.dwells[k].sample_sigma_rad_s / std::sqrt(double(sol.dwells[k].n));
    if (sd > 0.1 * H)
      sol.warnings.push_back(
          fmt::format("position {} (lines {}-{}): the noise of its mean is {:.0f}% of the horizontal "
                      "Earth rate; the dwell is too short for this noise",
                      sol.dwells[k].index, sol.dwells[k].line_first, sol.dwells[k].line_last, 100 * sd / H));
  }
  if (!o.hasX && std::abs(wrap_pi(sol.azimuth_rad)) > 80 * u::deg)
    sol.warnings.push_back(
        "only the East component of the Earth rate is sensed (A and 180 deg - A give the same rates); "
        "the azimuth is taken in [-90, 90] deg and is ill-determined near +-90 deg");
  if (sol.dof > 0 && sol.chi2 > 0) {
    // Wilson–Hilferty: chi2/dof is approximately normal with mean 1 - 2/(9 dof) and var 2/(9 dof).
    const double k = sol.dof;
    const double zc = (std::cbrt(sol.chi2 / k) - (1 - 2 / (9 * k))) / std::sqrt(2 / (9 * k));
    if (zc > 3.09)
      sol.warnings.push_back(fmt::format(
          "chi-square {:.3g} for {} degrees of freedom (p < 0.001): the residuals are "
          "larger than the {} allows",
          sol.chi2, sol.dof, C ? "noise model" : "white sample scatter (correlated drift or disturbance?)"));
  }
  if (sol.horizontal_rate_ratio && std::abs(*sol.horizontal_rate_ratio - 1) > 0.05 && sol.sigma_residual_rad < 0.05)
    sol.warnings.push_back(
        fmt::format("the horizontal rate fitted without the Earth-rate constraint is {:.3f} of "
                    "Omega cos L: check the latitude, the units and the schedule",
                    *sol.horizontal_rate_ratio));
}

}  // namespace

AzimuthSolution SingleAxisSolver::finish(long rows_read, long last_line) {
  Impl& I = *impl_;
  AzimuthSolution sol;
  sol.rows_read = rows_read;
  sol.method = I.cfg.carousel ? "carousel" : "least-squares";
  const int nz = I.nz, nb = nz - 2;
  const Assembled a = I.cfg.carousel ? assemble_carousel(I, last_line) : assemble_dwells(I, last_line);
  const double t_ref = 0.5 * (a.t_first + a.t_last);
  sol.epoch_s = t_ref + I.t_origin;
  sol.t_first_s = a.t_first + I.t_origin;
  sol.t_last_s = a.t_last + I.t_origin;
  sol.samples_used = a.n;
  sol.sample_interval_s = I.dt;
  const Eigen::MatrixXd Md = shift_time(a.M, I.i_d, t_ref);
  Observable o;
  const detail::QfResult ols = ordinary_fit(I, Md, a.n, last_line, o, sol);
  const double s2 = ols.S / static_cast<int>(std::max<long>(1, a.n - nb));
  sol.sample_sigma_rad_s = std::sqrt(s2);
  sol.covariance = s2 * ols.normal.ldlt().solve(Eigen::MatrixXd::Identity(nb, nb));
  sol.sigma_residual_rad = std::sqrt(std::max(0.0, sol.covariance(0, 0)));
  sol.parameters = ols.beta;
  sol.parameter_names = param_names(nz, I.i_d, I.i_ks);
  const DwellMeans dm = dwell_means(I, a.tilt_corr, t_ref);
  std::optional<Eigen::MatrixXd> C;
  if (I.has_model() && I.cfg.carousel && !moves_sinusoid(*I.carousel_model)) {
    sol.warnings.push_back(
        "carousel: the noise model has no term that moves the fitted sinusoid (turn-on bias and scale "
        "factor do not); sigma from the residuals");
  } else if (I.has_model() && I.cfg.carousel) {
    sol.covariance = carousel_sandwich(I, ols, t_ref, sol);
  } else if (I.has_model()) {
    C.emplace();
    const detail::QfResult gls = dwell_gls(I, ols, dm, *C, sol);
    sol.parameters = gls.beta;
    sol.covariance = gls.normal;
  }
  sol.azimuth_rad = wrap_2pi(sol.parameters(0));
  sol.reductions.azimuth_astronomic_instantaneous_rad = sol.azimuth_rad;
  const Eigen::VectorXd c = model_vector(I.H, sol.parameters, nz);
  if (I.cfg.carousel)
    summarise_bins(I, c, t_ref, sol);
  else
    summarise_dwells(I, dm, a.tilt_corr, c, t_ref, sol);
  if (!I.cfg.carousel) report_difference(I, dm, C, sol);
  add_diagnostics(I, o, C, sol);
  return sol;
}

AzimuthSolution solve_single_axis(LogReader& reader, const SingleAxisConfig& config) {
  SingleAxisSolver solver(config, reader.path());
  LogSample s;
  while (reader.next(s)) solver.add(s);
  return solver.finish(reader.rows_read(), reader.line());
}

}  // namespace meridian::inline solve
