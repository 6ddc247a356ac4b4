// Alignment throughput (solve/alignment.hpp): IMU epochs per second of the inertial-frame fit and of
// the Kalman filter + RTS smoother (which includes the streaming pre-integration and the inertial
// fit it starts from), on one core, from a record in memory: 10 min at 100 Hz of a navigation-grade
// IMU on a base swaying 1 deg at 5 s on all axes with random vibration (the alignment's reference scenario), and a
// 1-h record for the scaling. Targets (docs/alignment.md): inertial >= 2e6 epochs/s, kalman >= 2e5.
#include <benchmark/benchmark.h>

#include <map>

#include "meridian/model/earth.hpp"
#include "meridian/sim/imu_motion.hpp"
#include "meridian/solve/alignment.hpp"
#include "meridian/core/units.hpp"

using namespace meridian;
namespace u = meridian::units;

namespace {
const ImuRecord& record(double duration_s) {
  static std::map<double, ImuRecord> cache;
  auto it = cache.find(duration_s);
  if (it != cache.end()) return it->second;
  ImuMotionConfig c;
  c.sensor.latitude_rad = 34 * u::deg;
  c.sensor.gravity_m_s2 = normal_gravity(c.sensor.latitude_rad, 0);
  c.sensor.heading_rad = 1.0;
  c.sensor.duration_s = duration_s;
  c.sensor.sample_rate_hz = 100;
  c.sensor.arw_rad_sqrt_s = 0.002 * u::deg_per_sqrt_h;
  c.sensor.vrw_m_s_sqrt_s = 0.01 / 60;
  c.sensor.gyro_bias_rad_s = {0.004 * u::deg_per_h, -0.003 * u::deg_per_h, 0.002 * u::deg_per_h};
  c.sensor.accel_bias_m_s2 = {2e-4, -1e-4, 3e-4};
  c.sway.amplitude_rad = {1 * u::deg, 1 * u::deg, 1 * u::deg};
  c.sway.period_s = {5, 5, 5};
  c.angular_vibration = {1e-7, 2, 20, 16};
  c.linear_vibration = {1e-5, 2, 20, 16};
  return cache.emplace(duration_s, simulate_imu_motion(c)).first->second;
}
StrapdownConfig config() {
  StrapdownConfig c;
  c.latitude_rad = 34 * u::deg;
  c.gravity_m_s2 = normal_gravity(c.latitude_rad, 0);
  c.gyro_noise_model = white_gauss_markov_rrw_model(0.002 * u::deg_per_sqrt_h, 0, 0, 0);
  c.vrw_m_s_sqrt_s = 0.01 / 60;
  c.gyro_bias_sigma_rad_s = 0.005 * u::deg_per_h;
  c.accel_bias_sigma_m_s2 = 30e-6 * u::g0;
  return c;
}
void run(benchmark::State& state, AlignmentMethod m, bool noise_model = true) {
  const ImuRecord& rec = record(static_cast<double>(state.range(0)));
  AlignmentOptions o;
  o.method = m;
  StrapdownConfig c = config();
  if (!noise_model) {  // the default command: every noise level from the record
    c.gyro_noise_model.reset();
    c.vrw_m_s_sqrt_s = 0;
    c.gyro_bias_sigma_rad_s = 0;
    c.accel_bias_sigma_m_s2 = 0;
  }
  for (auto _ : state) {
    const AlignmentSolution s = align_record(rec, c, o);
    benchmark::DoNotOptimize(s.azimuth.azimuth_rad);
  }
  const double n = static_cast<double>(rec.increments.size());
  state.SetItemsProcessed(static_cast<long>(state.iterations() * n));
  state.counters["epochs_per_s"] = benchmark::Counter(n, benchmark::Counter::kIsIterationInvariantRate);
}
}  // namespace

static void BM_InertialAlignment(benchmark::State& state) { run(state, AlignmentMethod::inertial); }
BENCHMARK(BM_InertialAlignment)->Arg(600)->Arg(3600)->Unit(benchmark::kMillisecond);

static void BM_KalmanFilterSmoother(benchmark::State& state) { run(state, AlignmentMethod::kalman); }
BENCHMARK(BM_KalmanFilterSmoother)->Arg(600)->Arg(3600)->Unit(benchmark::kMillisecond);

// The default method on the same record: the still-base test, the static solver fed alongside, the
// sub-window fits and the filter (the record sways, so auto runs the filter). Target: <= 1.5x kalman.
static void BM_AutoAlignment(benchmark::State& state) { run(state, AlignmentMethod::automatic); }
BENCHMARK(BM_AutoAlignment)->Arg(600)->Arg(3600)->Unit(benchmark::kMillisecond);
// The default command with no noise model, against kalman with no noise model: both measure the
// noise on the record (second differences, the periodogram floor, the sub-window fits) and match
// R to the innovations; auto adds the still-base tests and the static solver. Target: <= 1.5x.
static void BM_AutoAlignmentNoNoiseModel(benchmark::State& state) { run(state, AlignmentMethod::automatic, false); }
BENCHMARK(BM_AutoAlignmentNoNoiseModel)->Arg(600)->Arg(3600)->Unit(benchmark::kMillisecond);
static void BM_KalmanNoNoiseModel(benchmark::State& state) { run(state, AlignmentMethod::kalman, false); }
BENCHMARK(BM_KalmanNoNoiseModel)->Arg(600)->Arg(3600)->Unit(benchmark::kMillisecond);

static void BM_SimulateImuMotion(benchmark::State& state) {
  ImuMotionConfig c;
  c.sensor.duration_s = 60;
  c.sensor.arw_rad_sqrt_s = 1e-6;
  c.sway.amplitude_rad = {0.01, 0.01, 0.01};
  c.sway.period_s = {5, 6, 7};
  c.angular_vibration = {1e-7, 2, 20, 16};
  c.linear_vibration = {1e-5, 2, 20, 16};
  for (auto _ : state) benchmark::DoNotOptimize(simulate_imu_motion(c).increments.data());
  state.counters["samples_per_s"] = benchmark::Counter(6000, benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_SimulateImuMotion)->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
