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

namespace {
Eigen::VectorXd c_of(const Eigen::VectorXd& beta, double H, int nz) {
  Eigen::VectorXd c(nz);
  c(0) = H * std::cos(beta(0));
  c(1) = H * std::sin(beta(0));
  for (int j = 1; j < beta.size(); ++j) c(j + 1) = beta(j);
  c(nz - 1) = -1.0;
  return c;
}
}  // namespace

QfResult solve_quadratic_form(const Eigen::MatrixXd& M, double H, double A0, const Eigen::VectorXd& lin0) {
  const int nz = static_cast<int>(M.rows());
  const int nb = nz - 2;  // A plus the linear parameters (z has X, Y, lin..., y)
  Eigen::VectorXd beta(nb);
  beta(0) = A0;
  beta.tail(nb - 1) = lin0;
  auto S_of = [&](const Eigen::VectorXd& b) {
    const Eigen::VectorXd c = c_of(b, H, nz);
    return c.dot(M * c);
  };
  QfResult r;
  double S = S_of(beta);
  Eigen::MatrixXd D = Eigen::MatrixXd::Zero(nz, nb);
  for (int it = 0; it < 100; ++it) {
    r.iterations = it + 1;
    D(0, 0) = -H * std::sin(beta(0));
    D(1, 0) = H * std::cos(beta(0));
    for (int j = 1; j < nb; ++j) D(j + 1, j) = 1.0;
    const Eigen::VectorXd c = c_of(beta, H, nz);
    const Eigen::MatrixXd N = D.transpose() * M * D;
    const Eigen::VectorXd g = D.transpose() * (M * c);
    Eigen::VectorXd step = -N.ldlt().solve(g);
    if (!step.allFinite()) break;
    double lambda = 1.0;
    Eigen::VectorXd trial = beta + step;
    double S_trial = S_of(trial);
    for (int h = 0; h < 40 && S_trial > S + 1e-15 * std::abs(S); ++h) {
      lambda *= 0.5;
      trial = beta + lambda * step;
      S_trial = S_of(trial);
    }
    const bool small = std::abs(lambda * step(0)) < 1e-15;
    if (S_trial <= S + 1e-15 * std::abs(S)) {
      beta = trial;
      S = S_trial;
    }
    if (small) break;
  }
  D(0, 0) = -H * std::sin(beta(0));
  D(1, 0) = H * std::cos(beta(0));
  for (int j = 1; j < nb; ++j) D(j + 1, j) = 1.0;
  r.beta = beta;
  r.normal = D.transpose() * M * D;
  r.S = std::max(0.0, S);
  return r;
}

}  // namespace meridian::inline solve::detail
