// North while the record grows: the live solver (meridian/solve/online.hpp) fed a strapdown IMU one
// second at a time, as a program reading a serial port or a socket would feed it.
//   1. simulate_imu_motion: a still navigation-grade IMU, 10 min at 100 Hz, true heading 123.4 deg;
//   2. OnlineSolver (method kalman): push() every second of samples; estimate() gives the heading
//      and its 1 sigma from the forward filter once its 60-s warm-up is over, and the state
//      (warming_up, converging, disturbed, target_met against the target sigma);
//   3. finish(): the batch solve of every sample pushed (filter + smoother), the same as
//      `meridian solve --strapdown --method kalman` on a log of these samples. Ctrl-C (SIGINT) or
//      SIGTERM ends the loop early with this final estimate (meridian/io/stop_signals.hpp).
// usage: live [TARGET_ARCSEC]   (default 100: stop as soon as the live sigma is below it; 0 = run to the end)
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include <meridian/meridian.hpp>

namespace u = meridian::units;

int main(int argc, char** argv) {
  try {
    const double target_arcsec = argc > 1 ? std::atof(argv[1]) : 100.0;
    const double lat = 34.0 * u::deg, heading = 123.4 * u::deg;
    meridian::ImuMotionConfig sim;
    sim.sensor.latitude_rad = lat;
    sim.sensor.gravity_m_s2 = meridian::normal_gravity(lat, 0.0);
    sim.sensor.heading_rad = heading;
    sim.sensor.axes = "RFU";
    sim.sensor.duration_s = 600;
    sim.sensor.sample_rate_hz = 100;
    sim.sensor.arw_rad_sqrt_s = 0.002 * u::deg_per_sqrt_h;  // navigation grade
    sim.sensor.vrw_m_s_sqrt_s = 0.01 / 60.0;
    sim.sensor.seed = 7;
    const meridian::ImuRecord rec = meridian::simulate_imu_motion(sim);

    meridian::StrapdownConfig config;
    config.latitude_rad = lat;
    config.gravity_m_s2 = sim.sensor.gravity_m_s2;
    config.axes = "RFU";
    config.gyro_noise_model = meridian::white_gauss_markov_rrw_model(sim.sensor.arw_rad_sqrt_s, 0, 0, 0);
    config.vrw_m_s_sqrt_s = sim.sensor.vrw_m_s_sqrt_s;
    meridian::AlignmentOptions options;
    options.method = meridian::AlignmentMethod::kalman;
    meridian::OnlineSolver solver(config, options, "simulated IMU");
    solver.set_target_sigma(target_arcsec * u::arcsec);

    // The increments as a log reader gives them: mean rates over each interval, in the declared axes.
    std::vector<meridian::LogSample> second;
    const long n = static_cast<long>(rec.increments.size()), per_second = 100;
    meridian::OnlineEstimate e;
    long pushed = 0;
    const meridian::StopSignals stop;  // the first Ctrl-C asks for the final estimate; a second one ends at once
    for (long i = 0; i < n && !stop.requested(); i += per_second) {
      second.clear();
      for (long k = i; k < std::min(n, i + per_second); ++k) {
        meridian::LogSample s;
        s.dt_s = rec.dt_s;
        s.t_mid_s = rec.t0_s + (k + 0.5) * rec.dt_s;
        s.t_s = s.t_mid_s + 0.5 * rec.dt_s;
        for (int a = 0; a < 3; ++a) {
          s.gyro_rad_s[a] = rec.increments[k][a] / rec.dt_s;
          s.accel_m_s2[a] = rec.increments[k][3 + a] / rec.dt_s;
        }
        s.line = k + 1;
        second.push_back(s);
      }
      solver.push(second);
      pushed += static_cast<long>(second.size());
      e = solver.estimate();
      if (static_cast<long>(std::lround(e.t_s)) % 30 == 0 || e.state == meridian::OnlineState::target_met)
        std::printf("t %6.1f s  %-10s  heading %s  1 sigma %s\n", e.t_s, meridian::online_state_name(e.state),
                    e.valid ? std::to_string(e.azimuth_rad / u::deg).c_str() : "    -    ",
                    e.valid ? (std::to_string(e.sigma_rad / u::arcsec) + " arcsec").c_str() : "-");
      if (e.state == meridian::OnlineState::target_met) break;
    }
    const meridian::AzimuthSolution final = solver.finish(pushed, pushed);
    const double err = std::remainder(final.azimuth_rad - heading, 2 * u::pi) / u::arcsec;
    std::printf("final (%s, %ld samples) heading %.6f deg  1 sigma %.2f arcsec  error %+.2f arcsec = %+.2f sigma\n",
                final.method.c_str(), pushed, final.azimuth_rad / u::deg, meridian::total_sigma(final) / u::arcsec, err,
                err / (meridian::total_sigma(final) / u::arcsec));
    return stop.exit_status();  // 0, or 130 / 143 after a signal, as a shell expects
  } catch (const meridian::Error& e) {
    std::fprintf(stderr, "live: error: %s\n", e.what());
    return 1;
  }
}
