// The residual bars of `solve --plot` and the multi-channel Allan plot (report/allan_report.hpp allan_plot_channels) as people read it: a
// gyro triad and an accelerometer triad drawn from Meridian's own noise generator, the SVG's text
// checked for the axis labels, the channel names and the fitted values in the key, the latter
// against the noise that was put in. gnuplot (a dependency) must be on PATH.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "meridian/allan/allan.hpp"
#include "meridian/allan/allan_analysis.hpp"
#include "meridian/allan/gyro_allan.hpp"
#include "meridian/core/error.hpp"
#include "meridian/core/units.hpp"
#include "meridian/model/noise_model.hpp"
#include "meridian/report/allan_report.hpp"
#include "meridian/report/plot.hpp"
#include "meridian/model/scenario.hpp"
#include "meridian/report/run_report.hpp"
#include "meridian/sim/simulate.hpp"
#include "meridian/sim/stochastic_noise.hpp"
#include "meridian/solve/solve_request.hpp"

using namespace meridian;
namespace fs = std::filesystem;
namespace u = meridian::units;

namespace {

bool have_gnuplot() {
  const char* path = std::getenv("PATH");
  std::stringstream dirs(path ? path : "");
  for (std::string d; std::getline(dirs, d, ':');)
    if (!d.empty() && ::access((fs::path(d) / "gnuplot").c_str(), X_OK) == 0) return true;
  return false;
}

// The text of an SVG (every <text> element's content, tags removed, entities decoded), one line each.
std::string svg_text(const fs::path& p) {
  std::ifstream f(p);
  const std::string svg((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  std::string out;
  const std::regex text("<text[^>]*>([\\s\\S]*?)</text>");
  for (std::sregex_iterator it(svg.begin(), svg.end(), text), end; it != end; ++it) {
    std::string t = std::regex_replace((*it)[1].str(), std::regex("<[^>]*>"), "");
    for (const auto& [e, c] : std::vector<std::pair<std::string, std::string>>{
             {"&lt;", "<"}, {"&gt;", ">"}, {"&quot;", "\""}, {"&apos;", "'"}, {"&amp;", "&"}})
      for (std::size_t k = t.find(e); k != std::string::npos; k = t.find(e, k + c.size())) t.replace(k, e.size(), c);
    out += t + "\n";
  }
  return out;
}

struct Channel {
  allan::AllanAnalysis analysis;
  std::optional<allan::GyroNoiseFit> fit;
};

// White noise of density n_si (unit/√s) at 100 Hz for 2e5 samples: the Allan deviation n/√τ
// (IEEE Std 952 Annex C), and its OADEV analysis at octave τ with the IEEE 952 fit.
Channel white_channel(double n_si, std::uint64_t seed) {
  NoiseModel m;
  m.arw_rad_sqrt_s = n_si;
  auto noise = make_gyro_noise(m, seed);
  noise->begin_sequence(1);
  const std::size_t n = 200000;
  const double dt = 0.01;
  std::vector<double> t(n), y(n, 0.0);
  for (std::size_t i = 0; i < n; ++i) t[i] = (static_cast<double>(i) + 0.5) * dt;
  noise->add(0, t, dt, y);
  const allan::PhaseRecord x = allan::phase_from_rate(std::move(y), dt);
  Channel c;
  c.analysis = allan::analyse(x, {allan::Estimator::oadev}, allan::parse_tau_set("octave"), 0.683);
  c.fit = allan::fit_gyro_noise(x, c.analysis, allan::default_gyro_fit_options());
  return c;
}

// The values after "<prefix> = " in the text, in order.
std::vector<double> values_after(const std::string& text, const std::string& prefix) {
  std::vector<double> v;
  const std::regex rx(prefix + " = ([-+0-9.eE]+)");
  for (std::sregex_iterator it(text.begin(), text.end(), rx), end; it != end; ++it) v.push_back(std::stod((*it)[1]));
  return v;
}

class AllanPlotChannels : public ::testing::Test {
 protected:
  void SetUp() override {
    // gnuplot is a dependency (gnuplot-nox, scripts/setup.sh): without it these tests fail, not skip.
    ASSERT_TRUE(have_gnuplot()) << "gnuplot is not on PATH: install gnuplot-nox (scripts/setup.sh)";
    // MERIDIAN_TEST_PLOT_DIR keeps the pictures there, to look at them.
    const char* keep = std::getenv("MERIDIAN_TEST_PLOT_DIR");
    keep_ = keep && *keep;
    dir_ = keep_ ? fs::path(keep) : fs::temp_directory_path() / ("meridian-test-plots-" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override {
    std::error_code ec;
    if (!dir_.empty() && !keep_) fs::remove_all(dir_, ec);
  }
  fs::path dir_;
  bool keep_ = false;
};

}  // namespace

TEST(PlotText, UnitLabels) {
  EXPECT_EQ(unit_label("m/s^2"), "m/s²");
  EXPECT_EQ(unit_label("deg/h/sqrt(h)"), "deg/h/√h");
  EXPECT_EQ(unit_label("arcmin^2/h^3"), "arcmin²/h³");
  EXPECT_EQ(unit_label("deg/h"), "deg/h");
  EXPECT_EQ(gp_text("imu_rad_s.txt"), "'imu_rad_s.txt' noenhanced");
}

TEST_F(AllanPlotChannels, GyroTriadInDegPerHour) {
  // N of 0.005, 0.01, 0.02 deg/√h; each fitted N from 2e5 samples is good to well under 5 %
  // (the OADEV at tau0 alone has edf ~ 1e5, a relative sigma of 0.2 %; the fit pools 17 octaves).
  const double n_dpsh[] = {0.005, 0.01, 0.02};
  std::vector<Channel> ch;
  for (int k = 0; k < 3; ++k) ch.push_back(white_channel(n_dpsh[k] * u::deg_per_sqrt_h, 11 + k));
  allan::AllanUnits dph{"deg/h", u::deg_per_h, "deg", u::deg};
  std::vector<AllanPlotChannel> plot;
  const char* names[] = {"gyro x", "gyro y", "gyro z"};
  for (int k = 0; k < 3; ++k) plot.push_back({names[k], ch[k].analysis, dph, &*ch[k].fit});
  const fs::path out = dir_ / "triad.svg";
  allan_plot_channels(out.string(), plot, "imu_triad_2024.csv gyros");
  const std::string text = svg_text(out);
  for (const char* want : {"gyro x", "gyro y", "gyro z", "Allan deviation (deg/h)", "averaging time τ (s)",
                           "gyro x IEEE 952 fit", "imu_triad_2024.csv gyros", "68.3 % confidence interval"})
    EXPECT_NE(text.find(want), std::string::npos) << want << " missing from:\n" << text;
  EXPECT_EQ(text.find("{/Symbol"), std::string::npos);

  // With the terms: one "angle random walk N = ... deg/√h" per channel, the values put in.
  AllanPlotOptions terms;
  terms.fit_lines = AllanPlotOptions::FitLines::terms;
  const fs::path out2 = dir_ / "triad_terms.svg";
  allan_plot_channels(out2.string(), plot, "gyros", terms);
  const std::string t2 = svg_text(out2);
  const std::vector<double> n = values_after(t2, "angle random walk N");
  ASSERT_EQ(n.size(), 3u) << t2;
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(n[k], n_dpsh[k], 0.05 * n_dpsh[k]) << names[k];
  EXPECT_NE(t2.find("deg/√h"), std::string::npos);
}

TEST_F(AllanPlotChannels, AccelerometerTriadInMetresPerSecondSquared) {
  // Velocity random walk 0.01 m/s/√h = 1.667e-4 m/s/√s on x and y, 0.02 on z.
  const double vrw[] = {0.01 / 60, 0.01 / 60, 0.02 / 60};
  std::vector<Channel> ch;
  for (int k = 0; k < 3; ++k) ch.push_back(white_channel(vrw[k], 21 + k));
  allan::AllanUnits ms2{"m/s^2", 1.0, "m/s", 1.0};
  std::vector<AllanPlotChannel> plot;
  const char* names[] = {"accel x", "accel y", "accel z"};
  for (int k = 0; k < 3; ++k) plot.push_back({names[k], ch[k].analysis, ms2, &*ch[k].fit});
  AllanPlotOptions terms;
  terms.fit_lines = AllanPlotOptions::FitLines::terms;
  const fs::path out = dir_ / "accel.svg";
  allan_plot_channels(out.string(), plot, "accelerometers", terms);
  const std::string text = svg_text(out);
  EXPECT_NE(text.find("Allan deviation (m/s²)"), std::string::npos) << text;
  EXPECT_EQ(text.find("m/s^2"), std::string::npos) << text;
  const std::vector<double> n = values_after(text, "velocity random walk N");
  ASSERT_EQ(n.size(), 3u) << text;
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(n[k], vrw[k], 0.05 * vrw[k]) << names[k];
  EXPECT_NE(text.find("m/s/√s"), std::string::npos) << text;
}

TEST_F(AllanPlotChannels, RefusesMixedUnitsAndTooManyChannels) {
  const Channel c = white_channel(1e-4, 31);
  allan::AllanUnits rad{"rad/s", 1.0, "rad", 1.0}, ms2{"m/s^2", 1.0, "m/s", 1.0};
  const fs::path out = dir_ / "never.svg";
  EXPECT_THROW(allan_plot_channels(out.string(),
                                   {{"gyro x", c.analysis, rad, nullptr}, {"accel x", c.analysis, ms2, nullptr}}, "t"),
               Error);
  std::vector<AllanPlotChannel> seven;
  for (int k = 0; k < 7; ++k) seven.push_back({"c", c.analysis, rad, nullptr});
  EXPECT_THROW(allan_plot_channels(out.string(), seven, "t"), Error);
  EXPECT_FALSE(fs::exists(out));
}

// The bars of `solve --plot` under a noise model are each residual's 1 sigma, sqrt diag(C - J P J').
// With one degree of freedom the residual vector is z s, Cov r = s s' with s' C^-1 s = 1 (the trace
// of the C^-1-projection is its rank), so every (r_k / sigma_k)^2 equals chi-square = z^2: a check
// from the geometry of GLS, not from the formula. Four positions, bias and drift fitted: 1 dof.
TEST(SolvePlotBars, ResidualSigmaUnderTheNoiseModel) {
  const std::string toml = R"(
[site]
latitude_deg = 45.0
longitude_deg = 10.0
[gyro.noise.white]
arw_dpsh = 0.002
[gyro.noise.gauss_markov]
preset = "production"
[schedule]
positions = "four-position"
dwell_s = 150
slew_s = 10
sample_rate_hz = 10
)";
  const Scenario sc = parse_scenario(toml, "<plot-bars>");
  const fs::path dir = fs::temp_directory_path() / ("meridian-test-bars-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const auto gen = make_gyro_noise(sc.noise, 1972);
  for (int run = 0; run < 5; ++run) {
    SimulationOptions opt;
    opt.keep_samples = true;
    opt.noise = gen.get();
    const SimulationResult sim = simulate(sc, opt);
    const std::string log = (dir / "log.csv").string();
    write_sample_log(log, sc, sim);
    SolveRequest q;
    q.log = log;
    q.scenario_data = sc;
    q.fit_drift = true;
    const AzimuthSolution s = solve_log(q).solution;
    ASSERT_EQ(s.dof, 1);
    ASSERT_EQ(s.dwells.size(), 4u);
    EXPECT_GT(s.chi2, 1e-12);  // a realisation, not an exact fit
    for (const auto& d : s.dwells) {
      ASSERT_TRUE(d.residual_sigma_model_rad_s.has_value());
      const double z = d.residual_rad_s / *d.residual_sigma_model_rad_s;
      EXPECT_NEAR(z * z, s.chi2, 1e-6 * std::max(1.0, s.chi2)) << "run " << run << " position " << d.index;
    }
  }
  std::error_code ec;
  fs::remove_all(dir, ec);
}
