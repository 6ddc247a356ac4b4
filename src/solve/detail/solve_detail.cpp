#include "solve/detail/solve_detail.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>

namespace meridian::inline solve::detail {

void Moments::add(double t, double y, double tn, double te, long line) {
  if (n == 0) {
    t_first = t;
    line_first = line;
  }
  t_last = t;
  line_last = line;
  ++n;
  const long double T = t, Y = y;
  St += T;
  Stt += T * T;
  Sy += Y;
  Sty += T * Y;
  Syy += Y * Y;
  Sn += tn;
  Stn += T * tn;
  Se += te;
  Ste += T * te;
}

void Moments::merge(const Moments& o) {
  if (o.n == 0) return;
  if (n == 0) {
    *this = o;
    return;
  }
  if (o.t_first < t_first) {
    t_first = o.t_first;
    line_first = o.line_first;
  }
  if (o.t_last > t_last) {
    t_last = o.t_last;
    line_last = o.line_last;
  }
  n += o.n;
  St += o.St;
  Stt += o.Stt;
  Sy += o.Sy;
  Sty += o.Sty;
  Syy += o.Syy;
  Sn += o.Sn;
  Stn += o.Stn;
  Se += o.Se;
  Ste += o.Ste;
  Rn += o.Rn;
  Re += o.Re;
}

double Moments::var_y() const {
  if (n < 2) return 0.0;
  const long double v = (Syy - Sy * Sy / n) / (n - 1);
  return v > 0 ? static_cast<double>(v) : 0.0;
}

double Moments::slope(long double S_tx, long double S_x) const {
  if (n < 2) return 0.0;
  const long double den = Stt - St * St / n;
  if (!(den > 0)) return 0.0;
  return static_cast<double>((S_tx - St * S_x / n) / den);
}

}  // namespace meridian::inline solve::detail
