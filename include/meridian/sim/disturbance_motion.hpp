#pragma once
/// \file disturbance_motion.hpp
/// One realisation of a scenario's platform disturbance (model/disturbance.hpp): the offsets d(t)
/// of the 3-2-1 angles (eps_N, eps_E, eps_D) and their rates, analytic at any time, for the exact
/// simulator (simulate.hpp).
///
/// Sway and seismic components are sinusoids a sin(w t + phi) (seismic: log-spaced jittered
/// frequencies, amplitude sqrt(2 S(f) df), random phases, from the seismic seed; the spectral
/// representation of a Gaussian process, Shinozuka & Deodatis 1991); bumps are
/// A (1 - e^{-x/t_r})^2 e^{-x/tau} = A (e^{-x/tau} - 2 e^{-x (1/t_r + 1/tau)} + e^{-x (2/t_r + 1/tau)}).
/// Quadrature support: breakpoints() cuts an interval where 5-point Gauss–Legendre of any smooth
/// function of d and its rate is exact to ~1e-12 relative: at bump onsets (the angular
/// acceleration jumps there) and into pieces with w h <= 1 for every component and mu h <= 1 for
/// every active exponential (the GL error is ~4e-13 (w h)^10 relative).

#include <cstdint>
#include <vector>

#include "meridian/core/frames.hpp"
#include "meridian/model/disturbance.hpp"

namespace meridian::inline sim {

class DisturbanceMotion {
 public:
  /// gravity_m_s2: for the NLNM tilt coupling (model/disturbance.hpp seismic_tilt_psd).
  DisturbanceMotion(const PlatformDisturbance& d, double gravity_m_s2);
  /// d(t) and its time derivative (rad, rad/s), t in s from the start of the sequence.
  void at(double t_s, Attitude321& angle, Attitude321& rate) const;
  /// a = x_0 < x_1 < ... < x_m = b: the pieces over which 5-point Gauss–Legendre is used.
  void breakpoints(double a, double b, std::vector<double>& out) const;

  struct Component {
    int axis;          ///< 0 about North, 1 about East, 2 about Down
    double a, w, phi;  ///< a sin(w t + phi)
  };
  const std::vector<Component>& components() const { return comp_; }

 private:
  std::vector<Component> comp_;
  std::vector<TiltBump> bumps_;
  double w_max_ = 0;  // largest component angular frequency
};

}  // namespace meridian::inline sim
