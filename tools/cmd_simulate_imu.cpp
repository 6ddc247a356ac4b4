// meridian simulate-imu: a strapdown IMU record (increments per sample) for testing solve: static, or on a base that moves (sim/imu_motion.hpp).
#include <iostream>

#include "commands.hpp"
#include "meridian/model/earth.hpp"
#include "meridian/core/error.hpp"
#include "meridian/sim/imu_motion.hpp"
#include "meridian/sim/imu_sim.hpp"
#include "meridian/core/units.hpp"

namespace meridian::cli {

Runner register_simulate_imu(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "simulate-imu",
      "Write a strapdown IMU log (time_s, dtheta_[xyz]_rad, dv_[xyz]_m_s) for solve --strapdown: a static base, or "
      "with sway, vibration, bumps, lever arm, seismic motion and a truth file (docs/alignment.md)");
  struct Opts {
    std::string out;
    double lat = 45, lon = 0, height = 0, heading = 0, pitch = 0, roll = 0, pitch_rate = 0, roll_rate = 0;
    double duration = 1800, rate = 100, arw = 0, gm_sigma = 0, gm_tau = 0, bias = 0, vrw = 0;
    std::vector<double> accel_bias_ug;
    std::string axes = "RFU";
    unsigned long long seed = 1;
    // base motion (sim/imu_motion.hpp): any of these selects the base-motion simulator
    std::vector<double> sway_amp_deg, sway_period_s, vib_band_hz, bump_at_s, bump_tilt_deg, lever_arm_m;
    double vib_rate_psd = 0, vib_accel_psd_g2 = 0, bump_relax_s = 2, seismic_db = 0;
    bool seismic = false, no_noise = false;
    std::string truth;
  };
  auto o = std::make_shared<Opts>();
  namespace u = units;
  cmd->add_option("output", o->out, "CSV file to write (atomically)")->required();
  cmd->add_option("--latitude-deg", o->lat, "latitude (deg)");
  cmd->add_option("--longitude-deg", o->lon, "east longitude (deg)");
  cmd->add_option("--height-m", o->height, "height (m), for normal gravity");
  cmd->add_option("--heading-deg", o->heading, "azimuth of the forward axis (deg, clockwise from North)");
  cmd->add_option("--pitch-deg", o->pitch, "pitch (deg, Z-Y-X)");
  cmd->add_option("--roll-deg", o->roll, "roll (deg, Z-Y-X)");
  cmd->add_option("--pitch-rate-arcsec-per-h", o->pitch_rate, "constant pitch rate (arcsec/h)");
  cmd->add_option("--roll-rate-arcsec-per-h", o->roll_rate, "constant roll rate (arcsec/h)");
  cmd->add_option("--axes", o->axes, "body axes of the written x y z (default RFU)");
  cmd->add_option("--duration-s", o->duration, "record length (s)");
  cmd->add_option("--sample-rate-hz", o->rate, "sample rate (Hz)");
  cmd->add_option("--arw-dpsh", o->arw, "gyro angle random walk (deg/sqrt(h))");
  cmd->add_option("--gm-sigma-dph", o->gm_sigma, "gyro Gauss-Markov drift std (deg/h)");
  cmd->add_option("--gm-tau-s", o->gm_tau, "gyro Gauss-Markov correlation time (s)");
  cmd->add_option("--bias-dph", o->bias, "constant gyro bias, the same on the written x, y, z axes (deg/h)");
  cmd->add_option("--accel-bias-ug", o->accel_bias_ug,
                  "constant accelerometer bias on the written x y z axes (three values, micro-g)")
      ->expected(3);
  cmd->add_option("--vrw-m-s-sqrt-h", o->vrw, "accelerometer velocity random walk (m/s/sqrt(h))");
  cmd->add_option("--seed", o->seed, "random seed");
  cmd->add_option("--sway-amplitude-deg", o->sway_amp_deg, "sinusoidal sway amplitude of roll, pitch, yaw (deg)")
      ->expected(3);
  cmd->add_option("--sway-period-s", o->sway_period_s, "sway period of roll, pitch, yaw (s)")->expected(3);
  cmd->add_option("--vibration-rate-psd-rad2-s2-hz", o->vib_rate_psd,
                  "random angular vibration: flat PSD of each Euler-angle rate ((rad/s)^2/Hz)");
  cmd->add_option("--vibration-accel-psd-g2-hz", o->vib_accel_psd_g2,
                  "random linear vibration: flat PSD of each NED acceleration (g^2/Hz)");
  cmd->add_option("--vibration-band-hz", o->vib_band_hz, "vibration band: low high (Hz; default 1 20)")->expected(2);
  cmd->add_option("--bump-at-s", o->bump_at_s, "bump onsets (s; repeatable list)");
  cmd->add_option("--bump-tilt-deg", o->bump_tilt_deg, "bump tilt step of roll, pitch, yaw (deg)")->expected(3);
  cmd->add_option("--bump-relax-s", o->bump_relax_s, "bump exponential relaxation time (s, default 2)");
  cmd->add_option("--lever-arm-m", o->lever_arm_m,
                  "IMU position from the centre of rotation on the written x y z axes (m)")
      ->expected(3);
  cmd->add_flag("--seismic", o->seismic, "seismic ground motion: Peterson's NLNM acceleration spectrum on each axis");
  cmd->add_option("--seismic-db-above-nlnm", o->seismic_db, "seismic level above the NLNM (dB; implies --seismic)");
  cmd->add_option("--truth", o->truth, "true attitude history CSV (base motion; default OUTPUT.truth.csv)");
  cmd->add_flag("--no-noise", o->no_noise,
                "a noise-free record (otherwise --arw-dpsh, --vrw-m-s-sqrt-h or --gm-sigma-dph)");
  return [o, cmd]() {
    // No unstated defaults: the site and the sensor noise (or --no-noise) must be given.
    const bool noise = o->arw > 0 || o->vrw > 0 || o->gm_sigma > 0;
    if (cmd->count("--latitude-deg") == 0 || (!noise && !o->no_noise) || (noise && o->no_noise))
      throw Error(noise && o->no_noise
                      ? "simulate-imu: --no-noise contradicts the noise flags given"
                      : "simulate-imu: give the site latitude (--latitude-deg) and the sensor noise "
                        "(--arw-dpsh, --vrw-m-s-sqrt-h, --gm-sigma-dph with --gm-tau-s), or --no-noise "
                        "for a noise-free record");
    ImuSimConfig c;
    c.latitude_rad = o->lat * u::deg;
    c.longitude_rad = o->lon * u::deg;
    c.gravity_m_s2 = normal_gravity(c.latitude_rad, o->height);
    c.heading_rad = o->heading * u::deg;
    c.pitch_rad = o->pitch * u::deg;
    c.roll_rad = o->roll * u::deg;
    c.pitch_rate_rad_s = o->pitch_rate * u::arcsec_per_h;
    c.roll_rate_rad_s = o->roll_rate * u::arcsec_per_h;
    c.axes = o->axes;
    c.duration_s = o->duration;
    c.sample_rate_hz = o->rate;
    c.arw_rad_sqrt_s = o->arw * u::deg_per_sqrt_h;
    c.gm_sigma_rad_s = o->gm_sigma * u::deg_per_h;
    c.gm_tau_s = o->gm_tau;
    c.gyro_bias_rad_s.fill(o->bias * u::deg_per_h);
    for (std::size_t k = 0; k < o->accel_bias_ug.size() && k < 3; ++k)
      c.accel_bias_m_s2[k] = o->accel_bias_ug[k] * 1e-6 * u::g0;
    c.vrw_m_s_sqrt_s = o->vrw / 60.0;
    c.seed = o->seed;
    const bool motion = !o->sway_amp_deg.empty() || o->vib_rate_psd > 0 || o->vib_accel_psd_g2 > 0 ||
                        !o->bump_at_s.empty() || !o->lever_arm_m.empty() || o->seismic || o->seismic_db != 0;
    if (!motion) {
      simulate_imu_log(c, o->out);
      return 0;
    }
    ImuMotionConfig m;
    m.sensor = c;
    for (int k = 0; k < 3 && k < int(o->sway_amp_deg.size()); ++k)
      m.sway.amplitude_rad[k] = o->sway_amp_deg[k] * u::deg;
    for (int k = 0; k < 3 && k < int(o->sway_period_s.size()); ++k) m.sway.period_s[k] = o->sway_period_s[k];
    if (!o->sway_amp_deg.empty() && o->sway_period_s.size() != 3)
      throw Error("--sway-amplitude-deg needs --sway-period-s R P Y");
    const double lo = o->vib_band_hz.empty() ? 1.0 : o->vib_band_hz[0],
                 hi = o->vib_band_hz.empty() ? 20.0 : o->vib_band_hz[1];
    m.angular_vibration = {o->vib_rate_psd, lo, hi, 16};
    m.linear_vibration = {o->vib_accel_psd_g2 * u::g0 * u::g0, lo, hi, 16};
    for (double t : o->bump_at_s) {
      Bump b;
      b.t_s = t;
      for (int k = 0; k < 3 && k < int(o->bump_tilt_deg.size()); ++k) b.tilt_rad[k] = o->bump_tilt_deg[k] * u::deg;
      b.relax_s = o->bump_relax_s;
      m.bumps.push_back(b);
    }
    for (int k = 0; k < 3 && k < int(o->lever_arm_m.size()); ++k) m.lever_arm_m[k] = o->lever_arm_m[k];
    m.seismic.enabled = o->seismic || o->seismic_db != 0;
    m.seismic.db_above_nlnm = o->seismic_db;
    write_imu_motion(m, o->out, o->truth.empty() ? o->out + ".truth.csv" : o->truth);
    return 0;
  };
}

}  // namespace meridian::cli
