// The live forward filter of the strapdown inertial, kalman and auto methods (detail/live_filter.hpp;
// docs/live-api.md). After a warm-up of min_duration_s (the batch's shortest record, 60 s by
// default, and at least 10 epochs) the nominal n0_R_b0 is the inertial (Wahba) fit of the warm-up
// epochs, B accumulated epoch by epoch; from then on the batch's 12-state error-state filter
// (alignment_kalman.cpp kalman_step) runs one step per epoch about that fixed nominal. Its noise:
// the configuration's (gyro noise model ARW, VRW) where given, else the white levels of the
// increments' second differences over the warm-up (6 sigma^2 per increment for white noise; the
// batch takes the median over epochs, the live filter the mean); the base velocity sigma from the
// scatter of the warm-up's velocity steps as the batch does (or velocity_sigma_m_s); the attitude
// prior by the batch's rule. The filter is relinearised about its current estimate when the error
// grows large (relinearise_if_needed). The batch differs in what a causal filter cannot do: it
// relinearises about the smoothed initial attitude, matches R to the innovations over the whole
// record and smooths backwards.
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "meridian/core/statistics.hpp"
#include "meridian/core/units.hpp"
#include "meridian/model/earth.hpp"
#include "solve/detail/live_filter.hpp"
#include "solve/detail/disturbance.hpp"

namespace meridian::inline solve::alignment_detail {

LiveFilter::LiveFilter(const StrapdownConfig& config, const AlignmentOptions& options) : cfg_(config), opt_(options) {
  w_ie_ = meridian::w_ie_n(cfg_.latitude_rad, 0.0, EarthRotation{cfg_.earth_rate_rad_s, 0, 0});
  warmup_s_ = std::max(opt_.min_duration_s, 10 * opt_.update_interval_s);
}

void LiveFilter::advance(const std::vector<Epoch>& e, const std::array<double, 6>& d2_mean, double dt) {
  for (; next_ < e.size(); ++next_) {
    if (started_) {
      step(e[next_ - 1], e[next_]);
      relinearise_if_needed(e);
      continue;
    }
    B_.noalias() += alpha_n0(w_ie_, cfg_.gravity_m_s2, e[next_].t) * e[next_].beta.transpose();
    if (next_ >= 10 && e[next_].t >= warmup_s_ - 0.5 * dt) start(e, d2_mean, dt);
  }
}

void LiveFilter::start(const std::vector<Epoch>& e, const std::array<double, 6>& d2, double dt) {
  const std::size_t n = next_;  // epochs 0..n
  const double h = e[n].t / double(n), g = cfg_.gravity_m_s2;
  C0_ = wahba(B_);
  // White noise per axis from the second differences: E[(x_k - 2 x_k-1 + x_k-2)^2] = 6 sigma^2.
  auto white = [&](int c0) { return std::sqrt((d2[c0] + d2[c0 + 1] + d2[c0 + 2]) / 3.0 / 6.0 / dt); };
  const bool model = cfg_.gyro_noise_model && cfg_.gyro_noise_model->arw_rad_sqrt_s > 0;
  km_.arw = model ? cfg_.gyro_noise_model->arw_rad_sqrt_s : white(0);
  km_.vrw = cfg_.vrw_m_s_sqrt_s > 0 ? cfg_.vrw_m_s_sqrt_s : white(3);
  double sbg2 = cfg_.gyro_bias_sigma_rad_s * cfg_.gyro_bias_sigma_rad_s;
  if (cfg_.gyro_noise_model)  // a Gauss-Markov drift as a bias of its stationary sigma, as the batch
    for (const auto& gm : cfg_.gyro_noise_model->gauss_markov) sbg2 += 0.5 * gm.psd_rad2_s3 * gm.correlation_time_s;
  km_.sigma_bg = std::max(std::sqrt(sbg2), 1e-6 * cfg_.earth_rate_rad_s);
  km_.sigma_ba = std::max(cfg_.accel_bias_sigma_m_s2, 1e-7 * g);
  // The prior about the warm-up's fit, by the batch's rule (alignment.cpp kalman_history): ten times
  // the fit's own heading sigma, within [initial_attitude_sigma_rad, 30 deg]. The fit's sigma is the
  // gyrocompassing error of the warm-up's mean rates (Titterton & Weston 2004, static alignment):
  // dpsi = dw_E / (Omega cos L) + df_E tan L / g, with the mean of white noise over the warm-up T
  // and the bias 1 sigma (the Gauss-Markov drift's stationary sigma included, as above).
  const double T = e[n].t, H = cfg_.earth_rate_rad_s * std::cos(cfg_.latitude_rad);
  const double var_w = km_.sigma_bg * km_.sigma_bg + km_.arw * km_.arw / T;
  const double var_f = km_.sigma_ba * km_.sigma_ba + km_.vrw * km_.vrw / T, tl = std::tan(cfg_.latitude_rad);
  const double sigma_fit = std::sqrt(var_w / (H * H) + var_f * tl * tl / (g * g));
  km_.sigma_att0 = std::clamp(10.0 * sigma_fit, opt_.initial_attitude_sigma_rad, 30.0 * units::deg);
  prior_capped_ = 10.0 * sigma_fit > 30.0 * units::deg;
  // Base velocity: the robust scatter of the steps of u = C0 beta - alpha is the accelerometer's
  // random walk (VRW^2 h) plus twice the white velocity variance.
  if (opt_.velocity_sigma_m_s > 0) {
    km_.sigma_v = opt_.velocity_sigma_m_s;
  } else {
    std::vector<double> steps;
    steps.reserve(3 * n);
    Vec3 u_prev = C0_ * e[0].beta - alpha_n0(w_ie_, g, e[0].t);
    for (std::size_t k = 1; k <= n; ++k) {
      const Vec3 u = C0_ * e[k].beta - alpha_n0(w_ie_, g, e[k].t);
      for (int a = 0; a < 3; ++a) steps.push_back(u(a) - u_prev(a));
      u_prev = u;
    }
    const double med = detail::median(steps);
    for (double& x : steps) x = std::abs(x - med);
    const double sd = 1.4826 * detail::median(steps);
    const double floor2 = opt_.velocity_floor_m_s * opt_.velocity_floor_m_s;
    km_.sigma_v = std::sqrt(std::max(floor2, 0.5 * (sd * sd - km_.vrw * km_.vrw * h)));
  }
  Qc_ = kalman_process_density(km_);
  R_ = Mat3::Identity() * (km_.sigma_v * km_.sigma_v);
  const std::size_t W = std::max<std::size_t>(1, static_cast<std::size_t>(std::lround(opt_.nis_window_s / h)));
  nis_ring_.assign(W, 0.0);
  nis_bound_ = chi_square_quantile(0.999, 3.0 * double(W));
  started_ = true;
  run_from_start(e, n);
  relinearise_if_needed(e);
}

// The filter from its prior at epoch 0 through epoch `last` about the current nominal C0.
void LiveFilter::run_from_start(const std::vector<Epoch>& e, std::size_t last) {
  x_.setZero();
  P_ = kalman_prior(km_);
  std::fill(nis_ring_.begin(), nis_ring_.end(), 0.0);
  nis_pos_ = nis_count_ = 0;
  nis_sum_ = 0;
  q_last_ = e[0].q;
  t_last_ = e[0].t;
  for (std::size_t k = 1; k <= last; ++k) step(e[k - 1], e[k]);
}

// The causal counterpart of the batch's relinearisation: when the attitude error phi about the
// nominal grows so large that its second-order term (|phi|^2 / 2) exceeds a tenth of the heading
// sigma, the nominal takes the current estimate (C0 <- exp(-phi) C0: the same attitude now, with
// phi = 0) and the filter runs again from its prior over the stored epochs. A warm-up fit degrees
// off (tactical and industrial grades) is so corrected as the data come in; a navigation-grade one
// rarely needs it. At most kMaxRelinearisations runs (each costs the epochs so far).
void LiveFilter::relinearise_if_needed(const std::vector<Epoch>& e) {
  const Vec3 phi = x_.segment<3>(0);
  const double a = phi.norm();
  if (relinearisations_ >= kMaxRelinearisations || a < 1e-3 || 0.5 * a * a <= 0.1 * sigma_rad()) return;
  C0_ = Eigen::AngleAxisd(-a, phi / a).toRotationMatrix() * C0_;
  ++relinearisations_;
  run_from_start(e, next_);
}

void LiveFilter::step(const Epoch& prev, const Epoch& cur) {
  const double g = cfg_.gravity_m_s2;
  const Vec3 a_prev = alpha_n0(w_ie_, g, prev.t), a_cur = alpha_n0(w_ie_, g, cur.t);
  const Vec3 u = C0_ * cur.beta - a_cur;
  const double nis = kalman_step(cur, a_cur - a_prev, cur.t - prev.t, C0_, Qc_, R_, u, x_, P_, xp_, Pp_, xf_, Pf_);
  x_ = xf_;
  P_ = Pf_;
  nis_sum_ += nis - nis_ring_[nis_pos_];
  nis_ring_[nis_pos_] = nis;
  nis_pos_ = (nis_pos_ + 1) % nis_ring_.size();
  nis_count_ = std::min(nis_count_ + 1, nis_ring_.size());
  q_last_ = cur.q;
  t_last_ = cur.t;
}

namespace {
// The attitude n_R_b at t of the error phi (n0) about the nominal C0, as the batch forms it.
Mat3 attitude(const Vec3& w_ie, double t, const Vec3& phi, const Mat3& C0, const Eigen::Quaterniond& q) {
  const double a = phi.norm();
  return n_R_n0(w_ie, t) * Eigen::AngleAxisd(-a, a > 0 ? Vec3(phi / a) : Vec3::UnitZ()).toRotationMatrix() * C0 *
         q.toRotationMatrix();
}
}  // namespace

double LiveFilter::heading_rad() const {
  const double h = heading_of(attitude(w_ie_, t_last_, x_.segment<3>(0), C0_, q_last_));
  return h < 0 ? h + 2 * units::pi : h;
}

double LiveFilter::sigma_rad() const {
  const Mat3 C = attitude(w_ie_, t_last_, x_.segment<3>(0), C0_, q_last_);
  const Vec3 P = n_R_n0(w_ie_, t_last_).transpose() * heading_gradient(C);
  return std::sqrt(std::max(0.0, P.dot(P_.block<3, 3>(0, 0) * P)));
}

bool LiveFilter::disturbed() const {
  // Only over a full window: the bound is the chi-square 0.999 quantile of 3 W dof.
  return nis_count_ == nis_ring_.size() && nis_sum_ > nis_bound_;
}

}  // namespace meridian::inline solve::alignment_detail
