// The IMU sensor stage (sim/imu_sensor.hpp).
#include "meridian/sim/imu_sensor.hpp"

#include "meridian/core/gaussian.hpp"
#include "meridian/sim/stochastic_noise.hpp"

namespace meridian::inline sim {

namespace {
void make_noise(const SensorTriadErrors& e, std::uint64_t seed, std::uint64_t stream0,
                std::array<std::unique_ptr<GyroNoise>, 3>& noise, std::array<double, 3>& bias_after, double dt) {
  for (int k = 0; k < 3; ++k) {
    const NoiseModel& n = e.noise[static_cast<std::size_t>(k)];
    if (!n.empty()) {
      noise[k] = make_gyro_noise(n, derive_seed(seed, stream0 + static_cast<std::uint64_t>(k)));
      noise[k]->begin_sequence(1);  // one record = one position: the turn-on bias is one constant
    }
    // A quantised axis takes the bias in its rate (before the quantiser); any other as b dt.
    bias_after[k] = n.quantization_rad > 0 ? 0.0 : e.bias[k] * dt;
  }
}
}  // namespace

ImuSensor::ImuSensor(const ImuErrorModel& model, double dt_s, std::uint64_t seed) : model_(model), dt_(dt_s) {
  make_noise(model_.gyro, seed, 1, gyro_noise_, gyro_bias_after_, dt_);
  make_noise(model_.accel, seed, 4, accel_noise_, accel_bias_after_, dt_);
}

ImuSensor::~ImuSensor() = default;

void ImuSensor::apply(const SensorTriadErrors& e, std::array<std::unique_ptr<GyroNoise>, 3>& noise,
                      std::array<std::span<double>, 3> v, std::uint64_t first) {
  const std::size_t n = v[0].size();
  if (!e.unit_matrix()) {
    const Mat3 M = e.matrix();
    for (std::size_t i = 0; i < n; ++i) {
      const Vec3 x(v[0][i], v[1][i], v[2][i]);
      const Vec3 y = M * x;
      for (int k = 0; k < 3; ++k) v[k][i] = y(k);
    }
  }
  bool any_noise = false;
  for (int k = 0; k < 3; ++k) any_noise = any_noise || noise[k] != nullptr;
  if (any_noise) t_mid_.resize(n);
  if (any_noise)
    for (std::size_t i = 0; i < n; ++i) t_mid_[i] = (static_cast<double>(first + i) + 0.5) * dt_;
  for (int k = 0; k < 3; ++k) {
    if (e.noise[static_cast<std::size_t>(k)].quantization_rad > 0 && e.bias[k] != 0.0)
      for (double& x : v[k]) x += e.bias[k];
    if (noise[k]) noise[k]->add(0, std::span<const double>(t_mid_.data(), n), dt_, v[k]);
  }
}

void ImuSensor::measure(std::uint64_t first, std::array<std::span<double>, 3> w, std::array<std::span<double>, 3> f) {
  apply(model_.gyro, gyro_noise_, w, first);
  apply(model_.accel, accel_noise_, f, first);
}

}  // namespace meridian::inline sim
