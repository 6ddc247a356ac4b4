// Noise generation and Monte Carlo throughput (targets and results in docs/performance.md).
//   BM_Normal                 ns per N(0,1) variate (ziggurat + xoshiro256++), the floor
//   BM_VariatesPerSample      the variates alone of white + Gauss-Markov samples (2 per sample:
//                             the GM state variate, and one for white + the GM mean innovation)
//   BM_SampleLevelWhiteGM     ns per sample of the sample-level generator (white + GM), one core
//   BM_AggregatedMonteCarlo/T four-position sequences per second (wall clock), dwell-means path, T threads
//   BM_SamplesMonteCarlo/T    sequences per second (wall clock), samples path (4 x 150 s at 100 Hz)
#include <benchmark/benchmark.h>

#include <vector>

#include "meridian/core/gaussian.hpp"
#include "meridian/design/montecarlo.hpp"
#include "meridian/model/noise_model.hpp"
#include "meridian/core/units.hpp"
#include "meridian/sim/stochastic_noise.hpp"

namespace m = meridian;
namespace u = meridian::units;

namespace {

m::NoiseModel white_gm() {
  m::NoiseModel nm;
  nm.arw_rad_sqrt_s = 0.0001 * u::deg_per_sqrt_h;
  nm.gauss_markov.push_back(m::gauss_markov_preset("production"));
  return nm;
}

m::Scenario bench_scenario() {
  m::Scenario sc = m::default_scenario();  // 4 x 150 s at 100 Hz, 45 deg
  sc.noise = white_gm();
  return sc;
}

}  // namespace

// N(0, 1) variates in blocks of 4096; simd = false runs the portable kernel (the same stream; what
// a CPU without AVX2 runs).
static void normal_fill(benchmark::State& state, bool simd) {
  m::Rng rng(1);
  std::vector<double> buf(4096);
  for (auto _ : state) {
    rng.fill_normal_with(buf.data(), buf.size(), simd);
    benchmark::DoNotOptimize(buf.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(buf.size()));
}
static void BM_Normal(benchmark::State& state) { normal_fill(state, true); }
BENCHMARK(BM_Normal);
static void BM_NormalPortable(benchmark::State& state) { normal_fill(state, false); }
BENCHMARK(BM_NormalPortable);

static void BM_VariatesPerSample(benchmark::State& state) {
  m::Rng rng(1);
  std::vector<double> buf(2 * 15000);
  for (auto _ : state) {
    rng.fill_normal(buf.data(), buf.size());
    benchmark::DoNotOptimize(buf.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * 15000);  // "items" = samples: 2 variates each
}
BENCHMARK(BM_VariatesPerSample);

static void BM_SampleLevelWhiteGM(benchmark::State& state) {
  m::StochasticGyroNoise noise(white_gm(), 1);
  const std::size_t n = 15000;  // one 150 s dwell at 100 Hz
  std::vector<double> t(n), y(n);
  for (std::size_t i = 0; i < n; ++i) t[i] = (static_cast<double>(i) + 0.5) * 0.01;
  noise.begin_sequence(1);
  for (auto _ : state) {
    noise.begin_sequence(1);
    std::fill(y.begin(), y.end(), 0.0);
    noise.add(0, t, 0.01, y);
    benchmark::DoNotOptimize(y.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(n));
}
BENCHMARK(BM_SampleLevelWhiteGM);

// The whole run_montecarlo on the bench scenario; Arg = threads (wall-clock rate, UseRealTime: the
// thread-scaling figure).
static void montecarlo(benchmark::State& state, m::McMethod method, std::uint64_t trials) {
  const m::Scenario sc = bench_scenario();
  m::MonteCarloOptions o;
  o.trials = trials;
  o.seed = 1;
  o.threads = static_cast<unsigned>(state.range(0));
  o.method = method;
  for (auto _ : state) benchmark::DoNotOptimize(m::run_montecarlo(sc, o).error_variance_rad2);
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(o.trials));
}
static void BM_AggregatedMonteCarlo(benchmark::State& state) { montecarlo(state, m::McMethod::dwell_means, 4000000); }
BENCHMARK(BM_AggregatedMonteCarlo)->Arg(1)->Arg(2)->UseRealTime()->Unit(benchmark::kMillisecond);
static void BM_SamplesMonteCarlo(benchmark::State& state) { montecarlo(state, m::McMethod::samples, 200); }
BENCHMARK(BM_SamplesMonteCarlo)->Arg(1)->Arg(2)->UseRealTime()->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
