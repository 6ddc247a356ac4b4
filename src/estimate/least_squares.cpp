// Linear azimuth estimation from dwell means (least_squares.hpp).
#include "meridian/estimate/least_squares.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <fmt/format.h>

#include "meridian/core/enum_names.hpp"
#include "meridian/core/error.hpp"
#include "meridian/model/noise_model.hpp"

namespace meridian::inline estimate {

namespace {

// (F)^-1 for the Fisher matrix F: the closed 2 x 2 inverse for (A, B) (symmetric as it stands),
// otherwise from F's LDLT, symmetrised (a covariance).
Eigen::MatrixXd small_inverse(const Eigen::MatrixXd& F) {
  if (F.rows() == 2) return Eigen::Matrix2d(F).inverse();
  const Eigen::MatrixXd X = F.ldlt().solve(Eigen::MatrixXd::Identity(F.rows(), F.cols()));
  return 0.5 * (X + X.transpose());
}

// The one GLS (least_squares.hpp): with the factored covariance S, S^-1 H and the inverse Fisher
// information (H' S^-1 H)^-1; the gain is their product.
struct Gls {
  Eigen::MatrixXd SiH, cov;
};
Gls gls(const Eigen::MatrixXd& H, const Eigen::LDLT<Eigen::MatrixXd>& S) {
  Gls g;
  g.SiH = S.solve(H);
  g.cov = small_inverse(H.transpose() * g.SiH);  // inverse Fisher information on theta
  return g;
}

}  // namespace

Eigen::MatrixXd azimuth_design_matrix(std::span<const Triad> triads, double L, double W, double A,
                                      const AzimuthModelOptions& o, std::span<const double> t_mid_s) {
  return SingleAxisModel(L, W, o).design_matrix(triads, A, t_mid_s);
}

Eigen::VectorXd azimuth_model_means(std::span<const Triad> triads, double L, double W, double A, double bin_width_rad) {
  AzimuthModelOptions o;
  o.bin_width_rad = bin_width_rad;
  const SingleAxisModel model(L, W, o);
  Eigen::VectorXd m(static_cast<Eigen::Index>(triads.size()));
  for (std::size_t k = 0; k < triads.size(); ++k) m(static_cast<Eigen::Index>(k)) = model.mean_rate_rad_s(triads[k], A);
  return m;
}

bool observable(const Eigen::MatrixXd& H) {
  const Eigen::MatrixXd HtH = H.transpose() * H;
  return std::abs(HtH.determinant()) >= 1e-30 * std::pow(HtH.norm(), static_cast<double>(HtH.rows()));
}

Eigen::MatrixXd ols_gain(const Eigen::MatrixXd& H) {
  const Eigen::MatrixXd HtH = H.transpose() * H;
  if (!observable(H))
    throw Error(
        "schedule cannot observe the unknowns separately (e.g. azimuth and bias: its input axes are all parallel)");
  return HtH.inverse() * H.transpose();
}

Eigen::MatrixXd cramer_rao_bound(const Eigen::MatrixXd& H, const Eigen::MatrixXd& S) {
  return gls(H, Eigen::LDLT<Eigen::MatrixXd>(S)).cov;
}

Eigen::MatrixXd gls_gain(const Eigen::MatrixXd& H, const Eigen::MatrixXd& S) {
  const Gls g = gls(H, Eigen::LDLT<Eigen::MatrixXd>(S));
  return g.cov * g.SiH.transpose();
}

Eigen::MatrixXd sandwich_covariance(const Eigen::MatrixXd& G, const Eigen::MatrixXd& S) {
  return G * S * G.transpose();
}

double sandwich_variance(std::span<const double> w, const Eigen::MatrixXd& S) {
  if (static_cast<Eigen::Index>(w.size()) != S.rows())
    throw Error(fmt::format("sandwich_variance: {} weights for a {} x {} covariance", w.size(), S.rows(), S.cols()));
  const Eigen::Map<const Eigen::VectorXd> v(w.data(), static_cast<Eigen::Index>(w.size()));
  return v.dot(S * v);
}

double chi_square(const Eigen::VectorXd& r, const Eigen::MatrixXd& S) {
  return r.dot(Eigen::LDLT<Eigen::MatrixXd>(S).solve(r));
}

std::vector<double> report_difference_weights() { return {0.25, -0.25, 0.25, -0.25}; }

double report_difference_scale(double L, double W) {
  const double horizontal = std::cos(L) * W;
  if (!(horizontal > 0)) throw Error("latitude too close to a pole: cos L * W_z must be positive");
  return -1.0 / horizontal;
}

namespace {
constexpr EnumName<AzimuthEstimator> kEstimatorNames[] = {
    {AzimuthEstimator::report, "report"}, {AzimuthEstimator::ols, "ols"}, {AzimuthEstimator::gls, "gls"}};
}  // namespace

std::string to_string(AzimuthEstimator e) { return std::string(enum_name(kEstimatorNames, e)); }

AzimuthEstimator parse_azimuth_estimator(const std::string& name) {
  return parse_enum(kEstimatorNames, name, "estimator");
}

double carousel_bin_width(const Schedule& sch) {
  if (sch.preset != "carousel" || sch.size() == 0) return 0.0;
  // Bins per revolution: positions until the input axis repeats.
  std::size_t bins = sch.size();
  for (std::size_t k = 1; k < sch.size(); ++k)
    if ((sch.positions[k].ira - sch.positions[0].ira).norm() < 1e-12) {
      bins = k;
      break;
    }
  return 2.0 * units::pi / static_cast<double>(bins);
}

Eigen::MatrixXd schedule_mean_covariance(const NoiseModel& model, const Schedule& sch) {
  if (carousel_bin_width(sch) == 0.0) return sampled_mean_covariance(model, sch);
  // Continuous rotation: the bins are one position for the turn-on bias.
  std::vector<double> t0, t1;
  for (std::size_t k = 0; k < sch.size(); ++k) {
    t0.push_back(sch.start_s(k));
    t1.push_back(sch.end_s(k));
  }
  const std::vector<int> pos(sch.size(), 0);
  return interval_mean_covariance(model, t0, t1, pos);
}

AzimuthWeights azimuth_weights(const Scenario& sc, AzimuthEstimator estimator, const Eigen::MatrixXd& S_in) {
  const Schedule& sch = sc.schedule;
  const Eigen::MatrixXd S = S_in.size() ? S_in : schedule_mean_covariance(sc.noise, sch);
  const double L = sc.site.latitude_used_rad, W = sc.earth.rate_rad_s, A0 = sc.platform.attitude_mid.eps_D;
  AzimuthModelOptions o;
  o.bin_width_rad = carousel_bin_width(sch);
  const Eigen::MatrixXd H = azimuth_design_matrix(sch.positions, L, W, A0, o);
  AzimuthWeights out;
  out.estimator = estimator;
  if (S.rows() == H.rows() && S.norm() > 0 && observable(H)) out.crb_variance_rad2 = cramer_rao_bound(H, S)(0, 0);
  if (estimator == AzimuthEstimator::report) {
    if (!sch.is_report_four_position())
      throw Error(
          "the report's estimator W = (W1 - W2 + W3 - W4)/4 needs the report's four positions "
          "(schedule.positions = \"four-position\"); use the ols or gls estimator for this schedule");
    out.weights = report_difference_weights();
    out.scale = report_difference_scale(L, W);
  } else {
    if (!observable(H))  // named by the scenario file and its key (ols_gain alone cannot)
      throw_input_error({sc.source, 0, "schedule.positions"},
                        fmt::format("the schedule's {} position{} cannot observe the azimuth and the bias separately "
                                    "(its input axes are all parallel): give at least two positions with different "
                                    "table angles",
                                    sch.positions.size(), sch.positions.size() == 1 ? "" : "s"));
    const Eigen::MatrixXd G = estimator == AzimuthEstimator::ols ? ols_gain(H) : gls_gain(H, S);
    const Eigen::RowVectorXd g = G.row(0);
    out.covariance = G * S * G.transpose();
    out.weights.assign(g.data(), g.data() + g.size());
    out.offset_rad = A0 - g.dot(azimuth_model_means(sch.positions, L, W, A0, o.bin_width_rad));
    out.variance_rad2 = (g * S * g.transpose())(0, 0);  // g S g^T
    return out;
  }
  out.variance_rad2 = out.scale * out.scale * sandwich_variance(out.weights, S);
  return out;
}

// Gauss–Newton with step halving on S(beta) = c(beta)' M c(beta) (least_squares.hpp).
namespace {
// c = (X, Y, lin..., -1) of beta: the model's coefficients with the data entry (single_axis_model.hpp).
Eigen::VectorXd c_of(const Eigen::VectorXd& beta, double H, int nz) {
  Eigen::VectorXd c = earth_rate_coefficients(H, beta, nz - 1 - static_cast<int>(beta.size()));
  c(nz - 1) = -1.0;
  return c;
}
}  // namespace

ConstrainedAzimuthFit constrained_azimuth_fit(const Eigen::MatrixXd& M, double H, double A0,
                                              const Eigen::VectorXd& lin0) {
  const int nz = static_cast<int>(M.rows());
  const int nb = nz - 2;  // A plus the linear parameters (z has X, Y, lin..., y)
  Eigen::VectorXd beta(nb);
  beta(0) = A0;
  beta.tail(nb - 1) = lin0;
  auto S_of = [&](const Eigen::VectorXd& b) {
    const Eigen::VectorXd c = c_of(b, H, nz);
    return c.dot(M * c);
  };
  ConstrainedAzimuthFit r;
  double S = S_of(beta);
  Eigen::MatrixXd D;
  for (int it = 0; it < 100; ++it) {
    r.iterations = it + 1;
    D = earth_rate_jacobian(H, beta(0), nb, nz - 1 - nb);
    const Eigen::VectorXd c = c_of(beta, H, nz);
    const Eigen::MatrixXd N = D.transpose() * M * D;
    const Eigen::VectorXd g = D.transpose() * (M * c);
    Eigen::VectorXd step = -N.ldlt().solve(g);
    if (!step.allFinite()) break;
    double lambda = 1.0;
    Eigen::VectorXd trial = beta + step;
    double S_trial = S_of(trial);
    for (int h = 0; h < 40 && S_trial > S + 1e-15 * std::abs(S); ++h) {
      lambda *= 0.5;
      trial = beta + lambda * step;
      S_trial = S_of(trial);
    }
    const bool small = std::abs(lambda * step(0)) < 1e-15;
    if (S_trial <= S + 1e-15 * std::abs(S)) {
      beta = trial;
      S = S_trial;
    }
    if (small) break;
  }
  D = earth_rate_jacobian(H, beta(0), nb, nz - 1 - nb);
  r.beta = beta;
  r.normal = D.transpose() * M * D;
  r.S = std::max(0.0, S);
  return r;
}

ConstrainedAzimuthGls constrained_azimuth_gls(const Eigen::MatrixXd& Z, const Eigen::MatrixXd& S, double H, double A0,
                                              const Eigen::VectorXd& lin0) {
  if (S.rows() != Z.rows() || S.cols() != Z.rows())
    throw Error(
        fmt::format("constrained_azimuth_gls: {} means but a {} x {} covariance", Z.rows(), S.rows(), S.cols()));
  const Eigen::LDLT<Eigen::MatrixXd> ldl(S);
  ConstrainedAzimuthGls out;
  out.fit = constrained_azimuth_fit(Z.transpose() * ldl.solve(Z), H, A0, lin0);
  const int nb = static_cast<int>(out.fit.beta.size());
  out.design = Z * earth_rate_jacobian(H, out.fit.beta(0), nb, static_cast<int>(Z.cols()) - 1 - nb);
  const Gls g = gls(out.design, ldl);
  out.covariance = g.cov;
  out.gain = g.cov * g.SiH.transpose();
  return out;
}

}  // namespace meridian::inline estimate
