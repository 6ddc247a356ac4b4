// The live solver (solve/online.hpp): samples pushed in any chunking give, at the end, the batch
// solve of the same samples; the live estimates along the way are time-ordered and their states
// sensible; solve_log_live on a file equals solve_log on it, and stops at a target or a duration.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <random>

#include "meridian/core/error.hpp"
#include "meridian/core/statistics.hpp"
#include "meridian/core/units.hpp"
#include "meridian/model/earth.hpp"
#include "meridian/model/scenario.hpp"
#include "meridian/sim/carousel.hpp"
#include "meridian/sim/imu_motion.hpp"
#include "meridian/sim/imu_request.hpp"
#include "meridian/sim/imu_sim.hpp"
#include "meridian/sim/simulate.hpp"
#include "meridian/sim/stochastic_noise.hpp"
#include "meridian/solve/online.hpp"
#include "meridian/solve/solve_request.hpp"
#include "temp_dir.hpp"

using namespace meridian;
namespace u = meridian::units;

namespace {

using meridian::test::tmp;

// White rate noise of density arw (rad/sqrt(s)): per-sample std arw / sqrt(dt).
class WhiteNoise : public GyroNoise {
 public:
  WhiteNoise(double arw, unsigned seed) : arw_(arw), rng_(seed) {}
  void begin_sequence(std::size_t) override {}
  void add(std::size_t, std::span<const double>, double dt, std::span<double> out) override {
    for (double& x : out) x += arw_ / std::sqrt(dt) * n_(rng_);
  }

 private:
  double arw_;
  std::mt19937 rng_;
  std::normal_distribution<double> n_{0.0, 1.0};
};

Scenario four_position(double dwell_s, double rate_hz, double azimuth_deg) {
  return parse_scenario(fmt::format(R"(
[site]
latitude_deg = 45.0
longitude_deg = 10.0
[platform]
azimuth_deg = {}
[gyro]
bias_dph = 0.05
[schedule]
positions = "four-position"
dwell_s = {}
sample_rate_hz = {}
)",
                                    azimuth_deg, dwell_s, rate_hz),
                        "<test>");
}

std::vector<LogSample> read_all(LogReader& r) {
  std::vector<LogSample> out;
  LogSample s;
  while (r.next(s)) out.push_back(s);
  return out;
}

// A noisy four-position record, repeated three times, through the log reader.
std::vector<LogSample> indexed_record(unsigned seed, SingleAxisConfig& cfg, const std::string& path) {
  const Scenario sc = four_position(30, 20, 33.0);
  WhiteNoise noise(0.05 * u::deg_per_sqrt_h, seed);
  SimulationOptions opt;
  opt.keep_samples = true;
  opt.noise = &noise;
  {
    std::ofstream f(path);
    f << "t_s,position,rate_rad_s\n";
    double t_offset = 0;
    for (int round = 0; round < 3; ++round) {  // three rounds, a 1-s slew (unsampled) between them
      const SimulationResult sim = simulate(sc, opt);
      const auto& s = sim.samples;
      for (std::size_t i = 0; i < s.t_s.size(); ++i)
        f << fmt::format("{:.6f},{},{:.17g}\n", s.t_s[i] + t_offset, s.position[i], s.rate_rad_s[i]);
      t_offset += s.t_s.back() + 1.0;
    }
  }
  cfg = SingleAxisConfig{};
  cfg.latitude_rad = sc.site.latitude_rad;
  cfg.earth_rate_rad_s = sc.earth.rate_rad_s;
  cfg.gravity_m_s2 = sc.site.gravity_m_s2;
  cfg.triads = sc.schedule.positions;
  LogColumns c;
  c.time = "t_s";
  c.gyro = {"rate_rad_s"};
  c.position = "position";
  LogReader r(path, {}, c);
  return read_all(r);
}

std::vector<LogSample> carousel_record(unsigned seed, SingleAxisConfig& cfg) {
  CarouselSpec spec;
  spec.table_rate_rad_s = 1.0 * u::deg;
  spec.duration_s = 400;
  spec.sample_rate_hz = 10;
  spec.mount = make_triad("+N", "+E", "+D");
  const Scenario sc = four_position(10, 10, 140.0);
  WhiteNoise noise(0.05 * u::deg_per_sqrt_h, seed);
  const std::string path = tmp("carousel.csv");
  simulate_carousel_log(sc, spec, &noise, path);
  cfg = SingleAxisConfig{};
  cfg.latitude_rad = sc.site.latitude_rad;
  cfg.gravity_m_s2 = sc.site.gravity_m_s2;
  cfg.table_mount = spec.mount;
  cfg.carousel = true;
  LogColumns col;
  col.time = "t_s";
  col.gyro = {"rate_rad_s"};
  col.table_angle = "table_angle_deg";
  col.table_angle_to_rad = u::deg;
  col.gaps_allowed_at_position_change = false;
  LogReader r(path, {}, col);
  return read_all(r);
}

constexpr double kLat = 34.0 * u::deg;
constexpr double kArw = 0.002 * u::deg_per_sqrt_h;  // navigation grade
constexpr double kVrw = 0.01 / 60.0;

// A still navigation-grade IMU record as the log reader gives it (rates in the declared axes).
std::vector<LogSample> strapdown_record(unsigned seed, double duration_s, double& heading_rad, bool sway = false) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  ImuMotionConfig c;
  ImuSimConfig& s = c.sensor;
  s.latitude_rad = kLat;
  s.gravity_m_s2 = normal_gravity(kLat, 0);
  s.heading_rad = heading_rad = 2 * u::pi * uni(rng);
  s.pitch_rad = 2 * u::deg * (2 * uni(rng) - 1);
  s.roll_rad = 2 * u::deg * (2 * uni(rng) - 1);
  s.axes = "RFU";
  s.duration_s = duration_s;
  s.sample_rate_hz = 100;
  s.arw_rad_sqrt_s = kArw;
  s.vrw_m_s_sqrt_s = kVrw;
  s.seed = seed;
  if (sway) {
    c.sway.amplitude_rad = {1 * u::deg, 1 * u::deg, 1 * u::deg};
    c.sway.period_s = {5, 5, 5};
  }
  const ImuRecord rec = simulate_imu_motion(c);
  std::vector<LogSample> out;
  for (std::size_t i = 0; i < rec.increments.size(); ++i) out.push_back(imu_record_sample(rec, i));
  return out;
}

StrapdownConfig nav_strapdown(bool noise_model = true) {
  StrapdownConfig c;
  c.latitude_rad = kLat;
  c.gravity_m_s2 = normal_gravity(kLat, 0);
  c.axes = "RFU";
  if (noise_model) {
    c.gyro_noise_model = white_gauss_markov_rrw_model(kArw, 0, 0, 0);
    c.vrw_m_s_sqrt_s = kVrw;
  }
  return c;
}

// Equal, or within 1e-12 relative (the brief's bound where the arithmetic differs).
::testing::AssertionResult same(double a, double b) {
  if (a == b || (std::isnan(a) && std::isnan(b)) || std::abs(a - b) <= 1e-12 * std::max(std::abs(a), std::abs(b)))
    return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << fmt::format("{:.17g} != {:.17g}", a, b);
}

void expect_same_solution(const AzimuthSolution& a, const AzimuthSolution& b, const std::string& what) {
  EXPECT_EQ(a.method, b.method) << what;
  EXPECT_TRUE(same(a.azimuth_rad, b.azimuth_rad)) << what;
  EXPECT_TRUE(same(total_sigma(a), total_sigma(b))) << what;
  EXPECT_TRUE(same(a.sigma_residual_rad, b.sigma_residual_rad)) << what;
  EXPECT_EQ(a.sigma_model_rad.has_value(), b.sigma_model_rad.has_value()) << what;
  if (a.sigma_model_rad && b.sigma_model_rad) {
    EXPECT_TRUE(same(*a.sigma_model_rad, *b.sigma_model_rad)) << what;
  }
  EXPECT_TRUE(same(a.chi2, b.chi2)) << what;
  EXPECT_EQ(a.dof, b.dof) << what;
  EXPECT_TRUE(same(a.sigma_inflation, b.sigma_inflation)) << what;
  ASSERT_EQ(a.parameters.size(), b.parameters.size()) << what;
  for (Eigen::Index i = 0; i < a.parameters.size(); ++i) EXPECT_TRUE(same(a.parameters(i), b.parameters(i))) << what;
  ASSERT_EQ(a.covariance.size(), b.covariance.size()) << what;
  for (Eigen::Index i = 0; i < a.covariance.size(); ++i)
    EXPECT_TRUE(same(a.covariance.data()[i], b.covariance.data()[i])) << what;
  EXPECT_EQ(a.samples_used, b.samples_used) << what;
  EXPECT_EQ(a.dwells.size(), b.dwells.size()) << what;
  EXPECT_EQ(a.windows.size(), b.windows.size()) << what;
  EXPECT_EQ(a.disturbances.size(), b.disturbances.size()) << what;
  EXPECT_EQ(a.warnings, b.warnings) << what;
  EXPECT_TRUE(same(a.epoch_s, b.epoch_s)) << what;
}

// Pushes the record in random chunks of 1..10000 samples (log-uniform, so that both single samples
// and long runs occur), taking an estimate after every chunk.
struct Pushed {
  AzimuthSolution final;
  std::vector<OnlineEstimate> estimates;
};
Pushed push_chunked(OnlineSolver& online, const std::vector<LogSample>& rec, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> lg(0.0, 4.0);
  Pushed p;
  p.estimates.push_back(online.estimate());  // nothing pushed yet
  for (std::size_t i = 0; i < rec.size();) {
    const std::size_t n = std::min(rec.size() - i, static_cast<std::size_t>(std::pow(10.0, lg(rng))));
    if (n == 1)
      online.push(rec[i]);
    else
      online.push(std::span<const LogSample>(rec.data() + i, n));
    i += n;
    p.estimates.push_back(online.estimate());
  }
  p.final = online.finish(static_cast<long>(rec.size()), rec.back().line);
  return p;
}

void expect_time_ordered(const std::vector<OnlineEstimate>& es, const std::string& what) {
  ASSERT_FALSE(es.empty());
  EXPECT_EQ(es.front().state, OnlineState::warming_up) << what;
  for (std::size_t k = 1; k < es.size(); ++k) EXPECT_GE(es[k].t_s, es[k - 1].t_s) << what;
  for (const auto& e : es) {
    EXPECT_EQ(e.valid, e.state != OnlineState::warming_up) << what;
    if (e.valid) {
      EXPECT_TRUE(std::isfinite(e.azimuth_rad) && e.azimuth_rad >= 0 && e.azimuth_rad < 2 * u::pi) << what;
      EXPECT_GT(e.sigma_rad, 0) << what;
      EXPECT_GT(e.samples, 0) << what;
    }
  }
}

}  // namespace

// Indexed four positions (three rounds), white noise, with and without a noise model: the final
// estimate is the batch solve bit for bit; the live estimate is the batch solve of the finished
// dwells (checked at one point), its position cycles 1..4 and the target is met at the end.
TEST(Online, IndexedFinalEqualsBatch) {
  for (unsigned seed : {1u, 2u, 3u}) {
    SingleAxisConfig cfg;
    const std::vector<LogSample> rec = indexed_record(seed, cfg, tmp("indexed.csv"));
    for (bool model : {false, true}) {
      if (model) cfg.noise_model = white_gauss_markov_rrw_model(0.05 * u::deg_per_sqrt_h, 0, 0, 0);
      SingleAxisSolver batch(cfg, "log");
      for (const auto& s : rec) batch.add(s);
      const AzimuthSolution b = batch.finish(static_cast<long>(rec.size()), rec.back().line);
      OnlineSolver online(cfg, "log");
      online.set_target_sigma(1.01 * total_sigma(b));
      const Pushed p = push_chunked(online, rec, 100 + seed);
      const std::string what = fmt::format("seed {} model {}", seed, model);
      expect_same_solution(p.final, b, what);
      expect_time_ordered(p.estimates, what);
      for (std::size_t k = 1; k < p.estimates.size(); ++k) {
        const OnlineEstimate& e = p.estimates[k];
        ASSERT_TRUE(e.current_position && e.next_position) << what;
        EXPECT_EQ(*e.next_position, *e.current_position % 4 + 1) << what;
      }
      EXPECT_EQ(p.estimates.back().state, OnlineState::converging) << what;  // the last dwell is still open
    }
  }
  // The live estimate after the first round is the batch solve of those four dwells, and the
  // next position cycles through 1, 2, 3, 4.
  SingleAxisConfig cfg;
  const std::vector<LogSample> rec = indexed_record(9, cfg, tmp("indexed.csv"));
  OnlineSolver online(cfg, "log");
  SingleAxisSolver first_round(cfg, "log");
  std::vector<int> seen;
  for (const LogSample& s : rec) {
    online.push(s);
    const OnlineEstimate e = online.estimate();
    if (seen.empty() || seen.back() != *e.current_position) seen.push_back(*e.current_position);
    if (seen.size() == 5) break;
    first_round.add(s);
  }
  EXPECT_EQ(seen, (std::vector<int>{1, 2, 3, 4, 1}));
  const OnlineEstimate e = online.estimate();  // the fifth dwell has started: four finished
  const AzimuthSolution fr = first_round.finish(0, 0);
  EXPECT_TRUE(e.valid);
  EXPECT_DOUBLE_EQ(e.azimuth_rad, fr.azimuth_rad);
  EXPECT_DOUBLE_EQ(e.sigma_rad, total_sigma(fr));
  EXPECT_EQ(e.samples, fr.samples_used);
}

TEST(Online, CarouselFinalEqualsBatch) {
  for (unsigned seed : {4u, 5u}) {
    SingleAxisConfig cfg;
    const std::vector<LogSample> rec = carousel_record(seed, cfg);
    SingleAxisSolver batch(cfg, "log");
    for (const auto& s : rec) batch.add(s);
    const AzimuthSolution b = batch.finish(static_cast<long>(rec.size()), rec.back().line);
    OnlineSolver online(cfg, "log");
    online.set_target_sigma(1.5 * total_sigma(b));
    const Pushed p = push_chunked(online, rec, 200 + seed);
    expect_same_solution(p.final, b, fmt::format("seed {}", seed));
    expect_time_ordered(p.estimates, fmt::format("seed {}", seed));
    EXPECT_EQ(p.estimates.back().state, OnlineState::target_met);
    EXPECT_FALSE(p.estimates.back().next_position);
  }
}

TEST(Online, StrapdownStaticFinalEqualsBatch) {
  for (unsigned seed : {6u, 7u, 8u}) {
    double heading = 0;
    const std::vector<LogSample> rec = strapdown_record(seed, 300, heading);
    for (bool model : {false, true}) {
      const StrapdownConfig cfg = nav_strapdown(model);
      StrapdownSolver batch(cfg, "log");
      for (const auto& s : rec) batch.add(s);
      const AzimuthSolution b = batch.finish(static_cast<long>(rec.size()), rec.back().line);
      AlignmentOptions ao;
      ao.method = AlignmentMethod::static_base;
      OnlineSolver online(cfg, ao, "log");
      online.set_target_sigma(1.01 * total_sigma(b));
      const Pushed p = push_chunked(online, rec, 300 + seed);
      const std::string what = fmt::format("seed {} model {}", seed, model);
      expect_same_solution(p.final, b, what);
      expect_time_ordered(p.estimates, what);
      EXPECT_EQ(p.estimates.back().state, OnlineState::target_met) << what;
      ASSERT_TRUE(online.heading()) << what;
      EXPECT_EQ(online.heading()->heading_rad.size(), 1u) << what;
      EXPECT_THROW(online.push(rec.back()), Error) << what;  // finished
    }
  }
}

// solve_log_live on a file equals solve_log on it; until_sigma_arcsec stops at the first update
// whose sigma is below it, max_duration_s at that much log time.
TEST(Online, SolveLogLiveEqualsSolveLog) {
  SingleAxisConfig cfg;
  const std::string path = tmp("live.csv");
  indexed_record(11, cfg, path);
  SolveRequest q;
  q.log = path;
  q.latitude_deg = 45.0;
  q.schedule = "four-position";
  q.gyro_noise = white_gauss_markov_rrw_model(0.05 * u::deg_per_sqrt_h, 0, 0, 0);
  const SolveOutcome batch = solve_log(q);
  LiveOptions lo;
  std::vector<OnlineEstimate> updates;
  lo.on_update = [&](const OnlineEstimate& e) { updates.push_back(e); };
  const LiveOutcome live = solve_log_live(q, lo);
  EXPECT_EQ(live.end, LiveEnd::input_end);
  expect_same_solution(live.outcome.solution, batch.solution, "file");
  EXPECT_EQ(live.outcome.solution.rows_read, batch.solution.rows_read);
  EXPECT_EQ(live.outcome.schedule, batch.schedule);
  EXPECT_EQ(live.outcome.noise_source, batch.noise_source);
  EXPECT_EQ(live.outcome.latitude_rad, batch.latitude_rad);
  // 1-s updates on the grid from the first sample: one per second of log time (the slews' gaps too).
  const double span = batch.solution.t_last_s - batch.solution.t_first_s;
  EXPECT_NEAR(double(updates.size()), span, 2.0);
  for (std::size_t k = 1; k < updates.size(); ++k) EXPECT_GT(updates[k].t_s, updates[k - 1].t_s);

  // A target at the sigma of the middle update: met at the first update with a sigma below it.
  const double target = updates[updates.size() / 2].sigma_rad * (1 + 1e-9);
  std::size_t j = 0;
  while (!(updates[j].valid && updates[j].sigma_rad <= target)) ++j;
  ASSERT_LT(j, updates.size() - 1);
  LiveOptions until;
  until.until_sigma_arcsec = target / u::arcsec;
  const LiveOutcome early = solve_log_live(q, until);
  EXPECT_EQ(early.end, LiveEnd::target_met);
  EXPECT_NEAR(early.outcome.solution.t_last_s, updates[j].t_s, 0.06);  // 20 Hz samples, stamped mid-interval

  LiveOptions upto;
  upto.max_duration_s = 100.0;
  const LiveOutcome cut = solve_log_live(q, upto);
  EXPECT_EQ(cut.end, LiveEnd::max_duration);
  EXPECT_NEAR(cut.outcome.solution.t_last_s - batch.solution.t_first_s, 100.0, 0.1);

  int polls = 0;
  LiveOptions stop;
  stop.stop = [&] { return ++polls > 1000; };
  EXPECT_EQ(solve_log_live(q, stop).end, LiveEnd::stopped);
}

// Strapdown inertial, kalman and auto: the final estimate is the batch solve (the same
// AlignmentSolver runs its finish); the live estimate is the forward filter after its warm-up of
// min_duration_s (60 s).
TEST(Online, StrapdownAlignmentFinalEqualsBatch) {
  for (unsigned seed : {12u, 13u}) {
    double heading = 0;
    const std::vector<LogSample> rec = strapdown_record(seed, 240, heading, seed == 13);  // 13: a swaying base
    for (AlignmentMethod m : {AlignmentMethod::inertial, AlignmentMethod::kalman, AlignmentMethod::automatic}) {
      for (bool model : {false, true}) {
        const StrapdownConfig cfg = nav_strapdown(model);
        AlignmentOptions ao;
        ao.method = m;
        AlignmentSolver batch(cfg, ao, "log");
        for (const auto& s : rec) batch.add(s);
        const AlignmentSolution b = batch.finish(static_cast<long>(rec.size()), rec.back().line);
        OnlineSolver online(cfg, ao, "log");
        const Pushed p = push_chunked(online, rec, 400 + 10 * seed + static_cast<unsigned>(m));
        const std::string what = fmt::format("seed {} {} model {}", seed, alignment_method_name(m), model);
        expect_same_solution(p.final, b.azimuth, what);
        expect_time_ordered(p.estimates, what);
        ASSERT_TRUE(online.heading()) << what;
        EXPECT_EQ(online.heading()->t_s, b.heading.t_s) << what;
        EXPECT_EQ(online.heading()->heading_rad, b.heading.heading_rad) << what;
        for (const auto& e : p.estimates) {
          if (e.t_s < 59.0) {
            EXPECT_EQ(e.state, OnlineState::warming_up) << what << " t " << e.t_s;
          }
          if (e.t_s > 62.0) {
            EXPECT_TRUE(e.valid) << what << " t " << e.t_s;
            EXPECT_EQ(e.method, "kalman-forward") << what;
          }
        }
      }
    }
  }
}

// The forward filter on still navigation-grade records (noise model given): at the end its sigma is
// within a factor 2 of the batch Kalman sigma (both see the same record and noise; the smoother's
// is the smaller), and its error is consistent with its sigma over the seeds: each |error| / sigma
// below 4 (p ~ 6e-5 per seed) and the mean of (error / sigma)^2 over S seeds inside the chi-square
// 0.001 and 0.999 quantiles of S dof over S.
TEST(Online, ForwardFilterSigmaIsHonest) {
  const int S = 8;
  double z2 = 0;
  for (int seed = 0; seed < S; ++seed) {
    double heading = 0;
    const std::vector<LogSample> rec = strapdown_record(700 + seed, 600, heading);
    const StrapdownConfig cfg = nav_strapdown(true);
    AlignmentOptions ao;
    ao.method = AlignmentMethod::kalman;
    OnlineSolver online(cfg, ao, "log");
    online.push(std::span<const LogSample>(rec));
    const OnlineEstimate e = online.estimate();
    const AzimuthSolution b = online.finish(static_cast<long>(rec.size()), rec.back().line);
    ASSERT_TRUE(e.valid);
    EXPECT_EQ(e.state, OnlineState::converging) << seed;
    const double batch_sigma = b.sigma_model_rad.value_or(b.sigma_residual_rad);
    EXPECT_GT(e.sigma_rad, 0.5 * batch_sigma) << seed;
    EXPECT_LT(e.sigma_rad, 2.0 * batch_sigma) << seed;
    const double z = wrap_pi(e.azimuth_rad - heading) / e.sigma_rad;
    EXPECT_LT(std::abs(z), 4.0) << seed;
    z2 += z * z;
  }
  EXPECT_GT(z2 / S, chi_square_quantile(0.001, S) / S);
  EXPECT_LT(z2 / S, chi_square_quantile(0.999, S) / S);
}

// Tactical and industrial grades (turn-on gyro biases of degrees per hour, near the 10.6 deg/h
// horizontal Earth rate at 45 deg): the warm-up fit can be degrees to tens of degrees off. The live
// filter's prior then follows the warm-up fit's own error and it relinearises as the estimate moves,
// so every live estimate it states lies within 4 sigma of the truth (a chi-square(1) value of 16 has
// p = 6e-5; 4 records x 15 correlated updates). Industrial: the heading stays the prior's (the
// bias exceeds what 15 min can separate), so no estimate is stated and the batch sigma says so.
TEST(Online, ForwardFilterIsHonestAtTacticalAndIndustrialGrade) {
  for (const char* grade : {"tactical", "industrial"}) {
    int stated = 0;
    for (int seed = 1; seed <= (std::string(grade) == "tactical" ? 4 : 1); ++seed) {
      SimulateImuRequest sim;
      sim.output = tmp(std::string(grade) + std::to_string(seed) + ".csv");
      sim.latitude_deg = 45.0;
      sim.heading_deg = 37.0 * seed;
      sim.duration_s = 900;
      sim.sample_rate_hz = 20;
      sim.seed = 40 + seed;
      sim.imu_grade = grade;
      simulate_imu(sim);
      SolveRequest q;
      q.log = sim.output;
      q.latitude_deg = 45.0;
      q.method = "kalman";
      q.imu_grade = grade;
      LiveOptions lo;
      lo.every_s = 60;
      lo.on_update = [&](const OnlineEstimate& e) {
        if (!e.valid) return;
        ++stated;
        EXPECT_LT(std::abs(wrap_pi(e.azimuth_rad - sim.heading_deg * u::deg)), 4.0 * e.sigma_rad)
            << grade << " seed " << seed << " t " << e.t_s << " sigma " << e.sigma_rad / u::deg;
      };
      const LiveOutcome live = solve_log_live(q, lo);
      // strapdown is not set: the record's increment columns say so (detect_strapdown)
      EXPECT_TRUE(live.outcome.schedule.starts_with("strapdown kalman")) << live.outcome.schedule;
      if (std::string(grade) == "industrial") {
        EXPECT_GT(total_sigma(live.outcome.solution), 10 * u::deg);
      }
      std::filesystem::remove(sim.output);
    }
    if (std::string(grade) == "tactical") {
      EXPECT_GT(stated, 40) << grade;
    } else {
      EXPECT_EQ(stated, 0) << grade;
    }
  }
}

// Strapdown logs (static and kalman): solve_log_live == solve_log, heading history included.
TEST(Online, SolveLogLiveEqualsSolveLogStrapdown) {
  ImuSimConfig c;
  c.latitude_rad = kLat;
  c.gravity_m_s2 = normal_gravity(kLat, 0);
  c.heading_rad = 1.1;
  c.duration_s = 180;
  c.sample_rate_hz = 50;
  c.arw_rad_sqrt_s = kArw;
  c.vrw_m_s_sqrt_s = kVrw;
  const std::string path = tmp("imu.csv");
  simulate_imu_log(c, path);
  for (const char* method : {"static", "kalman", "auto"}) {
    SolveRequest q;
    q.log = path;
    q.latitude_deg = kLat / u::deg;
    q.settings.strapdown = true;
    q.method = method;
    q.imu_grade = "navigation";
    const SolveOutcome batch = solve_log(q);
    long updates = 0;
    LiveOptions lo;
    lo.on_update = [&](const OnlineEstimate& e) {
      ++updates;
      if (e.t_s > 61.0) {
        EXPECT_TRUE(e.valid) << method << " " << e.t_s;
      }
    };
    const LiveOutcome live = solve_log_live(q, lo);
    EXPECT_EQ(live.end, LiveEnd::input_end);
    expect_same_solution(live.outcome.solution, batch.solution, method);
    EXPECT_EQ(live.outcome.schedule, batch.schedule);
    EXPECT_EQ(live.outcome.noise_source, batch.noise_source);
    ASSERT_TRUE(live.outcome.heading && batch.heading);
    EXPECT_EQ(live.outcome.heading->heading_rad, batch.heading->heading_rad);
    EXPECT_EQ(live.outcome.heading->forward_sigma_rad, batch.heading->forward_sigma_rad);
    EXPECT_NEAR(double(updates), 180.0, 1.0) << method;
  }
}

// A bad line ends the live solve with input_error, naming the line; the outcome is the solve of the
// rows before it (solve_log of the file cut there).
TEST(Online, BadLineEndsWithInputError) {
  SingleAxisConfig cfg;
  const std::string good = tmp("good.csv"), bad = tmp("bad.csv"), cut = tmp("cut.csv");
  indexed_record(21, cfg, good);
  std::ifstream in(good);
  std::ofstream b(bad), k(cut);
  std::string line;
  long n = 0;
  while (std::getline(in, line)) {
    ++n;
    if (n == 2001) b << "1e9,oops,0\n";
    b << line << "\n";
    if (n <= 2000) k << line << "\n";
  }
  b.close();
  k.close();
  SolveRequest q;
  q.latitude_deg = 45.0;
  q.schedule = "four-position";
  q.log = bad;
  EXPECT_THROW(solve_log(q), Error);
  const LiveOutcome live = solve_log_live(q, LiveOptions{});
  EXPECT_EQ(live.end, LiveEnd::input_error);
  EXPECT_NE(live.input_error.find("2001"), std::string::npos) << live.input_error;
  q.log = cut;
  const SolveOutcome before = solve_log(q);
  EXPECT_TRUE(same(live.outcome.solution.azimuth_rad, before.solution.azimuth_rad));
  EXPECT_EQ(live.outcome.solution.samples_used, before.solution.samples_used);
}
