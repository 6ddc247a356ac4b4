#include "meridian/sim/simulate.hpp"

#include <algorithm>
#include <cmath>
#include <optional>

#include "meridian/core/error.hpp"
#include "meridian/sim/disturbance_motion.hpp"

namespace meridian::inline sim {

namespace {

// Neumaier's compensated summation: the mean of ~1e5 nearly equal samples stays exact to ~1 ulp,
// which the 1e-9 arcsec recovery test needs.
class CompensatedSum {
 public:
  void add(double x) {
    const double t = sum_ + x;
    if (std::abs(sum_) >= std::abs(x))
      comp_ += (sum_ - t) + x;
    else
      comp_ += (x - t) + sum_;
    sum_ = t;
  }
  double value() const { return sum_ + comp_; }

 private:
  double sum_ = 0.0, comp_ = 0.0;
};

struct SiteVectors {
  Vec3 w_ie_n;
  Vec3 f_n;
};

SiteVectors site_vectors(const Scenario& sc) {
  return {w_ie_n(sc.site.latitude_rad, sc.site.longitude_rad, sc.earth), Vec3(0.0, 0.0, -sc.site.gravity_m_s2)};
}

double rate_at(const Scenario& sc, const SiteVectors& v, const Triad& triad, double t_s, double* input_rate) {
  const Attitude321 a = sc.attitude_at(t_s);
  const Mat3 C = p_R_n(a);
  const Vec3 w_ip_p = C * v.w_ie_n + w_np_p(a, sc.platform.rate);  // Eq. (4), exact
  const Vec3 f_p = C * v.f_n;                                      // physical specific force, up
  if (input_rate) *input_rate = triad.ira.dot(w_ip_p);
  return indicated_rate(sc.gyro, triad, w_ip_p, f_p);
}

bool platform_is_static(const Scenario& sc) {
  const Attitude321& r = sc.platform.rate;
  return r.eps_N == 0.0 && r.eps_E == 0.0 && r.eps_D == 0.0 && !sc.platform.disturbance;
}

Attitude321 plus(const Attitude321& a, const Attitude321& b) {
  return {a.eps_N + b.eps_N, a.eps_E + b.eps_E, a.eps_D + b.eps_D};
}

// Eq. (1) and the IRA rate at the instant t with the disturbance d(t) added to the 3-2-1 angles
// and d'(t) to their rates: the same exact Eq. (4) as rate_at.
double disturbed_rate_at(const Scenario& sc, const SiteVectors& v, const DisturbanceMotion& dm, const Triad& triad,
                         double t_s, double* input_rate, Attitude321* attitude = nullptr) {
  Attitude321 d, dd;
  dm.at(t_s, d, dd);
  const Attitude321 a = plus(sc.attitude_at(t_s), d);
  const Attitude321 r = plus(sc.platform.rate, dd);
  const Mat3 C = p_R_n(a);
  const Vec3 w_ip_p = C * v.w_ie_n + w_np_p(a, r);  // Eq. (4), exact
  const Vec3 f_p = C * v.f_n;
  if (input_rate) *input_rate = triad.ira.dot(w_ip_p);
  if (attitude) *attitude = a;
  return indicated_rate(sc.gyro, triad, w_ip_p, f_p);
}

// Five-point Gauss–Legendre on [-1, 1] (Abramowitz & Stegun 25.4.30).
constexpr double kGl5X[5] = {-0.9061798459386640, -0.5384693101056831, 0.0, 0.5384693101056831, 0.9061798459386640};
constexpr double kGl5W[5] = {0.2369268850561891, 0.4786286704993665, 0.5688888888888889, 0.4786286704993665,
                             0.2369268850561891};

// Means of Eq. (1) and of the IRA rate over [a, b] (the sample interval).
double disturbed_interval_mean(const Scenario& sc, const SiteVectors& v, const DisturbanceMotion& dm,
                               const Triad& triad, double a, double b, double& input_mean, std::vector<double>& cuts) {
  dm.breakpoints(a, b, cuts);
  double sr = 0, si = 0;
  for (std::size_t p = 0; p + 1 < cuts.size(); ++p) {
    const double c = 0.5 * (cuts[p] + cuts[p + 1]), h = 0.5 * (cuts[p + 1] - cuts[p]);
    for (int j = 0; j < 5; ++j) {
      double in = 0;
      sr += kGl5W[j] * h * disturbed_rate_at(sc, v, dm, triad, c + h * kGl5X[j], &in);
      si += kGl5W[j] * h * in;
    }
  }
  input_mean = si / (b - a);
  return sr / (b - a);
}

}  // namespace

double deterministic_rate(const Scenario& sc, std::size_t k, double t_s) {
  if (sc.platform.disturbance) {
    const DisturbanceMotion dm(*sc.platform.disturbance, sc.site.gravity_m_s2);
    return disturbed_rate_at(sc, site_vectors(sc), dm, sc.schedule.positions.at(k), t_s, nullptr);
  }
  return rate_at(sc, site_vectors(sc), sc.schedule.positions.at(k), t_s, nullptr);
}

SimulationResult simulate(const Scenario& sc, const SimulationOptions& options) {
  const Schedule& sched = sc.schedule;
  sched.validate();
  const SiteVectors v = site_vectors(sc);
  const double dt = 1.0 / sched.sample_rate_hz;
  const bool is_static = platform_is_static(sc);
  std::optional<DisturbanceMotion> dm;
  if (sc.platform.disturbance) dm.emplace(*sc.platform.disturbance, sc.site.gravity_m_s2);
  std::vector<double> cuts, tilt_n, tilt_e;

  SimulationResult out;
  out.midpoint_s = sched.midpoint_s();
  if (options.noise) options.noise->begin_sequence(sched.size());

  // Dwells are simulated in blocks of kBlock samples, so that memory does not grow with the dwell.
  // A multiple of the noise generator's 512-sample chunk: the realisation is the same as in one
  // call per dwell (stochastic_noise.cpp draws chunk by chunk), and the compensated sums run over
  // the same samples in the same order.
  constexpr long kBlock = 65536;
  std::uint64_t total = 0, done = 0;
  for (std::size_t k = 0; k < sched.size(); ++k) total += static_cast<std::uint64_t>(sched.samples_in(k));
  std::vector<double> t, truth, input, rate;
  for (std::size_t k = 0; k < sched.size(); ++k) {
    const long n = sched.samples_in(k);
    const double t0 = sched.start_s(k);
    double static_rate = 0, static_input = 0;
    if (is_static) {
      // A platform at rest has the same deterministic output at every sample: evaluate once.
      static_rate = rate_at(sc, v, sched.positions[k], t0 + 0.5 * dt, &static_input);
    }
    CompensatedSum s_rate, s_truth;
    for (long j0 = 0; j0 < n; j0 += kBlock) {
      const long m = std::min(kBlock, n - j0);
      t.resize(m);
      truth.resize(m);
      input.resize(m);
      for (long j = 0; j < m; ++j) t[j] = t0 + (static_cast<double>(j0 + j) + 0.5) * dt;
      if (is_static) {
        std::fill(truth.begin(), truth.end(), static_rate);
        std::fill(input.begin(), input.end(), static_input);
      } else if (dm) {
        // Each sample the exact interval mean; the tiltmeter reads the true tilt at the stamp.
        tilt_n.resize(m);
        tilt_e.resize(m);
        for (long j = 0; j < m; ++j) {
          truth[j] =
              disturbed_interval_mean(sc, v, *dm, sched.positions[k], t[j] - 0.5 * dt, t[j] + 0.5 * dt, input[j], cuts);
          Attitude321 a;
          disturbed_rate_at(sc, v, *dm, sched.positions[k], t[j], nullptr, &a);
          tilt_n[j] = a.eps_N;
          tilt_e[j] = a.eps_E;
        }
      } else {
        for (long j = 0; j < m; ++j) truth[j] = rate_at(sc, v, sched.positions[k], t[j], &input[j]);
      }
      rate = truth;
      if (options.noise) options.noise->add(k, t, dt, rate);

      for (long j = 0; j < m; ++j) {
        s_rate.add(rate[j]);
        s_truth.add(truth[j]);
      }
      if (options.sink) {
        SampleBlock b;
        b.position = k;
        b.t_s = t;
        b.rate_rad_s = rate;
        b.truth_rate_rad_s = truth;
        b.input_rate_rad_s = input;
        if (dm) {
          b.tilt_north_rad = tilt_n;
          b.tilt_east_rad = tilt_e;
        }
        options.sink->write(b);
      }
      if (options.keep_samples) {
        auto& s = out.samples;
        s.t_s.insert(s.t_s.end(), t.begin(), t.end());
        s.position.insert(s.position.end(), m, static_cast<int>(k + 1));
        s.rate_rad_s.insert(s.rate_rad_s.end(), rate.begin(), rate.end());
        s.truth_rate_rad_s.insert(s.truth_rate_rad_s.end(), truth.begin(), truth.end());
        s.input_rate_rad_s.insert(s.input_rate_rad_s.end(), input.begin(), input.end());
        if (dm) {
          s.tilt_north_rad.insert(s.tilt_north_rad.end(), tilt_n.begin(), tilt_n.end());
          s.tilt_east_rad.insert(s.tilt_east_rad.end(), tilt_e.begin(), tilt_e.end());
        }
      }
      done += static_cast<std::uint64_t>(m);
      if (options.progress) options.progress(done, total);
    }
    out.position_rates_rad_s.push_back(s_rate.value() / static_cast<double>(n));
    out.position_truth_rates_rad_s.push_back(s_truth.value() / static_cast<double>(n));
  }
  return out;
}

}  // namespace meridian::inline sim
