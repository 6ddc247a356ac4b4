#pragma once
/// \file imu_sim.hpp
/// IMU simulator for test logs: a static strapdown IMU at a site (the base-motion simulator is
/// imu_motion.hpp).
///
/// Model (docs/solve.md, "Strapdown"): the FRD body at heading, pitch and roll (Z-Y-X Euler angles,
/// n_R_b = Rz(heading) Ry(pitch) Rx(roll)) with constant pitch and roll rates about the record's
/// middle; the gyro senses w_ib_b = b_R_n w_ie_n + w_nb_b (exact Z-Y-X kinematics) and the
/// accelerometers f_b = b_R_n (0, 0, -g) (physical specific force, up), each evaluated at the
/// sample's middle and multiplied by dt. Sensor errors: white gyro noise (ARW), Gauss–Markov gyro
/// drift (exact AR(1) step), constant gyro and accelerometer biases (per written axis), white
/// accelerometer noise (VRW), drawn with meridian::Rng (core/gaussian.hpp): the same seed gives the
/// same bytes on every platform. Body axes as core/frames.hpp frd_R_body.

#include <array>
#include <string>

#include "meridian/core/frames.hpp"
#include "meridian/core/units.hpp"

namespace meridian::inline sim {

/// A static IMU at a site with heading, pitch and roll (Z-Y-X, of the FRD body) and constant
/// pitch/roll rates, with white gyro noise (ARW), Gauss–Markov gyro drift, constant gyro and
/// accelerometer biases (per written axis) and white accelerometer noise (VRW). Writes increments
/// per sample with the header time_s,dtheta_x_rad,dtheta_y_rad,dtheta_z_rad,dv_x_m_s,dv_y_m_s,dv_z_m_s
/// in the declared axes.
struct ImuSimConfig {
  double latitude_rad = 0, longitude_rad = 0, gravity_m_s2 = units::g0, earth_rate_rad_s = units::earth_rate;
  double heading_rad = 0, pitch_rad = 0, roll_rad = 0;  ///< at the middle of the record
  double pitch_rate_rad_s = 0, roll_rate_rad_s = 0;
  std::string axes = "RFU";
  double duration_s = 1800, sample_rate_hz = 100;
  double arw_rad_sqrt_s = 0, gm_sigma_rad_s = 0, gm_tau_s = 0;
  std::array<double, 3> gyro_bias_rad_s{0, 0, 0};  ///< constant, on the written x, y, z axes
  std::array<double, 3> accel_bias_m_s2{0, 0, 0};  ///< constant, on the written x, y, z axes
  double vrw_m_s_sqrt_s = 0;
  unsigned long long seed = 1;
};
/// Writes the CSV atomically.
void simulate_imu_log(const ImuSimConfig& config, const std::string& path);

}  // namespace meridian::inline sim
