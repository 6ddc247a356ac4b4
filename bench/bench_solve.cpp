// Streaming solve throughput: a generated four-position log (t_s,position,rate_rad_s, 17 digits)
// read through LogReader into the single-axis solver; and a strapdown record (7 columns).
// Memory is constant in the log length (a 1 MiB read buffer, per-dwell windows capped at 4096):
// see docs/performance.md for the peak RSS of the CLI on 10^6 and 10^7 lines.
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fmt/format.h>
#include <random>

#include "meridian/solve/solve.hpp"
#include "meridian/sim/imu_sim.hpp"
#include "meridian/solve/strapdown.hpp"

using namespace meridian;

namespace {
std::string make_log(long n) {
  const std::string path = (std::filesystem::temp_directory_path() / fmt::format("meridian_bench_{}.csv", n)).string();
  if (std::filesystem::exists(path)) return path;
  std::FILE* f = std::fopen(path.c_str(), "w");
  std::fprintf(f, "t_s,position,rate_rad_s\n");
  std::mt19937_64 rng(1);
  std::normal_distribution<double> nd(0, 1e-6);
  const long per = n / 4;
  for (long i = 0; i < n; ++i) {
    const int k = static_cast<int>(std::min(3L, i / per));
    const double r = (k % 2 ? 1.0 : -1.0) * 7.5e-9 + 2.4e-7 + nd(rng);
    std::fprintf(f, "%.6f,%d,%.17g\n", (i + 0.5) * 0.01, k + 1, r);
  }
  std::fclose(f);
  return path;
}
}  // namespace

static void BM_SolveSingleAxis(benchmark::State& state) {
  const long n = state.range(0);
  const std::string path = make_log(n);
  SingleAxisConfig cfg;
  cfg.latitude_rad = 0.785398;
  cfg.triads = schedule_preset_triads("four-position");
  LogColumns c;
  c.time = "t_s";
  c.gyro = {"rate_rad_s"};
  c.position = "position";
  for (auto _ : state) {
    LogReader r(path, {}, c);
    const AzimuthSolution s = solve_single_axis(r, cfg);
    benchmark::DoNotOptimize(s.azimuth_rad);
  }
  state.SetItemsProcessed(state.iterations() * n);
  state.counters["lines_per_s"] =
      benchmark::Counter(static_cast<double>(n), benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_SolveSingleAxis)->Arg(1000000)->Unit(benchmark::kMillisecond);

static void BM_SolveStrapdown(benchmark::State& state) {
  const long n = state.range(0);
  const std::string path =
      (std::filesystem::temp_directory_path() / fmt::format("meridian_bench_imu_{}.csv", n)).string();
  ImuSimConfig ic;
  ic.latitude_rad = 0.6;
  ic.duration_s = n / 100.0;
  ic.arw_rad_sqrt_s = 1e-6;
  ic.vrw_m_s_sqrt_s = 1e-4;
  if (!std::filesystem::exists(path)) simulate_imu_log(ic, path);
  LogColumns c;
  c.time = "time_s";
  c.gyro = {"dtheta_x_rad", "dtheta_y_rad", "dtheta_z_rad"};
  c.accel = {"dv_x_m_s", "dv_y_m_s", "dv_z_m_s"};
  c.gyro_unit = parse_gyro_unit("rad");
  c.accel_unit = parse_accel_unit("m/s");
  StrapdownConfig sc;
  sc.latitude_rad = 0.6;
  for (auto _ : state) {
    LogReader r(path, {}, c);
    const AzimuthSolution s = solve_strapdown(r, sc);
    benchmark::DoNotOptimize(s.azimuth_rad);
  }
  state.counters["lines_per_s"] =
      benchmark::Counter(static_cast<double>(n), benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_SolveStrapdown)->Arg(500000)->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
