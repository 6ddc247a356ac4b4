#pragma once
/// \file disturbance.hpp
/// Disturbances of the platform (a scenario's [platform.disturbance]; docs/disturbances.md): tilt
/// sway, bumps and seismic ground rotation, added to the platform's 3-2-1 angles.
///
/// Model: the platform attitude is p_R_n = R1(eps_N + d_N) R2(eps_E + d_E) R3(eps_D + d_D)
/// (frames.hpp) with the scenario's attitude eps(t) = attitude_mid + rate (t - T/2) and the
/// disturbance d(t) (index 0 = about North, 1 = about East, 2 = about Down, the azimuth), t from
/// the start of the sequence:
///  - sway: a_i sin(2 pi t / P_i + phi_i) per axis;
///  - bumps: A (1 - e^{-x/t_r})^2 e^{-x/tau}, x = t - t_bump >= 0 (a tilt step of rise time t_r
///    that relaxes back with the time constant tau; angle and rate continuous), the form of the
///    IMU simulator's bumps (sim/imu_motion.hpp);
///  - seismic: a Gaussian ground rotation with the one-sided tilt PSD S(f) (rad^2/Hz) on each chosen
///    axis, realised as a sum of sinusoids at log-spaced jittered frequencies over [f_min, f_max],
///    amplitude sqrt(2 S(f) df), random phases (Shinozuka & Deodatis 1991), from its own seed.
///    S is either Peterson's (1993, USGS OFR 93-322) New Low Noise Model of ground acceleration
///    turned into tilt by the gravity coupling of a horizontal sensor, S = S_a / g^2 (a tilt theta
///    reads as the horizontal acceleration g theta), raised by db_above_nlnm; or a user table of
///    (f, S) pairs, interpolated linearly in log f and log S, zero outside the table.
/// sim/simulate.hpp applies it exactly (the disturbed attitude and its Euler rates in Eq. 4).

#include <array>
#include <cstdint>
#include <optional>
#include <vector>

namespace meridian::inline model {

/// Sinusoidal sway of the three angles (0 about North, 1 about East, 2 about Down).
struct TiltSway {
  std::array<double, 3> amplitude_rad{0, 0, 0};
  std::array<double, 3> period_s{0, 0, 0};
  std::array<double, 3> phase_rad{0, 0, 0};  ///< at t = 0 (the start of the sequence)
};

/// A tilt step that relaxes back: A (1 - e^{-x/rise})^2 e^{-x/relax}, x = t - t_s >= 0.
struct TiltBump {
  double t_s = 0.0;                         ///< onset, s from the start of the sequence
  std::array<double, 3> step_rad{0, 0, 0};  ///< A about North, East, Down
  double relax_s = 5.0;                     ///< relaxation time constant tau
  double rise_s = 0.1;                      ///< rise time t_r (< relax_s)
};

enum class SeismicSpectrum { nlnm, table };

/// Seismic ground rotation (tilt) with a PSD; the same PSD, independent realisations per axis.
struct SeismicTilt {
  SeismicSpectrum spectrum = SeismicSpectrum::nlnm;
  double db_above_nlnm = 0.0;                         ///< nlnm: level above the NLNM, dB
  std::vector<double> table_f_hz, table_psd_rad2_hz;  ///< table: S(f), f increasing
  double f_min_hz = 1e-3, f_max_hz = 1.0;             ///< realised band
  int components = 64;                                ///< sinusoids per axis (log-spaced)
  std::array<bool, 3> axes{true, true, false};        ///< about North, East, Down
  std::uint64_t seed = 1;                             ///< the realisation's own seed
};

struct PlatformDisturbance {
  TiltSway sway;
  std::vector<TiltBump> bumps;
  std::optional<SeismicTilt> seismic;
};

/// Peterson (1993) NLNM: ground-acceleration PSD in dB re 1 (m/s^2)^2/Hz at period T (clamped to
/// the model's 0.1 .. 1e5 s).
double nlnm_db(double period_s);

/// One-sided tilt PSD (rad^2/Hz) of the seismic model at f (Hz); gravity for the NLNM coupling.
double seismic_tilt_psd(const SeismicTilt& s, double f_hz, double gravity_m_s2);

}  // namespace meridian::inline model
