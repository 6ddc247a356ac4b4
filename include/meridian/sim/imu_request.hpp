#pragma once
/// \file imu_request.hpp
/// One call from what a user asks of a strapdown IMU record to the written record: what `meridian
/// simulate-imu` (and any other front end) asks for, in the units people write, turned into SI
/// here and simulated by the static (imu_sim.hpp) or the base-motion simulator (imu_motion.hpp).
///
/// The sensor errors are the IMU noise file's (model/imu_errors.hpp), then an IMU grade's figures
/// (model/imu_grade.hpp: ARW, gyro bias instability, VRW, accelerometer bias instability) where no
/// field gives them, then every field given replaces that error of every axis. A per-axis field is
/// empty (not given), one value (all three written axes) or three (x, y, z). Conversions (core/
/// units.hpp): deg/sqrt(h), deg/h, deg/h/sqrt(h), arcsec, ppm, micro-g; a velocity random walk in
/// m/s/sqrt(h) is 1/60 m/s/sqrt(s), an acceleration random walk in micro-g/sqrt(h) is
/// 1e-6 g0 / 60 m/s^2/sqrt(s). A Gauss–Markov drift of standard deviation sigma and correlation
/// time tau has the driving PSD 2 sigma^2 / tau (sigma^2 = N tau / 2). A bias instability B is a
/// sum of Gauss–Markov terms over its band of correlation times (model/noise_model.hpp
/// bias_instability_terms, two per decade), default 1/sample rate to the duration. Gravity is normal
/// gravity at the latitude and height (model/earth.hpp). Any motion field (sway, vibration, bumps,
/// lever arm, seismic) selects the base-motion simulator, which also writes the true attitude.
///
/// Errors: meridian::Error; a message about a field names the field (Error::about), so that a front
/// end can name its own spelling of it. No site latitude, or no sensor noise without no_noise (or
/// noise with it), is an error: the request states every assumption.

#include <optional>
#include <string>
#include <vector>

#include "meridian/model/imu_errors.hpp"
#include "meridian/sim/imu_motion.hpp"
#include "meridian/sim/progress.hpp"

namespace meridian::inline sim {

struct SimulateImuRequest {
  std::string output;                  ///< the CSV to write (atomically)
  std::string truth;                   ///< base motion: the true attitude CSV; "" = output + ".truth.csv"
  std::optional<double> latitude_deg;  ///< required
  double longitude_deg = 0, height_m = 0;
  double heading_deg = 0, pitch_deg = 0, roll_deg = 0;  ///< Z-Y-X of the FRD body
  double pitch_rate_arcsec_per_h = 0, roll_rate_arcsec_per_h = 0;
  std::string axes = "RFU";  ///< body axes of the written x, y, z (core/frames.hpp)
  double duration_s = 1800, sample_rate_hz = 100;
  unsigned long long seed = 1;

  std::string noise_file;  ///< IMU noise file (TOML, model/imu_errors.hpp); "" = none
  std::string imu_grade;   ///< navigation, tactical, industrial, consumer; "" = none
  bool no_noise = false;   ///< a record without random noise, stated

  // Gyros: empty, V or {X, Y, Z}.
  std::vector<double> arw_dpsh, bias_instability_dph, rrw_dph_per_sqrt_h, gm_sigma_dph, gm_tau_s, angle_quantum_arcsec,
      bias_dph, scale_factor_error_ppm;
  std::vector<double> bias_instability_tau_s;  ///< {MIN, MAX} band of correlation times (s)
  std::vector<double> misalignment_arcsec;     ///< m_xy, m_xz, m_yx, m_yz, m_zx, m_zy
  // Accelerometers: the same forms.
  std::vector<double> vrw_m_s_sqrt_h, accel_bias_instability_ug, accel_random_walk_ug_per_sqrt_h, velocity_quantum_m_s,
      accel_bias_ug, accel_scale_factor_error_ppm;
  std::vector<double> accel_bias_instability_tau_s;  ///< {MIN, MAX} (s)
  std::vector<double> accel_misalignment_arcsec;     ///< six values

  // Base motion (imu_motion.hpp); any of these selects it.
  std::vector<double> sway_amplitude_deg, sway_period_s;  ///< roll, pitch, yaw
  double vibration_rate_psd_rad2_s2_hz = 0;               ///< each Euler-angle rate
  double vibration_accel_psd_g2_hz = 0;                   ///< each NED acceleration
  std::vector<double> vibration_band_hz;                  ///< {low, high}; default {1, 20}
  std::vector<double> bump_at_s;                          ///< onsets
  std::vector<double> bump_tilt_deg;                      ///< roll, pitch, yaw step of every bump
  double bump_relax_s = 2;
  std::vector<double> lever_arm_m;   ///< on the written x, y, z
  bool seismic = false;              ///< Peterson's NLNM on each axis
  double seismic_db_above_nlnm = 0;  ///< non-zero implies seismic

  SampleProgress progress;  ///< called as samples are written
};

/// The sensor errors of a request (SI, per written axis): file, grade, fields (file comment).
ImuErrorModel imu_request_errors(const SimulateImuRequest& request);

/// The simulator's configuration of a request: errors, site, gravity, attitude, record and the
/// base motion; `motion` says whether any base motion was asked for.
struct ImuSimulation {
  ImuMotionConfig config;  ///< config.sensor is the static simulator's
  bool motion = false;
  std::string truth_path;  ///< motion only
};
ImuSimulation prepare_imu_simulation(const SimulateImuRequest& request);

/// Prepares and writes the record (and, with base motion, the true attitude beside it).
void simulate_imu(const SimulateImuRequest& request);

}  // namespace meridian::inline sim
