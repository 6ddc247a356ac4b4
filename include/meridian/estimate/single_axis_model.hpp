#pragma once
/// \file single_axis_model.hpp
/// The measurement model of a single-degree-of-freedom rate gyro, written once: Rhoades (1972)
/// Eq. 1 with the platform Earth rate of Eq. 4 (level platform at rest on the Earth; frames as in
/// docs/theory.md §1). In a reading the gyro's input axis is ira = (x, y, z) in the platform frame p,
/// whose x axis lies at azimuth A clockwise from North, and the indicated rate is
///   w = W cos L (x cos A - y sin A) - W sin L z + B [+ d (t - t_ref)]
///       [+ k_SRA f_IRA - k_IRA f_SRA] + noise,                 f_p = (0, 0, -g)       (Eq. 1)
/// It is linear in every unknown but A. Two forms of the same row:
///  - linear (what the streaming solvers accumulate): X = W cos L cos A and Y = W cos L sin A taken
///    as free, the regressor z = (x, -y, 1 [, t - t_ref] [, -g z, g z_SRA]) on (X, Y, B [, d]
///    [, k_SRA, k_IRA]); the known vertical term -W sin L z is the known rate (moved to the data);
///  - azimuth (design matrix of the budget, design and Monte Carlo): theta = (A, B [, d] [, k_SRA,
///    k_IRA]); its row is the linear row times the Jacobian d(X, Y, lin)/d theta at A, i.e. the
///    exact derivatives of the mean rate.
/// The Earth-rate constraint X^2 + Y^2 = (W cos L)^2 ties the forms (constrained_azimuth_fit).
/// For continuous rotation binned by table angle, the horizontal part of a bin of width d is the
/// bin average of the sinusoid: multiplied by sin(d/2)/(d/2).
///
/// Parameter names, the one set (SI units in the names; solve's JSON prints them):
/// azimuth_rad, bias_rad_s, drift_rad_s2, k_sra_rad_s_per_m_s2, k_ira_rad_s_per_m_s2.

#include <span>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "meridian/core/frames.hpp"
#include "meridian/core/units.hpp"

namespace meridian::inline estimate {

/// Which extra unknowns (beyond azimuth A and bias B) the measurement model carries.
struct AzimuthModelOptions {
  bool fit_drift = false;           ///< a linear bias drift d (rad/s^2) about t_ref_s
  double t_ref_s = 0.0;             ///< reference epoch of the drift, s
  bool fit_g_sensitivity = false;   ///< k_SRA and k_IRA ((rad/s)/(m/s^2)), Eq. 1
  double gravity_m_s2 = units::g0;  ///< |g| at the site, m/s^2 (only with fit_g_sensitivity)
  double bin_width_rad = 0.0;       ///< > 0: each row is a carousel bin of this table-angle width
};

/// Eq. 1 at latitude L (rad) and Earth rate W (rad/s) with the unknowns of the options.
class SingleAxisModel {
 public:
  SingleAxisModel(double latitude_rad, double earth_rate_rad_s, const AzimuthModelOptions& options = {});

  const AzimuthModelOptions& options() const { return o_; }
  double horizontal_rate_rad_s() const { return h_; }  ///< W cos L
  double vertical_rate_rad_s() const { return v_; }    ///< W sin L

  /// Unknowns of the azimuth form: 2 (A, B) + 1 (drift) + 2 (g-sensitivity).
  int size() const { return size_; }
  /// Entries of the linear regressor: size() + 1 (X and Y in place of A).
  int linear_size() const { return size_ + 1; }
  /// Columns of the azimuth form (-1 when not fitted); the linear form's column is one more.
  int drift_column() const { return i_d_; }
  int k_sra_column() const { return i_ks_; }
  int k_ira_column() const { return i_ks_ < 0 ? -1 : i_ks_ + 1; }
  /// The parameter names in the order of the azimuth form's columns.
  std::vector<std::string> names() const;

  /// The linear regressor z (linear_size()) of a reading of the triad at time t_s (s); the drift
  /// entry is t_s - t_ref_s. Without the bin attenuation (a reading, not a bin).
  Eigen::VectorXd linear_row(const Triad& triad, double t_s) const;
  /// The known vertical Earth-rate term of a reading, -W sin L z (rad/s).
  double known_rate_rad_s(const Triad& triad) const { return -v_ * triad.ira.z(); }

  /// The row of the design matrix at azimuth A (size()): dw/dtheta, column 0 in rad/s per rad.
  Eigen::RowVectorXd design_row(const Triad& triad, double azimuth_rad, double t_s) const;
  /// Rows of design_row for each triad (with a drift, at the mean times t_mid_s; may be empty
  /// otherwise). Throws meridian::Error when a drift is fitted and the times do not match.
  Eigen::MatrixXd design_matrix(std::span<const Triad> triads, double azimuth_rad,
                                std::span<const double> t_mid_s = {}) const;
  /// The noise-free mean rate at azimuth A with B = d = k = 0 (rad/s), bin-averaged for bins.
  double mean_rate_rad_s(const Triad& triad, double azimuth_rad) const;

 private:
  AzimuthModelOptions o_;
  double h_ = 0, v_ = 0, sinc_ = 1;
  int size_ = 2, i_d_ = -1, i_ks_ = -1;
};

/// The Earth-rate constraint between the forms, for H = W cos L (rad/s): (X, Y, lin...) =
/// (H cos A, H sin A, lin...) of theta = (A, lin...), with `extra` zero entries appended (a data
/// entry of a quadratic form), and its Jacobian d(X, Y, lin...)/d theta (rows: theta.size() + 1 +
/// extra; the appended rows zero).
Eigen::VectorXd earth_rate_coefficients(double H, const Eigen::VectorXd& theta, int extra = 0);
Eigen::MatrixXd earth_rate_jacobian(double H, double azimuth_rad, int theta_size, int extra = 0);

}  // namespace meridian::inline estimate
