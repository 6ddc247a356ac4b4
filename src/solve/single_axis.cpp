// Single-axis solve (solve.hpp; docs/solve.md): what the indexed and the carousel solvers share,
// and SingleAxisSolver, which runs the one its configuration asks for.
#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <cmath>
#include <fmt/format.h>

#include "meridian/core/error.hpp"
#include "meridian/core/statistics.hpp"
#include "meridian/model/earth.hpp"
#include "solve/detail/single_axis_core.hpp"

namespace meridian::inline solve {

namespace u = units;

namespace detail {

namespace {
AzimuthModelOptions model_options(const SingleAxisConfig& c) {
  AzimuthModelOptions o;
  o.fit_drift = c.fit_drift;  // t_ref 0: the regressor's time is from the log origin (shift_time)
  o.fit_g_sensitivity = c.fit_g_sensitivity;
  o.gravity_m_s2 = c.gravity_m_s2;
  return o;
}
}  // namespace

SingleAxisCore::SingleAxisCore(SingleAxisConfig c, std::string s)
    : cfg(std::move(c)), source(std::move(s)), model(cfg.latitude_rad, cfg.earth_rate_rad_s, model_options(cfg)) {
  // Linear-form entries are one past the azimuth form's columns (X, Y for A).
  if (model.drift_column() >= 0) i_d = model.drift_column() + 1;
  if (model.k_sra_column() >= 0) {
    i_ks = model.k_sra_column() + 1;
    i_ki = model.k_ira_column() + 1;
  }
  nz = model.linear_size() + 1;
  iy = nz - 1;
  Omega_s = model.vertical_rate_rad_s();
  H = model.horizontal_rate_rad_s();
  if (!(std::abs(cfg.latitude_rad) < kMaxLatitudeDeg * u::deg))
    throw Error(fmt::format("latitude {} deg: |latitude| must be < {} deg (azimuth is unobservable at the poles)",
                            cfg.latitude_rad / u::deg, kMaxLatitudeDeg));
  if (cfg.carousel && !cfg.table_mount) throw Error("carousel solve needs a table-angle column and a gyro mount");
  if (cfg.triads.empty() && !cfg.table_mount)
    throw Error("solve needs a schedule (triads per position) or a table mount");
}

double SingleAxisCore::begin(const LogSample& s) {
  const double y = s.gyro_rad_s[0];
  if (const double step = std::abs(y - gyro_prev); step > 0 && step < gyro_quantum) gyro_quantum = step;
  gyro_prev = y;
  if (!started) {
    started = true;
    t_origin = s.t_mid_s - 0.5 * s.dt_s;
    dt = s.dt_s;
  }
  last_line = s.line;
  return s.t_mid_s - t_origin;
}

Eigen::VectorXd SingleAxisCore::regressor(const Triad& tr, double t, double& offset) const {
  Eigen::VectorXd z = Eigen::VectorXd::Zero(nz);
  z.head(nz - 1) = model.linear_row(tr, t);  // Eq. 1, the data entry z(iy) left 0
  offset = -model.known_rate_rad_s(tr);      // the known vertical Earth-rate term -Omega sin L z moved to the data
  return z;
}

Eigen::MatrixXd shift_time(const LMat& M, int i_d, double t_ref) {
  LMat T = LMat::Identity(M.rows(), M.cols());
  if (i_d >= 0) T(i_d, 2) = -static_cast<long double>(t_ref);
  return (T * M * T.transpose()).cast<double>();
}

namespace {

void check_separable(const SingleAxisCore& I, const Eigen::MatrixXd& Mll, const Observable& o, double tiny,
                     long last_line, std::size_t positions) {
  const auto names = I.model.names();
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
                  I.source, last_line, which, positions));
}

// Step 3, start: the unconstrained linear fit, A0 = atan2(Y, X) (asin / acos when only one of
// them is sensed), then Gauss–Newton on c' M c with X^2 + Y^2 = H^2 (docs/solve.md, step 3).
ConstrainedAzimuthFit ordinary_fit(const SingleAxisCore& I, const Eigen::MatrixXd& Md, long n, long last_line,
                                   std::size_t positions, Observable& o, AzimuthSolution& sol) {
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
  check_separable(I, Mll, o, tiny, last_line, positions);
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
  return constrained_azimuth_fit(Md, I.H, A0, theta.tail(nl - off));
}

}  // namespace

OrdinaryFit fit_ordinary(const SingleAxisCore& I, const Assembled& a, long rows_read, long last_line,
                         std::size_t positions, AzimuthSolution& sol) {
  const int nz = I.nz, nb = nz - 2;
  OrdinaryFit f;
  sol.rows_read = rows_read;
  f.t_ref = 0.5 * (a.t_first + a.t_last);
  sol.epoch_s = f.t_ref + I.t_origin;
  sol.t_first_s = a.t_first + I.t_origin;
  sol.t_last_s = a.t_last + I.t_origin;
  sol.samples_used = a.n;
  sol.sample_interval_s = I.dt;
  const Eigen::MatrixXd Md = shift_time(a.M, I.i_d, f.t_ref);
  f.ols = ordinary_fit(I, Md, a.n, last_line, positions, f.o, sol);
  const double s2 = f.ols.S / static_cast<int>(std::max<long>(1, a.n - nb));
  sol.sample_sigma_rad_s = std::sqrt(s2);
  sol.covariance = s2 * f.ols.normal.ldlt().solve(Eigen::MatrixXd::Identity(nb, nb));
  sol.sigma_residual_rad = std::sqrt(std::max(0.0, sol.covariance(0, 0)));
  sol.parameters = f.ols.beta;
  sol.parameter_names = I.model.names();
  return f;
}

void add_diagnostics(const SingleAxisCore& I, const Observable& o, const std::vector<DisturbedSegment>& disturbances,
                     int dropped_dwells, const std::vector<double>& dwell_mean_sigma, bool model_covariance,
                     AzimuthSolution& sol) {
  const double H = I.H;
  sol.disturbances = disturbances;
  if (!disturbances.empty())
    sol.warnings.push_back(
        fmt::format("{} disturbed segment(s) detected (window mean beyond {:g} sigma of the noise){}",
                    disturbances.size(), I.cfg.threshold_sigma,
                    I.cfg.exclude_disturbed ? "; excluded from the solve" : "; not excluded (use exclude_disturbed)"));
  if (dropped_dwells > 0)
    sol.warnings.push_back(fmt::format("{} position(s) entirely disturbed and dropped", dropped_dwells));
  if (std::abs(I.cfg.latitude_rad) > 80 * u::deg)
    sol.warnings.push_back(
        fmt::format("latitude {:.3f} deg is near a pole: the horizontal Earth rate is only {:.1f}% of "
                    "its equatorial value and azimuth errors grow as sec L",
                    I.cfg.latitude_rad / u::deg, 100 * std::cos(I.cfg.latitude_rad)));
  for (std::size_t k = 0; k < dwell_mean_sigma.size(); ++k) {
    const double sd = dwell_mean_sigma[k];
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
      sol.warnings.push_back(
          fmt::format("chi-square {:.3g} for {} degrees of freedom (p < 0.001): the residuals are "
                      "larger than the {} allows",
                      sol.chi2, sol.dof,
                      model_covariance ? "noise model" : "white sample scatter (correlated drift or disturbance?)"));
  }
  if (sol.horizontal_rate_ratio && std::abs(*sol.horizontal_rate_ratio - 1) > 0.05 && sol.sigma_residual_rad < 0.05)
    sol.warnings.push_back(
        fmt::format("the horizontal rate fitted without the Earth-rate constraint is {:.3f} of "
                    "Omega cos L: check the latitude, the units and the schedule",
                    *sol.horizontal_rate_ratio));
}

void inflate_rejected_sigma(AzimuthSolution& sol) {
  if (!(sol.dof > 0 && sol.chi2 > sol.dof)) return;
  const double R = std::sqrt(sol.chi2 / sol.dof);
  if (!sol.sigma_model_rad) {
    sol.sigma_inflation = R;
    sol.sigma_inflation_basis = "Birge ratio sqrt(chi2/dof)";
  } else if (sol.chi2 > chi_square_quantile(0.99, sol.dof)) {
    sol.sigma_inflation = R;
    sol.sigma_inflation_basis = "chi2 rejects the noise model at 1 %: Birge ratio sqrt(chi2/dof)";
  } else {
    return;
  }
  sol.warnings.push_back(fmt::format("the stated sigma is inflated by {:.3g} ({})", R, sol.sigma_inflation_basis));
}

}  // namespace detail

SingleAxisSolver::SingleAxisSolver(SingleAxisConfig config, std::string source) {
  // The detector's window and threshold, in the ranges the CLI states (docs/reliability.md), here so
  // that every caller (Python too) gets them: a window of 0 or NaN has no samples to test.
  if (!(config.window_s >= 1e-3 && config.window_s <= 1e7))
    throw Error(fmt::format("window_s: expected a window in [0.001, 1e7] s, got {}", config.window_s));
  if (!(config.threshold_sigma >= 0.1 && config.threshold_sigma <= 1e6))
    throw Error(
        fmt::format("threshold_sigma: expected a threshold in [0.1, 1e6] sigma, got {}", config.threshold_sigma));
  if (config.carousel)
    carousel_ = std::make_unique<CarouselSolver>(std::move(config), std::move(source));
  else
    indexed_ = std::make_unique<IndexedSolver>(std::move(config), std::move(source));
}
SingleAxisSolver::~SingleAxisSolver() = default;

void SingleAxisSolver::add(const LogSample& s) {
  if (carousel_)
    carousel_->add(s);
  else
    indexed_->add(s);
}

AzimuthSolution SingleAxisSolver::finish(long rows_read, long last_line) {
  return carousel_ ? carousel_->finish(rows_read, last_line) : indexed_->finish(rows_read, last_line);
}

AzimuthSolution solve_single_axis(LogReader& reader, const SingleAxisConfig& config) {
  SingleAxisSolver solver(config, reader.path());
  LogSample s;
  while (reader.next(s)) solver.add(s);
  return solver.finish(reader.rows_read(), reader.line());
}

}  // namespace meridian::inline solve
