#include "meridian/design/optimize.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <sstream>

#include "meridian/core/error.hpp"
#include "meridian/core/units.hpp"
#include "meridian/version.hpp"

namespace meridian::inline design {

namespace u = units;

namespace {

struct Candidate {
  std::vector<double> angles_deg;
  std::vector<double> dwell_s;
  double sigma_rad = INFINITY, crb_rad = INFINITY;
};

// Sigma of the estimator for a table schedule (angles, dwells) of the scenario's site and noise.
void evaluate(const Scenario& sc, DesignEstimator est, Candidate& c) {
  Scenario s = sc;
  s.schedule.preset = "custom";
  s.schedule.positions = table_triads(default_table_mount(), c.angles_deg);
  s.schedule.dwell_s = c.dwell_s;
  try {
    const AzimuthVariance v = azimuth_variance(s, est);
    c.sigma_rad = std::sqrt(v.variance_rad2);
    c.crb_rad = std::sqrt(v.crb_variance_rad2);
  } catch (const Error&) {  // e.g. IRA along North only (0, 180 deg at azimuth 0): A unobservable
    c.sigma_rad = c.crb_rad = INFINITY;
  }
}

// Dwells filling T after the slews with whole samples: equal, the remainder spread one sample
// each over the first ones (each at least one sample).
std::vector<double> equal_dwells(std::size_t n, double total_s, double slew_s, double rate_hz) {
  const long samples = std::max<long>(static_cast<long>(n), std::lround((total_s - double(n - 1) * slew_s) * rate_hz));
  std::vector<double> d(n);
  for (std::size_t k = 0; k < n; ++k)
    d[k] = double(samples / static_cast<long>(n) + (static_cast<long>(k) < samples % static_cast<long>(n))) / rate_hz;
  return d;
}

std::vector<double> angles(int n, bool opposite_pairs, double offset_deg) {
  std::vector<double> a;
  const double step = 360.0 / n;
  if (opposite_pairs && n % 2 == 0) {
    for (int k = 0; k < n / 2; ++k) {
      a.push_back(offset_deg + k * step);
      a.push_back(offset_deg + k * step + 180.0);
    }
  } else {
    for (int k = 0; k < n; ++k) a.push_back(offset_deg + k * step);
  }
  return a;
}

// Step 4: move 1/40 of T (whole samples) from one dwell to another while the sigma falls.
void split_dwells(const Scenario& sc, DesignEstimator est, Candidate& best) {
  const double unit = 1.0 / sc.schedule.sample_rate_hz;
  double total = 0;
  for (double d : best.dwell_s) total += d;
  const double delta = std::max(unit, std::round(total / 40.0 / unit) * unit);
  for (int sweep = 0; sweep < 50; ++sweep) {
    bool improved = false;
    for (std::size_t a = 0; a < best.dwell_s.size(); ++a)
      for (std::size_t b = 0; b < best.dwell_s.size(); ++b) {
        if (a == b || best.dwell_s[b] - delta < unit * 0.5) continue;
        Candidate t = best;
        t.dwell_s[a] += delta;
        t.dwell_s[b] -= delta;
        evaluate(sc, est, t);
        if (t.sigma_rad < best.sigma_rad * (1 - 1e-9)) {
          best = std::move(t);
          improved = true;
        }
      }
    if (!improved) break;
  }
}

}  // namespace

OptimizedSchedule optimize_schedule(const Scenario& sc, double total_s, DesignEstimator est) {
  if (sc.noise.empty()) throw Error(sc.source + ": the scenario has no [gyro.noise]: design needs a noise model");
  const double slew = sc.schedule.slew_s, rate = sc.schedule.sample_rate_hz;
  if (!(total_s >= slew + 2.0 / rate))
    throw Error(
        fmt::format("total_s {:g}: too short for two positions of one sample with a {:g} s slew", total_s, slew));
  OptimizedSchedule out;
  Candidate best;
  // 1-3. number of positions, repeats of the set, order, rotation: every combination
  int best_n = 0, best_r = 0;
  for (int n = 2; n <= 16; ++n)
    for (int rep : {1, 2, 3, 5, 10}) {
      const int np = n * rep;
      if (total_s - (np - 1) * slew < np / rate) continue;
      for (bool pairs : {false, true}) {
        if (pairs && n % 2) continue;
        for (double offset : {0.0, 180.0 / n}) {
          Candidate c;
          const std::vector<double> set = angles(n, pairs, offset);
          for (int k = 0; k < rep; ++k) c.angles_deg.insert(c.angles_deg.end(), set.begin(), set.end());
          c.dwell_s = equal_dwells(c.angles_deg.size(), total_s, slew, rate);
          evaluate(sc, est, c);
          if (c.sigma_rad < best.sigma_rad) {
            best = std::move(c);
            best_n = n;
            best_r = rep;
          }
        }
      }
    }
  if (best_n == 0 || !std::isfinite(best.sigma_rad))
    throw Error(fmt::format("total_s {:g}: no table schedule observes the azimuth in this time", total_s));
  out.steps.push_back(
      fmt::format("positions, repeats, order and rotation: {} angles x {} visit(s), equal dwells: "
                  "{:.4g} arcsec",
                  best_n, best_r, best.sigma_rad / u::arcsec));
  // 4. dwell split (coordinate descent; up to 16 dwells, beyond that the search is too costly)
  if (best.dwell_s.size() <= 16) {
    split_dwells(sc, est, best);
    out.steps.push_back(fmt::format("dwell split: {:.4g} arcsec", best.sigma_rad / u::arcsec));
  } else {
    out.steps.push_back(fmt::format("dwell split: not searched ({} dwells)", best.dwell_s.size()));
  }

  out.table_angles_deg = best.angles_deg;
  for (double& a : out.table_angles_deg) a = std::fmod(a, 360.0);
  out.schedule = sc.schedule;
  out.schedule.preset = "custom";
  out.schedule.positions = table_triads(default_table_mount(), out.table_angles_deg);
  out.schedule.dwell_s = best.dwell_s;
  out.total_s = out.schedule.total_s();
  out.sigma_rad = best.sigma_rad;
  out.crb_sigma_rad = best.crb_rad;
  {
    Scenario s = sc;
    s.schedule = out.schedule;
    out.estimator = azimuth_variance(s, est);
  }
  {
    Scenario four = sc;
    const double d = equal_dwells(4, total_s, slew, rate)[0];
    four.schedule = four_position_schedule(d, slew, rate);
    out.four_position_sigma_rad = std::sqrt(azimuth_variance(four, est).variance_rad2);
    out.gain_vs_four_position = out.four_position_sigma_rad / out.sigma_rad;
  }
  // The families at the same T, for comparison (the optimum is never worse than an indexed one).
  DesignOptions opt;
  opt.estimator = est;
  opt.total_s = total_s;
  const DesignResult fam = design_schedule(sc, INFINITY, opt);
  for (const auto& c : fam.curves)
    for (const auto& p : c)
      if (!out.best_family || p.sigma_rad < out.best_family->sigma_rad) out.best_family = p;
  return out;
}

std::string scenario_with_schedule(const std::string& text, const OptimizedSchedule& o) {
  // Drop the [schedule] table (to the next table header) and append the optimised one.
  std::istringstream in(text);
  std::string line, kept;
  bool in_schedule = false;
  while (std::getline(in, line)) {
    std::string t = line;
    t.erase(0, t.find_first_not_of(" \t"));
    if (!t.empty() && t[0] == '[') in_schedule = t.rfind("[schedule]", 0) == 0;
    if (!in_schedule) kept += line + "\n";
  }
  std::string a, d;
  for (std::size_t k = 0; k < o.table_angles_deg.size(); ++k) {
    a += fmt::format("{}{:.17g}", k ? ", " : "", o.table_angles_deg[k]);
    d += fmt::format("{}{:.17g}", k ? ", " : "", o.schedule.dwell_s[k]);
  }
  kept += fmt::format(
      "\n[schedule]  # written by Meridian {} (optimize_schedule): {:.6g} arcsec 1 sigma in {:g} s ({:.3g}x the "
      "report's four positions)\npositions = \"table\"\ntable_angles_deg = [{}]\ndwell_s = [{}]\nslew_s = {:.17g}\n"
      "sample_rate_hz = {:.17g}\n",
      version_string, o.sigma_rad / u::arcsec, o.total_s, o.gain_vs_four_position, a, d, o.schedule.slew_s,
      o.schedule.sample_rate_hz);
  return kept;
}

}  // namespace meridian::inline design
