// Static IMU log simulator (sim/imu_sim.hpp; docs/solve.md "Strapdown").
#include "meridian/sim/imu_sim.hpp"

#include <cmath>
#include <fmt/format.h>

#include "meridian/core/error.hpp"
#include "meridian/core/gaussian.hpp"
#include "meridian/io/atomic_file.hpp"
#include "meridian/model/earth.hpp"

namespace meridian::inline sim {

void simulate_imu_log(const ImuSimConfig& c, const std::string& path) {
  if (!(c.sample_rate_hz > 0) || !(c.duration_s > 0))
    throw Error("IMU simulation: duration and sample rate must be > 0");
  const Mat3 T_fb = frd_R_body(c.axes);
  const Mat3 body_R_frd = T_fb.transpose();
  EarthRotation earth{c.earth_rate_rad_s, 0, 0};
  const Vec3 w_ie_n = meridian::w_ie_n(c.latitude_rad, c.longitude_rad, earth);
  const Vec3 f_n(0, 0, -c.gravity_m_s2);
  const double dt = 1.0 / c.sample_rate_hz;
  const long n = std::lround(c.duration_s * c.sample_rate_hz);
  // The project's generator (core/gaussian.hpp): the same seed gives the same record on every
  // platform and standard library.
  Rng rng(c.seed);
  auto normal = [](Rng& r) { return r.normal(); };
  double gm = c.gm_sigma_rad_s > 0 ? c.gm_sigma_rad_s * normal(rng) : 0.0;  // stationary start
  std::array<double, 3> gm3{gm, c.gm_sigma_rad_s > 0 ? c.gm_sigma_rad_s * normal(rng) : 0.0,
                            c.gm_sigma_rad_s > 0 ? c.gm_sigma_rad_s * normal(rng) : 0.0};
  const double phi = c.gm_tau_s > 0 ? std::exp(-dt / c.gm_tau_s) : 0.0;
  const double gm_step = c.gm_sigma_rad_s * std::sqrt(std::max(0.0, 1 - phi * phi));
  AtomicFile file(path);
  auto& out = file.stream();
  out << "time_s,dtheta_x_rad,dtheta_y_rad,dtheta_z_rad,dv_x_m_s,dv_y_m_s,dv_z_m_s\n";
  const double t_mid_rec = 0.5 * c.duration_s;
  std::string line;
  for (long i = 0; i < n; ++i) {
    const double t_end = (i + 1) * dt, t_mid = (i + 0.5) * dt;
    const double pitch = c.pitch_rad + c.pitch_rate_rad_s * (t_mid - t_mid_rec);
    const double roll = c.roll_rad + c.roll_rate_rad_s * (t_mid - t_mid_rec);
    const Mat3 n_R_b = Rz(c.heading_rad) * Ry(pitch) * Rx(roll);  // FRD body to NED
    const Mat3 b_R_n = n_R_b.transpose();
    // Z-Y-X Euler kinematics (heading constant): w_nb_b = (roll', pitch' cos roll, -pitch' sin roll).
    const Vec3 w_nb_b(c.roll_rate_rad_s, c.pitch_rate_rad_s * std::cos(roll), -c.pitch_rate_rad_s * std::sin(roll));
    Vec3 w = b_R_n * w_ie_n + w_nb_b;
    const Vec3 f = b_R_n * f_n;
    Vec3 dth = w * dt, dv = f * dt;
    for (int k = 0; k < 3; ++k) {
      if (c.arw_rad_sqrt_s > 0) dth(k) += c.arw_rad_sqrt_s * std::sqrt(dt) * normal(rng);
      if (c.gm_sigma_rad_s > 0) {
        dth(k) += gm3[k] * dt;
        gm3[k] = phi * gm3[k] + gm_step * normal(rng);
      }
      if (c.vrw_m_s_sqrt_s > 0) dv(k) += c.vrw_m_s_sqrt_s * std::sqrt(dt) * normal(rng);
    }
    Vec3 db = body_R_frd * dth, vb = body_R_frd * dv;
    for (int k = 0; k < 3; ++k) {  // constant biases, on the written axes
      db(k) += c.gyro_bias_rad_s[k] * dt;
      vb(k) += c.accel_bias_m_s2[k] * dt;
    }
    line = fmt::format("{:.6f},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g}\n", t_end, db(0), db(1), db(2), vb(0),
                       vb(1), vb(2));
    out << line;
  }
  file.commit();
}

}  // namespace meridian::inline sim
