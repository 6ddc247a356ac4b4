// Schedule design: estimator weights and variances against closed forms, and the chosen schedule
// checked by a sample-level Monte Carlo of the real simulator and noise generator.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "meridian/sim/stochastic_noise.hpp"
#include "meridian/design/design.hpp"
#include "meridian/design/montecarlo.hpp"
#include "meridian/design/optimize.hpp"
#include "meridian/design/requests.hpp"
#include "meridian/design/gyrocompass.hpp"
#include "meridian/design/error_budget.hpp"
#include "meridian/design/noise_budget.hpp"
#include "meridian/sim/simulate.hpp"
#include "meridian/core/error.hpp"
#include "meridian/core/units.hpp"
#include "meridian/report/run_report.hpp"

using namespace meridian;
namespace u = meridian::units;

namespace {
Scenario base(double lat_deg, double arw_dpsh) {
  Scenario sc;
  sc.source = "test";
  sc.site.latitude_rad = sc.site.latitude_used_rad = lat_deg * u::deg;
  sc.site.gravity_m_s2 = u::g0;
  sc.earth = {u::earth_rate, 0, 0};
  sc.noise.arw_rad_sqrt_s = arw_dpsh * u::deg_per_sqrt_h;
  sc.schedule = four_position_schedule(100.0, 0.0, 1.0);
  return sc;
}
}  // namespace

TEST(Design, OlsOnTheReportsFourPositionsIsTheReportsDifference) {
  Scenario sc = base(45.0, 0.01);
  sc.noise.gauss_markov = {gauss_markov_preset("production")};
  const AzimuthVariance v = azimuth_variance(sc, DesignEstimator::ols);
  const double c = std::cos(45 * u::deg) * u::earth_rate;
  const double s[4] = {1, -1, 1, -1};
  for (int k = 0; k < 4; ++k) EXPECT_NEAR(v.weights[k], -s[k] / (4 * c), 1e-9 / c);
  // Same variance as the noise budget of the report's estimator (independent weights, same covariance).
  EXPECT_NEAR(v.variance_rad2, noise_budget(sc).random_total_variance_rad2, 1e-9 * v.variance_rad2);
  EXPECT_LE(v.crb_variance_rad2, v.variance_rad2 * (1 + 1e-12));
}

TEST(Design, WhiteNoiseClosedForms) {
  const double arw = 0.02, d = 200.0, lat = 30.0;
  const double q = arw * u::deg_per_sqrt_h, c = std::cos(lat * u::deg) * u::earth_rate;
  Scenario sc = base(lat, arw);
  // Two positions (IRA E, W): W = (m1 - m2)/2, Var = q^2/(2d)  =>  sigma_A^2 = q^2 / (2 d c^2).
  sc.schedule = make_family_schedule(ScheduleFamily::two_position, d, 0.0, 1.0);
  EXPECT_NEAR(azimuth_variance(sc, DesignEstimator::ols).variance_rad2, q * q / (2 * d * c * c),
              1e-9 * q * q / (d * c * c));
  // Eight positions at 45 deg steps: sum sin^2 = 4, bias orthogonal  =>  q^2 / (4 d c^2); CRB equal (white).
  sc.schedule = make_family_schedule(ScheduleFamily::eight_position, d, 0.0, 1.0);
  const AzimuthVariance v8 = azimuth_variance(sc, DesignEstimator::ols);
  EXPECT_NEAR(v8.variance_rad2, q * q / (4 * d * c * c), 1e-9 * q * q / (d * c * c));
  EXPECT_NEAR(v8.crb_variance_rad2, v8.variance_rad2, 1e-9 * v8.variance_rad2);
  // Carousel, one revolution of T: Var = q^2 / (T c^2 / 2) / sinc^2 with 36 bins.
  const double T = 720.0, h = u::pi / 36, sinc = std::sin(h) / h;
  sc.schedule = make_family_schedule(ScheduleFamily::carousel, T, 0.0, 36.0 / 20.0);  // 20 s bins, whole samples
  EXPECT_NEAR(azimuth_variance(sc, DesignEstimator::ols).variance_rad2, 2 * q * q / (T * c * c * sinc * sinc),
              1e-6 * q * q / (T * c * c));
}

TEST(Design, GlsReachesTheBoundAndBeatsOlsUnderCorrelatedDrift) {
  Scenario sc = base(45.0, 0.002);
  GaussMarkovTerm gm;
  gm.psd_rad2_s3 = 1e-17;
  gm.correlation_time_s = 300.0;  // correlated over a dwell: weighting helps
  sc.noise.gauss_markov = {gm};
  sc.schedule = make_family_schedule(ScheduleFamily::eight_position, 120.0, 10.0, 1.0);
  const AzimuthVariance ols = azimuth_variance(sc, DesignEstimator::ols);
  const AzimuthVariance gls = azimuth_variance(sc, DesignEstimator::gls);
  EXPECT_NEAR(gls.variance_rad2, gls.crb_variance_rad2, 1e-9 * gls.variance_rad2);
  EXPECT_LT(gls.variance_rad2, ols.variance_rad2 * 0.999);
}

TEST(Design, ChosenScheduleMeetsTheTargetInMonteCarloAndTheShorterOneDoesNot) {
  Scenario sc = base(45.0, 0.01);
  sc.noise.gauss_markov = {gauss_markov_preset("production")};
  sc.schedule.slew_s = 10.0;
  DesignOptions opt;
  opt.families = {ScheduleFamily::two_position, ScheduleFamily::four_position, ScheduleFamily::eight_position};
  opt.points_per_decade = 12;  // grid steps of 21 % in time: ~10 % in sigma, resolvable by the Monte Carlo below
  const double target = 200.0 * u::arcsec;
  const DesignResult r = design_schedule(sc, target, opt);
  ASSERT_TRUE(r.best.has_value());
  ASSERT_TRUE(r.best_rejected.has_value());
  EXPECT_LE(r.best->sigma_rad, target);
  EXPECT_GT(r.best_rejected->sigma_rad, target);

  // Monte Carlo with the sample-level simulator: the linearised estimator g . (m - m0).
  auto mc_sigma = [&](const DesignPoint& p, std::uint64_t seed) {
    Scenario s = sc;
    s.schedule =
        make_family_schedule(p.family, p.dwell_s, sc.schedule.slew_s, sc.schedule.sample_rate_hz, p.revolutions);
    const AzimuthVariance v = azimuth_variance(s, DesignEstimator::ols);
    const std::vector<double> m0 = simulate(s).position_rates_rad_s;
    auto noise = make_gyro_noise(s.noise, seed);
    SimulationOptions o;
    o.noise = noise.get();
    const int n = 6000;
    double sum2 = 0;
    for (int i = 0; i < n; ++i) {
      const std::vector<double> m = simulate(s, o).position_rates_rad_s;
      double e = 0;
      for (std::size_t k = 0; k < m.size(); ++k) e += v.weights[k] * (m[k] - m0[k]);
      sum2 += e * e;  // the mean error is zero: no deterministic source
    }
    return std::sqrt(sum2 / n);
  };
  // Relative std of a sigma estimate from n = 6000 zero-mean draws: 1/sqrt(2n) = 0.9 %; allow 4 of them.
  const double tol = 4.0 / std::sqrt(2.0 * 6000);
  const double s_best = mc_sigma(*r.best, 11), s_rej = mc_sigma(*r.best_rejected, 12);
  EXPECT_NEAR(s_best / r.best->sigma_rad, 1.0, tol);
  EXPECT_LT(s_best, target * (1 + tol));
  EXPECT_NEAR(s_rej / r.best_rejected->sigma_rad, 1.0, tol);
  EXPECT_GT(s_rej, target);
}

TEST(Design, SaysWhyWhenNothingMeetsTheTarget) {
  Scenario sc = base(45.0, 0.5);  // a poor MEMS gyro
  sc.noise.rrw_rad_s32 = 5.0 * u::deg_per_h / 60.0;
  DesignOptions opt;
  opt.max_total_s = 3600;
  const DesignResult r = design_schedule(sc, 1.0 * u::arcsec, opt);
  EXPECT_FALSE(r.best.has_value());
  EXPECT_NE(r.reason.find("smallest 1 sigma"), std::string::npos);
}

// Among schedules of the same length the lower sigma wins. The report's production gyro alone (GM
// drift, k = 24 h) at 45°: at the shortest length considered (40 s) two positions give 2.666″ and the
// report's four 1.333″ (white-noise-free GM drift: the four-position difference halves the error of a
// drift that is nearly constant over 40 s, sigma_4 = sigma_2 / 2). The four positions must be chosen.
TEST(Design, TieOnLengthGoesToTheLowerSigma) {
  Scenario sc = base(45.0, 0.0);
  sc.noise.gauss_markov = {gauss_markov_preset("production")};
  DesignOptions opt;
  opt.families = {ScheduleFamily::two_position, ScheduleFamily::four_position};
  const DesignResult r = design_schedule(sc, 3.0 * u::arcsec, opt);
  ASSERT_TRUE(r.best);
  EXPECT_EQ(r.best->family, ScheduleFamily::four_position);
  EXPECT_NEAR(r.best->total_s, 40.0, 1e-9);
  EXPECT_NEAR(r.curves[0].front().sigma_rad / r.curves[1].front().sigma_rad, 2.0, 0.01);
}

// The scenario's own schedule is evaluated beside the families, by the same estimator: a scenario
// whose schedule is the four-position preset (150 s dwells, T = 600 s) has the sigma of the
// four-position family point at a fixed total time of 600 s (two construction paths, one number).
TEST(Design, ScenarioScheduleAndFixedTotalTime) {
  Scenario sc = base(45.0, 0.005);
  sc.noise.gauss_markov = {gauss_markov_preset("production")};
  sc.schedule = four_position_schedule(150.0, 0.0, 1.0);
  DesignOptions opt;
  opt.total_s = 600.0;
  opt.estimator = DesignEstimator::gls;
  const DesignResult r = design_schedule(sc, 1000.0 * u::arcsec, opt);  // every point meets it
  EXPECT_NEAR(r.scenario_schedule.total_s, 600.0, 1e-9);
  EXPECT_EQ(r.scenario_schedule.positions, 4);
  const auto four = std::find_if(r.curves.begin(), r.curves.end(), [](const auto& c) {
    return !c.empty() && c.front().family == ScheduleFamily::four_position;
  });
  ASSERT_NE(four, r.curves.end());
  ASSERT_EQ(four->size(), 1u);  // one length only
  EXPECT_NEAR(four->front().total_s, 600.0, 1e-9);
  EXPECT_NEAR(four->front().sigma_rad, r.scenario_schedule.sigma_rad, 1e-9 * r.scenario_schedule.sigma_rad);
  ASSERT_TRUE(r.best);  // the lowest sigma at 600 s, every family evaluated there
  for (const auto& c : r.curves)
    for (const auto& p : c) EXPECT_GE(p.sigma_rad, r.best->sigma_rad * (1 - 1e-12));
}

// design --optimize: for white noise plus the report's production Gauss-Markov drift, 5 s slews, at
// a fixed 600 s, the optimised table schedule is never worse than the indexed families at that
// length, beats the report's four positions, and the scenario written with it is confirmed by the
// sample-level Monte Carlo (20,000 trials; the spread of the estimator within 5 % of its exact
// sigma: the Monte Carlo sigma's own relative std is 1/sqrt(2 n) = 0.5 %).
TEST(Design, OptimisedScheduleConfirmedByMonteCarlo) {
  const std::string text = R"(
[site]
latitude_deg = 45.0
longitude_deg = 0.0
[gyro.noise.white]
arw_dpsh = 0.002
[gyro.noise.gauss_markov]
preset = "production"
[schedule]
positions = "four-position"
dwell_s = 146.0
slew_s = 5.0
sample_rate_hz = 2.0
)";
  const Scenario sc = parse_scenario(text, "<optimise>");
  const OptimizedSchedule o = optimize_schedule(sc, 600.0, DesignEstimator::gls);
  EXPECT_NEAR(o.total_s, 600.0, 1e-9);
  EXPECT_GT(o.gain_vs_four_position, 1.0);
  DesignOptions opt;
  opt.estimator = DesignEstimator::gls;
  opt.total_s = 600.0;
  opt.families = {ScheduleFamily::two_position, ScheduleFamily::four_position, ScheduleFamily::eight_position};
  const DesignResult fam = design_schedule(sc, INFINITY, opt);
  for (const auto& c : fam.curves)
    for (const auto& p : c) EXPECT_LE(o.sigma_rad, p.sigma_rad * (1 + 1e-9)) << to_string(p.family);
  const Scenario written = parse_scenario(scenario_with_schedule(text, o), "<written>");
  EXPECT_NEAR(written.schedule.total_s(), o.total_s, 1e-9);
  MonteCarloOptions mc;
  mc.trials = 20000;
  mc.seed = 11;
  mc.threads = 2;
  mc.estimator = AzimuthEstimator::gls;
  const MonteCarloResult r = run_montecarlo(written, mc);
  EXPECT_NEAR(std::sqrt(r.exact_variance_rad2), o.sigma_rad, 1e-6 * o.sigma_rad);
  EXPECT_NEAR(std::sqrt(r.error_variance_rad2) / o.sigma_rad, 1.0, 0.05);
}

// The estimator's full covariance (G S G^T) on the report's four positions under white noise: the
// dwell means have variance N^2 / dwell each, so the bias (their mean, by symmetry of the positions)
// has sigma N / (2 sqrt(dwell)), uncorrelated with the azimuth; the design JSON reports both.
TEST(Design, EstimatorCovarianceClosedForm) {
  const Scenario sc = base(45.0, 0.01);  // four positions, 100 s dwells
  const AzimuthVariance v = azimuth_variance(sc, DesignEstimator::ols);
  ASSERT_EQ(v.covariance.rows(), 2);
  const double N = 0.01 * u::deg_per_sqrt_h;
  EXPECT_NEAR(std::sqrt(v.covariance(1, 1)), N / (2 * std::sqrt(100.0)), 1e-9 * N);
  EXPECT_NEAR(v.covariance(0, 1) / std::sqrt(v.covariance(0, 0) * v.covariance(1, 1)), 0.0, 1e-9);
  EXPECT_NEAR(v.covariance(0, 0), v.variance_rad2, 1e-12 * v.variance_rad2);
}

// The requests (design/requests.hpp): fields in the units of their names give the results of the
// SI calls they stand for, and their errors name the fields.
TEST(Requests, DesignTargetInArcsecIsTheSiDesign) {
  Scenario sc = base(45.0, 0.01);
  DesignRequest r;
  r.scenario_data = sc;
  r.target_arcsec = 300;
  r.estimator = "gls";
  r.families = {"two-position", "eight-position"};
  r.max_total_s = 7200;
  const DesignOutcome d = run_design(r);
  DesignOptions opt;
  opt.estimator = DesignEstimator::gls;
  opt.families = {ScheduleFamily::two_position, ScheduleFamily::eight_position};
  opt.max_total_s = 7200;
  const DesignResult si = design_schedule(sc, 300 * u::arcsec, opt);
  ASSERT_TRUE(si.best.has_value());
  ASSERT_TRUE(d.result.best.has_value());
  EXPECT_EQ(d.result.best->family, si.best->family);
  EXPECT_DOUBLE_EQ(d.result.best->total_s, si.best->total_s);
  EXPECT_DOUBLE_EQ(d.result.best->sigma_rad, si.best->sigma_rad);
  EXPECT_LE(d.result.best->sigma_rad, 300 * u::arcsec);
  EXPECT_DOUBLE_EQ(d.result.target_rad, 300 * u::arcsec);
}

TEST(Requests, BudgetAndMonteCarloAreTheirSiCalls) {
  Scenario sc = base(30.0, 0.02);
  sc.noise.gauss_markov = {gauss_markov_preset("production")};
  BudgetRequest b;
  b.scenario_data = sc;
  b.estimator = "gls";
  const BudgetOutcome bo = run_budget(b);
  EXPECT_DOUBLE_EQ(bo.noise.random_total_variance_rad2,
                   noise_budget(sc, AzimuthEstimator::gls).random_total_variance_rad2);
  b.estimator.clear();  // the schedule's default: the report's difference on its four positions
  EXPECT_DOUBLE_EQ(run_budget(b).noise.random_total_variance_rad2, noise_budget(sc).random_total_variance_rad2);

  MonteCarloRequest m;
  m.scenario_data = sc;
  m.trials = 400;
  m.seed = 3;
  m.method = "dwell-means";
  m.estimator = "ols";
  const MonteCarloOutcome mo = run_montecarlo(m);
  MonteCarloOptions opt;
  opt.trials = 400;
  opt.seed = 3;
  opt.method = McMethod::dwell_means;
  opt.estimator = AzimuthEstimator::ols;
  const MonteCarloResult si = run_montecarlo(sc, opt);
  EXPECT_DOUBLE_EQ(mo.result.error_mean_rad, si.error_mean_rad);
  EXPECT_DOUBLE_EQ(mo.result.error_variance_rad2, si.error_variance_rad2);
  // And the spread is the exact variance within its 95 % interval (chi-square, 399 dof: +-14 %).
  EXPECT_NEAR(mo.result.error_variance_rad2 / mo.result.exact_variance_rad2, 1.0, 0.2);
}

TEST(Requests, SimulationDrawsTheSeedsNoise) {
  Scenario sc = base(45.0, 0.01);
  SimulationRequest r;
  r.scenario_data = sc;
  r.seed = 11;
  const SimulationOutcome a = run_simulation(r);
  SimulationOptions opt;
  auto noise = make_gyro_noise(sc.noise, 11);
  opt.noise = noise.get();
  const GyrocompassRun si = run_gyrocompass(sc, opt);
  ASSERT_TRUE(a.run.e2_realised_rad.has_value());
  EXPECT_DOUBLE_EQ(*a.run.e2_realised_rad, *si.e2_realised_rad);
  EXPECT_EQ(a.seed, std::optional<std::uint64_t>(11));
  r.no_noise = true;
  const SimulationOutcome clean = run_simulation(r);
  EXPECT_FALSE(clean.seed.has_value());
  EXPECT_FALSE(clean.run.e2_realised_rad.has_value());
  // The demo: the embedded scenario with the fixed seed.
  EXPECT_EQ(demo_request().seed, kDemoSeed);
  EXPECT_TRUE(demo_request().scenario_data.has_value());
}

TEST(Requests, ErrorsNameTheFields) {
  const auto field_of = [](const DesignRequest& r) -> std::string {
    try {
      run_design(r);
    } catch (const Error& e) {
      return e.field();
    }
    return "(no error)";
  };
  DesignRequest r;
  r.scenario_data = base(45.0, 0.01);
  EXPECT_EQ(field_of(r), "target_arcsec");
  r.target_arcsec = 30;
  r.estimator = "report";
  EXPECT_EQ(field_of(r), "estimator");
  r.estimator = "ols";
  r.write_scenario = "x.toml";
  EXPECT_EQ(field_of(r), "write_scenario");
}

// What simulate and demo print (report/run_report.hpp run_output): the run's own seed is the one
// drawn (the demo's fixed seed for the demo), shown in the JSON object or the table.
TEST(Requests, RunOutputShowsTheSeedDrawn) {
  const SimulationOutcome r = run_simulation(demo_request());
  ASSERT_TRUE(r.seed.has_value());
  EXPECT_EQ(*r.seed, kDemoSeed);
  EXPECT_EQ(run_output(r, true), run_json(r.scenario, r.run, kDemoSeed) + "\n");
  EXPECT_EQ(run_output(r, false), run_table(r.scenario, r.run, kDemoSeed));
  SimulationRequest quiet = demo_request();
  quiet.no_noise = true;
  const SimulationOutcome q = run_simulation(quiet);
  EXPECT_FALSE(q.seed.has_value());  // nothing drawn: no seed to show
  EXPECT_EQ(run_output(q, false), run_table(q.scenario, q.run));
}
