#pragma once
/// \file imu_sensor.hpp
/// The sensor stage of the IMU simulators: an ImuErrorModel (model/imu_errors.hpp) applied to the
/// true mean rates and specific forces of consecutive samples, block by block, in place:
///     measured = b + M true + n(t)     (Groves 2013 Sec. 4.4.6),
/// n drawn per axis by the one noise generator (StochasticGyroNoise, sim/stochastic_noise.hpp),
/// exact in distribution for interval means; six independent streams from the seed
/// (derive_seed(seed, 1..3) gyro x, y, z; derive_seed(seed, 4..6) accelerometer x, y, z). The bias
/// enters before quantisation (the quantiser sees the whole output). Blocks of any length give the
/// same samples as one block when every block but the last is a multiple of 512 samples.

#include <array>
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "meridian/model/imu_errors.hpp"
#include "meridian/model/noise.hpp"

namespace meridian::inline sim {

class ImuSensor {
 public:
  /// dt_s: sample interval (s); the first sample covers [0, dt].
  ImuSensor(const ImuErrorModel& model, double dt_s, std::uint64_t seed);
  ~ImuSensor();
  ImuSensor(const ImuSensor&) = delete;
  ImuSensor& operator=(const ImuSensor&) = delete;
  /// Samples first .. first + n - 1 (in order, continuing the previous block): w[k][i] true mean
  /// rate about written axis k (rad/s), f[k][i] true mean specific force (m/s^2), replaced by the
  /// measured ones.
  void measure(std::uint64_t first, std::array<std::span<double>, 3> w, std::array<std::span<double>, 3> f);
  /// Increment of the constant bias over one sample that measure() leaves out because the axis is
  /// not quantised: add gyro_bias_increment(k) to w[k][i] dt (rad) and accel_bias_increment(k) to
  /// f[k][i] dt (m/s). Kept apart so that a bias-only record is w dt + b dt, as before.
  double gyro_bias_increment(int k) const { return gyro_bias_after_[k]; }
  double accel_bias_increment(int k) const { return accel_bias_after_[k]; }

 private:
  void apply(const SensorTriadErrors& e, std::array<std::unique_ptr<GyroNoise>, 3>& noise,
             std::array<std::span<double>, 3> v, std::uint64_t first);
  ImuErrorModel model_;
  double dt_;
  std::array<std::unique_ptr<GyroNoise>, 3> gyro_noise_, accel_noise_;
  std::array<double, 3> gyro_bias_after_{0, 0, 0}, accel_bias_after_{0, 0, 0};
  std::vector<double> t_mid_;
};

}  // namespace meridian::inline sim
