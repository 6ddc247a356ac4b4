// IEEE Std 952-1997 Annex C reading of an Allan variance, and the [gyro.noise] block.
#include "meridian/allan/gyro_allan.hpp"

#include <fmt/format.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "meridian/core/error.hpp"
#include "meridian/core/statistics.hpp"
#include "meridian/core/units.hpp"

namespace meridian::allan {

namespace u = units;

double gauss_markov_avar(double tau, double q, double k) {
  // (q k^2/tau) h(x), x = tau/k, h = 1 - (1/2x)(3 - 4e^-x + e^-2x) (docs/theory.md: C0 - C1).
  const double x = tau / k;
  double h;
  if (x < 0.5) {
    // Series h = sum_{n>=3} (-1)^(n+1) (2^n - 4) x^(n-1) / (2 n!) = x^2/3 - x^3/4 + 7x^4/60 - ...
    // (the closed form cancels for small x).
    h = 0.0;
    double fact = 6.0, xp = x * x, p2 = 8.0;
    for (int n = 3; n < 30; ++n) {
      const double term = ((n & 1) ? 1.0 : -1.0) * (p2 - 4.0) * xp / (2.0 * fact);
      h += term;
      if (std::abs(term) < 1e-18 * std::abs(h)) break;
      fact *= n + 1;
      xp *= x;
      p2 *= 2.0;
    }
  } else {
    const double e = std::exp(-x);
    h = 1.0 - (-std::expm1(-x)) * (3.0 - e) / (2.0 * x);
  }
  return q * k * k / tau * h;
}

double GyroNoiseFit::avar(double tau) const {
  double v = 3.0 * quantization_rad * quantization_rad / (tau * tau) + arw_rad_sqrt_s * arw_rad_sqrt_s / tau +
             (2.0 * std::numbers::ln2 / std::numbers::pi) * bias_instability_rad_s * bias_instability_rad_s +
             rrw_rad_s32 * rrw_rad_s32 * tau / 3.0 + rate_ramp_rad_s2 * rate_ramp_rad_s2 * tau * tau / 2.0;
  for (const auto& g : gauss_markov) v += gauss_markov_avar(tau, g.psd_rad2_s3, g.correlation_time_s);
  return v;
}

GyroFitOptions default_gyro_fit_options() { return {}; }

namespace {

struct Solution {
  double chi2 = std::numeric_limits<double>::infinity();
  Eigen::VectorXd coef;  // per basis column (0 if not in the subset)
  std::vector<double> gm_k;
};

// Best non-negative weighted LS over all subsets of the columns of A (rows already weighted).
Solution best_subset(const Eigen::MatrixXd& A, const Eigen::VectorXd& b, unsigned required_mask = 0) {
  const int p = static_cast<int>(A.cols());
  Solution best;
  for (unsigned mask = 1; mask < (1u << p); ++mask) {
    if ((mask & required_mask) != required_mask) continue;
    std::vector<int> cols;
    for (int j = 0; j < p; ++j)
      if (mask & (1u << j)) cols.push_back(j);
    if (static_cast<int>(cols.size()) > A.rows()) continue;
    Eigen::MatrixXd S(A.rows(), cols.size());
    Eigen::VectorXd scale(cols.size());
    for (std::size_t c = 0; c < cols.size(); ++c) {
      scale(c) = A.col(cols[c]).norm();
      if (!(scale(c) > 0)) scale(c) = 1.0;
      S.col(c) = A.col(cols[c]) / scale(c);
    }
    const Eigen::VectorXd z = S.colPivHouseholderQr().solve(b);
    bool ok = true;
    for (int c = 0; c < z.size(); ++c) ok = ok && z(c) > 0 && std::isfinite(z(c));
    if (!ok) continue;
    const double chi2 = (S * z - b).squaredNorm();
    if (chi2 < best.chi2) {
      best.chi2 = chi2;
      best.coef = Eigen::VectorXd::Zero(p);
      for (std::size_t c = 0; c < cols.size(); ++c) best.coef(cols[c]) = z(c) / scale(c);
    }
  }
  return best;
}

}  // namespace

GyroNoiseFit fit_gyro_noise(std::span<const AllanVariancePoint> pts_in, const GyroFitOptions& opt) {
  std::vector<AllanVariancePoint> pts;
  for (const auto& p : pts_in)
    if (p.edf > 0 && p.avar > 0 && p.tau_s > 0 && std::isfinite(p.avar)) pts.push_back(p);
  if (pts.size() < 2) throw Error("gyro fit: need at least two Allan variance points with edf > 0");
  if (opt.gauss_markov_terms < 0 || opt.gauss_markov_terms > 2)
    throw Error(fmt::format("gyro fit: 0, 1 or 2 Gauss-Markov terms, got {}", opt.gauss_markov_terms));
  const std::size_t n = pts.size();
  double tmin = pts.front().tau_s, tmax = pts.front().tau_s;
  for (const auto& p : pts) {
    tmin = std::min(tmin, p.tau_s);
    tmax = std::max(tmax, p.tau_s);
  }
  // Basis columns: 0 Q^2, 1 N^2, 2 B^2, 3 K^2, 4 R^2, then GM q_j.
  auto power_basis = [&](double tau, int j) {
    switch (j) {
      case 0:
        return 3.0 / (tau * tau);
      case 1:
        return 1.0 / tau;
      case 2:
        return 2.0 * std::numbers::ln2 / std::numbers::pi;
      case 3:
        return tau / 3.0;
      default:
        return tau * tau / 2.0;
    }
  };
  bool use[5] = {opt.fit_quantization, true, opt.fit_bias_instability, true, opt.fit_rate_ramp};
  const bool allowed[5] = {use[0], use[1], use[2], use[3], use[4]};
  std::vector<FitParameter> omitted_terms;
  std::vector<double> grid;
  if (opt.gauss_markov_terms > 0)
    for (double lk = std::log10(tmin / 3.0); lk <= std::log10(tmax * 3.0) + 1e-9; lk += 0.1)
      grid.push_back(std::pow(10.0, lk));
  std::vector<std::vector<double>> gm_sets;
  if (opt.gauss_markov_terms == 0)
    gm_sets.push_back({});
  else if (opt.gauss_markov_terms == 1)
    for (double k : grid) gm_sets.push_back({k});
  else
    for (std::size_t i = 0; i < grid.size(); i += 2)
      for (std::size_t j = i + 4; j < grid.size(); j += 2) gm_sets.push_back({grid[i], grid[j]});

  static const char* const kNames[5] = {"quantization", "angle_random_walk", "bias_instability", "rate_random_walk",
                                        "rate_ramp"};
  const double z_conf = normal_quantile(0.5 * (1.0 + opt.confidence));
  double octaves = std::log2(tmax / tmin) + 1.0;
  const double density = std::max(1.0, static_cast<double>(n) / octaves);
  // Overlapping estimates an octave apart still share data: with a neighbour correlation rho the
  // variance of a least-squares coefficient grows by about (1 + rho)/(1 - rho); rho = 1/3 gives 2.
  // The factor was checked by the coverage of the intervals in simulation (docs/allan.md).
  constexpr double kOctaveCorrelation = 2.0;
  std::vector<double> sigma(n);
  Solution best;
  GyroNoiseFit fit;
  Eigen::VectorXd se;  // standard errors of the power coefficients (0 when not fitted)
  for (int round = 0; round < 5; ++round) {
    for (std::size_t i = 0; i < n; ++i) sigma[i] = pts[i].avar * std::sqrt(2.0 / pts[i].edf);
    for (int pass = 0; pass < 3; ++pass) {
      best = Solution{};
      for (const auto& ks : gm_sets) {
        std::vector<int> map;  // column -> basis id (0..4 power, 5+ GM)
        for (int j = 0; j < 5; ++j)
          if (use[j]) map.push_back(j);
        for (std::size_t g = 0; g < ks.size(); ++g) map.push_back(5 + static_cast<int>(g));
        Eigen::MatrixXd A(n, map.size());
        Eigen::VectorXd b(n);
        for (std::size_t i = 0; i < n; ++i) {
          for (std::size_t c = 0; c < map.size(); ++c) {
            const int id = map[c];
            const double f = id < 5 ? power_basis(pts[i].tau_s, id) : gauss_markov_avar(pts[i].tau_s, 1.0, ks[id - 5]);
            A(i, c) = f / sigma[i];
          }
          b(i) = pts[i].avar / sigma[i];
        }
        Solution s = best_subset(A, b);
        if (s.chi2 < best.chi2) {
          Eigen::VectorXd full = Eigen::VectorXd::Zero(5 + ks.size());
          for (std::size_t c = 0; c < map.size(); ++c) full(map[c]) = s.coef(c);
          best.chi2 = s.chi2;
          best.coef = full;
          best.gm_k = ks;
        }
      }
      if (!std::isfinite(best.chi2)) throw Error("gyro fit: no admissible non-negative fit");
      fit = GyroNoiseFit{};
      fit.quantization_rad = std::sqrt(best.coef(0));
      fit.arw_rad_sqrt_s = std::sqrt(best.coef(1));
      fit.bias_instability_rad_s = std::sqrt(best.coef(2));
      fit.rrw_rad_s32 = std::sqrt(best.coef(3));
      fit.rate_ramp_rad_s2 = std::sqrt(best.coef(4));
      for (std::size_t g = 0; g < best.gm_k.size(); ++g)
        if (best.coef(5 + g) > 0) fit.gauss_markov.push_back({best.coef(5 + g), best.gm_k[g]});
      // Reweight on the model: the estimate's scatter is proportional to the true variance.
      for (std::size_t i = 0; i < n; ++i) sigma[i] = fit.avar(pts[i].tau_s) * std::sqrt(2.0 / pts[i].edf);
    }
    // Covariance of the kept coefficients (file comment), on the final weights.
    std::vector<int> kept;
    for (int j = 0; j < best.coef.size(); ++j)
      if (best.coef(j) > 0) kept.push_back(j);
    Eigen::MatrixXd A(n, kept.size());
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t c = 0; c < kept.size(); ++c) {
        const int id = kept[c];
        A(i, c) = (id < 5 ? power_basis(pts[i].tau_s, id) : gauss_markov_avar(pts[i].tau_s, 1.0, best.gm_k[id - 5])) /
                  sigma[i];
      }
    const double dof = static_cast<double>(n) - static_cast<double>(kept.size());
    const double chi2_dof = dof > 0 ? best.chi2 / dof : 0.0;
    const Eigen::MatrixXd cov =
        (A.transpose() * A).inverse() * (kOctaveCorrelation * density * std::max(1.0, chi2_dof));
    se = Eigen::VectorXd::Zero(best.coef.size());
    int weakest = -1;
    double weakest_z = opt.significance_sigma;
    for (std::size_t c = 0; c < kept.size(); ++c) {
      se(kept[c]) = std::sqrt(std::max(0.0, cov(c, c)));
      const double z = se(kept[c]) > 0 ? best.coef(kept[c]) / se(kept[c]) : 1e300;
      if (kept[c] < 5 && kept[c] != 1 && z < weakest_z) {  // N (white noise) is always kept
        weakest_z = z;
        weakest = kept[c];
      }
    }
    if (weakest < 0) break;
    FitParameter o;
    o.name = kNames[weakest];
    o.z = weakest_z;
    o.upper_bound = std::sqrt(best.coef(weakest) + z_conf * se(weakest));
    omitted_terms.push_back(o);
    use[weakest] = false;
  }
  std::size_t n_par = 0;
  for (int j = 0; j < best.coef.size(); ++j) n_par += best.coef(j) > 0;
  for (int j = 0; j < 5; ++j) {
    FitParameter p;
    p.name = kNames[j];
    const double c = best.coef(j);
    if (c > 0) {
      p.fitted = true;
      p.value = std::sqrt(c);
      p.sigma = se(j) / (2.0 * p.value);
      p.z = se(j) > 0 ? c / se(j) : 0;
      p.low = std::sqrt(std::max(0.0, c - z_conf * se(j)));
      p.high = std::sqrt(c + z_conf * se(j));
      fit.parameters.push_back(p);
      continue;
    }
    const auto it = std::find_if(omitted_terms.begin(), omitted_terms.end(),
                                 [&](const FitParameter& q) { return q.name == p.name; });
    if (it == omitted_terms.end() && !allowed[j]) continue;
    // Its bound: an unconstrained weighted least-squares fit of the kept terms and this one (its
    // coefficient may come out negative), with the covariance scaled as above: c + z sigma_c.
    std::vector<int> cols;
    for (int k = 0; k < best.coef.size(); ++k)
      if (best.coef(k) > 0) cols.push_back(k);
    cols.push_back(j);
    Eigen::MatrixXd B(n, cols.size());
    Eigen::VectorXd y(n);
    for (std::size_t i = 0; i < n; ++i) {
      for (std::size_t c2 = 0; c2 < cols.size(); ++c2) {
        const int id = cols[c2];
        B(i, c2) = (id < 5 ? power_basis(pts[i].tau_s, id) : gauss_markov_avar(pts[i].tau_s, 1.0, best.gm_k[id - 5])) /
                   sigma[i];
      }
      y(i) = pts[i].avar / sigma[i];
    }
    const Eigen::MatrixXd BtB = B.transpose() * B;
    const Eigen::VectorXd coef = BtB.ldlt().solve(B.transpose() * y);
    const double dof_j = static_cast<double>(n) - static_cast<double>(cols.size());
    const double chi2_j = dof_j > 0 ? (B * coef - y).squaredNorm() / dof_j : 0.0;
    const double var_j =
        BtB.inverse()(cols.size() - 1, cols.size() - 1) * kOctaveCorrelation * density * std::max(1.0, chi2_j);
    const double cj = coef(static_cast<Eigen::Index>(cols.size()) - 1);
    const double sj = std::sqrt(std::max(0.0, var_j));
    if (it != omitted_terms.end()) p = *it;
    p.z = sj > 0 ? cj / sj : 0.0;
    p.upper_bound = std::sqrt(std::max(0.0, cj + z_conf * sj));
    fit.parameters.push_back(p);
    fit.omitted.push_back(p.name);
  }
  fit.tau_min_s = tmin;
  fit.tau_max_s = tmax;
  fit.n_points = n;
  fit.chi2_per_dof = n > n_par ? best.chi2 / static_cast<double>(n - n_par) : 0.0;
  return fit;
}

std::string noise_block_toml(const GyroNoiseFit& fit, const std::string& header, const std::string& table, bool accel) {
  std::string out;
  std::size_t start = 0;
  while (start <= header.size() && !header.empty()) {
    const auto nl = header.find('\n', start);
    out += "# " + header.substr(start, nl == std::string::npos ? std::string::npos : nl - start) + "\n";
    if (nl == std::string::npos) break;
    start = nl + 1;
  }
  for (const auto& name : fit.omitted) out += fmt::format("# {}: not significant, left out\n", name);
  const char* t = table.c_str();
  if (accel) {
    // Accelerometer keys of [accel.noise] (docs/noise.md): SI m/s/sqrt(s), m/s^2, m/s^2/sqrt(s).
    if (fit.arw_rad_sqrt_s > 0)
      out += fmt::format("[{}.white]\nvrw_m_s_sqrt_h = {:.6g}  # IEEE 952 N of the accelerometer\n\n", t,
                         fit.arw_rad_sqrt_s * 60.0);
    if (fit.bias_instability_rad_s > 0)
      out += fmt::format(
          "[{}.bias_instability]\nbias_instability_ug = {:.6g}  # IEEE 952 B: floor / 0.664\ntau_min_s = {:.6g}\n"
          "tau_max_s = {:.6g}\n\n",
          t, fit.bias_instability_rad_s / u::micro_g, fit.tau_min_s, fit.tau_max_s);
    if (fit.rrw_rad_s32 > 0)
      out += fmt::format("[{}.acceleration_random_walk]\nrandom_walk_ug_per_sqrt_h = {:.6g}  # IEEE 952 K\n\n", t,
                         fit.rrw_rad_s32 * 60.0 / u::micro_g);
    if (fit.quantization_rad > 0)
      out += fmt::format("[{}.quantization]\nquantum_m_s = {:.6g}  # q = sqrt(12) Q\n\n", t,
                         std::sqrt(12.0) * fit.quantization_rad);
    return out;
  }
  if (fit.arw_rad_sqrt_s > 0)
    out += fmt::format("[{}.white]\narw_dpsh = {:.6g}  # IEEE 952 N: -1/2 slope line at tau = 1 s\n\n", t,
                       fit.arw_rad_sqrt_s / u::deg_per_sqrt_h);
  if (fit.bias_instability_rad_s > 0)
    out += fmt::format(
        "[{}.bias_instability]\nbias_instability_dph = {:.6g}  # IEEE 952 B: floor / 0.664\n"
        "tau_min_s = {:.6g}  # the fitted tau range: the 1/f band is only known there\n"
        "tau_max_s = {:.6g}\n\n",
        t, fit.bias_instability_rad_s / u::deg_per_h, fit.tau_min_s, fit.tau_max_s);
  if (fit.rrw_rad_s32 > 0)
    out += fmt::format(
        "[{}.rate_random_walk]\nrrw_dph_per_sqrt_h = {:.6g}  # IEEE 952 K: +1/2 slope line at tau = 3 s\n\n", t,
        fit.rrw_rad_s32 / u::deg_per_h_sqrt_h);
  if (fit.quantization_rad > 0)
    out += fmt::format(
        "[{}.quantization]\nquantum_arcsec = {:.6g}  # q = sqrt(12) Q, IEEE 952 Q = {:.6g} arcsec "
        "(-1 slope line at tau = sqrt 3 s)\n\n",
        t, std::sqrt(12.0) * fit.quantization_rad / u::arcsec, fit.quantization_rad / u::arcsec);
  for (const auto& g : fit.gauss_markov)
    out += fmt::format(
        "[[{}.gauss_markov]]\npsd_arcmin2_per_h3 = {:.6g}\ncorrelation_time_s = {:.6g}\n"
        "start = \"stationary\"\n\n",
        t, g.psd_rad2_s3 / u::arcmin2_per_h3, g.correlation_time_s);
  if (fit.rate_ramp_rad_s2 > 0)
    out += fmt::format("# rate ramp R = {:.6g} deg/h^2 fitted (+1 slope); Meridian's noise model has no ramp term\n",
                       fit.rate_ramp_rad_s2 / (u::deg_per_h / u::hour));
  return out;
}

std::vector<AllanVariancePoint> gyro_fit_points(const AllanAnalysis& a) {
  const EstimatorCurve* oc = nullptr;
  for (const auto& c : a.curves)
    if (c.estimator == Estimator::oadev) oc = &c;
  std::vector<AllanVariancePoint> pts;
  if (!oc) return pts;
  double last_lm = -1e300;
  for (std::size_t k = 0; k < a.m.size(); ++k) {
    if (!oc->deviation[k] || !oc->edf[k]) continue;
    const double lm = std::log10(static_cast<double>(a.m[k]));
    if (lm - last_lm < 0.01) continue;
    last_lm = lm;
    pts.push_back({a.tau_s[k], *oc->deviation[k] * *oc->deviation[k], *oc->edf[k]});
  }
  // For one noise type the EDF of OADEV falls as tau grows (fewer independent averages; NIST
  // SP 1065 Sec. 5.3); a rise means the noise identification at long tau (few subsamples, B1
  // ratio) picked a type with more EDF, which would over-weight those points. Keep it monotone.
  for (std::size_t i = 1; i < pts.size(); ++i) pts[i].edf = std::min(pts[i].edf, pts[i - 1].edf);
  return pts;
}

std::optional<GyroNoiseFit> fit_gyro_noise(const PhaseRecord& x, const AllanAnalysis& a,
                                           const GyroFitOptions& options) {
  std::vector<AllanVariancePoint> pts = gyro_fit_points(a);
  const bool has_oadev =
      std::any_of(a.curves.begin(), a.curves.end(), [](const auto& c) { return c.estimator == Estimator::oadev; });
  if (!has_oadev) pts = gyro_fit_points(analyse(x, {Estimator::oadev}, parse_tau_set("log:10"), a.confidence));
  if (pts.size() < 2) return std::nullopt;
  return fit_gyro_noise(pts, options);
}

}  // namespace meridian::allan
