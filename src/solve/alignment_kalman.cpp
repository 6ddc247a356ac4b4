// Quasi-static fine alignment: error-state Kalman filter in the frozen initial navigation frame n0
// and its Rauch–Tung–Striebel smoother (solve/alignment.hpp; docs/alignment.md "Fine alignment").
//
// States x = (phi, du, b_g, b_a): attitude error (n0; estimate = (I + [phi x]) truth), error of the
// velocity residual u = n0_R_b0 beta - alpha (n0), gyro and accelerometer biases (body). The
// attitude and velocity error equations of Groves (2013, Sec. 14.2), written in an inertial frame
// (no Earth-rate, transport-rate or Coriolis terms; derived again in docs/alignment.md), are
//   phi' = n0_R_b db_g,     du' = -[f_n0 x] phi + n0_R_b db_a,
// and over one epoch, with the pre-integrated J = int b0_R_b, M = int [f_b0 x] J(tau) (Epoch), the
// transition is, to first order in the errors,
//   Phi[phi, b_g] = C0 J,  Phi[du, phi] = -[dalpha x],  Phi[du, b_g] = -C0 M,  Phi[du, b_a] = C0 J,
// where int f_n0 dt over the epoch is taken as the model's dalpha (gravity turning with the Earth;
// the base is quasi-static) rather than the measured C0 dbeta: near the poles the horizontal part
// of f_n0 that carries the heading (g Omega cos L t) is smaller than the accelerometer noise in
// dbeta, which would otherwise pass for heading information.
// Process noise: white gyro and accelerometer noise, isotropic, Q = (Phi Qc Phi' + Qc) dt / 2.
// Measurement: z_k = u_k = du_k + (v_k - v_0); the base's velocity at the start, v_0, is absorbed in
// the du state (prior sigma_v), the rest is white with R = sigma_v^2 I.
// Smoother: x_s,k = x_f,k + G_k (x_s,k+1 - x_p,k+1), P_s,k = P_f,k + G_k (P_s,k+1 - P_p,k+1) G_k',
// G_k = P_f,k Phi_k+1' P_p,k+1^-1 (Rauch, Tung & Striebel 1965), with P_p scaled to unit diagonal
// before the solve (the bias states are orders of magnitude smaller than the attitude states).
#include <Eigen/Cholesky>
#include <Eigen/Dense>

#include "solve/detail/alignment_detail.hpp"

namespace meridian::inline solve::alignment_detail {

namespace {
Mat12 transition(const Epoch& cur, const Vec3& dalpha, const Mat3& C0) {
  Mat12 F = Mat12::Identity();
  const Mat3 CJ = C0 * cur.J;
  F.block<3, 3>(0, 6) = CJ;
  F.block<3, 3>(3, 0) = -skew(dalpha);
  F.block<3, 3>(3, 6) = -C0 * cur.M;
  F.block<3, 3>(3, 9) = CJ;
  return F;
}
}  // namespace

Mat12 kalman_prior(const KalmanModel& m) {
  Mat12 P0 = Mat12::Zero();
  for (int i = 0; i < 3; ++i) {
    P0(i, i) = m.sigma_att0 * m.sigma_att0;
    P0(3 + i, 3 + i) = m.sigma_v * m.sigma_v;
    P0(6 + i, 6 + i) = m.sigma_bg * m.sigma_bg;
    P0(9 + i, 9 + i) = m.sigma_ba * m.sigma_ba;
  }
  return P0;
}

Mat12 kalman_process_density(const KalmanModel& m) {
  Mat12 Qc = Mat12::Zero();
  for (int i = 0; i < 3; ++i) {
    Qc(i, i) = m.arw * m.arw;
    Qc(3 + i, 3 + i) = m.vrw * m.vrw;
  }
  return Qc;
}

double kalman_step(const Epoch& cur, const Vec3& dalpha, double h, const Mat3& C0, const Mat12& Qc, const Mat3& R,
                   const Vec3& u, const Vec12& xf_prev, const Mat12& Pf_prev, Vec12& xp, Mat12& Pp, Vec12& xf,
                   Mat12& Pf) {
  const Mat12 F = transition(cur, dalpha, C0);
  const Mat12 Q = 0.5 * (F * Qc * F.transpose() + Qc) * h;
  xp = F * xf_prev;
  Pp = F * Pf_prev * F.transpose() + Q;
  // Update with z = u_k, H = [0 I 0 0].
  const Vec3 nu = u - xp.segment<3>(3);
  const Mat3 S = Pp.block<3, 3>(3, 3) + R;
  const Eigen::LLT<Mat3> Sl(S);
  const Eigen::Matrix<double, 12, 3> PHt = Pp.block<12, 3>(0, 3);
  const Eigen::Matrix<double, 12, 3> K = Sl.solve(PHt.transpose()).transpose();
  xf = xp + K * nu;
  Mat12 IKH = Mat12::Identity();
  IKH.block<12, 3>(0, 3) -= K;
  Pf = IKH * Pp * IKH.transpose() + K * R * K.transpose();  // Joseph form
  return nu.dot(Sl.solve(nu));
}

KalmanOutput kalman_rts(const std::vector<Epoch>& e, const std::vector<Vec3>& u, const std::vector<Vec3>& alpha,
                        const Mat3& C0, const KalmanModel& m) {
  const std::size_t N = e.size() - 1;
  std::vector<Vec12> xp(N + 1), xf(N + 1);
  std::vector<Mat12> Pp(N + 1), Pf(N + 1);
  const Mat12 P0 = kalman_prior(m);
  xf[0].setZero();
  xp[0].setZero();
  Pf[0] = P0;
  Pp[0] = P0;
  const Mat12 Qc = kalman_process_density(m);
  const Mat3 R = Mat3::Identity() * (m.sigma_v * m.sigma_v);
  KalmanOutput out;
  out.nis.assign(N + 1, 0.0);
  for (std::size_t k = 1; k <= N; ++k) {
    const double h = e[k].t - e[k - 1].t;
    out.nis[k] = kalman_step(e[k], alpha[k] - alpha[k - 1], h, C0, Qc, R, u[k], xf[k - 1], Pf[k - 1], xp[k], Pp[k],
                             xf[k], Pf[k]);
    out.nis_sum += out.nis[k];
    out.nis_dof += 3;
  }
  // The forward (filter-only) attitude error and covariance: what a north finder shows while it runs.
  out.phi_forward.resize(N + 1);
  out.P_phi_forward.resize(N + 1);
  for (std::size_t k = 0; k <= N; ++k) {
    out.phi_forward[k] = xf[k].segment<3>(0);
    out.P_phi_forward[k] = Pf[k].block<3, 3>(0, 0);
  }
  // RTS smoother, in place (xf, Pf become the smoothed values).
  for (std::size_t k = N; k-- > 0;) {
    const Mat12 F = transition(e[k + 1], alpha[k + 1] - alpha[k], C0);
    const Eigen::Matrix<double, 12, 1> d = Pp[k + 1].diagonal().cwiseSqrt().cwiseMax(1e-300);
    const Mat12 Dinv = d.cwiseInverse().asDiagonal();
    const Mat12 Ps = Dinv * Pp[k + 1] * Dinv;
    const Eigen::LDLT<Mat12> L(Ps);
    // G = Pf F' Pp^-1 = Pf F' D^-1 Ps^-1 D^-1  ->  G' = D^-1 Ps^-1 D^-1 F Pf
    const Mat12 Gt = Dinv * L.solve(Dinv * F * Pf[k]);
    const Mat12 G = Gt.transpose();
    xf[k] = xf[k] + G * (xf[k + 1] - xp[k + 1]);
    Pf[k] = Pf[k] + G * (Pf[k + 1] - Pp[k + 1]) * Gt;
    Pf[k] = 0.5 * (Pf[k] + Pf[k].transpose());
  }
  out.phi.resize(N + 1);
  out.P_phi.resize(N + 1);
  for (std::size_t k = 0; k <= N; ++k) {
    out.phi[k] = xf[k].segment<3>(0);
    out.P_phi[k] = Pf[k].block<3, 3>(0, 0);
  }
  out.stored_bytes = (N + 1) * (2 * sizeof(Vec12) + 2 * sizeof(Mat12) + sizeof(Vec3) + sizeof(Mat3));
  return out;
}

}  // namespace meridian::inline solve::alignment_detail
