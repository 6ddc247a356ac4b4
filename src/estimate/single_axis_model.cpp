// The single-axis measurement model, Rhoades (1972) Eq. 1 (single_axis_model.hpp).
#include "meridian/estimate/single_axis_model.hpp"

#include <cmath>
#include <fmt/format.h>

#include "meridian/core/error.hpp"

namespace meridian::inline estimate {

SingleAxisModel::SingleAxisModel(double L, double W, const AzimuthModelOptions& o)
    : o_(o), h_(W * std::cos(L)), v_(W * std::sin(L)) {
  int k = 2;
  if (o_.fit_drift) i_d_ = k++;
  if (o_.fit_g_sensitivity) {
    i_ks_ = k;
    k += 2;
  }
  size_ = k;
  if (o_.bin_width_rad > 0) {  // sin(d/2)/(d/2): the bin average of a sinusoid over a bin of width d
    const double half = 0.5 * o_.bin_width_rad;
    sinc_ = std::sin(half) / half;
  }
}

std::vector<std::string> SingleAxisModel::names() const {
  std::vector<std::string> v{"azimuth_rad", "bias_rad_s"};
  if (i_d_ >= 0) v.push_back("drift_rad_s2");
  if (i_ks_ >= 0) {
    v.push_back("k_sra_rad_s_per_m_s2");
    v.push_back("k_ira_rad_s_per_m_s2");
  }
  return v;
}

Eigen::VectorXd SingleAxisModel::linear_row(const Triad& tr, double t_s) const {
  Eigen::VectorXd z = Eigen::VectorXd::Zero(linear_size());
  z(0) = tr.ira.x();
  z(1) = -tr.ira.y();
  z(2) = 1.0;
  if (i_d_ >= 0) z(i_d_ + 1) = t_s - o_.t_ref_s;
  if (i_ks_ >= 0) {
    const double g = o_.gravity_m_s2;
    z(i_ks_ + 1) = -g * tr.ira.z();  // k_SRA f_IRA, f_p = (0, 0, -g)   (Eq. 1)
    z(i_ks_ + 2) = g * tr.sra.z();   // -k_IRA f_SRA
  }
  return z;
}

Eigen::RowVectorXd SingleAxisModel::design_row(const Triad& tr, double A, double t_s) const {
  // The linear row times the Jacobian of (X, Y, lin) in theta: column 0 is x dX/dA - y dY/dA
  // (earth_rate_jacobian), bin-averaged; the linear unknowns keep their regressors.
  const Eigen::VectorXd z = linear_row(tr, t_s);
  const Eigen::MatrixXd D = earth_rate_jacobian(h_, A, size_);
  Eigen::RowVectorXd r(size_);
  r(0) = sinc_ * (z(0) * D(0, 0) + z(1) * D(1, 0));
  for (int j = 1; j < size_; ++j) r(j) = z(j + 1);
  return r;
}

Eigen::MatrixXd SingleAxisModel::design_matrix(std::span<const Triad> triads, double A,
                                               std::span<const double> t_mid_s) const {
  const std::size_t n = triads.size();
  if (o_.fit_drift && t_mid_s.size() != n)
    throw Error(fmt::format("design_matrix: {} dwells but {} mean times for the drift column", n, t_mid_s.size()));
  Eigen::MatrixXd H(static_cast<Eigen::Index>(n), size_);
  for (std::size_t k = 0; k < n; ++k)
    H.row(static_cast<Eigen::Index>(k)) = design_row(triads[k], A, o_.fit_drift ? t_mid_s[k] : 0.0);
  return H;
}

double SingleAxisModel::mean_rate_rad_s(const Triad& tr, double A) const {
  const Vec3& a = tr.ira;
  return sinc_ * h_ * (a.x() * std::cos(A) - a.y() * std::sin(A)) + known_rate_rad_s(tr);  // Eqs. 1, 4
}

Eigen::VectorXd earth_rate_coefficients(double H, const Eigen::VectorXd& theta, int extra) {
  const auto nb = theta.size();
  Eigen::VectorXd c = Eigen::VectorXd::Zero(nb + 1 + extra);
  c(0) = H * std::cos(theta(0));
  c(1) = H * std::sin(theta(0));
  for (Eigen::Index j = 1; j < nb; ++j) c(j + 1) = theta(j);
  return c;
}

Eigen::MatrixXd earth_rate_jacobian(double H, double A, int nb, int extra) {
  Eigen::MatrixXd D = Eigen::MatrixXd::Zero(nb + 1 + extra, nb);
  D(0, 0) = -H * std::sin(A);
  D(1, 0) = H * std::cos(A);
  for (int j = 1; j < nb; ++j) D(j + 1, j) = 1.0;
  return D;
}

}  // namespace meridian::inline estimate
