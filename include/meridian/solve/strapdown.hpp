#pragma once
/// \file strapdown.hpp
/// Static strapdown gyrocompassing of a 3-axis IMU record, streamed.
///
/// Body axes: the log's x, y, z are declared by StrapdownConfig::axes (three letters from R L F B U D, or NED/ENU
/// meaning FRD/RFU); internally everything is turned into FRD (x forward, y right, z down). The
/// azimuth reported is that of the forward axis, clockwise from North.
///
/// Model (docs/solve.md, "Strapdown"): at rest f_b = b_R_n (0, 0, -g) and w_ib_b = b_R_n w_ie_n.
///  - Level from the mean specific force: pitch = atan2(f_x, hypot(f_y, f_z)), roll = atan2(-f_y, -f_z)
///    (Z-Y-X Euler angles), L_R_b = Ry(pitch) Rx(roll) takes b to the heading-rotated level frame L.
///  - In L the mean gyro rate is (Omega cos L cos psi, -Omega cos L sin psi, -Omega sin L), so
///    psi = atan2(-w_Ly, w_Lx) exactly, and the implied latitude atan2(-w_Lz, hypot(w_Lx, w_Ly)) checks
///    the record against the site latitude.
///  - Optional tilt-rate compensation: a rotation rate w of the body about the level axes makes the
///    leveled specific force drift, df_L/dt = f_L x w = (g w_y, -g w_x, 0); the least-squares slope of
///    f over the window gives w_x, w_y, which are removed from w_L before the heading (the report's
///    East tilt rate, e1 = -sec L deps_E/dt / W_z, is this term).
/// Uncertainty: 1 sigma from the residuals (scatter of window-wise heading perturbations, linear),
/// and with a noise model from it: sigma_psi^2 = var_gyro_mean / (Omega cos L)^2 + tan^2 L var_tilt
/// (+ 12 VRW^2 / (g^2 T^3) / (Omega cos L)^2 with tilt-rate compensation). A constant gyro bias b is
/// not separable in a static record; it errs the azimuth by b / (Omega cos L) (stated in warnings).
/// var_gyro_mean is interval_mean_covariance (noise_model.hpp) of the gyro model over the record.
/// Valid for |L| < kMaxLatitudeDeg = 89.9 deg (model/earth.hpp) and |pitch| < 80 deg. Accuracy:
/// the heading is exact for the mean rates (no small-angle step); the linear sigma holds while
/// the noise of the mean rate is small against Omega cos L (a warning says when the implied
/// latitude disagrees). Tests: coverage of the stated sigma at headings 0..359.9 deg, latitudes
/// -60..75 deg, and the constant-bias sensitivities to 1 % (tests/test_solve.cpp).

#include <optional>
#include <string>

#include "meridian/model/noise_model.hpp"
#include "meridian/core/frames.hpp"
#include "meridian/io/log.hpp"
#include "meridian/solve/solve.hpp"

namespace meridian::inline solve {

/// The body-axes declaration parser is a frame convention (core/frames.hpp); the name stays
/// visible here for solve's users.
using core::frd_R_body;

struct StrapdownConfig {
  double latitude_rad = 0.0;
  double earth_rate_rad_s = units::earth_rate;
  double gravity_m_s2 = units::g0;
  std::string axes = "RFU";
  bool compensate_tilt_rate = false;
  /// Gyro noise model (noise_model.hpp), the same on each axis; empty or unset = none.
  std::optional<NoiseModel> gyro_noise_model;
  double vrw_m_s_sqrt_s = 0.0;  ///< accelerometer white noise, m/s/sqrt(s)
  /// Constant biases over the record, 1 sigma per axis (turn-on repeatability). A static record
  /// cannot separate them from the Earth rate and the level, so they enter the azimuth sigma as a
  /// systematic part: (sigma_bg / (Omega cos L))^2 + (tan L sigma_ba / g)^2.
  double gyro_bias_sigma_rad_s = 0.0;
  double accel_bias_sigma_m_s2 = 0.0;
  bool detect_disturbance = true;
  double window_s = 10.0;
  double threshold_sigma = 5.0;
  bool exclude_disturbed = false;
};

/// Streaming strapdown solver: feed samples (rad/s, m/s^2, time in s) in time order, then
/// finish(); throws meridian::Error when the window holds no (undisturbed) samples.
class StrapdownSolver {
 public:
  StrapdownSolver(StrapdownConfig config, std::string source);
  ~StrapdownSolver();
  /// A copy of the accumulated state (online.hpp: the live estimate is finish() on a copy; the
  /// window store is bounded at 4096 windows, so the copy is too).
  StrapdownSolver(const StrapdownSolver& other);
  void add(const LogSample& s);
  /// Does not change the solver: it may be called again as samples arrive (a live estimate).
  AzimuthSolution finish(long rows_read, long last_line) const;
  struct Impl;  ///< opaque: the accumulated state (src/solve/strapdown.cpp)

 private:
  std::unique_ptr<Impl> impl_;
};

/// The static level and heading of mean rates w and specific force f (FRD): pitch, roll (Z-Y-X),
/// L_R_b = Ry(pitch) Rx(roll) and psi = atan2(-w_Ly, w_Lx), w_L = L_R_b w (no tilt-rate term).
struct StaticAttitude {
  double pitch_rad = 0, roll_rad = 0, heading_rad = 0;
  Mat3 L_R_b = Mat3::Identity();
};
StaticAttitude static_attitude(const Vec3& mean_rate_frd_rad_s, const Vec3& mean_force_frd_m_s2);

/// Reads the whole log (three gyro and three accelerometer channels) through the solver.
AzimuthSolution solve_strapdown(LogReader& reader, const StrapdownConfig& config);

}  // namespace meridian::inline solve
