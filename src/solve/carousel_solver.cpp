// Carousel single-axis solve (solve.hpp; docs/solve.md): the table turns continuously, every
// sample is its own position; the per-sample quadratic form, the ordinary fit, and under a noise
// model the exact sandwich variance from one-pass recursions; 5-degree table-angle bins for the
// summaries.
#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <fmt/format.h>

#include "meridian/core/error.hpp"
#include "solve/detail/single_axis_core.hpp"

namespace meridian::inline solve {

using detail::Assembled;
using detail::LMat;
using detail::shift_time;
namespace u = units;

struct CarouselSolver::State : detail::SingleAxisCore {
  State(SingleAxisConfig c, std::string s) : SingleAxisCore(std::move(c), std::move(s)) {
    if (!cfg.table_mount) throw Error("carousel solve needs a table-angle column and a gyro mount");
    Mc = LMat::Zero(nz, nz);
    if (has_model()) carousel_model = *cfg.noise_model;
  }
  Eigen::Matrix<long double, Eigen::Dynamic, Eigen::Dynamic> Mc;
  long nc = 0;
  double tc_first = 0, tc_last = 0;
  static constexpr int kBins = 72;
  std::vector<Eigen::VectorXd> bins;  // per table-angle bin: sum of z (nz), count
  double prev_angle = 0, prev_t = 0;
  // Carousel under a correlated noise model: the ordinary least-squares estimate's exact variance
  // needs X' Sigma X over all sample pairs. The noise model gives the sample covariance in terms
  // (sampled_mean_covariance_terms) that a running recursion sums exactly in one pass (docs/solve.md,
  // "Carouseling"): per GM term (lag-m covariance c1 q^(m-1)) r = sum_{j<i} q^(i-j-1) x_j and
  // A = sum_i (x_i r_i' + r_i x_i'); for the rate random walk (covariance K^2 min(tau_i, tau_j) plus
  // a diagonal term, tau from the first sample's start) u = sum_{j<i} tau_j x_j and
  // R = sum_i (tau_i x_i x_i' + u_i x_i' + x_i u_i'); for quantisation (lag-1 covariance) the
  // products of neighbours. x is the regressor without the data.
  std::optional<NoiseModel> carousel_model;
  SampledMeanCovariance sample_cov;  // the model's coefficients at the log's sample interval
  std::vector<double> gm_q;          // per GM term: e^{-dt/k}
  std::vector<Eigen::VectorXd> gm_r;
  std::vector<Eigen::MatrixXd> gm_A;
  Eigen::VectorXd rrw_u, x_prev;
  Eigen::MatrixXd rrw_R, quant_Q1;
  double tc_start = 0;

  void carousel_noise_add(const Eigen::VectorXd& x, double t) {
    if (!carousel_model) return;
    if (gm_r.empty() && gm_A.empty() && rrw_R.size() == 0) {  // first sample: set up
      tc_start = t - 0.5 * dt;
      sample_cov = sampled_mean_covariance_terms(*carousel_model, dt);
      for (const auto& g : sample_cov.gauss_markov) {
        gm_q.push_back(g.q);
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
    const SampledMeanCovariance& c = sample_cov;
    Eigen::MatrixXd G = c.lag0_rad2_s2 * Mreg;  // white and quantisation at lag 0
    for (std::size_t g = 0; g < gm_q.size(); ++g)
      G += c.gauss_markov[g].c0_rad2_s2 * Mreg + c.gauss_markov[g].c1_rad2_s2 * gm_A[g];
    if (m.rrw_rad_s32 > 0) G += c.rrw_slope_rad2_s3 * rrw_R + c.rrw_lag0_rad2_s2 * Mreg;
    if (m.quantization_rad > 0) G += c.lag1_rad2_s2 * quant_Q1;
    // Turn-on bias (one constant over the record) is absorbed by the bias parameter; a scale-factor
    // error scales the sinusoid without turning it. Neither changes the azimuth.
    return G;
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
};

CarouselSolver::CarouselSolver(SingleAxisConfig config, std::string source) {
  config.carousel = true;
  s_ = std::make_unique<State>(std::move(config), std::move(source));
}
CarouselSolver::~CarouselSolver() = default;
CarouselSolver::CarouselSolver(const CarouselSolver& other) : s_(std::make_unique<State>(*other.s_)) {}

void CarouselSolver::add(const LogSample& s) {
  State& I = *s_;
  if (!I.started) {
    I.prev_angle = s.table_angle_rad;
    I.prev_t = s.t_mid_s;
  }
  I.add_carousel(s, I.begin(s));
}

namespace {

Assembled assemble_carousel(const CarouselSolver::State& I, long last_line) {
  if (I.nc == 0) throw Error(fmt::format("{}:{}: no samples in the chosen window", I.source, last_line));
  Assembled a;
  a.M = I.Mc.selfadjointView<Eigen::Upper>();
  a.n = I.nc;
  a.t_first = I.tc_first;
  a.t_last = I.tc_last;
  return a;
}

// Step 4a, carousel under a noise model: ordinary least squares over the samples (not weighted
// by the model); its exact variance is the sandwich N^-1 D' (X' Sigma X) D N^-1, N = D' X'X D.
Eigen::MatrixXd carousel_sandwich(const CarouselSolver::State& I, const ConstrainedAzimuthFit& ols, double t_ref,
                                  AzimuthSolution& sol) {
  const int nz = I.nz, nb = nz - 2;
  const LMat Mfull = I.Mc.selfadjointView<Eigen::Upper>();
  Eigen::MatrixXd Mreg = Mfull.cast<double>();
  Mreg.row(I.iy).setZero();
  Mreg.col(I.iy).setZero();
  const Eigen::MatrixXd G = shift_time(I.carousel_noise_moment(Mreg).cast<long double>(), I.i_d, t_ref);
  const Eigen::MatrixXd D = earth_rate_jacobian(I.H, ols.beta(0), nb, 1);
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

bool moves_sinusoid(const NoiseModel& m) {
  return m.arw_rad_sqrt_s > 0 || !m.gauss_markov.empty() || m.rrw_rad_s32 > 0 || m.quantization_rad > 0;
}

// Step 5 (carousel): 5-degree table-angle bins of regressor and data; the model is linear in
// them, so the bin-mean residual is exact (for the plot and the table).
void summarise_bins(const CarouselSolver::State& I, const Eigen::VectorXd& c, double t_ref, AzimuthSolution& sol) {
  sol.chi2_basis = "n/a (carousel)";
  const int nz = I.nz;
  for (int b = 0; b < static_cast<int>(I.bins.size()); ++b) {
    const double cnt = I.bins[b](nz);
    if (cnt == 0) continue;
    Eigen::VectorXd zm = I.bins[b].head(nz) / cnt;
    if (I.i_d >= 0) zm(I.i_d) -= t_ref;  // the bins hold origin-relative t; the model term is d (t - t_ref)
    DwellSummary d;
    d.index = b + 1;
    d.table_angle_rad = (b + 0.5) * 2 * u::pi / CarouselSolver::State::kBins;
    d.n = static_cast<long>(cnt);
    d.mean_rate_rad_s = zm(I.iy);
    zm(I.iy) = 0;
    d.predicted_rate_rad_s = zm.dot(c);
    d.residual_rad_s = d.mean_rate_rad_s - d.predicted_rate_rad_s;
    d.t_first_s = d.t_last_s = d.t_mean_s = 0;
    sol.dwells.push_back(d);
  }
}

}  // namespace

AzimuthSolution CarouselSolver::finish(long rows_read, long last_line) {
  State& I = *s_;
  AzimuthSolution sol;
  sol.method = "carousel";
  const Assembled a = assemble_carousel(I, last_line);
  const detail::OrdinaryFit f = detail::fit_ordinary(I, a, rows_read, last_line, 0, sol);
  if (I.has_model() && !moves_sinusoid(*I.carousel_model)) {
    sol.warnings.push_back(
        "carousel: the noise model has no term that moves the fitted sinusoid (turn-on bias and scale "
        "factor do not); sigma from the residuals");
  } else if (I.has_model()) {
    sol.covariance = carousel_sandwich(I, f.ols, f.t_ref, sol);
  }
  sol.azimuth_rad = wrap_2pi(sol.parameters(0));
  sol.reductions.azimuth_astronomic_instantaneous_rad = sol.azimuth_rad;
  const Eigen::VectorXd c = detail::model_vector(I.H, sol.parameters);
  summarise_bins(I, c, f.t_ref, sol);
  detail::add_diagnostics(I, f.o, {}, 0, {}, false, sol);
  return sol;
}

}  // namespace meridian::inline solve
