// Base-motion IMU simulator (sim/imu_motion.hpp; docs/alignment.md "Simulator").
#include "meridian/sim/imu_motion.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>

#include "meridian/model/earth.hpp"
#include "meridian/core/error.hpp"
#include "meridian/core/gaussian.hpp"
#include "meridian/io/atomic_file.hpp"
#include "meridian/core/units.hpp"

namespace meridian::inline sim {

namespace {
constexpr double kTwoPi = 2.0 * units::pi;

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

BaseMotion::BaseMotion(const ImuMotionConfig& c) {
  const ImuSimConfig& s = c.sensor;
  if (!(s.sample_rate_hz > 0) || !(s.duration_s > 0))
    throw Error("IMU simulation: duration and sample rate must be > 0");
  Rng rng(derive_seed(s.seed, 0x6d6f74696f6eULL));  // phases: a stream of their own, apart from the sensor noise
  const double nyquist = 0.5 * s.sample_rate_hz;
  for (int e = 0; e < 3; ++e) {
    const double a = c.sway.amplitude_rad[e], P = c.sway.period_s[e];
    if (a == 0.0) continue;
    if (!(P > 0) || 1.0 / P >= nyquist)
      throw Error(fmt::format("sway period {} s on axis {}: must be > 0 and below the Nyquist rate", P, e));
    const double phi = c.sway.random_phase ? kTwoPi * rng.uniform() : c.sway.phase_rad[e];
    channels[e].push_back({a, kTwoPi / P, phi});
  }
  auto add_band = [&](const BandPsd& b, bool angular, const char* what) {
    if (!(b.psd > 0)) return;
    if (!(b.f_lo_hz > 0) || !(b.f_hi_hz > b.f_lo_hz) || b.f_hi_hz >= nyquist || b.components < 1)
      throw Error(fmt::format("{} vibration band {}..{} Hz: need 0 < low < high < Nyquist ({} Hz) and >= 1 component",
                              what, b.f_lo_hz, b.f_hi_hz, nyquist));
    const double df = (b.f_hi_hz - b.f_lo_hz) / b.components;
    for (int e = 0; e < 3; ++e)
      for (int k = 0; k < b.components; ++k) {
        const double w = kTwoPi * (b.f_lo_hz + (k + rng.uniform()) * df);
        const double amp = std::sqrt(2.0 * b.psd * df);  // rate (angular) or acceleration (linear) amplitude
        channels[angular ? e : 3 + e].push_back({angular ? amp / w : amp / (w * w), w, kTwoPi * rng.uniform()});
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
        const double w = kTwoPi * f;
        channels[3 + e].push_back({std::sqrt(2.0 * S * df) / (w * w), w, kTwoPi * rng.uniform()});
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

ImuRecord simulate_imu_motion(const ImuMotionConfig& c) {
  const BaseMotion m(c);
  const ImuSimConfig& s = c.sensor;
  const double dt = 1.0 / s.sample_rate_hz;
  const long n = std::lround(s.duration_s * s.sample_rate_hz);
  ImuRecord rec;
  rec.dt_s = dt;
  rec.axes = s.axes;
  rec.increments.resize(static_cast<std::size_t>(n));
  const Mat3 body_R_frd = frd_R_body(s.axes).transpose();

  // Phasors (cos, sin) of every component at the three quadrature nodes of the current sample,
  // advanced by one sample per step and refreshed exactly every kRefresh samples.
  struct Phasor {
    double c[3], s[3];
    double cs, sn;  // rotation by w dt
    double a, w;
  };
  std::array<std::vector<Phasor>, 6> ph;
  for (int ch = 0; ch < 6; ++ch)
    for (const auto& k : m.channels[ch]) ph[ch].push_back({{}, {}, std::cos(k.w * dt), std::sin(k.w * dt), k.a, k.w});
  constexpr long kRefresh = 512;
  auto refresh = [&](long i) {
    for (int ch = 0; ch < 6; ++ch)
      for (std::size_t q = 0; q < ph[ch].size(); ++q) {
        const auto& k = m.channels[ch][q];
        for (int j = 0; j < 3; ++j) {
          const double arg = k.w * ((i + kGlX[j]) * dt) + k.phi;
          ph[ch][q].c[j] = std::cos(arg);
          ph[ch][q].s[j] = std::sin(arg);
        }
      }
  };
  // Sensor noise: blocks of normals from the project's generator.
  Rng rng(s.seed);
  const bool gm_on = s.gm_sigma_rad_s > 0;
  std::array<double, 3> gm{0, 0, 0};
  if (gm_on)
    for (auto& x : gm) x = s.gm_sigma_rad_s * rng.normal();  // stationary start
  const double phi_gm = gm_on && s.gm_tau_s > 0 ? std::exp(-dt / s.gm_tau_s) : 0.0;
  const double gm_step = s.gm_sigma_rad_s * std::sqrt(std::max(0.0, 1 - phi_gm * phi_gm));
  constexpr long kBlock = 1024;
  std::vector<double> z(static_cast<std::size_t>(9 * kBlock));
  const double sq = std::sqrt(dt);

  for (long i = 0; i < n; ++i) {
    if (i % kRefresh == 0) refresh(i);
    if (i % kBlock == 0) rng.fill_normal(z.data(), z.size());
    const double ta = i * dt, tb = (i + 1) * dt;
    Vec3 dth = Vec3::Zero(), dv = Vec3::Zero(), w, f;
    double split = -1;
    for (const Bump& b : m.bumps)
      if (b.t_s > ta && b.t_s < tb) split = b.t_s;
    if (split < 0) {
      for (int j = 0; j < 3; ++j) {
        ChannelValues v{};
        for (int ch = 0; ch < 6; ++ch) {
          double s0 = 0, s1 = 0, s2 = 0;
          for (const Phasor& p : ph[ch]) {
            s0 += p.a * p.s[j];
            s1 += p.a * p.w * p.c[j];
            s2 -= p.a * p.w * p.w * p.s[j];
          }
          v[ch] = {s0, s1, s2};
        }
        m.kinematics((i + kGlX[j]) * dt, v, w, f);
        dth += kGlW[j] * dt * w;
        dv += kGlW[j] * dt * f;
      }
    } else {  // a bump starts inside: integrate each side (the angular acceleration jumps there)
      const double edges[3] = {ta, split, tb};
      for (int part = 0; part < 2; ++part) {
        const double h = edges[part + 1] - edges[part];
        for (int j = 0; j < 3; ++j) {
          const double t = edges[part] + kGlX[j] * h;
          m.kinematics(t, direct_values(m, t), w, f);
          dth += kGlW[j] * h * w;
          dv += kGlW[j] * h * f;
        }
      }
    }
    for (int ch = 0; ch < 6; ++ch)
      for (Phasor& p : ph[ch])
        for (int j = 0; j < 3; ++j) {
          const double c0 = p.c[j], s0 = p.s[j];
          p.c[j] = c0 * p.cs - s0 * p.sn;
          p.s[j] = s0 * p.cs + c0 * p.sn;
        }
    const double* zi = &z[static_cast<std::size_t>(9 * (i % kBlock))];
    for (int k = 0; k < 3; ++k) {
      dth(k) += s.arw_rad_sqrt_s * sq * zi[k];
      dv(k) += s.vrw_m_s_sqrt_s * sq * zi[3 + k];
      if (gm_on) {
        dth(k) += gm[k] * dt;
        gm[k] = phi_gm * gm[k] + gm_step * zi[6 + k];
      }
    }
    const Vec3 db = body_R_frd * dth, vb = body_R_frd * dv;
    auto& row = rec.increments[static_cast<std::size_t>(i)];
    for (int k = 0; k < 3; ++k) {
      row[k] = db(k) + s.gyro_bias_rad_s[k] * dt;
      row[3 + k] = vb(k) + s.accel_bias_m_s2[k] * dt;
    }
  }
  return rec;
}

void write_imu_motion(const ImuMotionConfig& c, const std::string& path, const std::string& truth_path) {
  const ImuRecord rec = simulate_imu_motion(c);
  const BaseMotion m(c);
  AtomicFile file(path);
  AtomicFile truth(truth_path);
  auto& out = file.stream();
  auto& tr = truth.stream();
  out << "time_s,dtheta_x_rad,dtheta_y_rad,dtheta_z_rad,dv_x_m_s,dv_y_m_s,dv_z_m_s\n";
  tr << "time_s,q_w,q_x,q_y,q_z,heading_deg,pitch_deg,roll_deg\n";
  for (std::size_t i = 0; i < rec.increments.size(); ++i) {
    const auto& r = rec.increments[i];
    const double t = (i + 1) * rec.dt_s;
    out << fmt::format("{:.6f},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g}\n", t, r[0], r[1], r[2], r[3], r[4],
                       r[5]);
    const Mat3 C = m.n_R_b(t);
    const Eigen::Quaterniond q(C);
    const double heading = std::atan2(C(1, 0), C(0, 0)), pitch = std::asin(std::clamp(-C(2, 0), -1.0, 1.0));
    const double roll = std::atan2(C(2, 1), C(2, 2));
    tr << fmt::format("{:.6f},{:.17g},{:.17g},{:.17g},{:.17g},{:.12f},{:.12f},{:.12f}\n", t, q.w(), q.x(), q.y(), q.z(),
                      heading / units::deg, pitch / units::deg, roll / units::deg);
  }
  file.commit();
  truth.commit();
}

}  // namespace meridian::inline sim
