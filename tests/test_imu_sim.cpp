// The strapdown IMU simulator's sensor errors per axis (model/imu_errors.hpp, sim/imu_sensor.hpp,
// sim/imu_sim.hpp) and the streaming writers (io::AtomicFileStream, sim/sample_log.hpp): the
// noise of each axis against its closed-form variance and Allan floor, scale factor and
// misalignment against the closed-form Earth rate, the truth header, and what an interrupted run
// leaves behind.
#include <gtest/gtest.h>

#include <charconv>
#include <cmath>
#include <cstring>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <unistd.h>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "meridian/allan/allan.hpp"
#include "meridian/allan/allan_stats.hpp"
#include "error_of.hpp"
#include "meridian/core/error.hpp"
#include "meridian/core/units.hpp"
#include "meridian/io/atomic_file.hpp"
#include "meridian/io/number_text.hpp"
#include "meridian/model/imu_errors.hpp"
#include "meridian/model/imu_grade.hpp"
#include "meridian/model/scenario.hpp"
#include "meridian/model/earth.hpp"
#include "meridian/sim/imu_motion.hpp"
#include "meridian/sim/imu_request.hpp"
#include "meridian/sim/imu_sensor.hpp"
#include "meridian/sim/imu_sim.hpp"
#include "meridian/sim/sample_log.hpp"
#include "meridian/sim/simulate.hpp"
#include "meridian/sim/stochastic_noise.hpp"
#include "meridian/version.hpp"
#include "temp_dir.hpp"

using namespace meridian;
namespace u = meridian::units;
namespace fs = std::filesystem;

namespace {

using meridian::test::tmp;

bool leftovers(const std::string& path) {
  const fs::path p(path);
  for (const auto& e : fs::directory_iterator(p.parent_path()))
    if (e.path().filename().string().rfind(p.filename().string(), 0) == 0) return true;
  return false;
}

struct Record {
  std::vector<std::string> header;          // the "# " lines, without the prefix
  std::vector<std::array<double, 7>> rows;  // time_s, dtheta x y z, dv x y z
};

Record read_record(const std::string& path) {
  std::ifstream in(path);
  Record r;
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("# ", 0) == 0) {
      r.header.push_back(line.substr(2));
      continue;
    }
    if (line.rfind("time_s", 0) == 0) continue;
    std::array<double, 7> v{};
    const char* p = line.c_str();
    for (double& x : v) {
      char* e = nullptr;
      x = std::strtod(p, &e);
      p = *e == ',' ? e + 1 : e;
    }
    r.rows.push_back(v);
  }
  return r;
}

std::map<std::string, std::string> header_keys(const Record& r) {
  std::map<std::string, std::string> m;
  for (const auto& l : r.header) {
    const auto eq = l.find(" = ");
    if (eq != std::string::npos) m[l.substr(0, eq)] = l.substr(eq + 3);
  }
  return m;
}

// Closed form (Titterton & Weston 2004, Eq. 3.47): C_b^n of Z-Y-X Euler angles (heading psi,
// pitch theta, roll phi) of the FRD body; Earth rate in NED w_ie_n = W (cos L, 0, -sin L).
std::array<double, 3> earth_rate_frd(double lat, double psi, double theta, double phi) {
  const double cps = std::cos(psi), sps = std::sin(psi), ct = std::cos(theta), st = std::sin(theta);
  const double cph = std::cos(phi), sph = std::sin(phi);
  const double C[3][3] = {{ct * cps, -cph * sps + sph * st * cps, sph * sps + cph * st * cps},
                          {ct * sps, cph * cps + sph * st * sps, -sph * cps + cph * st * sps},
                          {-st, sph * ct, cph * ct}};
  const double w[3] = {u::earth_rate * std::cos(lat), 0.0, -u::earth_rate * std::sin(lat)};
  std::array<double, 3> b{};
  for (int i = 0; i < 3; ++i) b[i] = C[0][i] * w[0] + C[1][i] * w[1] + C[2][i] * w[2];  // C_n^b = (C_b^n)^T
  return b;
}
// The same for the specific force f_n = (0, 0, -g).
std::array<double, 3> gravity_frd(double g, double theta, double phi) {
  return {-g * -std::sin(theta), -g * std::sin(phi) * std::cos(theta), -g * std::cos(phi) * std::cos(theta)};
}
// RFU written axes from FRD: x = right (FRD y), y = forward (FRD x), z = up (-FRD z).
std::array<double, 3> rfu(const std::array<double, 3>& frd) { return {frd[1], frd[0], -frd[2]}; }

ImuSimConfig site_config() {
  ImuSimConfig c;
  c.latitude_rad = 34.0 * u::deg;
  c.heading_rad = 200.0 * u::deg;
  c.pitch_rad = 1.5 * u::deg;
  c.roll_rad = -0.8 * u::deg;
  c.gravity_m_s2 = 9.79;
  c.axes = "RFU";
  return c;
}

}  // namespace

// (a) ARW on the x gyro only: the x increments scatter about the closed-form truth with variance
// arw^2 dt (white rate noise of PSD arw^2 integrated over dt), inside the chi-square band of the
// sample variance (N - 1 degrees of freedom, normal approximation, 5 sigma); y and z and every
// accelerometer axis are the noise-free closed form.
TEST(ImuSensorErrors, ArwOnOneAxisOnly) {
  ImuSimConfig c = site_config();
  c.duration_s = 1000;
  c.sample_rate_hz = 100;
  const double arw = 0.05 * u::deg_per_sqrt_h, dt = 1.0 / c.sample_rate_hz;
  c.errors.gyro.noise[0].arw_rad_sqrt_s = arw;
  const std::string path = tmp("arw_x.csv");
  simulate_imu_log(c, path);
  const Record r = read_record(path);
  fs::remove(path);
  ASSERT_EQ(r.rows.size(), 100000u);
  const auto w = rfu(earth_rate_frd(c.latitude_rad, c.heading_rad, c.pitch_rad, c.roll_rad));
  const auto f = rfu(gravity_frd(c.gravity_m_s2, c.pitch_rad, c.roll_rad));
  double s1 = 0, s2 = 0;
  for (const auto& row : r.rows) {
    const double e = row[1] - w[0] * dt;
    s1 += e;
    s2 += e * e;
    for (int k = 1; k < 3; ++k) ASSERT_NEAR(row[1 + k], w[k] * dt, 1e-12 * u::earth_rate * dt);
    for (int k = 0; k < 3; ++k) ASSERT_NEAR(row[4 + k], f[k] * dt, 1e-12 * c.gravity_m_s2 * dt);
  }
  const double n = static_cast<double>(r.rows.size());
  const double var = (s2 - s1 * s1 / n) / (n - 1);
  EXPECT_NEAR(var / (arw * arw * dt), 1.0, 5.0 * std::sqrt(2.0 / (n - 1)));
}

// (b) Bias instability B on the y gyro only: the overlapping Allan deviation of its rate at
// tau = 300 s is the flicker floor sqrt(2 ln 2 / pi) B = 0.664 B (IEEE Std 952 Annex C). The band
// [1 s, 1e5 s] at 2 terms per decade puts the GM sum's floor within 0.2 % of that at 300 s (closed
// form of each term's Allan variance); the tolerance is the 99.99 % chi-square interval of the
// estimate for flicker FM with the EDF of NIST SP 1065 (allan::edf), widened by that 0.2 %. x and
// z stay noise-free.
TEST(ImuSensorErrors, BiasInstabilityFloorOnOneAxis) {
  const double B = 0.01 * u::deg_per_h, dt = 1.0;
  ImuErrorModel e;
  BiasInstability bi{B, 1.0, 1e5, 2};
  for (auto& t : bias_instability_terms(bi)) {
    t.label = "bias_instability";
    e.gyro.noise[1].gauss_markov.push_back(t);
  }
  e.gyro.noise[1].bias_instability.push_back(bi);
  ImuSensor sensor(e, dt, 42);
  const std::size_t n = 200000, block = 4096;
  std::vector<double> y;
  y.reserve(n + 1);
  std::array<std::vector<double>, 6> buf;
  for (std::size_t i0 = 0; i0 < n; i0 += block) {
    const std::size_t m = std::min(block, n - i0);
    for (auto& b : buf) b.assign(m, 0.0);
    sensor.measure(i0, {buf[0], buf[1], buf[2]}, {buf[3], buf[4], buf[5]});
    for (std::size_t i = 0; i < m; ++i) {
      ASSERT_EQ(buf[0][i], 0.0);
      ASSERT_EQ(buf[2][i], 0.0);
    }
    y.insert(y.end(), buf[1].begin(), buf[1].end());
  }
  const allan::PhaseRecord x = allan::phase_from_rate(std::move(y), dt);
  const std::size_t m = 300;
  const double avar = allan::variance_at(allan::Estimator::oadev, x, m).variance;
  const double nu = allan::edf(allan::Estimator::oadev, -1, m, x.size());
  ASSERT_GT(nu, 50.0);
  const double floor = std::sqrt(2.0 * std::log(2.0) / u::pi) * B;
  const double lo = std::sqrt(allan::chi2_quantile(0.00005, nu) / nu) * 0.998;
  const double hi = std::sqrt(allan::chi2_quantile(0.99995, nu) / nu) * 1.002;
  EXPECT_GT(std::sqrt(avar) / floor, lo);
  EXPECT_LT(std::sqrt(avar) / floor, hi);
}

// (c) Scale factors and misalignments, noise-free and static: every sample's mean rate is
// M (C_n^b w_ie_n) and mean specific force M_a (C_n^b f_n), M = I + S + m_ij (Groves 2013
// Sec. 4.4.6), built here from the closed forms, to 1e-12 relative; the constant biases add.
TEST(ImuSensorErrors, ScaleFactorAndMisalignmentClosedForm) {
  ImuSimConfig c = site_config();
  c.duration_s = 10;
  c.sample_rate_hz = 50;
  const double dt = 1.0 / c.sample_rate_hz;
  const double sg[3] = {300e-6, -150e-6, 80e-6}, sa[3] = {-200e-6, 50e-6, 400e-6};
  const double mg[6] = {20, -35, 10, 45, -5, 60}, ma[6] = {-15, 25, 30, -40, 12, 7};  // arcsec
  for (int k = 0; k < 3; ++k) {
    c.errors.gyro.scale_factor[k] = sg[k];
    c.errors.accel.scale_factor[k] = sa[k];
  }
  for (int k = 0; k < 6; ++k) {
    c.errors.gyro.misalignment_rad[k] = mg[k] * u::arcsec;
    c.errors.accel.misalignment_rad[k] = ma[k] * u::arcsec;
  }
  c.errors.gyro.bias = {0.01 * u::deg_per_h, -0.02 * u::deg_per_h, 0.005 * u::deg_per_h};
  c.errors.accel.bias = {50 * u::micro_g, -20 * u::micro_g, 10 * u::micro_g};
  const std::string path = tmp("sf_mis.csv");
  simulate_imu_log(c, path);
  const Record r = read_record(path);
  fs::remove(path);
  ASSERT_EQ(r.rows.size(), 500u);
  const auto w = rfu(earth_rate_frd(c.latitude_rad, c.heading_rad, c.pitch_rad, c.roll_rad));
  const auto f = rfu(gravity_frd(c.gravity_m_s2, c.pitch_rad, c.roll_rad));
  auto apply = [](const double s[3], const double m[6], const std::array<double, 3>& v) {
    const double a = u::arcsec;
    return std::array<double, 3>{(1 + s[0]) * v[0] + m[0] * a * v[1] + m[1] * a * v[2],
                                 m[2] * a * v[0] + (1 + s[1]) * v[1] + m[3] * a * v[2],
                                 m[4] * a * v[0] + m[5] * a * v[1] + (1 + s[2]) * v[2]};
  };
  const auto wm = apply(sg, mg, w), fm = apply(sa, ma, f);
  for (const auto& row : r.rows)
    for (int k = 0; k < 3; ++k) {
      ASSERT_NEAR(row[1 + k] / dt, wm[k] + c.errors.gyro.bias[k], 1e-12 * u::earth_rate);
      ASSERT_NEAR(row[4 + k] / dt, fm[k] + c.errors.accel.bias[k], 1e-12 * c.gravity_m_s2);
    }
}

// (d) The truth header: "# key = value" lines state the site, attitude, rate, seed and version,
// and its gyro./accel. lines read back (parse_imu_error_model) as the errors injected.
TEST(ImuTruthHeader, StatesWhatWasInjected) {
  ImuSimConfig c = site_config();
  c.duration_s = 2;
  c.sample_rate_hz = 100;
  c.seed = 77;
  c.errors = parse_imu_error_model(R"(
[gyro.noise.white]
arw_dpsh = 0.005
[gyro.noise.z.white]
arw_dpsh = 0.004
[gyro.noise.y.bias_instability]
bias_instability_dph = 0.02
tau_min_s = 1
tau_max_s = 1000
[gyro.noise.x.gauss_markov]
sigma_dph = 0.03
correlation_time_s = 300
[gyro.noise.x.quantization]
quantum_arcsec = 0.1
[gyro.noise.rate_random_walk]
rrw_dph_per_sqrt_h = 0.002
[gyro]
bias_dph = [0.1, -0.2, 0.3]
scale_factor_error_ppm = 50
misalignment_arcsec = [1, 2, 3, 4, 5, 6]
[accel.noise.white]
vrw_m_s_sqrt_h = 0.02
[accel.noise.acceleration_random_walk]
random_walk_ug_per_sqrt_h = 3
[accel.noise.x.quantization]
quantum_m_s = 1e-4
[accel.noise.y.bias_instability]
bias_instability_ug = 20
tau_min_s = 1
tau_max_s = 100
[accel]
bias_ug = [100, 0, -50]
scale_factor_error_ppm = [10, 20, 30]
misalignment_arcsec = [-1, -2, -3, -4, -5, -6]
)",
                                   "noise.toml");
  const std::string path = tmp("header.csv");
  simulate_imu_log(c, path);
  const Record r = read_record(path);
  fs::remove(path);
  const auto k = header_keys(r);
  EXPECT_EQ(k.at("meridian_version"), std::string("\"") + version_string + "\"");
  EXPECT_EQ(k.at("site.latitude_deg"), "34");
  EXPECT_EQ(k.at("attitude.heading_deg"), "200");
  EXPECT_EQ(k.at("attitude.pitch_deg"), "1.5");
  EXPECT_EQ(k.at("attitude.roll_deg"), "-0.8");
  EXPECT_EQ(k.at("record.sample_rate_hz"), "100");
  EXPECT_EQ(k.at("record.seed"), "77");
  EXPECT_EQ(k.at("record.axes"), "\"RFU\"");
  EXPECT_EQ(k.at("gyro.noise.x.white.arw_dpsh"), "0.005");
  EXPECT_EQ(k.at("gyro.noise.z.white.arw_dpsh"), "0.004");
  EXPECT_EQ(k.at("gyro.bias_dph"), "[0.1, -0.2, 0.3]");
  EXPECT_EQ(k.at("gyro.misalignment_arcsec"), "[1, 2, 3, 4, 5, 6]");
  EXPECT_EQ(k.at("accel.scale_factor_error_ppm"), "[10, 20, 30]");
  std::string errors;
  for (const auto& l : r.header)
    if (l.rfind("gyro.", 0) == 0 || l.rfind("accel.", 0) == 0) errors += l + "\n";
  const ImuErrorModel back = parse_imu_error_model(errors, "header");
  auto same_triad = [](const SensorTriadErrors& a, const SensorTriadErrors& b) {
    for (int i = 0; i < 3; ++i) {
      EXPECT_NEAR(a.bias[i], b.bias[i], 1e-14 * std::abs(b.bias[i]));
      EXPECT_NEAR(a.scale_factor[i], b.scale_factor[i], 1e-14 * std::abs(b.scale_factor[i]));
      const NoiseModel &x = a.noise[i], &y = b.noise[i];
      EXPECT_NEAR(x.arw_rad_sqrt_s, y.arw_rad_sqrt_s, 1e-14 * y.arw_rad_sqrt_s);
      EXPECT_NEAR(x.rrw_rad_s32, y.rrw_rad_s32, 1e-14 * y.rrw_rad_s32);
      EXPECT_NEAR(x.quantization_rad, y.quantization_rad, 1e-14 * y.quantization_rad);
      ASSERT_EQ(x.gauss_markov.size(), y.gauss_markov.size());
      for (std::size_t j = 0; j < x.gauss_markov.size(); ++j) {
        EXPECT_NEAR(x.gauss_markov[j].psd_rad2_s3, y.gauss_markov[j].psd_rad2_s3,
                    1e-13 * y.gauss_markov[j].psd_rad2_s3);
        EXPECT_NEAR(x.gauss_markov[j].correlation_time_s, y.gauss_markov[j].correlation_time_s,
                    1e-13 * y.gauss_markov[j].correlation_time_s);
      }
    }
    for (int i = 0; i < 6; ++i)
      EXPECT_NEAR(a.misalignment_rad[i], b.misalignment_rad[i], 1e-14 * std::abs(b.misalignment_rad[i]));
  };
  same_triad(back.gyro, c.errors.gyro);
  same_triad(back.accel, c.errors.accel);
  // The per-axis table replaced only its own component: z has its own white term and the common
  // rate random walk; x its GM term and quantum besides the common white term.
  EXPECT_NEAR(back.gyro.noise[2].arw_rad_sqrt_s, 0.004 * u::deg_per_sqrt_h, 1e-18);
  EXPECT_NEAR(back.gyro.noise[2].rrw_rad_s32, 0.002 * u::deg_per_h_sqrt_h, 1e-20);
  EXPECT_NEAR(back.gyro.noise[0].arw_rad_sqrt_s, 0.005 * u::deg_per_sqrt_h, 1e-18);
  EXPECT_EQ(back.gyro.noise[0].gauss_markov.size(), 1u);
  EXPECT_NEAR(back.gyro.noise[0].gauss_markov[0].stationary_variance(), std::pow(0.03 * u::deg_per_h, 2), 1e-30);
}

// Bad input in a noise file names file, line and key.
TEST(ImuTruthHeader, NoiseFileErrorsNameTheKey) {
  auto err = [](const std::string& text) {
    try {
      parse_imu_error_model(text, "n.toml");
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(err("[gyro.noise.w.white]\narw_dpsh = 1\n").find("n.toml"), std::string::npos);
  EXPECT_NE(err("[gyro.noise.w.white]\narw_dpsh = 1\n").find("key 'gyro.noise.w'"), std::string::npos);
  EXPECT_NE(err("[gyro.noise.x.white]\narw_dps = 1\n").find("n.toml:2"), std::string::npos);
  EXPECT_NE(err("[accel.noise.white]\narw_dpsh = 1\n").find("vrw_m_s_sqrt_h"), std::string::npos);
  EXPECT_NE(err("[gyro]\nbias_dph = [1, 2]\n").find("three [x, y, z]"), std::string::npos);
  EXPECT_NE(err("[gyro]\nmisalignment_arcsec = [1, 2, 3]\n").find("six numbers"), std::string::npos);
}

// (e) Streaming: the sensor's realisation does not depend on how the record is cut into blocks
// (multiples of 512), two runs with one seed write the same bytes, and an interrupted write (an
// exception in the middle, or no commit) leaves neither the file nor its temporary.
TEST(StreamingWriters, BlocksDoNotChangeTheRealisation) {
  ImuErrorModel e;
  for (int k = 0; k < 3; ++k) {
    e.gyro.noise[k].arw_rad_sqrt_s = 0.01 * u::deg_per_sqrt_h;
    e.gyro.noise[k].quantization_rad = 0.5 * u::arcsec;
    e.accel.noise[k].arw_rad_sqrt_s = 0.01 / 60;
    e.gyro.bias[k] = 1.0 * u::deg_per_h;
  }
  e.gyro.noise[1].gauss_markov = bias_instability_terms({0.01 * u::deg_per_h, 1, 1000, 2});
  auto run = [&](std::size_t block) {
    ImuSensor s(e, 0.01, 9);
    std::vector<double> out;
    std::array<std::vector<double>, 6> b;
    for (std::size_t i0 = 0; i0 < 5000; i0 += block) {
      const std::size_t m = std::min<std::size_t>(block, 5000 - i0);
      for (auto& v : b) v.assign(m, 1e-5);
      s.measure(i0, {b[0], b[1], b[2]}, {b[3], b[4], b[5]});
      for (auto& v : b) out.insert(out.end(), v.begin(), v.end());
    }
    return out;
  };
  const auto one = run(5000), blocks = run(1024);
  // The same samples, reordered by axis within each block: compare per axis.
  auto axis = [](const std::vector<double>& v, std::size_t block, int k) {
    std::vector<double> a;
    for (std::size_t i0 = 0, off = 0; i0 < 5000; i0 += block) {
      const std::size_t m = std::min<std::size_t>(block, 5000 - i0);
      a.insert(a.end(), v.begin() + off + k * m, v.begin() + off + (k + 1) * m);
      off += 6 * m;
    }
    return a;
  };
  for (int k = 0; k < 6; ++k) EXPECT_EQ(axis(one, 5000, k), axis(blocks, 1024, k)) << "axis " << k;
}

TEST(StreamingWriters, SameSeedSameBytes) {
  ImuSimConfig c = site_config();
  c.duration_s = 30;
  c.arw_rad_sqrt_s = 0.01 * u::deg_per_sqrt_h;
  c.vrw_m_s_sqrt_s = 0.01 / 60;
  c.errors.gyro.noise[2].rrw_rad_s32 = 0.01 * u::deg_per_h_sqrt_h;
  c.seed = 5;
  const std::string a = tmp("same_a.csv"), b = tmp("same_b.csv");
  simulate_imu_log(c, a);
  simulate_imu_log(c, b);
  auto bytes = [](const std::string& p) {
    std::ifstream in(p, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
  };
  const std::string ta = bytes(a), tb = bytes(b);
  fs::remove(a);
  fs::remove(b);
  EXPECT_GT(ta.size(), 3000u * 7u);
  EXPECT_EQ(ta, tb);
}

TEST(StreamingWriters, InterruptedWriteLeavesNoFile) {
  const std::string path = tmp("interrupted.csv");
  fs::remove(path);
  {
    AtomicFileStream f(path);
    for (int i = 0; i < 100000; ++i) f.write("0.000000,1,2,3\n");  // past the 1 MiB buffer
    EXPECT_TRUE(leftovers(path));                                  // the temporary exists meanwhile
  }                                                                // no commit
  EXPECT_FALSE(leftovers(path));
  ImuSimConfig c = site_config();
  c.duration_s = 600;
  c.arw_rad_sqrt_s = 0.01 * u::deg_per_sqrt_h;
  const SampleProgress fail_halfway = [](std::uint64_t done, std::uint64_t total) {
    if (2 * done >= total) throw std::runtime_error("interrupted");
  };
  EXPECT_THROW(simulate_imu_log(c, path, fail_halfway), std::runtime_error);
  EXPECT_FALSE(leftovers(path));
  EXPECT_THROW(AtomicFileStream(tmp("no/such/folder/x.csv")), Error);
}

// The streamed sample log of simulate --log holds the simulated doubles exactly (shortest
// round-trip text): parsed back, every column equals the in-memory samples bit for bit.
TEST(StreamingWriters, SampleLogRoundTripsTheDoubles) {
  Scenario sc = default_scenario();
  sc.schedule.dwell_s.assign(sc.schedule.size(), 20.0);
  const std::string path = tmp("sample_log.csv");
  auto noise = make_gyro_noise(sc.noise, 3);
  SampleLogWriter log(path, sc, 3);
  SimulationOptions opt;
  opt.keep_samples = true;
  opt.noise = noise.get();
  opt.sink = &log;
  const SimulationResult sim = simulate(sc, opt);
  log.commit();
  std::ifstream in(path);
  std::string line;
  std::size_t i = 0;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#' || line[0] == 't') continue;
    std::stringstream ss(line);
    std::string cell;
    std::vector<double> v;
    while (std::getline(ss, cell, ',')) v.push_back(std::strtod(cell.c_str(), nullptr));
    ASSERT_EQ(v.size(), 6u);
    ASSERT_LT(i, sim.samples.t_s.size());
    EXPECT_NEAR(v[0], sim.samples.t_s[i], 5e-7);  // 6 decimals
    EXPECT_EQ(static_cast<int>(v[1]), sim.samples.position[i]);
    EXPECT_EQ(v[2], sim.samples.rate_rad_s[i]);
    EXPECT_EQ(v[3], sim.samples.truth_rate_rad_s[i]);
    EXPECT_EQ(v[4], sim.samples.input_rate_rad_s[i]);
    EXPECT_EQ(v[5], sim.samples.rate_rad_s[i] - sim.samples.truth_rate_rad_s[i]);
    ++i;
  }
  EXPECT_EQ(i, sim.samples.t_s.size());
  fs::remove(path);
}

// write_fixed's fast path gives the text of std::to_chars fixed (correct rounding) for time stamps
// of every rate, halfway cases included, and write_shortest reads back as the same double.
TEST(StreamingWriters, NumberTextMatchesToChars) {
  char a[64], b[64];
  std::uint64_t state = 12345;
  auto next = [&state] {
    state = state * 6364136223846793005ULL + 1442695040888963407ULL;
    return static_cast<double>(state >> 11) * 0x1.0p-53;
  };
  for (int d : {0, 3, 6, 7, 9, 12}) {
    for (int i = 0; i < 200000; ++i) {
      const double rate = std::pow(10.0, 6 * next());  // 1 Hz .. 1 MHz
      const double v = i % 3 == 0   ? (i + 0.5) / rate
                       : i % 3 == 1 ? (i + 0.5) * std::pow(10.0, -d)  // exactly on a half in decimal
                                    : 1e6 * next();
      const std::string fast(a, write_fixed(a, v, d));
      const std::string ref(b, std::to_chars(b, b + 64, v, std::chars_format::fixed, d).ptr);
      ASSERT_EQ(fast, ref) << v << " " << d;
    }
  }
  for (int i = 0; i < 100000; ++i) {
    const double v = (next() - 0.5) * std::pow(10.0, 40 * next() - 20);
    const char* e = write_shortest(a, v);
    *const_cast<char*>(e) = '\0';
    ASSERT_EQ(std::strtod(a, nullptr), v);
  }
}

// simulate-imu's domain (sim/imu_sim.hpp validate_imu_sim, sim/imu_motion.hpp validate_imu_motion):
// before these checks each case below wrote NaN, absurd increments, or streamed without bound.
namespace {
constexpr auto imu_error = &test::error_of;
ImuSimConfig plausible_imu() {
  ImuSimConfig c;
  c.latitude_rad = 34 * u::deg;
  c.gravity_m_s2 = normal_gravity(c.latitude_rad, 8848);  // the highest site on Earth passes
  c.duration_s = 10;
  c.sample_rate_hz = 10;
  return c;
}
}  // namespace

TEST(ImuSimBounds, SiteAttitudeAndSizeAreChecked) {
  EXPECT_EQ(imu_error([] { validate_imu_sim(plausible_imu()); }), "(no error)");
  auto refused = [](auto edit, const std::string& what) {
    ImuSimConfig c = plausible_imu();
    edit(c);
    const std::string e = imu_error([&] { validate_imu_sim(c); });
    EXPECT_NE(e.find(what), std::string::npos) << e;
  };
  refused([](ImuSimConfig& c) { c.latitude_rad = 91 * u::deg; }, "latitude_deg 91: expected within [-90, 90]");
  refused([](ImuSimConfig& c) { c.latitude_rad = 1e300; }, "latitude_deg");
  EXPECT_NE(imu_error([] { normal_gravity(0.5, 1e300); }).find("height_m 1e+300"), std::string::npos);
  refused([](ImuSimConfig& c) { c.gravity_m_s2 = 0.0; }, "gravity_m_s2");
  refused([](ImuSimConfig& c) { c.heading_rad = 1e300 * u::deg; }, "heading_deg");
  refused([](ImuSimConfig& c) { c.pitch_rad = 1e300 * u::deg; }, "pitch_deg");
  refused([](ImuSimConfig& c) { c.sample_rate_hz = 1e9; }, "sample_rate_hz");
  refused([](ImuSimConfig& c) { c.duration_s = 0.001; }, "is 0 samples");
  // 1e12 s at 10 Hz: the count and the size are stated before anything is written.
  refused([](ImuSimConfig& c) { c.duration_s = 1e12; }, "is 1e+13 samples (~1.68 PB of text); the limit is 1e+08");
  refused([](ImuSimConfig& c) { c.duration_s = 2e7; }, "the limit is 1e+08 samples");
  // Nothing is created for a refused record.
  const std::string path = (fs::temp_directory_path() / ("imu_bounds." + std::to_string(::getpid()) + ".csv")).string();
  ImuSimConfig c = plausible_imu();
  c.duration_s = 1e12;
  EXPECT_NE(imu_error([&] { simulate_imu_log(c, path); }).find("limit"), std::string::npos);
  EXPECT_FALSE(fs::exists(path));
}

TEST(ImuSimBounds, BaseMotionIsChecked) {
  auto refused = [](auto edit, const std::string& what) {
    ImuMotionConfig m;
    m.sensor = plausible_imu();
    edit(m);
    const std::string e = imu_error([&] { validate_imu_motion(m); });
    EXPECT_NE(e.find(what), std::string::npos) << e;
  };
  ImuMotionConfig ok;
  ok.sensor = plausible_imu();
  ok.sway.amplitude_rad = {1 * u::deg, 0, 0};
  ok.sway.period_s = {5, 0, 0};
  EXPECT_EQ(imu_error([&] { validate_imu_motion(ok); }), "(no error)");
  refused([](ImuMotionConfig& m) { m.lever_arm_m = {1e300, 0, 0}; }, "lever_arm_m (x)");
  refused(
      [](ImuMotionConfig& m) {
        m.sway.amplitude_rad = {1e6 * u::deg, 0, 0};
        m.sway.period_s = {5, 0, 0};
      },
      "sway_amplitude_deg (roll)");
  refused([](ImuMotionConfig& m) { m.angular_vibration.psd = -1e-6; }, "vibration_rate_psd_rad2_s2_hz");
  refused([](ImuMotionConfig& m) { m.bumps.push_back(Bump{11.0}); }, "bump_at_s (bump 1) 11: expected within [0, 10]");
  // A record and a truth file at one path.
  const std::string p = (fs::temp_directory_path() / ("imu_same." + std::to_string(::getpid()) + ".csv")).string();
  EXPECT_NE(imu_error([&] { write_imu_motion(ok, p, p); }).find("the same file"), std::string::npos);
  EXPECT_FALSE(fs::exists(p));
}

// SimulateImuRequest (sim/imu_request.hpp): the request in the units of its field names writes the
// very bytes of the simulator configured in SI by hand, the grade is its four figures, and its
// errors name the fields.
namespace {
std::string file_bytes(const std::string& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}
}  // namespace

TEST(SimulateImuRequest, UnitsAtTheEdgeSameRecordAsSi) {
  SimulateImuRequest r;
  r.output = tmp("request_units.csv");
  r.latitude_deg = 34.2;
  r.longitude_deg = 108.9;
  r.height_m = 400;
  r.heading_deg = 200;
  r.pitch_deg = 1.5;
  r.roll_rate_arcsec_per_h = 30;
  r.duration_s = 20;
  r.sample_rate_hz = 10;
  r.seed = 9;
  r.arw_dpsh = {0.005};
  r.vrw_m_s_sqrt_h = {0.01, 0.02, 0.03};
  r.gm_sigma_dph = {0.01};
  r.gm_tau_s = {60};
  r.bias_dph = {0.1, 0, -0.1};
  r.accel_bias_ug = {50};
  r.misalignment_arcsec = {1, 2, 3, 4, 5, 6};
  simulate_imu(r);

  ImuSimConfig c;  // the same record, every quantity in SI
  c.latitude_rad = 34.2 * u::deg;
  c.longitude_rad = 108.9 * u::deg;
  c.gravity_m_s2 = normal_gravity(34.2 * u::deg, 400);
  c.heading_rad = 200 * u::deg;
  c.pitch_rad = 1.5 * u::deg;
  c.roll_rate_rad_s = 30 * u::arcsec_per_h;
  c.duration_s = 20;
  c.sample_rate_hz = 10;
  c.seed = 9;
  c.arw_rad_sqrt_s = 0.005 * u::deg_per_sqrt_h;
  for (int k = 0; k < 3; ++k) c.errors.accel.noise[k].arw_rad_sqrt_s = 0.01 * (k + 1) / 60.0;  // m/s/sqrt(h)
  c.gm_sigma_rad_s = 0.01 * u::deg_per_h;
  c.gm_tau_s = 60;
  c.gyro_bias_rad_s = {0.1 * u::deg_per_h, 0, -0.1 * u::deg_per_h};
  c.accel_bias_m_s2 = {50e-6 * u::g0, 50e-6 * u::g0, 50e-6 * u::g0};
  for (int k = 0; k < 6; ++k) c.errors.gyro.misalignment_rad[k] = (k + 1) * u::arcsec;
  const std::string si = tmp("request_si.csv");
  simulate_imu_log(c, si);
  const std::string a = file_bytes(r.output), b = file_bytes(si);
  fs::remove(r.output);
  fs::remove(si);
  EXPECT_GT(a.size(), 200u * 7u);
  EXPECT_EQ(a, b);
}

TEST(SimulateImuRequest, GradeIsItsFiguresAndFieldsWin) {
  SimulateImuRequest graded;
  graded.latitude_deg = 45;
  graded.duration_s = 100;
  graded.sample_rate_hz = 10;
  graded.imu_grade = "tactical";
  graded.arw_dpsh = {0.5};  // a field wins over the grade
  const ImuGrade& g = imu_grade("tactical");
  SimulateImuRequest spelled = graded;
  spelled.imu_grade.clear();
  spelled.bias_instability_dph = {g.gyro_bias_instability_dph};
  spelled.vrw_m_s_sqrt_h = {g.vrw_m_s_sqrt_h};
  spelled.accel_bias_instability_ug = {g.accel_bias_instability_ug};
  const ImuErrorModel a = imu_request_errors(graded), b = imu_request_errors(spelled);
  EXPECT_EQ(imu_error_model_toml(a), imu_error_model_toml(b));
  EXPECT_DOUBLE_EQ(a.gyro.noise[1].arw_rad_sqrt_s, 0.5 * u::deg_per_sqrt_h);
  EXPECT_DOUBLE_EQ(a.accel.noise[2].arw_rad_sqrt_s, g.vrw_m_s_sqrt_h / 60.0);
  // Bias instability over the default band 1/rate .. duration, B kept in SI.
  ASSERT_EQ(a.gyro.noise[0].bias_instability.size(), 1u);
  EXPECT_DOUBLE_EQ(a.gyro.noise[0].bias_instability[0].tau_min_s, 0.1);
  EXPECT_DOUBLE_EQ(a.gyro.noise[0].bias_instability[0].tau_max_s, 100);
}

TEST(SimulateImuRequest, ErrorsNameTheFields) {
  const auto field_of = [](const SimulateImuRequest& r) -> std::string {
    try {
      prepare_imu_simulation(r);
    } catch (const Error& e) {
      return e.field();
    }
    return "(no error)";
  };
  SimulateImuRequest r;
  EXPECT_EQ(field_of(r), "latitude_deg");  // no site, no noise
  r.latitude_deg = 45;
  r.no_noise = true;
  EXPECT_EQ(field_of(r), "(no error)");
  r.arw_dpsh = {0.01};
  EXPECT_EQ(field_of(r), "no_noise");
  r.no_noise = false;
  r.arw_dpsh = {0.01, 0.02};
  EXPECT_EQ(field_of(r), "arw_dpsh");
  r.arw_dpsh = {0.01};
  r.gm_sigma_dph = {0.01};
  EXPECT_EQ(field_of(r), "gm_sigma_dph");
  r.gm_sigma_dph.clear();
  r.bias_instability_dph = {0.01};
  r.bias_instability_tau_s = {10, 1};
  EXPECT_EQ(field_of(r), "bias_instability_tau_s");
  r.bias_instability_tau_s.clear();
  r.sway_amplitude_deg = {1, 1, 1};
  EXPECT_EQ(field_of(r), "sway_amplitude_deg");
  r.sway_period_s = {5, 6, 7};
  EXPECT_EQ(field_of(r), "(no error)");
}
