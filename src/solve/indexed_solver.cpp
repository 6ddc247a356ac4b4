// Indexed single-axis solve (solve.hpp; docs/solve.md): dwells by position index or table angle,
// each cut into detection windows (window_accumulator.hpp) and tested for disturbances
// (disturbance.hpp, shared with the strapdown solver); per-dwell moments (exact, constant memory);
// the ordinary fit, then GLS on the dwell means under a noise model, and the report's difference.
#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <fmt/format.h>

#include "meridian/core/error.hpp"
#include "meridian/estimate/least_squares.hpp"
#include "solve/detail/disturbance.hpp"
#include "solve/detail/single_axis_core.hpp"
#include "solve/detail/solve_detail.hpp"
#include "solve/detail/window_accumulator.hpp"

namespace meridian::inline solve {

using detail::Assembled;
using detail::LMat;
using detail::LVec;
using detail::Moments;
namespace u = units;

struct IndexedSolver::State : detail::SingleAxisCore {
  using SingleAxisCore::SingleAxisCore;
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
  // The quadratic-form matrix M = sum z z' over the kept dwells' samples, their tilt corrections
  // and sample count, summed as each dwell closes (in dwell order: the same sums, bit for bit, as
  // summing at the end), so a solve of the finished dwells does no work per dwell on M.
  LMat M_sum;
  std::vector<double> tilt_corr;
  long n_sum = 0;
  std::vector<DisturbedSegment> disturbances;
  int dropped_dwells = 0;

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
    // Quantisation (uniform rounding of each reading, variance q^2/12) bounds a window mean's noise
    // below, even where the readings sit on one level and their scatter is zero.
    if (std::isfinite(gyro_quantum))
      for (std::size_t k = 0; k < sig.size(); ++k)
        sig[k] = std::max(sig[k], gyro_quantum / std::sqrt(12.0 * double(ws[map[k]].n)));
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
    accumulate(dwells.back());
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

  // The dwell's rows z_i = v + t_i e_d + y_i e_y (v: the regressor at t = 0 with the known rate and
  // tilt correction in the data entry) add sum z z' to M, from the moments (exact).
  void accumulate(const Dwell& d) {
    if (M_sum.size() == 0) M_sum = LMat::Zero(nz, nz);
    double off = 0;
    const Eigen::VectorXd zc = regressor(d.triad, 0.0, off);
    const double corr = tilt_correction(d);
    tilt_corr.push_back(corr);
    LVec v = zc.cast<long double>();
    v(iy) = static_cast<long double>(off) - corr;
    const Moments& m = d.m;
    const long double nn = m.n;
    LVec ed = LVec::Zero(nz), ey = LVec::Zero(nz);
    ey(iy) = 1;
    M_sum += nn * v * v.transpose() + m.Sy * (v * ey.transpose() + ey * v.transpose()) + m.Syy * ey * ey.transpose();
    if (i_d >= 0) {
      ed(i_d) = 1;
      M_sum += m.St * (v * ed.transpose() + ed * v.transpose()) + m.Stt * ed * ed.transpose() +
               m.Sty * (ed * ey.transpose() + ey * ed.transpose());
    }
    n_sum += m.n;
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

IndexedSolver::IndexedSolver(SingleAxisConfig config, std::string source) {
  config.carousel = false;
  s_ = std::make_unique<State>(std::move(config), std::move(source));
}
IndexedSolver::~IndexedSolver() = default;
void IndexedSolver::add(const LogSample& s) { s_->add_indexed(s, s_->begin(s)); }

int IndexedSolver::finished_dwells() const { return static_cast<int>(s_->dwells.size()) + s_->dropped_dwells; }
int IndexedSolver::current_position() const { return s_->have_cur ? s_->cur.index : 0; }

namespace {

Assembled assemble_dwells(const IndexedSolver::State& I, long last_line) {
  if (I.dwells.empty()) throw Error(fmt::format("{}:{}: no samples in the chosen window", I.source, last_line));
  if (I.dwells.size() < 2) {
    const auto& d = I.dwells.front();
    throw Error(
        fmt::format("{}:{}: the log ends within its first position (position {}, lines {}-{}); a solve needs at "
                    "least two positions",
                    I.source, last_line, d.index, d.m.line_first, d.m.line_last));
  }
  Assembled a;
  a.M = I.M_sum;
  a.t_first = I.dwells.front().m.t_first;
  a.t_last = I.dwells.back().m.t_last;
  a.tilt_corr = I.tilt_corr;
  a.n = I.n_sum;
  return a;
}

// The dwell means as regression rows (Z: regressor and data at the dwell's mean time) and their
// intervals, for the generalised least squares and the report's difference.
struct DwellMeans {
  std::vector<double> t0, t1, ybar;
  Eigen::MatrixXd Z;
};

DwellMeans dwell_means(const IndexedSolver::State& I, const std::vector<double>& tilt_corr, double t_ref) {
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

// Step 4b, indexed schedule under a noise model: generalised least squares on the dwell means
// with their exact covariance C (estimate's constrained_azimuth_gls: the fit on Z' C^-1 Z, then the
// one GLS gain and covariance); Cov = (J' C^-1 J)^-1, the Cramér–Rao bound for Gaussian means.
ConstrainedAzimuthFit dwell_gls(const IndexedSolver::State& I, const ConstrainedAzimuthFit& ols, const DwellMeans& dm,
                                Eigen::MatrixXd& C, AzimuthSolution& sol, std::vector<double>& residual_sigma) {
  const std::size_t nd = I.dwells.size();
  const int nb = I.nz - 2;
  std::vector<int> pos(nd);
  for (std::size_t k = 0; k < nd; ++k) pos[k] = static_cast<int>(k);
  C = I.cov_means(dm.t0, dm.t1, pos);
  const ConstrainedAzimuthGls g = constrained_azimuth_gls(dm.Z, C, I.H, ols.beta(0), ols.beta.tail(nb - 1));
  ConstrainedAzimuthFit gls = g.fit;
  gls.normal = g.covariance;  // now the covariance
  sol.sigma_model_rad = std::sqrt(std::max(0.0, gls.normal(0, 0)));
  sol.crb_rad = sol.sigma_model_rad;  // Fisher information J' C^-1 J at the estimate
  sol.chi2 = gls.S;
  sol.dof = static_cast<int>(nd) - nb;
  sol.chi2_basis = "dwell-mean residuals against the noise model's covariance";
  sol.method = "generalised-least-squares";
  // The azimuth's gain on each dwell mean, dA/dm_k: row 0 of the GLS gain Cov J' C^-1 (J = Z D the
  // linearised design at the estimate). Sum_k g_k J_kA = 1, and the gains are orthogonal to the
  // bias column (a common offset of every mean leaves A unchanged).
  const Eigen::VectorXd w = g.gain.row(0).transpose();
  sol.azimuth_weights_rad_per_rad_s.assign(w.data(), w.data() + w.size());
  // The residuals r = m - J beta of a GLS fit have Cov r = C - J Cov J' (the hat matrix of C^-1).
  const Eigen::VectorXd rv = (C - g.design * gls.normal * g.design.transpose()).diagonal();
  for (Eigen::Index k = 0; k < rv.size(); ++k) residual_sigma.push_back(std::sqrt(std::max(0.0, rv(k))));
  return gls;
}

// Step 5, per-position summaries and the white-noise chi-square of the dwell-mean residuals.
void summarise_dwells(const IndexedSolver::State& I, const DwellMeans& dm, const std::vector<double>& tilt_corr,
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

// The report's four-position difference, when the dwells are exactly its positions 1..4
// (Rhoades 1972 Eq. 5): A = asin(-W / H), and its exact sigma under the noise model.
void report_difference(const IndexedSolver::State& I, const DwellMeans& dm, const std::optional<Eigen::MatrixXd>& C,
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

// Steps 1-5 on the finished dwells (the dwell in progress, if any, is not among them).
AzimuthSolution solve_dwells(const IndexedSolver::State& I, long rows_read, long last_line) {
  AzimuthSolution sol;
  sol.method = "least-squares";
  const Assembled a = assemble_dwells(I, last_line);
  const detail::OrdinaryFit f = detail::fit_ordinary(I, a, rows_read, last_line, I.dwells.size(), sol);
  const DwellMeans dm = dwell_means(I, a.tilt_corr, f.t_ref);
  std::optional<Eigen::MatrixXd> C;
  std::vector<double> residual_sigma;
  if (I.has_model()) {
    C.emplace();
    const ConstrainedAzimuthFit gls = dwell_gls(I, f.ols, dm, *C, sol, residual_sigma);
    sol.parameters = gls.beta;
    sol.covariance = gls.normal;
  }
  sol.azimuth_rad = wrap_2pi(sol.parameters(0));
  sol.reductions.azimuth_astronomic_instantaneous_rad = sol.azimuth_rad;
  const Eigen::VectorXd c = detail::model_vector(I.H, sol.parameters);
  summarise_dwells(I, dm, a.tilt_corr, c, f.t_ref, sol);
  for (std::size_t k = 0; k < residual_sigma.size() && k < sol.dwells.size(); ++k)
    sol.dwells[k].residual_sigma_model_rad_s = residual_sigma[k];
  report_difference(I, dm, C, sol);
  std::vector<double> sd;
  for (std::size_t k = 0; k < sol.dwells.size(); ++k)
    sd.push_back(C ? std::sqrt((*C)(k, k)) : sol.dwells[k].sample_sigma_rad_s / std::sqrt(double(sol.dwells[k].n)));
  detail::add_diagnostics(I, f.o, I.disturbances, I.dropped_dwells, sd, C.has_value(), sol);
  detail::inflate_rejected_sigma(sol);
  return sol;
}

}  // namespace

AzimuthSolution IndexedSolver::finish(long rows_read, long last_line) {
  s_->close_dwell();
  return solve_dwells(*s_, rows_read, last_line);
}

// The live view reads the finished dwells in place: no copy of the state, whose size grows with
// the number of dwells.
AzimuthSolution IndexedSolver::solve_finished_dwells(long rows_read, long last_line) const {
  return solve_dwells(*s_, rows_read, last_line);
}

}  // namespace meridian::inline solve
