#pragma once
// Internal: the concrete GyroNoise behind make_gyro_noise(), reseedable for the Monte Carlo.
#include <cstdint>
#include <vector>

#include "meridian/gaussian.hpp"
#include "meridian/noise_model.hpp"

namespace meridian::detail {

/// Exact one-step coefficients of a first-order Gauss-Markov state x over an interval dt:
///   x_end = phi x0 + a z1,   mean = cm x0 + b z1 + c z2   (z1, z2 independent N(0, 1)),
/// from the exact joint Gaussian of (x_end, interval mean) given x0 (docs/noise.md, "Exact
/// discretisation"). For dt -> 0 it tends to the random-walk pair (sqrt(N dt), sqrt(N dt)/2,
/// sqrt(N dt / 12)).
struct GmStep {
  double phi = 1, a = 0, cm = 1, b = 0, c = 0;
};
GmStep gm_step(const GaussMarkovTerm& g, double dt_s);

/// Over one chunk of m samples: o[i] += cm x_i + b z_i (+ w zw[i] if zw is given) and
/// x_{i+1} = phi x_i + a z_i, from x_0 = x; returns x_m. Blocked so that the recursion's latency
/// overlaps (see gyro_noise.cpp); equal to the serial recursion up to rounding.
double ar1_accumulate(double* o, const double* z, std::size_t m, double x, double phi, double cm, double a, double b,
                      const double* zw = nullptr, double w = 0.0);

class StochasticGyroNoise final : public GyroNoise {
 public:
  StochasticGyroNoise(const NoiseModel& model, std::uint64_t seed);
  void reseed(std::uint64_t seed) { rng_.reseed(seed); }
  void begin_sequence(std::size_t n_positions) override;
  void add(std::size_t k, std::span<const double> t_mid_s, double dt_s, std::span<double> out) override;
  Rng& rng() { return rng_; }

 private:
  void propagate_gap(double gap_s);
  void refresh_steps(double dt_s);

  NoiseModel model_;
  Rng rng_;
  std::vector<double> gm_x_;       // Gauss-Markov states
  std::vector<GmStep> gm_step_;    // per term, for step_dt_
  double step_dt_ = -1.0;
  double rrw_rate_ = 0.0;          // rate random walk state, rad/s
  double quant_residual_ = 0.0;    // accumulated angle minus its quantised value, in [0, q)
  std::vector<double> turn_on_;    // per position, rad/s
  double scale_ = 0.0;             // scale-factor error of this sequence
  std::vector<double> z_;          // variates of one chunk
  double t_end_ = 0.0;             // end of the last generated interval, s
  bool started_ = false;
};

}  // namespace meridian::detail
