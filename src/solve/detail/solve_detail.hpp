#pragma once
// Internal to the solve module: streaming moments (the constrained fit is
// estimate/least_squares.hpp constrained_azimuth_fit; the disturbance test is disturbance.hpp, the windows window_accumulator.hpp).

#include <Eigen/Core>
#include <string>
#include <vector>

namespace meridian::inline solve::detail {

/// Moments of (t, y) and of two tilt channels over a set of samples; t relative to the log origin.
/// Mergeable by addition. long double (64-bit mantissa) keeps sums of 1e8 samples exact to ~1e-11.
struct Moments {
  long n = 0;
  long double St = 0, Stt = 0, Sy = 0, Sty = 0, Syy = 0;
  long double Sn = 0, Stn = 0, Se = 0, Ste = 0;
  long double Rn = 0, Re = 0;      // sums of each sample interval's tilt change / interval (TiltRate::integrated)
  double t_first = 0, t_last = 0;  // relative to the origin
  long line_first = 0, line_last = 0;
  void add(double t, double y, double tilt_n, double tilt_e, long line);
  void merge(const Moments& o);
  double mean_y() const { return static_cast<double>(Sy / n); }
  double mean_t() const { return static_cast<double>(St / n); }
  double var_y() const;                                   // sample variance, 0 if n < 2
  double slope(long double S_tx, long double S_x) const;  // least-squares slope of x on t
};

}  // namespace meridian::inline solve::detail
