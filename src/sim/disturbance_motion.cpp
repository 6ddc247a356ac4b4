// A realisation of the platform disturbance (sim/disturbance_motion.hpp; docs/disturbances.md).
#include "meridian/sim/disturbance_motion.hpp"

#include <algorithm>
#include <cmath>

#include "meridian/core/gaussian.hpp"
#include "meridian/core/units.hpp"

namespace meridian::inline sim {

namespace {
constexpr double kTwoPi = 2.0 * units::pi;
constexpr int kMaxPieces = 4096;  // per interval

double& axis_of(Attitude321& a, int i) { return i == 0 ? a.eps_N : i == 1 ? a.eps_E : a.eps_D; }
}  // namespace

DisturbanceMotion::DisturbanceMotion(const PlatformDisturbance& d, double g) : bumps_(d.bumps) {
  for (int i = 0; i < 3; ++i)
    if (d.sway.amplitude_rad[i] != 0.0)
      comp_.push_back({i, d.sway.amplitude_rad[i], kTwoPi / d.sway.period_s[i], d.sway.phase_rad[i]});
  if (d.seismic) {
    const SeismicTilt& s = *d.seismic;
    const double span = std::log(s.f_max_hz / s.f_min_hz);
    for (int i = 0; i < 3; ++i) {
      if (!s.axes[i]) continue;
      Rng rng(derive_seed(s.seed, static_cast<std::uint64_t>(i)));  // one stream per axis
      for (int k = 0; k < s.components; ++k) {
        const double f = s.f_min_hz * std::exp(span * (k + rng.uniform()) / s.components);
        const double df = f * span / s.components;  // the log bin's width at f
        const double amp = std::sqrt(2.0 * seismic_tilt_psd(s, f, g) * df);
        const double phi = kTwoPi * rng.uniform();
        if (amp > 0) comp_.push_back({i, amp, kTwoPi * f, phi});
      }
    }
  }
  for (const Component& c : comp_) w_max_ = std::max(w_max_, c.w);
}

void DisturbanceMotion::at(double t, Attitude321& angle, Attitude321& rate) const {
  angle = {};
  rate = {};
  for (const Component& c : comp_) {
    const double x = c.w * t + c.phi;
    axis_of(angle, c.axis) += c.a * std::sin(x);
    axis_of(rate, c.axis) += c.a * c.w * std::cos(x);
  }
  for (const TiltBump& b : bumps_) {
    const double x = t - b.t_s;
    if (x <= 0 || x > 60.0 * b.relax_s) continue;
    // A (1 - e^{-x/tr})^2 e^{-x/tau} = A sum c_i e^{-mu_i x}
    const double mu[3] = {1 / b.relax_s, 1 / b.rise_s + 1 / b.relax_s, 2 / b.rise_s + 1 / b.relax_s};
    const double cc[3] = {1, -2, 1};
    double s0 = 0, s1 = 0;
    for (int i = 0; i < 3; ++i) {
      const double e = cc[i] * std::exp(-mu[i] * x);
      s0 += e;
      s1 -= mu[i] * e;
    }
    for (int i = 0; i < 3; ++i) {
      axis_of(angle, i) += b.step_rad[i] * s0;
      axis_of(rate, i) += b.step_rad[i] * s1;
    }
  }
}

void DisturbanceMotion::breakpoints(double a, double b, std::vector<double>& out) const {
  out.clear();
  out.push_back(a);
  std::vector<double> cuts;
  for (const TiltBump& k : bumps_)
    if (k.t_s > a && k.t_s < b) cuts.push_back(k.t_s);
  std::sort(cuts.begin(), cuts.end());
  cuts.push_back(b);
  double x0 = a;
  for (double x1 : cuts) {
    if (!(x1 > x0)) continue;
    // the finest scale active over [x0, x1]: w h <= 1 for the sinusoids, mu h <= 1 for the bumps
    double h = w_max_ > 0 ? 1.0 / w_max_ : x1 - x0;
    for (const TiltBump& k : bumps_) {
      if (k.step_rad[0] == 0 && k.step_rad[1] == 0 && k.step_rad[2] == 0) continue;
      if (x1 <= k.t_s || x0 >= k.t_s + 60.0 * k.relax_s) continue;
      const bool rising = x0 < k.t_s + 40.0 * k.rise_s;
      h = std::min(h, rising ? 1.0 / (2 / k.rise_s + 1 / k.relax_s) : k.relax_s);
    }
    const int m = std::clamp(static_cast<int>(std::ceil((x1 - x0) / h)), 1, kMaxPieces);
    for (int j = 1; j < m; ++j) out.push_back(x0 + (x1 - x0) * j / m);
    out.push_back(x1);
    x0 = x1;
  }
}

}  // namespace meridian::inline sim
