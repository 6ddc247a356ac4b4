// Monte Carlo of the four-position gyrocompass with noise (montecarlo.hpp).
#include "meridian/design/montecarlo.hpp"
#include "meridian/core/statistics.hpp"

#include <atomic>
#include <chrono>
#include <cmath>
#include <fmt/format.h>
#include <limits>
#include <thread>
#include <vector>

#include "meridian/core/enum_names.hpp"
#include "meridian/core/error.hpp"
#include "meridian/core/gaussian.hpp"
#include "meridian/design/noise_budget.hpp"
#include "meridian/sim/simulate.hpp"
#include "meridian/sim/stochastic_noise.hpp"

namespace meridian::inline design {

namespace {
constexpr EnumName<McMethod> kMethodNames[] = {{McMethod::samples, "samples"}, {McMethod::dwell_means, "dwell-means"}};
}  // namespace

// The library names the field (method), not the command's flag.
McMethod parse_mc_method(const std::string& name) { return parse_enum(kMethodNames, name, "method"); }

std::string to_string(McMethod m) { return std::string(enum_name(kMethodNames, m)); }

namespace {

#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
#define MERIDIAN_MC_CLONES __attribute__((target_clones("avx2", "default")))
#else
#define MERIDIAN_MC_CLONES
#endif

struct Moments {  // Welford / Chan et al. (1979) pairwise update
  double n = 0, mean = 0, m2 = 0;
  void add(double x) {
    n += 1;
    const double d = x - mean;
    mean += d / n;
    m2 += d * (x - mean);
  }
  void merge(const Moments& o) {
    if (o.n == 0) return;
    const double N = n + o.n, d = o.mean - mean;
    mean += d * o.n / N;
    m2 += o.m2 + d * d * n * o.n / N;
    n = N;
  }
};

// Dwell-means path, one sub-block of nt trials: z holds npos * nt standard normals, position-major
// (z[k nt + t] is trial t's k-th). Trial t's dwell-mean noise is M_t = A z_t; the report's
// estimator is linear, W = W0 + w^T M_t = W0 + g^T z_t with g = A^T w, so W is formed from the
// same draws without storing M_t. The error e = c W - offset is accumulated as sums of e and e^2.
// Eight trials at a time in registers; compiled for AVX2 and the baseline (no FMA in either, so
// both give the same bits).
MERIDIAN_MC_CLONES void dwell_means_sums(const double* __restrict z, std::size_t nt, std::size_t npos,
                                         const double* __restrict g, double W0, double c, double offset, double& s1,
                                         double& s2) {
  double a1[8] = {0, 0, 0, 0, 0, 0, 0, 0}, a2[8] = {0, 0, 0, 0, 0, 0, 0, 0};
  std::size_t t = 0;
  for (; t + 8 <= nt; t += 8) {
    double W[8];
    for (int l = 0; l < 8; ++l) W[l] = W0;
    for (std::size_t j = 0; j < npos; ++j) {
      const double gj = g[j];
      const double* zj = z + j * nt + t;
      for (int l = 0; l < 8; ++l) W[l] += gj * zj[l];
    }
    for (int l = 0; l < 8; ++l) {
      const double e = c * W[l] - offset;
      a1[l] += e;
      a2[l] += e * e;
    }
  }
  for (; t < nt; ++t) {
    double W = W0;
    for (std::size_t j = 0; j < npos; ++j) W += g[j] * z[j * nt + t];
    const double e = c * W - offset;
    a1[0] += e;
    a2[0] += e * e;
  }
  s1 += ((a1[0] + a1[1]) + (a1[2] + a1[3])) + ((a1[4] + a1[5]) + (a1[6] + a1[7]));
  s2 += ((a2[0] + a2[1]) + (a2[2] + a2[3])) + ((a2[4] + a2[5]) + (a2[6] + a2[7]));
}

// Trials per block (fixed per method, so results do not depend on the thread count): a samples-path
// trial costs ~1 ms, a dwell-means trial ~5 ns.
constexpr std::uint64_t kBlockSamples = 8;
constexpr std::uint64_t kBlockDwellMeans = 4096;
constexpr std::size_t kSubDwellMeans = 256;  // trials per generator call: the normals stay in L1

// Everything a block of trials needs, computed once per run.
struct McPlan {
  const Scenario* sc = nullptr;
  const MonteCarloOptions* opt = nullptr;
  std::vector<double> w;        // estimator weights on the dwell means
  double c = 0.0, truth = 0.0;  // A_hat - A = c w^T m - truth (truth shifted by the offset)
  double W0 = 0.0;              // w^T d, d = noise-free dwell means
  double shift = 0.0;           // the deterministic error, subtracted before summing squares
  std::size_t npos = 0;
  SimulationResult det;            // noise-free samples (samples path) and dwell means
  std::vector<std::size_t> first;  // per-position sample spans of det.samples
  double dt = 0.0;
  Eigen::VectorXd g;  // dwell-means path: A^T w, the weights on a trial's normals
};

// Dwell-means path: A A^T = Sigma (Cholesky; eigen-decomposition if only semi-definite), g = A^T w.
Eigen::VectorXd dwell_means_gain(Eigen::MatrixXd S, const Scenario& sc, const std::vector<double>& d_means,
                                 const std::vector<double>& w) {
  const auto npos = static_cast<Eigen::Index>(w.size());
  if (sc.noise.scale_factor_sigma > 0) {
    const Eigen::Map<const Eigen::VectorXd> d(d_means.data(), npos);
    S += sc.noise.scale_factor_sigma * sc.noise.scale_factor_sigma * d * d.transpose();
  }
  Eigen::MatrixXd A;
  Eigen::LLT<Eigen::MatrixXd> llt(S);
  if (llt.info() == Eigen::Success) {
    A = llt.matrixL();
  } else {
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(S);
    A = es.eigenvectors() * es.eigenvalues().cwiseMax(0.0).cwiseSqrt().asDiagonal();
  }
  return A.transpose() * Eigen::Map<const Eigen::VectorXd>(w.data(), npos);
}

McPlan make_plan(const Scenario& sc, const MonteCarloOptions& opt, MonteCarloResult& res) {
  McPlan p;
  p.sc = &sc;
  p.opt = &opt;
  const Schedule& sched = sc.schedule;
  const AzimuthEstimator estimator = opt.estimator.value_or(default_estimator(sched));
  // Deterministic part, once: the exact noise-free samples and their dwell means, which the budget
  // (the estimator's weights and exact variance) reads too.
  SimulationOptions so;
  so.keep_samples = opt.method == McMethod::samples;
  p.det = simulate(sc, so);
  const NoiseBudget budget = noise_budget(sc, estimator, &p.det);
  p.w = budget.weights;
  p.npos = sched.size();
  p.c = budget.azimuth_per_rate_s;
  // A_hat = offset + c w^T m (least_squares.hpp); the error is c w^T m - (truth - offset).
  p.truth = sc.platform.attitude_mid.eps_D - budget.offset_rad;
  for (std::size_t k = 0; k < p.npos; ++k) p.W0 += p.w[k] * p.det.position_truth_rates_rad_s[k];
  res.trials = opt.trials;
  res.seed = opt.seed;
  res.threads = opt.threads;
  res.method = opt.method;
  res.estimator = estimator;
  res.confidence = opt.confidence;
  res.deterministic_error_rad = p.c * p.W0 - p.truth;
  res.exact_variance_rad2 = budget.random_total_variance_rad2;
  p.shift = res.deterministic_error_rad;
  if (opt.method == McMethod::dwell_means)
    p.g = dwell_means_gain(budget.dwell_mean_covariance, sc, p.det.position_truth_rates_rad_s, p.w);
  p.first.assign(p.npos + 1, 0);
  for (std::size_t k = 0; k < p.npos; ++k) p.first[k + 1] = p.first[k] + static_cast<std::size_t>(sched.samples_in(k));
  p.dt = 1.0 / sched.sample_rate_hz;
  return p;
}

// Samples path, trials [t0, t1): every sample generated, averaged per dwell; sums of e and e^2.
void samples_block_sums(const McPlan& p, StochasticGyroNoise& noise, std::vector<double>& buf, std::uint64_t t0,
                        std::uint64_t t1, double& s1, double& s2) {
  for (std::uint64_t trial = t0; trial < t1; ++trial) {
    noise.reseed(derive_seed(p.opt->seed, trial));  // trial i's stream: (seed, i)
    noise.begin_sequence(p.npos);
    double W = 0;
    for (std::size_t k = 0; k < p.npos; ++k) {
      const std::size_t n = p.first[k + 1] - p.first[k];
      buf.assign(p.det.samples.truth_rate_rad_s.begin() + p.first[k],
                 p.det.samples.truth_rate_rad_s.begin() + p.first[k + 1]);
      noise.add(k, std::span<const double>(p.det.samples.t_s.data() + p.first[k], n), p.dt, buf);
      // Four partial sums: independent add chains (the order is fixed, so still reproducible).
      double s4[4] = {0, 0, 0, 0};
      std::size_t i = 0;
      for (; i + 4 <= n; i += 4)
        for (int l = 0; l < 4; ++l) s4[l] += buf[i + l];
      for (; i < n; ++i) s4[0] += buf[i];
      W += p.w[k] * (((s4[0] + s4[1]) + (s4[2] + s4[3])) / static_cast<double>(n));
    }
    const double e = (p.c * W - p.truth) - p.shift;
    s1 += e;
    s2 += e * e;
  }
}

// Dwell-means path, block bi = trials [t0, t1): block b's stream is (seed, b); its trials draw from
// it in order (independent of threads), kSubDwellMeans trials per call, position-major per call.
void dwell_means_block_sums(const McPlan& p, Rng& rng, std::vector<double>& z, std::uint64_t bi, std::uint64_t t0,
                            std::uint64_t t1, double& s1, double& s2) {
  rng.reseed(derive_seed(p.opt->seed, bi));
  z.resize(kSubDwellMeans * p.npos);
  for (std::uint64_t u0 = t0; u0 < t1; u0 += kSubDwellMeans) {
    const std::size_t nt = static_cast<std::size_t>(std::min<std::uint64_t>(kSubDwellMeans, t1 - u0));
    rng.fill_normal(z.data(), nt * p.npos);
    dwell_means_sums(z.data(), nt, p.npos, p.g.data(), p.W0, p.c, p.truth + p.shift, s1, s2);
  }
}

// Runs worker on opt.threads threads; the calling thread reports progress while the pool works.
template <class Worker>
void run_pool(const MonteCarloOptions& opt, const std::atomic<std::uint64_t>& done, Worker worker) {
  std::vector<std::thread> pool;
  for (unsigned i = 1; i < opt.threads; ++i) pool.emplace_back(worker);
  if (opt.progress) {
    std::thread last(worker);
    while (done.load() < opt.trials) {
      opt.progress(done.load(), opt.trials);
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    opt.progress(opt.trials, opt.trials);
    last.join();
  } else {
    worker();
  }
  for (auto& t : pool) t.join();
}

// Mean with a normal-theory interval, unbiased variance with a chi-square interval (n - 1 dof).
void set_statistics(const std::vector<Moments>& blocks, double confidence, MonteCarloResult& res) {
  Moments all;
  for (const auto& b : blocks) all.merge(b);
  const double n = all.n;
  res.error_mean_rad = all.mean;
  res.error_variance_rad2 = all.m2 / (n - 1.0);
  const double alpha = 1.0 - confidence;
  const double z = normal_quantile(1.0 - alpha / 2.0);
  const double se = std::sqrt(res.error_variance_rad2 / n);
  res.error_mean_ci_rad = {all.mean - z * se, all.mean + z * se};
  const double dof = n - 1.0;
  res.error_variance_ci_rad2 = {dof * res.error_variance_rad2 / chi_square_quantile(1.0 - alpha / 2.0, dof),
                                dof * res.error_variance_rad2 / chi_square_quantile(alpha / 2.0, dof)};
}

}  // namespace

MonteCarloResult run_montecarlo(const Scenario& sc, const MonteCarloOptions& opt) {
  if (opt.trials < 2) throw Error::about("trials", fmt::format("trials: need at least 2 trials, got {}", opt.trials));
  if (opt.threads < 1 || opt.threads > kMaxMonteCarloThreads)
    throw Error::about("threads",
                       fmt::format("threads {}: expected 1 to {} worker threads", opt.threads, kMaxMonteCarloThreads));
  if (!(opt.confidence > 0 && opt.confidence < 1))
    throw Error::about("confidence", fmt::format("confidence {:g}: expected a level in (0, 1)", opt.confidence));
  MonteCarloResult res;
  const McPlan plan = make_plan(sc, opt, res);
  const std::uint64_t kBlock = opt.method == McMethod::samples ? kBlockSamples : kBlockDwellMeans;
  const std::uint64_t nblocks = (opt.trials + kBlock - 1) / kBlock;
  std::vector<Moments> block(nblocks);
  std::atomic<std::uint64_t> next_block{0}, done{0};

  auto worker = [&]() {
    std::vector<double> buf, z;  // samples path: one dwell; dwell-means path: one generator call
    std::unique_ptr<StochasticGyroNoise> noise;
    if (opt.method == McMethod::samples) noise = std::make_unique<StochasticGyroNoise>(sc.noise, 0);
    Rng rng(0);
    for (;;) {
      const std::uint64_t bi = next_block.fetch_add(1);
      if (bi >= nblocks) break;
      const std::uint64_t t0 = bi * kBlock, t1 = std::min(opt.trials, t0 + kBlock);
      // Block statistics from sums of (error - deterministic error): no division per trial.
      double s1 = 0, s2 = 0;
      if (opt.method == McMethod::samples)
        samples_block_sums(plan, *noise, buf, t0, t1, s1, s2);
      else
        dwell_means_block_sums(plan, rng, z, bi, t0, t1, s1, s2);
      Moments mo;
      mo.n = static_cast<double>(t1 - t0);
      mo.mean = plan.shift + s1 / mo.n;
      mo.m2 = std::max(0.0, s2 - s1 * s1 / mo.n);
      block[bi] = mo;
      done.fetch_add(t1 - t0);
    }
  };
  const auto start = std::chrono::steady_clock::now();
  run_pool(opt, done, worker);
  res.elapsed_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  set_statistics(block, opt.confidence, res);
  return res;
}

}  // namespace meridian::inline design
