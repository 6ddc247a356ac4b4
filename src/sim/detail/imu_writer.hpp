#pragma once
// Internal: the block and the CSV row writer shared by the static and the base-motion IMU
// simulators (sim/imu_sim.hpp, sim/imu_motion.hpp).
#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "meridian/io/atomic_file.hpp"
#include "meridian/io/number_text.hpp"
#include "meridian/sim/imu_sensor.hpp"
#include "meridian/sim/imu_sim.hpp"

namespace meridian::inline sim::detail {

/// Samples per block: a multiple of the noise generator's 512, so that blocks do not change the
/// realisation (sim/imu_sensor.hpp); 4096 x 6 doubles = 192 KiB.
inline constexpr std::uint64_t kImuBlock = 4096;

/// Mean rates w[k][i] (rad/s) and specific forces f[k][i] (m/s^2) of a block, written axes.
struct ImuBlock {
  std::array<std::span<double>, 3> w, f;
  std::array<std::vector<double>, 3> w_store, f_store;
  void resize(std::size_t n);
};

/// Streams the truth header, the column header and the rows (time at each interval's end,
/// increments = measured mean x dt + the bias increment the sensor left out).
class ImuRowWriter {
 public:
  ImuRowWriter(const ImuSimConfig& config, const std::string& path, const std::string& header);
  void write(std::uint64_t first, const ImuBlock& block, const ImuSensor& sensor);
  void commit() { file_.commit(); }

 private:
  AtomicFileStream file_;
  ShortestColumn column_[6];  // an axis without noise repeats its increment at rest
  double dt_;
  int decimals_;
};

}  // namespace meridian::inline sim::detail
