#pragma once
/// \file simulate.hpp
/// Exact simulation of a multi-position gyrocompass sequence (no small-angle shortcuts).
///
/// At each mid-interval sample time t the platform attitude is p_R_n(t) = R1 R2 R3 of the angles
/// attitude_mid + rate (t - T/2); the gyro case's inertial rate is w_ip_p = p_R_n w_ie_n + w_np_p
/// (Rhoades Eq. 4, exact Euler kinematics for w_np_p, no transport rate: the site is fixed on the
/// Earth); the specific force is f_p = p_R_n (0, 0, -g). Eq. (1) gives the output, the noise seam
/// adds sigma, and each position's indicated rate is the mean of its samples (compensated sum).
///
/// With a platform disturbance ([platform.disturbance], model/disturbance.hpp) the angles are
/// attitude_mid + rate (t - T/2) + d(t) and their rates rate + d'(t) (disturbance_motion.hpp), in
/// the same exact Eq. (4): the disturbance rotates the platform and its own angular rate enters
/// w_np_p. Each sample is then the exact mean of Eq. (1) over its interval [t - dt/2, t + dt/2]
/// (5-point Gauss–Legendre on pieces cut by DisturbanceMotion::breakpoints, ~1e-12 relative), as
/// a rate-integrating gyro reports; so a dwell's mean holds the tilt change over the dwell,
/// ira . (d(t_end) - d(t_start)) / T to first order. The samples also carry the true tilt
/// (eps_N, eps_E with the disturbance) at their stamps, for a simulated tiltmeter.

#include <span>
#include <vector>

#include "meridian/model/noise.hpp"
#include "meridian/model/scenario.hpp"
#include "meridian/sim/progress.hpp"

namespace meridian::inline sim {

/// Consecutive samples of one dwell (a block of at most 65536), as simulate() produces them.
struct SampleBlock {
  std::size_t position = 0;                  ///< 0-based position index
  std::span<const double> t_s;               ///< mid-interval time from the start of the sequence, s
  std::span<const double> rate_rad_s;        ///< gyro output, rad/s (with noise)
  std::span<const double> truth_rate_rad_s;  ///< deterministic part of Eq. (1), rad/s
  std::span<const double> input_rate_rad_s;  ///< IRA component of the case's inertial rate, rad/s
  /// With [platform.disturbance] only (else empty): true tilt about North and East at t_s, rad.
  std::span<const double> tilt_north_rad, tilt_east_rad;
};

/// Receives every sample block in time order (a streaming sample log, sim/sample_log.hpp), so that
/// a long sequence needs no memory proportional to its length.
class SampleSink {
 public:
  virtual ~SampleSink() = default;
  virtual void write(const SampleBlock& block) = 0;
};

struct SimulationOptions {
  bool keep_samples = false;     ///< also return every sample
  GyroNoise* noise = nullptr;    ///< random term; nullptr = none
  SampleSink* sink = nullptr;    ///< also hand every block here
  SampleProgress progress = {};  ///< called after each block with the samples done and the total
};

/// The sample stream of one simulated sequence (only dwell samples; slews are not sampled).
struct SampleStream {
  std::vector<double> t_s;               ///< mid-interval time from the start of the sequence, s
  std::vector<int> position;             ///< 1-based position index
  std::vector<double> rate_rad_s;        ///< gyro output, rad/s (with noise)
  std::vector<double> truth_rate_rad_s;  ///< deterministic part of Eq. (1), rad/s
  std::vector<double> input_rate_rad_s;  ///< IRA component of the case's inertial rate, rad/s
  /// With [platform.disturbance] only (else empty): the true tilt about North and East (the 3-2-1
  /// angles eps_N, eps_E, disturbance included) at t_s, rad.
  std::vector<double> tilt_north_rad, tilt_east_rad;
};

struct SimulationResult {
  std::vector<double> position_rates_rad_s;        ///< indicated rate of each position (sample mean)
  std::vector<double> position_truth_rates_rad_s;  ///< the same without the random term
  double midpoint_s = 0.0;                         ///< epoch of the estimate (T/2)
  SampleStream samples;                            ///< filled when keep_samples
};

/// Deterministic gyro output (Eq. 1 without sigma) in position k at the instant t (with the
/// disturbance, if any).
double deterministic_rate(const Scenario& sc, std::size_t k, double t_s);

SimulationResult simulate(const Scenario& sc, const SimulationOptions& options = {});

}  // namespace meridian::inline sim
