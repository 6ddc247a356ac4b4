#pragma once
// Internals of the alignment estimators (solve/alignment.hpp), shared by alignment.cpp (inertial
// fit, checks, entry point) and alignment_kalman.cpp (error-state filter and RTS smoother).
#include <Eigen/Geometry>
#include <vector>

#include "meridian/core/frames.hpp"
#include "meridian/solve/alignment.hpp"

namespace meridian::inline solve::alignment_detail {

/// One decimated epoch: b0_R_b at t, beta(t) = int b0_R_b f dt (b0), and over the interval that
/// ends here J = int b0_R_b dt and M = int [f_b0 x] (int_{t_prev}^{tau} b0_R_b ds) dtau (b0).
struct Epoch {
  double t = 0;   ///< s from the first sample's start
  long line = 0;  ///< line of the log row that ends the epoch (0 in memory)
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
  Vec3 beta = Vec3::Zero();
  Mat3 J = Mat3::Zero(), M = Mat3::Zero();
};

/// n_R_n0(t) = exp(-[w x] t): n at t from n0, for the Earth-fixed site frame turning at w = w_ie_n.
Mat3 n_R_n0(const Vec3& w_ie_n, double t);
/// alpha(t) = int_0^t n0_R_n(tau) (0, 0, -g) dtau, closed form (rotation about the fixed axis w).
Vec3 alpha_n0(const Vec3& w_ie_n, double g, double t);
/// Linear map from the attitude error phi_n (estimate = (I + [phi x]) truth) to the Z-Y-X heading error.
Vec3 heading_gradient(const Mat3& n_R_b);
/// Wahba's problem by SVD (Markley 1988): the rotation C maximising tr(C' B), B = sum alpha beta'.
Mat3 wahba(const Mat3& B);
inline double heading_of(const Mat3& n_R_b) { return std::atan2(n_R_b(1, 0), n_R_b(0, 0)); }

/// The static method's AlignmentSolution of the static solver's result, as solve_alignment gives
/// it for a log: a one-point heading history, and a warning when windows were disturbed.
AlignmentSolution static_alignment_solution(AzimuthSolution azimuth);

struct KalmanModel {
  double arw = 0, vrw = 0;            ///< white gyro (rad/sqrt(s)) and accelerometer (m/s/sqrt(s)) noise
  double sigma_bg = 0, sigma_ba = 0;  ///< prior 1 sigma of the constant biases (rad/s, m/s^2)
  double sigma_v = 0;                 ///< base velocity about rest (m/s): R = sigma_v^2 I
  double sigma_att0 = 0;              ///< prior attitude error about the nominal (rad)
};
struct KalmanOutput {
  std::vector<Vec3> phi;            ///< smoothed attitude error in n0 per epoch
  std::vector<Mat3> P_phi;          ///< its covariance
  std::vector<Vec3> phi_forward;    ///< the filter's (forward-only) attitude error per epoch
  std::vector<Mat3> P_phi_forward;  ///< its covariance
  std::vector<double> nis;          ///< per update (epochs 1..N; nis[0] = 0)
  double nis_sum = 0;
  int nis_dof = 0;
  std::size_t stored_bytes = 0;
};
using Vec12 = Eigen::Matrix<double, 12, 1>;
using Mat12 = Eigen::Matrix<double, 12, 12>;
/// The initial covariance of the 12 states (diagonal from the model's prior sigmas) and the
/// continuous white-noise density Qc (gyro and accelerometer white noise).
Mat12 kalman_prior(const KalmanModel& m);
Mat12 kalman_process_density(const KalmanModel& m);
/// One epoch of the filter (kalman_rts's forward pass; the live filter of online.hpp runs it step
/// by step): predict from (xf_prev, Pf_prev) over epoch `cur` (dalpha = alpha_k - alpha_k-1, h its
/// length), then update with z = u_k. Returns the normalised innovation squared (3 dof).
double kalman_step(const Epoch& cur, const Vec3& dalpha, double h, const Mat3& n0_R_b0, const Mat12& Qc, const Mat3& R,
                   const Vec3& u, const Vec12& xf_prev, const Mat12& Pf_prev, Vec12& xp, Mat12& Pp, Vec12& xf,
                   Mat12& Pf);

/// Filter (forward) and RTS smoother (backward) over the epochs, u[k] = n0_R_b0 beta_k - alpha_k.
KalmanOutput kalman_rts(const std::vector<Epoch>& epochs, const std::vector<Vec3>& u, const std::vector<Vec3>& alpha,
                        const Mat3& n0_R_b0, const KalmanModel& m);

}  // namespace meridian::inline solve::alignment_detail
