// The live solver (solve/online.hpp): sustained push throughput (samples/s) from samples in
// memory, the work per update (1000 samples at 1 kHz pushed, then estimate(): one update per
// second of log time) an hour into the record, for every kind; and, with --memory, the RSS after
// 1 h and 24 h of 1 kHz input (static, indexed: flat; inertial/kalman: the epoch store per hour);
// with --file, solve_log_live against solve_log on a text log (the whole path from bytes).
// Targets (docs/performance.md "Live solver"): >= 5e6 samples/s for strapdown static and inertial,
// >= 1e6 for the forward filter (kalman), < 1 ms per update, RSS at 24 h within 10 % of 1 h.
#include <benchmark/benchmark.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <unistd.h>
#include <vector>

#include "meridian/core/units.hpp"
#include "meridian/model/earth.hpp"
#include "meridian/model/schedule.hpp"
#include "meridian/sim/imu_motion.hpp"
#include "meridian/sim/imu_sim.hpp"
#include "meridian/solve/online.hpp"
#include "solve/detail/alignment_detail.hpp"

using namespace meridian;
namespace u = meridian::units;

namespace {

constexpr double kRate = 1000.0;  // Hz
constexpr double kBlock = 60.0;   // s of samples generated once, repeated with shifted times

// 60 s of a still navigation-grade IMU at 1 kHz, as the log reader gives it (rates, FRD = RFU here).
const std::vector<LogSample>& imu_block() {
  static const std::vector<LogSample> block = [] {
    ImuMotionConfig c;
    c.sensor.latitude_rad = 34 * u::deg;
    c.sensor.gravity_m_s2 = normal_gravity(c.sensor.latitude_rad, 0);
    c.sensor.heading_rad = 1.0;
    c.sensor.duration_s = kBlock;
    c.sensor.sample_rate_hz = kRate;
    c.sensor.arw_rad_sqrt_s = 0.002 * u::deg_per_sqrt_h;
    c.sensor.vrw_m_s_sqrt_s = 0.01 / 60;
    const ImuRecord rec = simulate_imu_motion(c);
    std::vector<LogSample> out;
    for (std::size_t i = 0; i < rec.increments.size(); ++i) out.push_back(imu_record_sample(rec, i));
    return out;
  }();
  return block;
}

// 60 s of a single-axis gyro on a four-position schedule, 15-s dwells (the block is one round).
const std::vector<LogSample>& indexed_block() {
  static const std::vector<LogSample> block = [] {
    std::vector<LogSample> out;
    const double dt = 1 / kRate, H = u::earth_rate * std::cos(45 * u::deg);
    unsigned x = 12345;
    for (long i = 0; i < static_cast<long>(kBlock * kRate); ++i) {
      LogSample s;
      s.dt_s = dt;
      s.t_s = s.t_mid_s = (i + 0.5) * dt;
      s.position = 1 + (i / static_cast<long>(15 * kRate)) % 4;
      x = x * 1664525u + 1013904223u;  // a small LCG: noise for the throughput only
      const double noise = (double(x) / 4294967296.0 - 0.5) * 1e-6;
      const double sgn[4] = {1, -1, 1, -1};  // +-E, the report's positions at A = 0.3 rad
      s.gyro_rad_s[0] = sgn[int(s.position) - 1] * -H * std::sin(0.3) + noise;
      s.line = i + 1;
      out.push_back(s);
    }
    return out;
  }();
  return block;
}

enum Kind { kStatic, kInertial, kKalman, kAuto, kIndexed, kIndexedGls };
const char* kind_name(int k) {
  static const char* n[] = {"static", "inertial", "kalman", "auto", "indexed", "indexed-gls"};
  return n[k];
}

OnlineSolver make(int kind) {
  if (kind >= kIndexed) {
    SingleAxisConfig c;
    c.latitude_rad = 45 * u::deg;
    c.triads = schedule_preset_triads("four-position");
    if (kind == kIndexedGls)  // GLS on the dwell means: ARW and a Gauss-Markov drift
      c.noise_model = white_gauss_markov_rrw_model(0.002 * u::deg_per_sqrt_h, 0.003 * u::deg / 3600, 300, 0);
    return OnlineSolver(c, "bench");
  }
  StrapdownConfig c;
  c.latitude_rad = 34 * u::deg;
  c.gravity_m_s2 = normal_gravity(c.latitude_rad, 0);
  c.gyro_noise_model = white_gauss_markov_rrw_model(0.002 * u::deg_per_sqrt_h, 0, 0, 0);
  c.vrw_m_s_sqrt_s = 0.01 / 60;
  AlignmentOptions o;
  o.method = kind == kStatic     ? AlignmentMethod::static_base
             : kind == kInertial ? AlignmentMethod::inertial
             : kind == kKalman   ? AlignmentMethod::kalman
                                 : AlignmentMethod::automatic;
  return OnlineSolver(c, o, "bench");
}

// Pushes block `b` (0, 1, ...) of the repeated record in chunks of `chunk` samples.
struct Feeder {
  const std::vector<LogSample>& block;
  std::vector<LogSample> buf;
  long b = 0;
  explicit Feeder(int kind) : block(kind >= kIndexed ? indexed_block() : imu_block()), buf(block) {}
  void next_block() {
    const double shift = kBlock * double(b);
    const long lines = static_cast<long>(block.size()) * b;
    for (std::size_t i = 0; i < block.size(); ++i) {
      buf[i].t_s = block[i].t_s + shift;
      buf[i].t_mid_s = block[i].t_mid_s + shift;
      buf[i].line = block[i].line + lines;
    }
    ++b;
  }
};

// Sustained throughput: one solver across iterations, each iteration one more minute of samples.
void BM_Push(benchmark::State& state) {
  const int kind = static_cast<int>(state.range(0));
  OnlineSolver s = make(kind);
  Feeder f(kind);
  for (auto _ : state) {
    state.PauseTiming();
    f.next_block();
    state.ResumeTiming();
    for (std::size_t i = 0; i < f.buf.size(); i += 1000)
      s.push(std::span<const LogSample>(f.buf.data() + i, std::min<std::size_t>(1000, f.buf.size() - i)));
  }
  state.SetLabel(kind_name(kind));
  state.counters["samples_per_s"] =
      benchmark::Counter(double(f.block.size()), benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_Push)->DenseRange(kStatic, kIndexed)->Unit(benchmark::kMillisecond)->MinTime(2.0);

// The work per update an hour into a 1 kHz record: push 1000 samples (one second), then estimate().
void BM_Update(benchmark::State& state) {
  const int kind = static_cast<int>(state.range(0));
  OnlineSolver s = make(kind);
  Feeder f(kind);
  for (int m = 0; m < 60; ++m) {  // the first hour
    f.next_block();
    s.push(std::span<const LogSample>(f.buf));
  }
  std::size_t i = f.buf.size();
  double sigma = 0;
  for (auto _ : state) {
    if (i >= f.buf.size()) {
      state.PauseTiming();
      f.next_block();
      i = 0;
      state.ResumeTiming();
    }
    s.push(std::span<const LogSample>(f.buf.data() + i, 1000));
    i += 1000;
    const OnlineEstimate e = s.estimate();
    sigma = e.sigma_rad;
    benchmark::DoNotOptimize(e.azimuth_rad);
  }
  state.SetLabel(kind_name(kind));
  state.counters["sigma_arcsec"] = sigma / u::arcsec;
}
BENCHMARK(BM_Update)->DenseRange(kStatic, kIndexedGls)->Unit(benchmark::kMicrosecond);

// estimate() alone, an hour in (static: the copy of the window store and the finish; indexed: the
// finish of the finished dwells, forced by a dwell just finished).
void BM_Estimate(benchmark::State& state) {
  const int kind = static_cast<int>(state.range(0));
  OnlineSolver s = make(kind);
  Feeder f(kind);
  for (int m = 0; m < 60; ++m) {
    f.next_block();
    s.push(std::span<const LogSample>(f.buf));
  }
  for (auto _ : state) {
    if (kind >= kIndexed) {  // recomputed only when a dwell finishes: start a new one each time
      state.PauseTiming();
      f.next_block();
      s.push(std::span<const LogSample>(f.buf.data(), static_cast<std::size_t>(15 * kRate) + 1));
      state.ResumeTiming();
    }
    benchmark::DoNotOptimize(s.estimate().azimuth_rad);
  }
  state.SetLabel(kind_name(kind));
}
BENCHMARK(BM_Estimate)->DenseRange(kStatic, kIndexedGls)->Unit(benchmark::kMicrosecond);

double rss_mb() {
  std::ifstream f("/proc/self/status");
  std::string key;
  double kb = 0;
  while (f >> key) {
    if (key == "VmRSS:") {
      f >> kb;
      break;
    }
    std::getline(f, key);
  }
  return kb / 1024.0;
}

// RSS after 1 h and 24 h of 1 kHz samples; the alignment's epoch store per hour.
int memory() {
  for (int kind : {kStatic, kIndexed, kInertial, kKalman, kAuto}) {
    OnlineSolver s = make(kind);
    Feeder f(kind);
    double rss1 = 0, rss12 = 0, est1_us = 0, est24_us = 0;
    const auto t0 = std::chrono::steady_clock::now();
    for (int m = 1; m <= 24 * 60; ++m) {
      f.next_block();
      s.push(std::span<const LogSample>(f.buf));
      if (m == 60) rss1 = rss_mb();
      if (m == 12 * 60) rss12 = rss_mb();
      if (m % 60 == 0) {  // hourly: a recompute (indexed: dwells finished since the last one)
        const auto e0 = std::chrono::steady_clock::now();
        benchmark::DoNotOptimize(s.estimate().sigma_rad);
        const double us = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - e0).count();
        (m == 60 ? est1_us : est24_us) = us;
      }
    }
    const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const double rss24 = rss_mb();
    const OnlineEstimate e = s.estimate();
    std::printf(
        "%-8s 24 h at 1 kHz (8.64e7 samples) in %.1f s (%.3g samples/s): RSS %.1f MB at 1 h, %.1f MB at 12 h, "
        "%.1f MB at 24 h (%+.1f %% from 1 h, %+.1f %% from 12 h); estimate() %.0f us at 1 h, %.0f us at 24 h; "
        "estimate %s, sigma %.3g arcsec\n",
        kind_name(kind), secs, 8.64e7 / secs, rss1, rss12, rss24, 100 * (rss24 / rss1 - 1), 100 * (rss24 / rss12 - 1),
        est1_us, est24_us, online_state_name(e.state), e.sigma_rad / u::arcsec);
    std::fflush(stdout);
  }
  const std::size_t per_epoch = sizeof(alignment_detail::Epoch) + 2 * 6 * sizeof(double);
  std::printf("alignment epoch store (inertial, kalman, auto; 1-s epochs): %zu B per epoch, %.2f MB per hour\n",
              per_epoch, per_epoch * 3600.0 / 1e6);
  return 0;
}

// The whole path from bytes: a 10-min 1 kHz text log (CSV of increments) through solve_log and
// solve_log_live (static and kalman), rows/s.
int file() {
  const std::string path =
      (std::filesystem::temp_directory_path() / ("meridian_bench_online." + std::to_string(::getpid()) + ".csv"))
          .string();
  ImuSimConfig c;
  c.latitude_rad = 34 * u::deg;
  c.gravity_m_s2 = normal_gravity(c.latitude_rad, 0);
  c.heading_rad = 1.0;
  c.duration_s = 600;
  c.sample_rate_hz = kRate;
  c.arw_rad_sqrt_s = 0.002 * u::deg_per_sqrt_h;
  c.vrw_m_s_sqrt_s = 0.01 / 60;
  simulate_imu_log(c, path);
  const double bytes = double(std::filesystem::file_size(path));
  for (const char* method : {"static", "kalman"}) {
    SolveRequest q;
    q.log = path;
    q.latitude_deg = 34.0;
    q.settings.strapdown = true;
    q.method = method;
    q.imu_grade = "navigation";
    auto time = [](auto&& fn) {
      const auto t0 = std::chrono::steady_clock::now();
      fn();
      return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    };
    SolveOutcome batch;
    LiveOutcome live;
    long updates = 0;
    LiveOptions lo;
    lo.on_update = [&](const OnlineEstimate&) { ++updates; };
    const double tb = time([&] { batch = solve_log(q); });
    const double tl = time([&] { live = solve_log_live(q, lo); });
    std::printf(
        "%-6s text log %.0f MB, 6e5 rows: solve_log %.2f s (%.3g rows/s, %.0f MB/s), solve_log_live %.2f s "
        "(%.3g rows/s, %ld updates); same azimuth: %s\n",
        method, bytes / 1e6, tb, 6e5 / tb, bytes / 1e6 / tb, tl, 6e5 / tl, updates,
        batch.solution.azimuth_rad == live.outcome.solution.azimuth_rad ? "yes" : "NO");
  }
  std::filesystem::remove(path);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc > 1 && std::strcmp(argv[1], "--memory") == 0) return memory();
  if (argc > 1 && std::strcmp(argv[1], "--file") == 0) return file();
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
