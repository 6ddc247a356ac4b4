// Base-motion IMU simulator (sim/imu_motion.hpp; docs/alignment.md "Simulator").
#include "meridian/sim/imu_motion.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fmt/format.h>

#include "meridian/model/earth.hpp"
#include "meridian/core/error.hpp"
#include "meridian/core/gaussian.hpp"
#include "meridian/io/atomic_file.hpp"
#include "meridian/io/input_file.hpp"
#include "meridian/io/number_text.hpp"
#include "meridian/sim/imu_sensor.hpp"
#include "sim/detail/imu_writer.hpp"
#include "meridian/core/units.hpp"

namespace meridian::inline sim {

namespace {
constexpr double kMotionTwoPi = 2.0 * units::pi;

Mat3 euler_zyx(double roll, double pitch, double yaw) {
  const double cr = std::cos(roll), sr = std::sin(roll), cp = std::cos(pitch), sp = std::sin(pitch);
  const double cy = std::cos(yaw), sy = std::sin(yaw);
  Mat3 m;                                                        // Rz(yaw) Ry(pitch) Rx(roll): FRD body to NED
  m << cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr,  //
      sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr,   //
      -sp, cp * sr, cp * cr;
  return m;
}

// Three-point Gauss–Legendre on [0, 1]: nodes and weights.
constexpr double kGlX[3] = {0.5 - 0.3872983346207417, 0.5, 0.5 + 0.3872983346207417};
constexpr double kGlW[3] = {5.0 / 18.0, 8.0 / 18.0, 5.0 / 18.0};

using ChannelValues = std::array<std::array<double, 3>, 6>;
}  // namespace

namespace {
void check_motion_range(const std::string& key, double v, double lo, double hi, std::string_view unit) {
  if (!(v >= lo && v <= hi))
    throw Error(fmt::format("IMU simulation: {} {:g}: expected within [{:g}, {:g}] {}", key, v, lo, hi, unit));
}
}  // namespace

void validate_imu_motion(const ImuMotionConfig& c) {
  const ImuSimConfig& s = c.sensor;
  validate_imu_sim(s);
  static const char* axis[] = {"roll", "pitch", "yaw"};
  for (int e = 0; e < 3; ++e) {
    check_motion_range(fmt::format("sway_amplitude_deg ({})", axis[e]), c.sway.amplitude_rad[e] / units::deg, -90, 90,
                       "deg");
    check_motion_range(fmt::format("sway_phase_deg ({})", axis[e]), c.sway.phase_rad[e] / units::deg, -360, 360, "deg");
    if (c.sway.amplitude_rad[e] != 0.0)
      check_motion_range(fmt::format("sway_period_s ({})", axis[e]), c.sway.period_s[e], 2.0 / s.sample_rate_hz, 1e7,
                         "s (above two samples: the Nyquist rate)");
  }
  check_motion_range("vibration_rate_psd_rad2_s2_hz", c.angular_vibration.psd, 0, 1, "(rad/s)^2/Hz");
  check_motion_range("vibration_accel_psd (m/s^2)^2/Hz", c.linear_vibration.psd, 0, 1e4, "(m/s^2)^2/Hz (~100 g^2/Hz)");
  for (std::size_t k = 0; k < c.bumps.size(); ++k) {
    const Bump& b = c.bumps[k];
    check_motion_range(fmt::format("bump_at_s (bump {})", k + 1), b.t_s, 0, s.duration_s, "s (inside the record)");
    for (int e = 0; e < 3; ++e)
      check_motion_range(fmt::format("bump_tilt_deg ({}, bump {})", axis[e], k + 1), b.tilt_rad[e] / units::deg, -90,
                         90, "deg");
    check_motion_range(fmt::format("bump_relax_s (bump {})", k + 1), b.relax_s, 1e-6, 1e7, "s");
    check_motion_range(fmt::format("bump_rise_s (bump {})", k + 1), b.rise_s, 1e-6, 1e7, "s");
  }
  for (int k = 0; k < 3; ++k)
    check_motion_range(fmt::format("lever_arm_m ({})", "xyz"[k]), c.lever_arm_m[k], -100, 100, "m");
  if (c.seismic.enabled) check_motion_range("seismic_db_above_nlnm", c.seismic.db_above_nlnm, -100, 100, "dB");
}

BaseMotion::BaseMotion(const ImuMotionConfig& c) {
  const ImuSimConfig& s = c.sensor;
  validate_imu_motion(c);
  Rng rng(derive_seed(s.seed, 0x6d6f74696f6eULL));  // phases: a stream of their own, apart from the sensor noise
  const double nyquist = 0.5 * s.sample_rate_hz;
  for (int e = 0; e < 3; ++e) {
    const double a = c.sway.amplitude_rad[e], P = c.sway.period_s[e];
    if (a == 0.0) continue;
    if (!(P > 0) || 1.0 / P >= nyquist)
      throw Error(fmt::format("sway period {} s on axis {}: must be > 0 and below the Nyquist rate", P, e));
    const double phi = c.sway.random_phase ? kMotionTwoPi * rng.uniform() : c.sway.phase_rad[e];
    channels[e].push_back({a, kMotionTwoPi / P, phi});
  }
  auto add_band = [&](const BandPsd& b, bool angular, const char* what) {
    if (!(b.psd > 0)) return;
    if (!(b.f_lo_hz > 0) || !(b.f_hi_hz > b.f_lo_hz) || b.f_hi_hz >= nyquist || b.components < 1)
      throw Error(fmt::format("{} vibration band {}..{} Hz: need 0 < low < high < Nyquist ({} Hz) and >= 1 component",
                              what, b.f_lo_hz, b.f_hi_hz, nyquist));
    const double df = (b.f_hi_hz - b.f_lo_hz) / b.components;
    for (int e = 0; e < 3; ++e)
      for (int k = 0; k < b.components; ++k) {
        const double w = kMotionTwoPi * (b.f_lo_hz + (k + rng.uniform()) * df);
        const double amp = std::sqrt(2.0 * b.psd * df);  // rate (angular) or acceleration (linear) amplitude
        channels[angular ? e : 3 + e].push_back({angular ? amp / w : amp / (w * w), w, kMotionTwoPi * rng.uniform()});
      }
  };
  add_band(c.angular_vibration, true, "angular");
  add_band(c.linear_vibration, false, "linear");
  if (c.seismic.enabled) {
    const SeismicMotion& q = c.seismic;
    if (!(q.f_lo_hz > 0) || !(q.f_hi_hz > q.f_lo_hz) || q.f_hi_hz >= nyquist || q.components < 1)
      throw Error("seismic band: need 0 < low < high < Nyquist and >= 1 component");
    const double span = std::log(q.f_hi_hz / q.f_lo_hz);
    for (int e = 0; e < 3; ++e)
      for (int k = 0; k < q.components; ++k) {
        const double f = q.f_lo_hz * std::exp(span * (k + rng.uniform()) / q.components);
        const double df = f * span / q.components;
        const double S = std::pow(10.0, (nlnm_db(1.0 / f) + q.db_above_nlnm) / 10.0);
        const double w = kMotionTwoPi * f;
        channels[3 + e].push_back({std::sqrt(2.0 * S * df) / (w * w), w, kMotionTwoPi * rng.uniform()});
      }
  }
  base_angles = {s.roll_rad, s.pitch_rad, s.heading_rad};
  bumps = c.bumps;
  for (const Bump& b : bumps)
    if (!(b.relax_s > 0) || !(b.rise_s > 0)) throw Error("bump: relaxation and rise times must be > 0");
  lever_frd = frd_R_body(s.axes) * Vec3(c.lever_arm_m[0], c.lever_arm_m[1], c.lever_arm_m[2]);
  w_ie_n = meridian::w_ie_n(s.latitude_rad, s.longitude_rad, EarthRotation{s.earth_rate_rad_s, 0, 0});
  g = s.gravity_m_s2;
}

void BaseMotion::kinematics(double t, const ChannelValues& v, Vec3& w_ib_b, Vec3& f_b, Mat3* n_R_b_out) const {
  double a[3], ad[3], add[3];
  for (int e = 0; e < 3; ++e) {
    a[e] = base_angles[e] + v[e][0];
    ad[e] = v[e][1];
    add[e] = v[e][2];
  }
  for (const Bump& b : bumps) {  // A (1 - e^{-x/tr})^2 e^{-x/tau} = A sum c_i e^{-mu_i x}
    const double x = t - b.t_s;
    if (x < 0 || x > 60.0 * b.relax_s) continue;
    const double mu[3] = {1 / b.relax_s, 1 / b.rise_s + 1 / b.relax_s, 2 / b.rise_s + 1 / b.relax_s};
    const double cc[3] = {1, -2, 1};
    double s0 = 0, s1 = 0, s2 = 0;
    for (int i = 0; i < 3; ++i) {
      const double ex = cc[i] * std::exp(-mu[i] * x);
      s0 += ex;
      s1 -= mu[i] * ex;
      s2 += mu[i] * mu[i] * ex;
    }
    for (int e = 0; e < 3; ++e) {
      a[e] += b.tilt_rad[e] * s0;
      ad[e] += b.tilt_rad[e] * s1;
      add[e] += b.tilt_rad[e] * s2;
    }
  }
  const double r = a[0], p = a[1], y = a[2], rd = ad[0], pd = ad[1], yd = ad[2], rdd = add[0], pdd = add[1],
               ydd = add[2];
  const double cr = std::cos(r), sr = std::sin(r), cp = std::cos(p), sp = std::sin(p);
  // Z-Y-X Euler kinematics and its time derivative.
  const Vec3 w(rd - yd * sp, pd * cr + yd * sr * cp, -pd * sr + yd * cr * cp);
  const Vec3 wd(rdd - ydd * sp - yd * pd * cp,
                pdd * cr - pd * rd * sr + ydd * sr * cp + yd * rd * cr * cp - yd * pd * sr * sp,
                -pdd * sr - pd * rd * cr + ydd * cr * cp - yd * rd * sr * cp - yd * pd * cr * sp);
  const Mat3 C = euler_zyx(r, p, y);
  const Vec3 d_dot(v[3][1], v[4][1], v[5][1]), d_ddot(v[3][2], v[4][2], v[5][2]);
  const Vec3 wl = w.cross(lever_frd);
  const Vec3 p_dot = d_dot + C * wl;
  const Vec3 p_ddot = d_ddot + C * (wd.cross(lever_frd) + w.cross(wl));
  const Vec3 f_n = p_ddot + 2.0 * w_ie_n.cross(p_dot) - Vec3(0, 0, g);
  f_b = C.transpose() * f_n;
  w_ib_b = C.transpose() * w_ie_n + w;
  if (n_R_b_out) *n_R_b_out = C;
}

namespace {
ChannelValues direct_values(const BaseMotion& m, double t) {
  ChannelValues v{};
  for (int c = 0; c < 6; ++c)
    for (const auto& k : m.channels[c]) {
      const double s = std::sin(k.w * t + k.phi), co = std::cos(k.w * t + k.phi);
      v[c][0] += k.a * s;
      v[c][1] += k.a * k.w * co;
      v[c][2] -= k.a * k.w * k.w * s;
    }
  return v;
}
}  // namespace

Mat3 BaseMotion::n_R_b(double t) const {
  Vec3 w, f;
  Mat3 C;
  kinematics(t, direct_values(*this, t), w, f, &C);
  return C;
}

double BaseMotion::heading_rad(double t) const {
  const Mat3 C = n_R_b(t);
  return std::atan2(C(1, 0), C(0, 0));
}

void BaseMotion::sense(double t, Vec3& w_ib_b, Vec3& f_b) const { kinematics(t, direct_values(*this, t), w_ib_b, f_b); }

namespace {

// The true mean rate and specific force of consecutive samples on the written axes: three-point
// Gauss–Legendre over each sample interval (split at a bump onset), the sinusoids advanced by
// phasor rotation and refreshed exactly every kRefresh samples.
class MotionSampler {
 public:
  explicit MotionSampler(const ImuMotionConfig& c)
      : m_(c), dt_(1.0 / c.sensor.sample_rate_hz), body_R_frd_(frd_R_body(c.sensor.axes).transpose()) {
    for (int ch = 0; ch < 6; ++ch)
      for (const auto& k : m_.channels[ch])
        ph_[ch].push_back({{}, {}, std::cos(k.w * dt_), std::sin(k.w * dt_), k.a, k.w});
  }
  const BaseMotion& motion() const { return m_; }

  /// Samples first .. first + block size - 1; blocks must follow each other.
  void fill(std::uint64_t first, detail::ImuBlock& b) {
    const std::size_t n = b.w[0].size();
    for (std::size_t q = 0; q < n; ++q) {
      const std::uint64_t i = first + q;
      if (i % kRefresh == 0) refresh(i);
      const double ta = static_cast<double>(i) * dt_, tb = static_cast<double>(i + 1) * dt_;
      Vec3 wm = Vec3::Zero(), fm = Vec3::Zero(), w, f;
      double split = -1;
      for (const Bump& bump : m_.bumps)
        if (bump.t_s > ta && bump.t_s < tb) split = bump.t_s;
      if (split < 0) {
        for (int j = 0; j < 3; ++j) {
          ChannelValues v{};
          for (int ch = 0; ch < 6; ++ch) {
            double s0 = 0, s1 = 0, s2 = 0;
            for (const Phasor& p : ph_[ch]) {
              s0 += p.a * p.s[j];
              s1 += p.a * p.w * p.c[j];
              s2 -= p.a * p.w * p.w * p.s[j];
            }
            v[ch] = {s0, s1, s2};
          }
          m_.kinematics((static_cast<double>(i) + kGlX[j]) * dt_, v, w, f);
          wm += kGlW[j] * w;
          fm += kGlW[j] * f;
        }
      } else {  // a bump starts inside: integrate each side (the angular acceleration jumps there)
        const double edges[3] = {ta, split, tb};
        for (int part = 0; part < 2; ++part) {
          const double h = (edges[part + 1] - edges[part]) / dt_;
          for (int j = 0; j < 3; ++j) {
            const double t = edges[part] + kGlX[j] * h * dt_;
            m_.kinematics(t, direct_values(m_, t), w, f);
            wm += kGlW[j] * h * w;
            fm += kGlW[j] * h * f;
          }
        }
      }
      for (int ch = 0; ch < 6; ++ch)
        for (Phasor& p : ph_[ch])
          for (int j = 0; j < 3; ++j) {
            const double c0 = p.c[j], s0 = p.s[j];
            p.c[j] = c0 * p.cs - s0 * p.sn;
            p.s[j] = s0 * p.cs + c0 * p.sn;
          }
      const Vec3 ws = body_R_frd_ * wm, fs = body_R_frd_ * fm;
      for (int k = 0; k < 3; ++k) {
        b.w[k][q] = ws(k);
        b.f[k][q] = fs(k);
      }
    }
  }

 private:
  struct Phasor {
    double c[3], s[3];
    double cs, sn;  // rotation by w dt
    double a, w;
  };
  static constexpr std::uint64_t kRefresh = 512;
  void refresh(std::uint64_t i) {
    for (int ch = 0; ch < 6; ++ch)
      for (std::size_t q = 0; q < ph_[ch].size(); ++q) {
        const auto& k = m_.channels[ch][q];
        for (int j = 0; j < 3; ++j) {
          const double arg = k.w * ((static_cast<double>(i) + kGlX[j]) * dt_) + k.phi;
          ph_[ch][q].c[j] = std::cos(arg);
          ph_[ch][q].s[j] = std::sin(arg);
        }
      }
  }
  BaseMotion m_;
  double dt_;
  Mat3 body_R_frd_;
  std::array<std::vector<Phasor>, 6> ph_;
};

std::uint64_t sample_count(const ImuSimConfig& s) { return imu_sample_count(s); }

std::string list(const std::array<double, 3>& v, double unit) {
  return fmt::format("[{:.15g}, {:.15g}, {:.15g}]", v[0] / unit, v[1] / unit, v[2] / unit);
}

// The base motion as header keys (imu_truth_header's extra).
std::string motion_keys(const ImuMotionConfig& c, const std::string& truth_path) {
  std::string o;
  const std::size_t slash = truth_path.find_last_of('/');
  o += fmt::format("motion.truth_file = \"{}\"\n",
                   slash == std::string::npos ? truth_path : truth_path.substr(slash + 1));
  o += fmt::format("motion.sway_amplitude_deg = {}\n", list(c.sway.amplitude_rad, units::deg));
  o += fmt::format("motion.sway_period_s = {}\n", list(c.sway.period_s, 1.0));
  o += fmt::format("motion.vibration_rate_psd_rad2_s2_hz = {:.15g}\n", c.angular_vibration.psd);
  o += fmt::format("motion.vibration_accel_psd_g2_hz = {:.15g}\n", c.linear_vibration.psd / (units::g0 * units::g0));
  o += fmt::format("motion.vibration_band_hz = [{:.15g}, {:.15g}]\n", c.angular_vibration.f_lo_hz,
                   c.angular_vibration.f_hi_hz);
  std::vector<std::string> at;
  for (const Bump& b : c.bumps) at.push_back(fmt::format("{:.15g}", b.t_s));
  o += fmt::format("motion.bump_at_s = [{}]\n", fmt::join(at, ", "));
  o += fmt::format("motion.lever_arm_m = {}\n", list(c.lever_arm_m, 1.0));
  o += fmt::format("motion.seismic = {}\n", c.seismic.enabled);
  o += fmt::format("motion.seismic_db_above_nlnm = {:.15g}\n", c.seismic.db_above_nlnm);
  return o;
}

}  // namespace

ImuRecord simulate_imu_motion(const ImuMotionConfig& c) {
  const ImuSimConfig& s = c.sensor;
  MotionSampler sampler(c);
  const double dt = 1.0 / s.sample_rate_hz;
  const std::uint64_t n = sample_count(s);
  ImuRecord rec;
  rec.dt_s = dt;
  rec.axes = s.axes;
  rec.increments.resize(static_cast<std::size_t>(n));
  ImuSensor sensor(effective_errors(s), dt, s.seed);
  detail::ImuBlock block;
  for (std::uint64_t i0 = 0; i0 < n; i0 += detail::kImuBlock) {
    const std::size_t m = static_cast<std::size_t>(std::min<std::uint64_t>(detail::kImuBlock, n - i0));
    block.resize(m);
    sampler.fill(i0, block);
    sensor.measure(i0, block.w, block.f);
    for (std::size_t q = 0; q < m; ++q) {
      auto& row = rec.increments[static_cast<std::size_t>(i0 + q)];
      for (int k = 0; k < 3; ++k) {
        row[k] = block.w[k][q] * dt + sensor.gyro_bias_increment(k);
        row[3 + k] = block.f[k][q] * dt + sensor.accel_bias_increment(k);
      }
    }
  }
  return rec;
}

void write_imu_motion(const ImuMotionConfig& c, const std::string& path, const std::string& truth_path,
                      const SampleProgress& progress) {
  const ImuSimConfig& s = c.sensor;
  {
    // One file named twice would hold only the one renamed last: refuse before writing anything.
    std::error_code e1, e2;
    const auto a = std::filesystem::weakly_canonical(path, e1), b = std::filesystem::weakly_canonical(truth_path, e2);
    if (path == truth_path || (!e1 && !e2 && a == b))
      throw Error(fmt::format("IMU simulation: the record and the truth file are the same file ({}); name two files",
                              quote_input(path)));
  }
  MotionSampler sampler(c);
  const BaseMotion& m = sampler.motion();
  const double dt = 1.0 / s.sample_rate_hz;
  const std::uint64_t n = sample_count(s);
  const int decimals = time_decimals(s.sample_rate_hz);
  ImuSensor sensor(effective_errors(s), dt, s.seed);
  detail::ImuRowWriter out(s, path, imu_truth_header(s, "base_motion", motion_keys(c, truth_path)));
  AtomicFileStream truth(truth_path);
  truth.write("time_s,q_w,q_x,q_y,q_z,heading_deg,pitch_deg,roll_deg\n");
  detail::pipelined_blocks(
      n,
      [&](std::uint64_t i0, detail::ImuBlock& block) {
        sampler.fill(i0, block);
        sensor.measure(i0, block.w, block.f);
      },
      [&](std::uint64_t i0, const detail::ImuBlock& block) {
        const std::size_t mm = block.w[0].size();
        out.write(i0, block, sensor);
        for (std::size_t q = 0; q < mm; ++q) {
          const double t = static_cast<double>(i0 + q + 1) * dt;
          const Mat3 C = m.n_R_b(t);
          const Eigen::Quaterniond qb(C);
          const double heading = std::atan2(C(1, 0), C(0, 0)), pitch = std::asin(std::clamp(-C(2, 0), -1.0, 1.0));
          const double roll = std::atan2(C(2, 1), C(2, 2));
          char* p = truth.reserve(8 * (kNumberChars + 1));
          p = write_fixed(p, t, decimals);
          for (double v : {qb.w(), qb.x(), qb.y(), qb.z()}) {
            *p++ = ',';
            p = write_shortest(p, v);
          }
          for (double v : {heading, pitch, roll}) {
            *p++ = ',';
            p = write_fixed(p, v / units::deg, 12);
          }
          *p++ = '\n';
          truth.advance(p);
        }
        if (progress) progress(i0 + mm, n);
      });
  out.commit();
  truth.commit();
}

}  // namespace meridian::inline sim
