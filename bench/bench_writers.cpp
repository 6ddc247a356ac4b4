// Streaming writers: MB/s of text for `simulate --log` (sim/sample_log.hpp through simulate()) and
// `simulate-imu` (sim/imu_sim.hpp, static and on a swaying base), each end to end (simulation,
// noise, std::to_chars formatting, write(2) to a temporary file renamed at the end). Memory does
// not grow with the record: the counter peak_rss_growth_MB is the growth of the process's peak
// RSS (VmHWM) over the run, which stays at the block buffers (a few MB) for 1e6 and 1e7 samples
// alike; docs/performance.md has the CLI's peak RSS from /usr/bin/time -v. Rates are per wall-clock
// second (UseRealTime): the write(2) half runs on a helper thread, so CPU time of the caller alone
// would flatter them; on a shared machine they fall with its load.
#include <benchmark/benchmark.h>

#include <cstdio>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <string>

#include "meridian/core/units.hpp"
#include "meridian/model/scenario.hpp"
#include "meridian/sim/imu_motion.hpp"
#include "meridian/sim/imu_sim.hpp"
#include "meridian/sim/sample_log.hpp"
#include "meridian/sim/simulate.hpp"
#include "meridian/sim/stochastic_noise.hpp"

using namespace meridian;
namespace u = meridian::units;

namespace {

std::string out_path(const char* name) {
  return (std::filesystem::temp_directory_path() / fmt::format("meridian_bench_{}.csv", name)).string();
}

double peak_rss_mb() {
  std::ifstream in("/proc/self/status");
  std::string key;
  while (in >> key) {
    if (key == "VmHWM:") {
      double kb = 0;
      in >> kb;
      return kb / 1024.0;
    }
  }
  return 0.0;
}

void report(benchmark::State& state, double bytes, double samples, double rss0) {
  state.SetBytesProcessed(static_cast<std::int64_t>(bytes) * state.iterations());
  state.counters["MB_per_s"] = benchmark::Counter(bytes / 1e6, benchmark::Counter::kIsIterationInvariantRate);
  state.counters["samples_per_s"] = benchmark::Counter(samples, benchmark::Counter::kIsIterationInvariantRate);
  state.counters["bytes_per_sample"] = bytes / samples;
  state.counters["peak_rss_growth_MB"] = peak_rss_mb() - rss0;
}

}  // namespace

// simulate --log: the embedded four-position scenario (production-class Gauss–Markov drift),
// n samples in all, one noise realisation per run.
static void BM_SampleLogWriter(benchmark::State& state) {
  const long n = state.range(0);
  Scenario sc = default_scenario();
  sc.schedule.sample_rate_hz = 1000;
  sc.schedule.dwell_s.assign(sc.schedule.size(), static_cast<double>(n) / 4 / sc.schedule.sample_rate_hz);
  const std::string path = out_path("sample_log");
  const double rss0 = peak_rss_mb();
  double bytes = 0;
  for (auto _ : state) {
    auto noise = make_gyro_noise(sc.noise, 1);
    SampleLogWriter log(path, sc, 1);
    SimulationOptions opt;
    opt.noise = noise.get();
    opt.sink = &log;
    benchmark::DoNotOptimize(simulate(sc, opt).position_rates_rad_s.data());
    bytes = static_cast<double>(log.bytes());
    log.commit();
  }
  report(state, bytes, static_cast<double>(n), rss0);
  std::filesystem::remove(path);
}
BENCHMARK(BM_SampleLogWriter)->Arg(1000000)->Arg(10000000)->Unit(benchmark::kMillisecond)->Iterations(1)->UseRealTime();

// simulate-imu, static: arg 0 noise-free; 1 ARW and VRW on every axis; 2 the full model per axis
// (ARW, bias instability over 1 s..1e4 s, RRW, quantisation, biases, scale factors, misalignments).
static void BM_ImuLogWriter(benchmark::State& state) {
  const long n = state.range(0);
  ImuSimConfig c;
  c.latitude_rad = 34 * u::deg;
  c.heading_rad = 200 * u::deg;
  c.sample_rate_hz = 1000;
  c.duration_s = static_cast<double>(n) / c.sample_rate_hz;
  if (state.range(1) >= 1) {
    c.arw_rad_sqrt_s = 0.005 * u::deg_per_sqrt_h;
    c.vrw_m_s_sqrt_s = 0.01 / 60;
  }
  if (state.range(1) >= 2)
    for (std::size_t k = 0; k < 3; ++k) {
      c.errors.gyro.noise[k].gauss_markov = bias_instability_terms({0.01 * u::deg_per_h, 1, 1e4, 2});
      c.errors.gyro.noise[k].rrw_rad_s32 = 0.001 * u::deg_per_h_sqrt_h;
      c.errors.gyro.noise[k].quantization_rad = 0.01 * u::arcsec;
      c.errors.gyro.bias[k] = 0.01 * u::deg_per_h;
      c.errors.gyro.scale_factor[k] = 100e-6;
      c.errors.accel.bias[k] = 50 * u::micro_g;
      c.errors.gyro.misalignment_rad = {1e-5, 2e-5, -1e-5, 3e-5, 2e-5, -2e-5};
    }
  const std::string path = out_path("imu");
  const double rss0 = peak_rss_mb();
  for (auto _ : state) simulate_imu_log(c, path);
  const double bytes = static_cast<double>(std::filesystem::file_size(path));
  report(state, bytes, static_cast<double>(n), rss0);
  std::filesystem::remove(path);
}
BENCHMARK(BM_ImuLogWriter)
    ->Args({1000000, 0})
    ->Args({1000000, 1})
    ->Args({1000000, 2})
    ->Args({10000000, 1})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1)
    ->UseRealTime();

// simulate-imu on a swaying base (3 sinusoids, 16 vibration components per axis) with its truth
// file: both files' bytes count.
static void BM_ImuMotionWriter(benchmark::State& state) {
  const long n = state.range(0);
  ImuMotionConfig m;
  ImuSimConfig& c = m.sensor;
  c.latitude_rad = 34 * u::deg;
  c.sample_rate_hz = 100;
  c.duration_s = static_cast<double>(n) / c.sample_rate_hz;
  c.arw_rad_sqrt_s = 0.005 * u::deg_per_sqrt_h;
  c.vrw_m_s_sqrt_s = 0.01 / 60;
  m.sway.amplitude_rad = {0.5 * u::deg, 0.5 * u::deg, 0.2 * u::deg};
  m.sway.period_s = {5, 6, 7};
  m.angular_vibration = {1e-7, 1, 20, 16};
  const std::string path = out_path("imu_motion"), truth = path + ".truth.csv";
  const double rss0 = peak_rss_mb();
  for (auto _ : state) write_imu_motion(m, path, truth);
  const double bytes = static_cast<double>(std::filesystem::file_size(path) + std::filesystem::file_size(truth));
  report(state, bytes, static_cast<double>(n), rss0);
  std::filesystem::remove(path);
  std::filesystem::remove(truth);
}
BENCHMARK(BM_ImuMotionWriter)->Arg(1000000)->Unit(benchmark::kMillisecond)->Iterations(1)->UseRealTime();
BENCHMARK_MAIN();
