#pragma once
/// \file progress.hpp
/// The progress seam of the long simulations (sim/simulate.hpp with a sink, sim/imu_sim.hpp,
/// sim/imu_motion.hpp): the library never prints; a caller that wants a display passes this.
#include <cstdint>
#include <functional>

namespace meridian::inline sim {

/// Called after each block with the samples done and the total.
using SampleProgress = std::function<void(std::uint64_t done, std::uint64_t total)>;

}  // namespace meridian::inline sim
