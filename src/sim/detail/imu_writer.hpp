#pragma once
// Internal: the block and the CSV row writer shared by the static and the base-motion IMU
// simulators (sim/imu_sim.hpp, sim/imu_motion.hpp).
#include <array>
#include <condition_variable>
#include <cstdint>
#include <exception>
#include <mutex>
#include <span>
#include <string>
#include <thread>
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

/// Runs produce(i0, block) (the truth and the sensor: the random numbers) for the blocks of n
/// samples on a helper thread, one block ahead of consume(i0, block) (the formatting) on the
/// calling thread, so that the two share the cores; blocks are produced in order, so the record is
/// the one a single thread writes. An exception on either side stops both and is rethrown here.
template <class Produce, class Consume>
void pipelined_blocks(std::uint64_t n, Produce&& produce, Consume&& consume) {
  ImuBlock slot[2];
  bool full[2] = {false, false}, stop = false;
  std::mutex mu;
  std::condition_variable cv;
  std::exception_ptr error;
  auto fail = [&](std::exception_ptr e) {
    std::lock_guard lock(mu);
    if (!error) error = e;
    stop = true;
    cv.notify_all();
  };
  std::thread helper([&] {
    try {
      int s = 0;
      for (std::uint64_t i0 = 0; i0 < n; i0 += kImuBlock, s ^= 1) {
        {
          std::unique_lock lock(mu);
          cv.wait(lock, [&] { return !full[s] || stop; });
          if (stop) return;
        }
        slot[s].resize(static_cast<std::size_t>(std::min<std::uint64_t>(kImuBlock, n - i0)));
        produce(i0, slot[s]);
        std::lock_guard lock(mu);
        full[s] = true;
        cv.notify_all();
      }
    } catch (...) {
      fail(std::current_exception());
    }
  });
  try {
    int s = 0;
    for (std::uint64_t i0 = 0; i0 < n; i0 += kImuBlock, s ^= 1) {
      {
        std::unique_lock lock(mu);
        cv.wait(lock, [&] { return full[s] || stop; });
        if (stop) break;
      }
      consume(i0, static_cast<const ImuBlock&>(slot[s]));
      std::lock_guard lock(mu);
      full[s] = false;
      cv.notify_all();
    }
  } catch (...) {
    fail(std::current_exception());
  }
  helper.join();
  if (error) std::rethrow_exception(error);
}

}  // namespace meridian::inline sim::detail
