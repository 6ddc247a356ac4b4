// Allan-variance bindings: the NIST SP 1065 estimators at given factors (for meridian.allantools),
// the EDF / chi-square / noise-identification helpers, and the whole analysis (meridian.allan).
#include <cmath>
#include <limits>
#include <memory>
#include <new>
#include <optional>
#include <span>

#include "bindings.hpp"
#include "meridian/allan/allan.hpp"
#include "meridian/allan/allan_analysis.hpp"
#include "meridian/allan/allan_stats.hpp"
#include "meridian/allan/edf_tables.hpp"
#include "meridian/allan/gyro_allan.hpp"
#include "meridian/allan/multi_factor.hpp"
#include "meridian/allan/spectral.hpp"
#include "meridian/allan/streaming.hpp"
#include "meridian/allan/total_estimators.hpp"
#include "meridian/allan/edf.hpp"
#include "meridian/allan/total_stats.hpp"
#include "meridian/core/error.hpp"
#include "meridian/core/units.hpp"

namespace meridian::python {

namespace {

using allan::Estimator;

std::vector<std::size_t> factors_from(const py::array_t<long long, py::array::c_style | py::array::forcecast>& ms) {
  std::vector<std::size_t> out;
  const auto r = ms.unchecked<1>();
  for (py::ssize_t i = 0; i < r.shape(0); ++i) {
    if (r(i) < 1) throw Error("averaging factor m must be >= 1, got " + std::to_string(r(i)));
    out.push_back(static_cast<std::size_t>(r(i)));
  }
  return out;
}

/// The O(N) SP 1065 sums of allan.hpp (the estimator table's phase_sums), as against the
/// per-factor estimators of total_estimators.hpp.
bool direct_estimator(Estimator e) { return allan::estimator_info(e).algorithm == allan::Algorithm::phase_sums; }

/// Phase of frequency input, integrated here and kept per thread between calls (up to kKeep
/// points): a fresh buffer of N doubles costs more in page faults than the O(N) sums themselves
/// (measured 25 ms for 8 MB against 0.3 ms to integrate into a reused one).
class PhaseWorkspace {
 public:
  static constexpr std::size_t kKeep = std::size_t{1} << 22;
  /// n doubles, uninitialised (integrate_rate writes every point), on a 64-byte boundary (whole
  /// cache lines for the vector loads).
  double* get(std::size_t n) {
    if (n > capacity_) {
      data_.reset();
      data_.reset(static_cast<double*>(::operator new (n * sizeof(double), std::align_val_t{64})));
      capacity_ = n;
    }
    return data_.get();
  }
  void trim() {
    if (capacity_ > kKeep) {
      data_.reset();
      capacity_ = 0;
    }
  }

 private:
  struct Free {
    void operator()(double* p) const { ::operator delete (p, std::align_val_t{64}); }
  };
  std::unique_ptr<double, Free> data_;
  std::size_t capacity_ = 0;
};

/// Variances of one estimator at factors m straight from the caller's array (allantools' drop-in):
/// phase as given (no copy, no trend removed), or frequency integrated once into the per-thread
/// workspace (allan/multi_factor.hpp); ADEV and HDEV of frequency at powers of two from block sums
/// of the frequency itself (no phase at all). OADEV at every factor 1..K with K > 400 goes through the
/// all-tau FFT algorithm on a detrended copy, as before.
py::array_t<double> series_variances(const std::string& name, const DoubleArray& data, bool is_rate, double tau0_s,
                                     const py::array_t<long long, py::array::c_style | py::array::forcecast>& ms_in) {
  const Estimator e = allan::parse_estimator(name);
  if (!(tau0_s > 0) || !std::isfinite(tau0_s)) throw Error("sample interval must be positive and finite");
  const std::vector<std::size_t> ms = factors_from(ms_in);
  const std::size_t n = static_cast<std::size_t>(data.shape(0));
  const double* p = data.data();
  thread_local PhaseWorkspace workspace;
  std::vector<double> var;
  {
    py::gil_scoped_release release;
    std::span<const double> phase(p, n);
    if (is_rate && allan::rate_pyramid_applies(e, ms)) {  // ADEV/HDEV at 2^k: no phase needed
      const std::span<const double> y(p, n);
      double total = 0.0;
      var = allan::rate_pyramid_variances(e, y, tau0_s, ms, {workspace.get(n / 2 + 1), n / 2 + 1}, total);
      if (!std::isfinite(total)) {
        const std::size_t bad = allan::first_non_finite(y);
        if (bad < n) throw Error("frequency data: value " + std::to_string(bad) + " is not finite");
      }
    } else if (is_rate) {
      double* x = workspace.get(n + 1);
      const std::span<const double> y(p, n);
      // the sum of the samples is finite unless one is NaN or infinite (or they overflow)
      if (!std::isfinite(allan::integrate_rate(y, tau0_s, {x, n + 1}))) {
        const std::size_t bad = allan::first_non_finite(y);
        if (bad < n) throw Error("frequency data: value " + std::to_string(bad) + " is not finite");
      }
      phase = {x, n + 1};
    } else if (const std::size_t bad = allan::first_non_finite(phase); bad < n) {
      throw Error("phase data: value " + std::to_string(bad) + " is not finite");
    }
    bool all = e == Estimator::oadev && ms.size() > 400;
    for (std::size_t k = 0; all && k < ms.size(); ++k) all = ms[k] == k + 1;
    if (!var.empty() || ms.empty()) {
      // done (pyramid), or nothing to compute
    } else if (all) {
      allan::PhaseRecord rec = allan::phase_from_angle(std::vector<double>(phase.begin(), phase.end()), tau0_s);
      const auto v = allan::variances(e, rec, ms, true);
      var.resize(v.size());
      for (std::size_t k = 0; k < v.size(); ++k) var[k] = v[k].variance;
    } else {
      var = allan::multi_factor_variances(e, phase, tau0_s, ms);
    }
  }
  workspace.trim();
  return to_numpy(std::move(var));
}

/// Variances (rate^2, or angle^2 for TDEV/TTOT, squared statistic for MTIE/TIE rms) of one
/// estimator at each factor, and the library's term counts. `phase` is used as given for the
/// raw-span estimators (MTOT, TTOT, HTOT, Theo1, MTIE, TIE rms, PDEV); the SP 1065 sums of
/// allan.hpp see it with its least-squares line removed (they are invariant to it).
py::tuple phase_variances(const std::string& name, const DoubleArray& phase, double tau0_s,
                          const py::array_t<long long, py::array::c_style | py::array::forcecast>& ms_in) {
  const Estimator e = allan::parse_estimator(name);
  if (!(tau0_s > 0) || !std::isfinite(tau0_s)) throw Error("sample interval must be positive and finite");
  const std::vector<std::size_t> ms = factors_from(ms_in);
  const std::size_t n = static_cast<std::size_t>(phase.shape(0));
  std::vector<double> var(ms.size(), std::numeric_limits<double>::quiet_NaN());
  std::vector<long long> terms(ms.size(), 0);
  const double* x = phase.data();
  if (const std::size_t bad = allan::first_non_finite({x, n}); bad < n)
    throw Error("phase data: value " + std::to_string(bad) + " is not finite");
  {
    py::gil_scoped_release release;
    if (direct_estimator(e)) {
      allan::PhaseRecord rec = allan::phase_from_angle(std::vector<double>(x, x + n), tau0_s);
      bool all = !ms.empty();
      for (std::size_t k = 0; k < ms.size(); ++k) all = all && ms[k] == k + 1;
      const auto v = allan::variances(e, rec, ms, all && ms.size() > 400);
      for (std::size_t k = 0; k < ms.size(); ++k) {
        var[k] = v[k].variance;
        terms[k] = static_cast<long long>(v[k].n_terms);
      }
    } else {
      const std::span<const double> xs(x, n);
      for (std::size_t k = 0; k < ms.size(); ++k) {
        const std::size_t m = ms[k];
        switch (e) {
          case Estimator::mtotdev:
            var[k] = allan::mtot_variance(xs, tau0_s, m);
            break;
          case Estimator::ttotdev:
            var[k] = allan::ttot_variance(xs, tau0_s, m);
            break;
          case Estimator::htotdev:
            var[k] = allan::htot_variance(xs, tau0_s, m);
            break;
          case Estimator::theo1:
            var[k] = allan::theo1_variance(xs, tau0_s, m);
            break;
          case Estimator::mtie: {
            const double v = allan::mtie(xs, m);
            var[k] = v * v;
            break;
          }
          case Estimator::tierms: {
            const double v = allan::tie_rms(xs, m);
            var[k] = v * v;
            break;
          }
          case Estimator::pdev:
            var[k] = allan::pdev_variance(xs, tau0_s, m);
            break;
          default:
            break;
        }
        terms[k] = static_cast<long long>(allan::term_count(e, n, m));
      }
    }
  }
  return py::make_tuple(to_numpy(std::move(var)), to_numpy(std::move(terms)));
}

std::vector<double> opt_array(const std::vector<std::optional<double>>& v) {
  std::vector<double> out(v.size());
  for (std::size_t i = 0; i < v.size(); ++i) out[i] = v[i].value_or(std::numeric_limits<double>::quiet_NaN());
  return out;
}

py::dict fit_dict(const allan::GyroNoiseFit& f) {
  namespace u = units;
  py::dict d;
  d["arw_rad_sqrt_s"] = f.arw_rad_sqrt_s;
  d["arw_dpsh"] = f.arw_rad_sqrt_s / u::deg_per_sqrt_h;
  d["bias_instability_rad_s"] = f.bias_instability_rad_s;
  d["bias_instability_dph"] = f.bias_instability_rad_s / u::deg_per_h;
  d["rrw_rad_s32"] = f.rrw_rad_s32;
  d["rrw_dph_per_sqrt_h"] = f.rrw_rad_s32 / u::deg_per_h_sqrt_h;
  d["quantization_rad"] = f.quantization_rad;
  d["quantization_q_arcsec"] = f.quantization_rad / u::arcsec;
  d["rate_ramp_rad_s2"] = f.rate_ramp_rad_s2;
  d["rate_ramp_dph_per_h"] = f.rate_ramp_rad_s2 / (u::deg_per_h / u::hour);
  py::list gm;
  for (const auto& g : f.gauss_markov) {
    py::dict t;
    t["psd_rad2_s3"] = g.psd_rad2_s3;
    t["psd_arcmin2_per_h3"] = g.psd_rad2_s3 / u::arcmin2_per_h3;
    t["correlation_time_s"] = g.correlation_time_s;
    gm.append(t);
  }
  d["gauss_markov"] = gm;
  d["tau_min_s"] = f.tau_min_s;
  d["tau_max_s"] = f.tau_max_s;
  d["n_points"] = f.n_points;
  d["chi2_per_dof"] = f.chi2_per_dof;
  // Every power-law term (SI): fitted with its interval at the analysis' confidence, or left out
  // with its upper bound, as the CLI's "parameters".
  py::list params;
  for (const auto& p : f.parameters) {
    py::dict t;
    t["name"] = p.name;
    t["fitted"] = p.fitted;
    t["value"] = p.value;
    t["sigma"] = p.sigma;
    t["low"] = p.low;
    t["high"] = p.high;
    t["upper_bound"] = p.upper_bound;
    t["z"] = p.z;
    params.append(t);
  }
  d["parameters"] = params;
  d["omitted_terms"] = f.omitted;
  return d;
}

/// The arguments of analyse, checked as `meridian allan` checks its flags; the estimators parsed.
std::vector<Estimator> checked_analysis_arguments(const DoubleArray& data, double rate_hz, const std::string& input,
                                                  const std::vector<std::string>& estimators, double confidence,
                                                  int gm_terms) {
  if (!(rate_hz > 0) || !std::isfinite(rate_hz)) throw Error("rate_hz must be positive and finite");
  if (input != "rate" && input != "angle") throw Error("input: expected 'rate' or 'angle', got '" + input + "'");
  if (!(confidence > 0 && confidence < 1)) throw Error("confidence must be in (0, 1)");
  if (gm_terms < 0 || gm_terms > 2) throw Error("gm_terms: expected 0, 1 or 2");
  if (data.shape(0) < 3) throw Error(std::to_string(data.shape(0)) + " samples: at least 3 are needed");
  std::vector<Estimator> est;
  for (const auto& s : estimators) est.push_back(allan::parse_estimator(s));
  if (est.empty()) throw Error("estimators: give at least one");
  return est;
}

/// Per estimator: deviations with their bounds, EDF, term counts, tau and factors (NaN where none).
py::dict curves_dict(const allan::AllanAnalysis& a) {
  py::dict curves;
  for (const auto& c : a.curves) {
    py::dict d;
    d["deviation"] = to_numpy(opt_array(c.deviation));
    d["lo"] = to_numpy(opt_array(c.lo));
    d["hi"] = to_numpy(opt_array(c.hi));
    d["edf"] = to_numpy(opt_array(c.edf));
    std::vector<long long> nt(c.n_terms.begin(), c.n_terms.end());
    d["n_terms"] = to_numpy(std::move(nt));
    d["tau_s"] = to_numpy(std::vector<double>(c.tau_s));
    std::vector<long long> f(c.factor.begin(), c.factor.end());
    d["factor"] = to_numpy(std::move(f));
    d["angle"] = allan::is_angle_statistic(c.estimator);
    curves[py::str(std::string(allan::estimator_name(c.estimator)))] = d;
  }
  return curves;
}

/// The analysis as a dict: the averaging times, the noise type at each, the curves and the fit.
py::dict analysis_dict(const allan::AllanAnalysis& a, const std::optional<allan::GyroNoiseFit>& fit) {
  py::dict out;
  out["tau0_s"] = a.tau0_s;
  out["n_phase"] = a.n_phase;
  out["confidence"] = a.confidence;
  std::vector<long long> m(a.m.begin(), a.m.end());
  out["m"] = to_numpy(std::move(m));
  out["tau_s"] = to_numpy(std::vector<double>(a.tau_s));
  std::vector<long long> alpha;
  py::list names, methods;
  for (const auto& n : a.noise) {
    alpha.push_back(n.alpha);
    names.append(allan::noise_name(n.alpha));
    methods.append(std::string(allan::noise_id_method_name(n.method)));
  }
  out["noise_alpha"] = to_numpy(std::move(alpha));
  out["noise_type"] = names;
  out["noise_id_method"] = methods;
  out["curves"] = curves_dict(a);
  if (fit) {
    out["gyro"] = fit_dict(*fit);
    out["noise_block_toml"] = allan::noise_block_toml(*fit, "Gyro noise identified by meridian.allan (Python)");
  } else {
    out["gyro"] = py::none();
    out["noise_block_toml"] = py::none();
  }
  return out;
}

/// The whole analysis of `meridian allan` on an array: SI data (rate rad/s or angle rad).
py::dict analyse(const DoubleArray& data, double rate_hz, const std::string& input,
                 const std::vector<std::string>& estimators, const std::string& taus, double confidence, int gm_terms) {
  const std::vector<Estimator> est = checked_analysis_arguments(data, rate_hz, input, estimators, confidence, gm_terms);
  const allan::TauSet set = allan::parse_tau_set(taus);
  std::vector<double> v = to_vector(data);
  for (std::size_t i = 0; i < v.size(); ++i)
    if (!std::isfinite(v[i])) throw Error("data: sample " + std::to_string(i) + " is not finite");
  const double tau0 = 1.0 / rate_hz;
  allan::AllanAnalysis a;
  std::optional<allan::GyroNoiseFit> fit;
  {
    py::gil_scoped_release release;
    v.reserve(v.size() + 1);
    const allan::PhaseRecord x =
        input == "rate" ? allan::phase_from_rate(std::move(v), tau0) : allan::phase_from_angle(std::move(v), tau0);
    a = allan::analyse(x, est, set, confidence);
    // The IEEE 952 fit exactly as run_allan makes it (gyro_allan.hpp: this analysis' OADEV, else
    // one at log:10), with the intervals at the same confidence.
    allan::GyroFitOptions fo = allan::default_gyro_fit_options();
    fo.gauss_markov_terms = gm_terms;
    fo.confidence = confidence;
    fit = allan::fit_gyro_noise(x, a, fo);
  }
  return analysis_dict(a, fit);
}

/// The estimators' variances at given factors and their term counts (meridian.allantools' deviations).
void bind_variances(py::module_& m) {
  m.def("_phase_variances", &phase_variances, py::arg("estimator"), py::arg("phase"), py::arg("tau0_s"), py::arg("m"),
        "Variances of one SP 1065 estimator at factors m on a phase record (GIL released).");
  m.def("_series_variances", &series_variances, py::arg("estimator"), py::arg("data"), py::arg("is_rate"),
        py::arg("tau0_s"), py::arg("m"),
        "Variances of one estimator at factors m on phase (as given) or frequency data (GIL released).");
  m.def(
      "_phase_from_rate",
      [](const DoubleArray& rate, double tau0_s) {
        if (!(tau0_s > 0) || !std::isfinite(tau0_s)) throw Error("sample interval must be positive and finite");
        const std::size_t n = static_cast<std::size_t>(rate.shape(0));
        const std::span<const double> y(rate.data(), n);
        py::array_t<double> out(static_cast<py::ssize_t>(n + 1));
        double* x = out.mutable_data();
        {
          py::gil_scoped_release release;
          // one read for the mean (which is also the finiteness check), one pass into the array
          if (!std::isfinite(allan::integrate_rate(y, tau0_s, {x, n + 1}))) {
            const std::size_t bad = allan::first_non_finite(y);
            if (bad < n) throw Error("frequency data: value " + std::to_string(bad) + " is not finite");
          }
        }
        return out;
      },
      py::arg("rate"), py::arg("tau0_s"),
      "Phase x[0] = 0, x[i+1] = x[i] + (y[i] - mean y) tau0 (N + 1 points), as allantools' frequency2phase.");
  m.def("_max_factor",
        [](const std::string& e, std::size_t n) { return allan::max_factor(allan::parse_estimator(e), n); });
  m.def("_term_count", [](const std::string& e, std::size_t n, std::size_t mm) {
    return allan::term_count(allan::parse_estimator(e), n, mm);
  });
}

/// Equivalent degrees of freedom, chi-square intervals, bias ratios and the estimator table
/// (allantools' ci / edf functions).
void bind_confidence(py::module_& m) {
  m.def(
      "_edf",
      [](const std::string& e, int alpha, std::size_t mm, std::size_t n) {
        if (alpha < -2 || alpha > 2)
          throw Error("alpha must be in -2..2 (WPM 2 ... RWFM -2), got " + std::to_string(alpha));
        return allan::edf(allan::parse_estimator(e), alpha, mm, n);
      },
      py::arg("estimator"), py::arg("alpha"), py::arg("m"), py::arg("n_phase"),
      "Equivalent degrees of freedom (allan/edf.hpp: Greenhall & Riley 2003; SP 1065 fits for the total family).");
  m.def(
      "_estimator_table",
      [] {
        py::list out;
        for (const allan::EstimatorInfo& e : allan::estimator_table()) {
          py::dict d;
          d["name"] = std::string(e.name);
          d["phase_like"] = e.phase_like;
          d["per_factor"] = e.algorithm == allan::Algorithm::per_factor;
          d["greenhall_riley_edf"] = e.edf == allan::EdfMethod::greenhall_riley;
          d["difference"] = e.difference;
          d["overlapping"] = e.overlapping;
          d["modified"] = e.modified;
          d["bias_corrected"] = e.bias_corrected;
          d["reference"] = std::string(e.reference);
          out.append(d);
        }
        return out;
      },
      "The library's estimator table (allan.hpp): name, phase-like, algorithm, EDF method and kernel.");
  m.def("_bias_ratio", [](const std::string& e, int alpha, std::size_t mm) {
    return allan::bias_ratio(allan::parse_estimator(e), alpha, mm);
  });
  m.def(
      "chi2_quantile",
      [](double p, double nu) {
        if (!(p > 0 && p < 1)) throw Error("p must be in (0, 1)");
        if (!(nu > 0)) throw Error("nu must be > 0");
        return allan::chi2_quantile(p, nu);
      },
      py::arg("p"), py::arg("nu"), "Chi-square quantile: the x with P(chi2_nu <= x) = p.");
  m.def("_deviation_interval", [](double variance, double nu, double confidence) {
    const allan::Interval i = allan::deviation_interval(variance, nu, confidence);
    return py::make_tuple(i.lo, i.hi);
  });
  m.def(
      "_edf_greenhall",
      [](int alpha, int d, std::size_t mm, std::size_t n, bool overlapping, bool modified) {
        return allan::edf_greenhall(alpha, d, mm, n, overlapping, modified);
      },
      py::arg("alpha"), py::arg("d"), py::arg("m"), py::arg("n_phase"), py::arg("overlapping"), py::arg("modified"),
      "EDF by Greenhall's algorithm (Greenhall 2004; as Stable32).");
  m.def("_edf_table5_oadev", &allan::edf_table5_oadev, py::arg("n_phase"), py::arg("m"), py::arg("alpha"),
        "SP 1065 Table 5 EDF of the overlapping Allan variance (NaN for an alpha it lacks).");
  m.def("_edf_table7_totdev", &allan::edf_table7_totdev, py::arg("alpha"), py::arg("t_over_tau"),
        "SP 1065 Table 7 EDF of TOTDEV, b T/tau - c (NaN for an alpha it lacks).");
  m.def("_edf_table8_mtotdev", &allan::edf_table8_mtotdev, py::arg("alpha"), py::arg("t_over_tau"),
        "SP 1065 Table 8 EDF of MTOT, b T/tau - c (NaN for an alpha it lacks).");
}

/// Power-law noise identification (lag-1 autocorrelation, B1/R(n)) and the detrending it uses.
void bind_noise_identification(py::module_& m) {
  m.def("_identify_noise", [](const DoubleArray& phase, double tau0, std::size_t mm) {
    allan::PhaseRecord x = allan::phase_from_angle(to_vector(phase), tau0);
    const allan::NoiseId id = allan::identify_noise(x, mm);
    return py::make_tuple(id.alpha, id.alpha_raw);
  });
  m.def(
      "_lag1_noise_id",
      [](const DoubleArray& data, std::size_t af, bool frequency, int dmin, int dmax) {
        const std::span<const double> x(data.data(), static_cast<std::size_t>(data.shape(0)));
        allan::Lag1NoiseId id;
        {
          py::gil_scoped_release release;
          id = allan::lag1_noise_id(x, af, frequency, dmin, dmax);
        }
        return py::make_tuple(id.alpha_int, id.alpha, id.d, id.rho);
      },
      py::arg("data"), py::arg("af"), py::arg("frequency"), py::arg("dmin"), py::arg("dmax"),
      "(alpha_int, alpha, d, rho) by the lag-1 autocorrelation (Riley & Greenhall 2004).");
  m.def(
      "_lag1_acf",
      [](const DoubleArray& data) {
        return allan::lag1_autocorrelation({data.data(), static_cast<std::size_t>(data.shape(0))});
      },
      py::arg("x"));
  m.def(
      "_detrend",
      [](const DoubleArray& data, int deg) {
        std::vector<double> out;
        {
          py::gil_scoped_release release;
          out = allan::remove_polynomial({data.data(), static_cast<std::size_t>(data.shape(0))}, deg);
        }
        return to_numpy(std::move(out));
      },
      py::arg("x"), py::arg("deg"));
}

/// Sums over records with gaps (NaN) and between two records (allantools' gap-robust and
/// covariance deviations).
void bind_gap_sums(py::module_& m) {
  m.def(
      "_gap_oadev_sum",
      [](const DoubleArray& x, std::size_t mm) {
        const allan::GapSum g = allan::gap_oadev_sum({x.data(), static_cast<std::size_t>(x.shape(0))}, mm);
        return py::make_tuple(g.sum, g.n);
      },
      py::arg("phase"), py::arg("m"), "Gap-tolerant OADEV sum: (sum of squares over finite triples, their number).");
  m.def(
      "_allan_covariance_sum",
      [](const DoubleArray& a, const DoubleArray& b, std::size_t mm) {
        const allan::GapSum g = allan::allan_covariance_sum({a.data(), static_cast<std::size_t>(a.shape(0))},
                                                            {b.data(), static_cast<std::size_t>(b.shape(0))}, mm);
        return py::make_tuple(g.sum, g.n);
      },
      py::arg("phase1"), py::arg("phase2"), py::arg("m"), "Allan covariance sum: (sum of products, number).");
}

/// The running deviations of allantools.realtime.
void bind_streaming(py::module_& m) {
  py::class_<allan::StreamingDeviation>(m, "_StreamingDeviation")
      .def(py::init([](const std::string& kind, double tau0, const std::vector<std::size_t>& afs) {
             using K = allan::StreamingDeviation::Kind;
             const K k =
                 kind == "oadev"   ? K::oadev
                 : kind == "ohdev" ? K::ohdev
                 : kind == "tdev"
                     ? K::tdev
                     : throw Error("streaming deviation: kind must be oadev, ohdev or tdev, got '" + kind + "'");
             return allan::StreamingDeviation(k, tau0, afs);
           }),
           py::arg("kind"), py::arg("tau0"), py::arg("afs"))
      .def("add_phase", &allan::StreamingDeviation::add_phase, py::arg("x"))
      .def("add_factor", &allan::StreamingDeviation::add_factor, py::arg("m"))
      .def("deviations", [](const allan::StreamingDeviation& s) { return to_numpy(s.deviations()); })
      .def("mdev", [](const allan::StreamingDeviation& s) { return to_numpy(s.mdev()); })
      .def("sums", [](const allan::StreamingDeviation& s) { return to_numpy(s.sums()); })
      .def("outer_sums", [](const allan::StreamingDeviation& s) { return to_numpy(s.outer_sums()); })
      .def("phase", [](const allan::StreamingDeviation& s) { return s.phase(); })
      .def("n_points", [](const allan::StreamingDeviation& s) { return s.phase().size(); });
}

/// Conversions between a frequency PSD and Allan variances (allantools' noise models).
void bind_spectral(py::module_& m) {
  m.def(
      "_psd_to_allan_variance",
      [](const DoubleArray& s_y, double df, const DoubleArray& taus, bool modified) {
        std::vector<double> v;
        {
          py::gil_scoped_release release;
          v = allan::psd_to_allan_variance({s_y.data(), static_cast<std::size_t>(s_y.shape(0))}, df,
                                           {taus.data(), static_cast<std::size_t>(taus.shape(0))}, modified);
        }
        return to_numpy(std::move(v));
      },
      py::arg("s_y"), py::arg("df_hz"), py::arg("tau_s"), py::arg("modified"),
      "Allan (or modified Allan) variance from a one-sided frequency PSD on a uniform grid from f = 0.");
  m.def(
      "_piecewise_psd_to_variance",
      [](const DoubleArray& h, const DoubleArray& alpha, const DoubleArray& breaks, const DoubleArray& taus, int d) {
        auto sp = [](const DoubleArray& a) {
          return std::span<const double>(a.data(), static_cast<std::size_t>(a.shape(0)));
        };
        std::vector<double> v;
        {
          py::gil_scoped_release release;
          v = allan::piecewise_psd_to_variance(sp(h), sp(alpha), sp(breaks), sp(taus), d);
        }
        return to_numpy(std::move(v));
      },
      py::arg("h"), py::arg("alpha"), py::arg("breaks_hz"), py::arg("tau_s"), py::arg("d"));
  m.def(
      "_allan_to_piecewise_psd",
      [](const DoubleArray& taus, const DoubleArray& devs, int d) {
        allan::PiecewisePsd p =
            allan::allan_to_piecewise_psd({taus.data(), static_cast<std::size_t>(taus.shape(0))},
                                          {devs.data(), static_cast<std::size_t>(devs.shape(0))}, d);
        return py::make_tuple(to_numpy(std::move(p.nodes_hz)), to_numpy(std::move(p.s_y_nodes)),
                              to_numpy(std::move(p.h)), to_numpy(std::move(p.alpha)));
      },
      py::arg("tau_s"), py::arg("deviation"), py::arg("d"));
}

}  // namespace

void bind_allan(py::module_& m) {
  bind_variances(m);
  bind_confidence(m);
  bind_noise_identification(m);
  bind_gap_sums(m);
  bind_streaming(m);
  bind_spectral(m);
  m.def("_analyse", &analyse, py::arg("data"), py::arg("rate_hz"), py::arg("input"), py::arg("estimators"),
        py::arg("taus"), py::arg("confidence"), py::arg("gm_terms"));
}

}  // namespace meridian::python
