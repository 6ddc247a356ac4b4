// meridian simulate-imu: flags -> SimulateImuRequest -> simulate_imu (sim/imu_request.hpp): a
// strapdown IMU record (increments per sample) for testing solve, static or on a base that moves.
#include "commands.hpp"
#include "meridian/sim/imu_request.hpp"

namespace meridian::cli {

Runner register_simulate_imu(CLI::App& app, FieldFlags& flags) {
  auto* cmd = app.add_subcommand(
      "simulate-imu",
      "Write a strapdown IMU log (time_s, dtheta_[xyz]_rad, dv_[xyz]_m_s) for solve --strapdown: a static base, or "
      "with sway, vibration, bumps, lever arm, seismic motion and a truth file (docs/alignment.md)");
  auto o = std::make_shared<SimulateImuRequest>();
  SimulateImuRequest& r = *o;
  cmd->add_option("output", r.output, "CSV file to write (atomically)")->required();
  cmd->add_option("--latitude-deg", r.latitude_deg, "latitude (deg)");
  cmd->add_option("--longitude-deg", r.longitude_deg, "east longitude (deg)");
  cmd->add_option("--height-m", r.height_m, "height (m), for normal gravity");
  cmd->add_option("--heading-deg", r.heading_deg, "azimuth of the forward axis (deg, clockwise from North)");
  cmd->add_option("--pitch-deg", r.pitch_deg, "pitch (deg, Z-Y-X)");
  cmd->add_option("--roll-deg", r.roll_deg, "roll (deg, Z-Y-X)");
  cmd->add_option("--pitch-rate-arcsec-per-h", r.pitch_rate_arcsec_per_h, "constant pitch rate (arcsec/h)");
  cmd->add_option("--roll-rate-arcsec-per-h", r.roll_rate_arcsec_per_h, "constant roll rate (arcsec/h)");
  cmd->add_option("--axes", r.axes, "body axes of the written x y z (default RFU)");
  cmd->add_option("--duration-s", r.duration_s, "record length (s)");
  cmd->add_option("--sample-rate-hz", r.sample_rate_hz, "sample rate (Hz)");
  // Every sensor error flag takes V (all three written axes) or X,Y,Z (docs/noise.md "simulate-imu"):
  // the text, once checked, is read into the request's numbers.
  const auto text = [&](const char* flag, std::vector<double>& to, const std::string& help, CLI::Validator check,
                        const char* type) {
    const auto read = [&to](const std::string& t) { to = parse_number_list(t); };
    cmd->add_option_function<std::string>(flag, read, help)->check(check)->type_name(type);
  };
  const auto per_axis = [&](const char* flag, std::vector<double>& v, const char* help, double lo, double hi) {
    text(flag, v, std::string(help) + "; V for all axes or X,Y,Z", number_list(lo, hi, {1, 3}, "V or X,Y,Z"),
         "V|X,Y,Z");
  };
  const auto band = [&](const char* flag, std::vector<double>& v, const char* help) {
    text(flag, v, help, number_list(1e-6, 1e10, {2}, "MIN,MAX"), "MIN,MAX");
  };
  const auto six = [&](const char* flag, std::vector<double>& v, const char* help) {
    text(flag, v, help, number_list(-36000, 36000, {6}, "XY,XZ,YX,YZ,ZX,ZY"), "XY,XZ,YX,YZ,ZX,ZY");
  };
  cmd->add_option("--noise", r.noise_file,
                  "sensor errors from a TOML file: [gyro.noise], [gyro.noise.x|y|z], [gyro], [accel.noise], ... "
                  "(docs/noise.md); a flag below replaces that error of the file");
  cmd->add_option("--imu-grade", r.imu_grade,
                  "sensor noise of an IMU grade: navigation, tactical, industrial, consumer (ARW, bias instability, "
                  "VRW, accelerometer bias instability; a flag below wins; turn-on biases only as --bias-dph, "
                  "--accel-bias-ug) — docs/alignment.md")
      ->check(CLI::IsMember({"navigation", "tactical", "industrial", "consumer"}));
  per_axis("--arw-dpsh", r.arw_dpsh, "gyro angle random walk (deg/sqrt(h))", 0, 1e6);
  per_axis("--bias-instability-dph", r.bias_instability_dph, "gyro bias instability B (deg/h; Allan floor 0.664 B)", 0,
           1e6);
  band("--bias-instability-tau-s", r.bias_instability_tau_s,
       "band of correlation times of the bias instability (s; default 1/rate to the duration)");
  per_axis("--rrw-dph-per-sqrt-h", r.rrw_dph_per_sqrt_h, "gyro rate random walk (deg/h/sqrt(h))", 0, 1e6);
  per_axis("--gm-sigma-dph", r.gm_sigma_dph, "gyro Gauss-Markov drift std (deg/h)", 0, 1e6);
  per_axis("--gm-tau-s", r.gm_tau_s, "gyro Gauss-Markov correlation time (s)", 0, 1e10);
  per_axis("--angle-quantum-arcsec", r.angle_quantum_arcsec, "gyro angle quantisation (arcsec)", 0, 1e6);
  per_axis("--bias-dph", r.bias_dph, "constant gyro bias on the written axes (deg/h)", -1e6, 1e6);
  per_axis("--scale-factor-error-ppm", r.scale_factor_error_ppm, "gyro scale-factor error (ppm)", -1e5, 1e5);
  six("--misalignment-arcsec", r.misalignment_arcsec,
      "gyro misalignments m_xy,m_xz,m_yx,m_yz,m_zx,m_zy (arcsec; sensor i's sensitivity to axis j)");
  per_axis("--vrw-m-s-sqrt-h", r.vrw_m_s_sqrt_h, "accelerometer velocity random walk (m/s/sqrt(h))", 0, 1e6);
  per_axis("--accel-bias-instability-ug", r.accel_bias_instability_ug, "accelerometer bias instability B (micro-g)", 0,
           1e7);
  band("--accel-bias-instability-tau-s", r.accel_bias_instability_tau_s,
       "band of correlation times of the accelerometer bias instability (s; default 1/rate to the duration)");
  per_axis("--accel-random-walk-ug-per-sqrt-h", r.accel_random_walk_ug_per_sqrt_h,
           "accelerometer acceleration random walk (micro-g/sqrt(h))", 0, 1e7);
  per_axis("--velocity-quantum-m-s", r.velocity_quantum_m_s, "accelerometer velocity quantisation (m/s)", 0, 1e3);
  // V, X,Y,Z or X Y Z (words joined); the request's check counts the values (one or three).
  const auto read_words = [&r](const std::vector<std::string>& w) {
    r.accel_bias_ug = parse_number_list(joined(w, ","));
  };
  cmd->add_option_function<std::vector<std::string>>("--accel-bias-ug", read_words,
                                                     "constant accelerometer bias on the written axes (micro-g): V, "
                                                     "X,Y,Z or X Y Z")
      ->expected(1, 3)
      ->check(number_list(-1e7, 1e7, {1, 3}, "V or X,Y,Z"))
      ->type_name("V|X,Y,Z");
  per_axis("--accel-scale-factor-error-ppm", r.accel_scale_factor_error_ppm, "accelerometer scale-factor error (ppm)",
           -1e5, 1e5);
  six("--accel-misalignment-arcsec", r.accel_misalignment_arcsec,
      "accelerometer misalignments m_xy,m_xz,m_yx,m_yz,m_zx,m_zy (arcsec)");
  cmd->add_option("--seed", r.seed, "random seed");
  const auto three = [&](const char* flag, std::vector<double>& v, const char* help, int n = 3) {
    cmd->add_option(flag, v, help)->expected(n);
  };
  three("--sway-amplitude-deg", r.sway_amplitude_deg, "sinusoidal sway amplitude of roll, pitch, yaw (deg)");
  three("--sway-period-s", r.sway_period_s, "sway period of roll, pitch, yaw (s)");
  cmd->add_option("--vibration-rate-psd-rad2-s2-hz", r.vibration_rate_psd_rad2_s2_hz,
                  "random angular vibration: flat PSD of each Euler-angle rate ((rad/s)^2/Hz)");
  cmd->add_option("--vibration-accel-psd-g2-hz", r.vibration_accel_psd_g2_hz,
                  "random linear vibration: flat PSD of each NED acceleration (g^2/Hz)");
  three("--vibration-band-hz", r.vibration_band_hz, "vibration band: low high (Hz; default 1 20)", 2);
  cmd->add_option("--bump-at-s", r.bump_at_s, "bump onsets (s; repeatable list)");
  three("--bump-tilt-deg", r.bump_tilt_deg, "bump tilt step of roll, pitch, yaw (deg)");
  cmd->add_option("--bump-relax-s", r.bump_relax_s, "bump exponential relaxation time (s, default 2)");
  three("--lever-arm-m", r.lever_arm_m, "IMU position from the centre of rotation on the written x y z axes (m)");
  cmd->add_flag("--seismic", r.seismic, "seismic ground motion: Peterson's NLNM acceleration spectrum on each axis");
  cmd->add_option("--seismic-db-above-nlnm", r.seismic_db_above_nlnm,
                  "seismic level above the NLNM (dB; implies --seismic)");
  cmd->add_option("--truth", r.truth, "true attitude history CSV (base motion; default OUTPUT.truth.csv)");
  cmd->add_flag("--no-noise", r.no_noise,
                "no random sensor noise (otherwise give --arw-dpsh, --vrw-m-s-sqrt-h, ... or --noise FILE); the "
                "constant biases, scale factors and misalignments still apply");
  flags.register_options(*cmd);
  flags("--noise", "noise_file");
  return [o]() {
    SimulateImuRequest q = *o;
    ProgressLine progress = ProgressLine::on_terminal("simulate-imu");
    q.progress = progress.callback();
    simulate_imu(q);
    return 0;
  };
}

}  // namespace meridian::cli
