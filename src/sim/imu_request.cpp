// The IMU simulation request (sim/imu_request.hpp): fields in the units people write to the SI
// configuration of the static or base-motion simulator.
#include "meridian/sim/imu_request.hpp"

#include <array>
#include <cmath>
#include <fmt/format.h>

#include "meridian/core/error.hpp"
#include "meridian/core/units.hpp"
#include "meridian/model/earth.hpp"
#include "meridian/model/imu_grade.hpp"

namespace meridian::inline sim {

namespace {

namespace u = units;

// A per-axis field as three values (V for all axes, or X, Y, Z), scaled to SI; nullopt when not given.
std::optional<std::array<double, 3>> axes3(const std::vector<double>& v, const char* field, double scale) {
  if (v.empty()) return std::nullopt;
  if (v.size() != 1 && v.size() != 3)
    throw Error::about(field, fmt::format("{} takes one value (all axes) or three (x, y, z), got {}", field, v.size()));
  std::array<double, 3> out{};
  for (std::size_t k = 0; k < 3; ++k) out[k] = v[v.size() == 1 ? 0 : k] * scale;
  return out;
}

// Sets each axis' `member` from a per-axis field.
template <class Set>
void per_axis(const std::vector<double>& v, const char* field, double scale, Set set) {
  if (auto a = axes3(v, field, scale))
    for (std::size_t k = 0; k < 3; ++k) set(k, (*a)[k]);
}

void misalignments(SensorTriadErrors& t, const std::vector<double>& v, const char* field) {
  if (v.empty()) return;
  if (v.size() != 6)
    throw Error::about(field, fmt::format("{} takes six values (xy, xz, yx, yz, zx, zy), got {}", field, v.size()));
  for (std::size_t k = 0; k < 6; ++k) t.misalignment_rad[k] = v[k] * u::arcsec;
}

bool is_bias_instability(const GaussMarkovTerm& g) { return g.label.rfind("bias_instability", 0) == 0; }

// Replaces the bias instability of every axis of t: B[k] (SI) over the band [lo, hi] s (IEEE Std
// 952-1997 flicker floor as Gauss–Markov terms, model/noise_model.hpp bias_instability_terms).
void set_bias_instability(SensorTriadErrors& t, const std::array<double, 3>& b_si, const std::vector<double>& band,
                          double rate_hz, double duration_s, const char* field) {
  double lo = 1.0 / rate_hz, hi = duration_s;
  if (!band.empty()) {
    if (band.size() != 2)
      throw Error::about(field, fmt::format("{} takes two values (MIN, MAX s), got {}", field, band.size()));
    lo = band[0];
    hi = band[1];
  }
  if (!(hi > lo && lo > 0) || hi / lo > 1e12)
    throw Error::about(field, fmt::format("IMU simulation: {}: the band of correlation times needs 0 < MIN < MAX <= "
                                          "1e12 MIN, got {:g} to {:g} s",
                                          field, lo, hi));
  for (std::size_t k = 0; k < 3; ++k) {
    NoiseModel& n = t.noise[k];
    std::erase_if(n.gauss_markov, is_bias_instability);
    n.bias_instability.clear();
    if (!(b_si[k] > 0)) continue;
    BiasInstability bi{b_si[k], lo, hi, 2};
    auto terms = bias_instability_terms(bi);
    for (std::size_t i = 0; i < terms.size(); ++i) {
      terms[i].label = fmt::format("bias_instability[{}]", i);
      n.gauss_markov.push_back(terms[i]);
    }
    n.bias_instability.push_back(bi);
  }
}

// Three values of a fixed-count field (sway, bump tilt, lever arm) into `out`, scaled.
void triple(const std::vector<double>& v, const char* field, double scale, std::array<double, 3>& out) {
  if (v.empty()) return;
  if (v.size() != 3) throw Error::about(field, fmt::format("{} takes three values, got {}", field, v.size()));
  for (std::size_t k = 0; k < 3; ++k) out[k] = v[k] * scale;
}

}  // namespace

ImuErrorModel imu_request_errors(const SimulateImuRequest& r0) {
  SimulateImuRequest r = r0;
  if (!r.imu_grade.empty()) {  // a grade's figures where no field gives them
    const ImuGrade& gr = imu_grade(r.imu_grade);
    const auto fill = [](std::vector<double>& v, double x) {
      if (v.empty()) v = {x};
    };
    fill(r.arw_dpsh, gr.arw_dpsh);
    fill(r.bias_instability_dph, gr.gyro_bias_instability_dph);
    fill(r.vrw_m_s_sqrt_h, gr.vrw_m_s_sqrt_h);
    fill(r.accel_bias_instability_ug, gr.accel_bias_instability_ug);
  }
  ImuErrorModel e = r.noise_file.empty() ? ImuErrorModel{} : load_imu_error_model(r.noise_file);
  SensorTriadErrors& g = e.gyro;
  SensorTriadErrors& a = e.accel;
  const double rate = r.sample_rate_hz, duration = r.duration_s;
  per_axis(r.arw_dpsh, "arw_dpsh", u::deg_per_sqrt_h, [&](std::size_t k, double x) { g.noise[k].arw_rad_sqrt_s = x; });
  if (auto v = axes3(r.bias_instability_dph, "bias_instability_dph", u::deg_per_h))
    set_bias_instability(g, *v, r.bias_instability_tau_s, rate, duration, "bias_instability_tau_s");
  per_axis(r.rrw_dph_per_sqrt_h, "rrw_dph_per_sqrt_h", u::deg_per_h_sqrt_h,
           [&](std::size_t k, double x) { g.noise[k].rrw_rad_s32 = x; });
  if (auto v = axes3(r.gm_sigma_dph, "gm_sigma_dph", u::deg_per_h)) {
    const auto tau = axes3(r.gm_tau_s, "gm_tau_s", 1.0).value_or(std::array<double, 3>{0, 0, 0});
    for (std::size_t k = 0; k < 3; ++k) {
      NoiseModel& n = g.noise[k];
      std::erase_if(n.gauss_markov, [](const GaussMarkovTerm& t) { return !is_bias_instability(t); });
      if (!((*v)[k] > 0)) continue;
      if (!(tau[k] > 0))
        throw Error::about("gm_sigma_dph", "gm_sigma_dph needs gm_tau_s > 0 (the correlation time, s)", {"gm_tau_s"});
      GaussMarkovTerm t;
      t.correlation_time_s = tau[k];
      t.psd_rad2_s3 = 2.0 * std::pow((*v)[k], 2) / tau[k];  // sigma^2 = N tau / 2
      t.label = "gauss_markov";
      n.gauss_markov.push_back(t);
    }
  }
  per_axis(r.angle_quantum_arcsec, "angle_quantum_arcsec", u::arcsec,
           [&](std::size_t k, double x) { g.noise[k].quantization_rad = x; });
  per_axis(r.bias_dph, "bias_dph", u::deg_per_h, [&](std::size_t k, double x) { g.bias[k] = x; });
  per_axis(r.scale_factor_error_ppm, "scale_factor_error_ppm", u::ppm,
           [&](std::size_t k, double x) { g.scale_factor[k] = x; });
  misalignments(g, r.misalignment_arcsec, "misalignment_arcsec");
  // Accelerometers: velocity random walk m/s/sqrt(h) = 1/60 m/s/sqrt(s); 1 ug = 1e-6 g0.
  per_axis(r.vrw_m_s_sqrt_h, "vrw_m_s_sqrt_h", 1.0,
           [&](std::size_t k, double x) { a.noise[k].arw_rad_sqrt_s = x / 60.0; });
  if (auto v = axes3(r.accel_bias_instability_ug, "accel_bias_instability_ug", u::micro_g))
    set_bias_instability(a, *v, r.accel_bias_instability_tau_s, rate, duration, "accel_bias_instability_tau_s");
  per_axis(r.accel_random_walk_ug_per_sqrt_h, "accel_random_walk_ug_per_sqrt_h", u::micro_g,
           [&](std::size_t k, double x) { a.noise[k].rrw_rad_s32 = x / 60.0; });
  per_axis(r.velocity_quantum_m_s, "velocity_quantum_m_s", 1.0,
           [&](std::size_t k, double x) { a.noise[k].quantization_rad = x; });
  per_axis(r.accel_bias_ug, "accel_bias_ug", u::micro_g, [&](std::size_t k, double x) { a.bias[k] = x; });
  per_axis(r.accel_scale_factor_error_ppm, "accel_scale_factor_error_ppm", u::ppm,
           [&](std::size_t k, double x) { a.scale_factor[k] = x; });
  misalignments(a, r.accel_misalignment_arcsec, "accel_misalignment_arcsec");
  return e;
}

ImuSimulation prepare_imu_simulation(const SimulateImuRequest& r) {
  ImuSimulation out;
  ImuSimConfig& c = out.config.sensor;
  c.duration_s = r.duration_s;
  c.sample_rate_hz = r.sample_rate_hz;
  c.errors = imu_request_errors(r);
  // No unstated defaults: the site and the sensor noise (or no_noise) must be given.
  const bool noise = !c.errors.noise_free();
  if (noise && r.no_noise) throw Error::about("no_noise", "no_noise contradicts the noise given");
  if (!r.latitude_deg || (!noise && !r.no_noise))
    throw Error::about(
        "latitude_deg",
        "give the site latitude (latitude_deg) and the sensor noise (arw_dpsh, vrw_m_s_sqrt_h, "
        "bias_instability_dph, gm_sigma_dph with gm_tau_s, ... or noise_file, a TOML file), or no_noise "
        "for a noise-free record",
        {"arw_dpsh", "vrw_m_s_sqrt_h", "bias_instability_dph", "gm_sigma_dph", "gm_tau_s", "noise_file", "no_noise"});
  c.latitude_rad = *r.latitude_deg * u::deg;
  c.longitude_rad = r.longitude_deg * u::deg;
  c.gravity_m_s2 = normal_gravity(c.latitude_rad, r.height_m);
  c.heading_rad = r.heading_deg * u::deg;
  c.pitch_rad = r.pitch_deg * u::deg;
  c.roll_rad = r.roll_deg * u::deg;
  c.pitch_rate_rad_s = r.pitch_rate_arcsec_per_h * u::arcsec_per_h;
  c.roll_rate_rad_s = r.roll_rate_arcsec_per_h * u::arcsec_per_h;
  c.axes = r.axes;
  c.seed = r.seed;
  out.motion = !r.sway_amplitude_deg.empty() || r.vibration_rate_psd_rad2_s2_hz != 0 ||
               r.vibration_accel_psd_g2_hz != 0 || !r.bump_at_s.empty() || !r.lever_arm_m.empty() || r.seismic ||
               r.seismic_db_above_nlnm != 0;
  if (!out.motion) return out;
  ImuMotionConfig& m = out.config;
  triple(r.sway_amplitude_deg, "sway_amplitude_deg", u::deg, m.sway.amplitude_rad);
  triple(r.sway_period_s, "sway_period_s", 1.0, m.sway.period_s);
  if (!r.sway_amplitude_deg.empty() && r.sway_period_s.size() != 3)
    throw Error::about("sway_amplitude_deg", "sway_amplitude_deg needs sway_period_s (roll, pitch, yaw)",
                       {"sway_period_s"});
  if (!r.vibration_band_hz.empty() && r.vibration_band_hz.size() != 2)
    throw Error::about("vibration_band_hz", "vibration_band_hz takes two values (low, high Hz)");
  // Default band 1-20 Hz: the structural vibration of a vehicle or building (docs/alignment.md).
  const double lo = r.vibration_band_hz.empty() ? 1.0 : r.vibration_band_hz[0],
               hi = r.vibration_band_hz.empty() ? 20.0 : r.vibration_band_hz[1];
  m.angular_vibration = {r.vibration_rate_psd_rad2_s2_hz, lo, hi, 16};
  m.linear_vibration = {r.vibration_accel_psd_g2_hz * u::g0 * u::g0, lo, hi, 16};
  std::array<double, 3> tilt{0, 0, 0};
  triple(r.bump_tilt_deg, "bump_tilt_deg", u::deg, tilt);
  for (double t : r.bump_at_s) {
    Bump b;
    b.t_s = t;
    b.tilt_rad = tilt;
    b.relax_s = r.bump_relax_s;
    m.bumps.push_back(b);
  }
  triple(r.lever_arm_m, "lever_arm_m", 1.0, m.lever_arm_m);
  m.seismic.enabled = r.seismic || r.seismic_db_above_nlnm != 0;
  m.seismic.db_above_nlnm = r.seismic_db_above_nlnm;
  out.truth_path = r.truth.empty() ? r.output + ".truth.csv" : r.truth;
  return out;
}

void simulate_imu(const SimulateImuRequest& r) {
  const ImuSimulation s = prepare_imu_simulation(r);
  if (s.motion)
    write_imu_motion(s.config, r.output, s.truth_path, r.progress);
  else
    simulate_imu_log(s.config.sensor, r.output, r.progress);
}

}  // namespace meridian::inline sim
