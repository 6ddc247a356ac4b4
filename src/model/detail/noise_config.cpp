// [gyro.noise] of a scenario file: one sub-table per component, keys carrying their units.
#include "model/detail/noise_config.hpp"

#include <cmath>
#include <fmt/format.h>

#include "meridian/core/units.hpp"

namespace meridian::inline model::detail {

namespace u = units;

namespace {

// Plausible magnitudes (docs/reliability.md): far beyond any gyro, well inside where variances
// (value^2 x time) stay finite, so that no noise term can overflow to inf or NaN.
constexpr double kMaxNoise = 1e6;

double positive(io::TableReader& r, const char* key, std::optional<double> v, const char* what) {
  if (!v) r.fail(key, fmt::format("missing required key: {}", what));
  if (!(*v > 0 && *v <= kMaxNoise)) r.fail(key, fmt::format("expected {} in (0, {:g}], got {}", what, kMaxNoise, *v));
  return *v;
}

double non_negative(io::TableReader& r, const char* key, double v, const char* what) {
  if (!(v >= 0 && v <= kMaxNoise)) r.fail(key, fmt::format("expected {} in [0, {:g}], got {}", what, kMaxNoise, v));
  return v;
}

GaussMarkovTerm parse_gauss_markov(io::TableReader& r, const NoiseKeys& k) {
  // Two forms: the driving PSD N (the report's parameter; gyro only) or the stationary 1-sigma
  // sigma = sqrt(N k / 2) (a data sheet's), so N = 2 sigma^2 / k (Rhoades 1972 p. 8).
  if (k.gm_psd)
    r.allow({"preset", "psd_arcmin2_per_h3", k.gm_sigma_key, "correlation_time_h", "correlation_time_s", "start"});
  else
    r.allow({k.gm_sigma_key, "correlation_time_h", "correlation_time_s", "start"});
  r.finish();  // a misspelled key is reported as such, before any "missing key"
  GaussMarkovTerm t;
  const auto preset = k.gm_psd ? r.string("preset") : std::nullopt;
  const bool has_psd = k.gm_psd && r.has("psd_arcmin2_per_h3");
  const bool has_sigma = r.has(k.gm_sigma_key);
  const bool has_k = r.has("correlation_time_h") || r.has("correlation_time_s");
  if (preset) {
    if (has_psd || has_k || has_sigma)
      r.fail(has_psd     ? "psd_arcmin2_per_h3"
             : has_sigma ? k.gm_sigma_key
                         : (r.has("correlation_time_h") ? "correlation_time_h" : "correlation_time_s"),
             "give either preset or psd_arcmin2_per_h3 with correlation_time_h|_s, not both");
    try {
      t = gauss_markov_preset(*preset);
    } catch (const Error& e) {
      r.fail("preset", e.what());
    }
  } else {
    if (has_psd && has_sigma)
      r.fail(k.gm_sigma_key, fmt::format("give either psd_arcmin2_per_h3 or {}, not both", k.gm_sigma_key));
    if (!has_psd && !has_sigma)
      throw_input_error(r.where_table(),
                        k.gm_psd ? fmt::format("missing required key: psd_arcmin2_per_h3 (or {}, or preset = "
                                               "\"production\"|\"state_of_the_art\"|\"future\")",
                                               k.gm_sigma_key)
                                 : fmt::format("missing required key: {}", k.gm_sigma_key));
    const auto kk = r.quantity({{"correlation_time_h", u::hour}, {"correlation_time_s", u::s}});
    if (!kk) throw_input_error(r.where_table(), "missing required key: correlation_time_h or correlation_time_s");
    if (!(*kk >= 1e-6 && *kk <= 1e10))
      r.fail(r.has("correlation_time_h") ? "correlation_time_h" : "correlation_time_s",
             fmt::format("expected a correlation time > 0, in [1e-6, 1e10] s, got {} s", *kk));
    t.correlation_time_s = *kk;
    if (has_psd) {
      const auto psd = r.number("psd_arcmin2_per_h3");
      t.psd_rad2_s3 = non_negative(r, "psd_arcmin2_per_h3", *psd, "a PSD in arcmin^2/h^3") * u::arcmin2_per_h3;
    } else {
      const double sigma = non_negative(r, k.gm_sigma_key, *r.number(k.gm_sigma_key), k.gm_sigma_what) * k.gm_sigma_si;
      t.psd_rad2_s3 = 2.0 * sigma * sigma / t.correlation_time_s;
    }
  }
  if (const auto start = r.string("start")) {
    if (*start == "stationary")
      t.start = GaussMarkovStart::stationary;
    else if (*start == "zero")
      t.start = GaussMarkovStart::zero;
    else
      r.fail("start", "expected \"stationary\" or \"zero\", got '" + *start + "'");
  }
  r.finish();
  return t;
}

}  // namespace

const NoiseKeys& gyro_noise_keys() {
  static const NoiseKeys k{"arw_dpsh",
                           u::deg_per_sqrt_h,
                           "an angle random walk in deg/sqrt(h)",
                           "rate_random_walk",
                           "rrw_dph_per_sqrt_h",
                           u::deg_per_h_sqrt_h,
                           "a rate random walk in deg/h/sqrt(h)",
                           "bias_instability_dph",
                           u::deg_per_h,
                           "a bias instability B in deg/h",
                           "quantum_arcsec",
                           u::arcsec,
                           "an angle quantum in arcsec",
                           "sigma_dph",
                           u::deg_per_h,
                           "a 1-sigma turn-on bias in deg/h",
                           "sigma_dph",
                           u::deg_per_h,
                           "a Gauss-Markov 1-sigma in deg/h",
                           true};
  return k;
}

const NoiseKeys& accel_noise_keys() {
  // Accelerometer analogues (SI inside: m/s/sqrt(s), m/s^2, m/s^2/sqrt(s), m/s): 1 ug = 1e-6 g0;
  // 1 m/s/sqrt(h) = 1/60 m/s/sqrt(s); 1 ug/sqrt(h) = 1e-6 g0 / 60 m/s^2/sqrt(s).
  static const NoiseKeys k{"vrw_m_s_sqrt_h",
                           1.0 / 60.0,
                           "a velocity random walk in m/s/sqrt(h)",
                           "acceleration_random_walk",
                           "random_walk_ug_per_sqrt_h",
                           u::micro_g / 60.0,
                           "an acceleration random walk in ug/sqrt(h)",
                           "bias_instability_ug",
                           u::micro_g,
                           "a bias instability B in ug",
                           "quantum_m_s",
                           1.0,
                           "a velocity quantum in m/s",
                           "sigma_ug",
                           u::micro_g,
                           "a 1-sigma turn-on bias in ug",
                           "sigma_ug",
                           u::micro_g,
                           "a Gauss-Markov 1-sigma in ug",
                           false};
  return k;
}

NoiseModel parse_noise_table(io::TableReader& r, const NoiseKeys& k, std::initializer_list<const char*> extra_tables) {
  NoiseModel m;
  r.allow({"white", "gauss_markov", k.rw_table, "bias_instability", "quantization", "turn_on_bias", "scale_factor"});
  r.allow(extra_tables);
  r.finish();

  if (const toml::table* t = r.table("white")) {
    io::TableReader w(*t, r.file(), r.child_prefix("white"));
    w.allow({k.white_key});
    w.finish();
    m.arw_rad_sqrt_s = non_negative(w, k.white_key, w.required_number(k.white_key), k.white_what) * k.white_si;
    w.finish();
  }

  if (const toml::node* gm = r.node("gauss_markov")) {
    const std::string prefix = r.child_prefix("gauss_markov");
    if (const toml::table* t = gm->as_table()) {
      io::TableReader g(*t, r.file(), prefix);
      m.gauss_markov.push_back(parse_gauss_markov(g, k));
      m.gauss_markov.back().label = "gauss_markov";
    } else if (const toml::array* a = gm->as_array()) {
      int i = 0;
      for (auto&& e : *a) {
        const std::string p = fmt::format("{}[{}]", prefix, i);
        const toml::table* t = e.as_table();
        if (!t)
          throw_input_error({r.file(), static_cast<int>(e.source().begin.line), p},
                            "expected a table [[" + prefix + "]]");
        io::TableReader g(*t, r.file(), p);
        m.gauss_markov.push_back(parse_gauss_markov(g, k));
        m.gauss_markov.back().label = a->size() == 1 ? "gauss_markov" : fmt::format("gauss_markov[{}]", i);
        ++i;
      }
      if (i == 0) r.fail("gauss_markov", "empty array of Gauss-Markov tables");
    } else {
      r.fail("gauss_markov", "expected a table [" + prefix + "] or an array of tables [[" + prefix + "]]");
    }
  }

  if (const toml::table* t = r.table(k.rw_table)) {
    io::TableReader w(*t, r.file(), r.child_prefix(k.rw_table));
    w.allow({k.rw_key});
    w.finish();
    m.rrw_rad_s32 = non_negative(w, k.rw_key, w.required_number(k.rw_key), k.rw_what) * k.rw_si;
    w.finish();
  }

  if (const toml::table* t = r.table("bias_instability")) {
    io::TableReader w(*t, r.file(), r.child_prefix("bias_instability"));
    w.allow({k.bi_key, "tau_min_s", "tau_min_h", "tau_max_s", "tau_max_h", "terms_per_decade"});
    w.finish();
    BiasInstability b;
    b.b_rad_s = positive(w, k.bi_key, w.number(k.bi_key), k.bi_what) * k.bi_si;
    const auto lo = w.quantity({{"tau_min_s", u::s}, {"tau_min_h", u::hour}});
    const auto hi = w.quantity({{"tau_max_s", u::s}, {"tau_max_h", u::hour}});
    if (!lo || !hi)
      throw_input_error(w.where_table(),
                        "missing required keys: tau_min_s|tau_min_h and tau_max_s|tau_max_h "
                        "(the band of correlation times over which the PSD is 1/f)");
    b.tau_min_s = *lo;
    b.tau_max_s = *hi;
    const char* lo_key = w.has("tau_min_s") ? "tau_min_s" : "tau_min_h";
    const char* hi_key = w.has("tau_max_s") ? "tau_max_s" : "tau_max_h";
    if (!(b.tau_min_s >= 1e-6)) w.fail(lo_key, fmt::format("expected a time >= 1e-6 s, got {} s", b.tau_min_s));
    if (!(b.tau_max_s <= 1e10)) w.fail(hi_key, fmt::format("expected a time <= 1e10 s, got {} s", b.tau_max_s));
    if (!(b.tau_max_s / b.tau_min_s <= 1e12)) w.fail(hi_key, "expected tau_max / tau_min <= 1e12 (12 decades)");
    if (!(b.tau_max_s > b.tau_min_s))
      w.fail(hi_key, fmt::format("expected tau_max > tau_min ({} s), got {} s", b.tau_min_s, b.tau_max_s));
    const auto per = w.integer("terms_per_decade").value_or(2);
    if (per < 1 || per > 20) w.fail("terms_per_decade", fmt::format("expected an integer in [1, 20], got {}", per));
    b.terms_per_decade = static_cast<int>(per);
    w.finish();
    auto terms = bias_instability_terms(b);
    const std::size_t base = m.bias_instability.size();
    for (std::size_t i = 0; i < terms.size(); ++i) {
      terms[i].label =
          base == 0 ? fmt::format("bias_instability[{}]", i) : fmt::format("bias_instability{}[{}]", base, i);
      m.gauss_markov.push_back(terms[i]);
    }
    m.bias_instability.push_back(b);
  }

  if (const toml::table* t = r.table("quantization")) {
    io::TableReader w(*t, r.file(), r.child_prefix("quantization"));
    w.allow({k.quantum_key});
    w.finish();
    m.quantization_rad = positive(w, k.quantum_key, w.number(k.quantum_key), k.quantum_what) * k.quantum_si;
    w.finish();
  }
  if (const toml::table* t = r.table("turn_on_bias")) {
    io::TableReader w(*t, r.file(), r.child_prefix("turn_on_bias"));
    w.allow({k.turn_on_key});
    w.finish();
    m.turn_on_bias_rad_s =
        non_negative(w, k.turn_on_key, w.required_number(k.turn_on_key), k.turn_on_what) * k.turn_on_si;
    w.finish();
  }
  if (const toml::table* t = r.table("scale_factor")) {
    io::TableReader w(*t, r.file(), r.child_prefix("scale_factor"));
    w.allow({"sigma_ppm"});
    w.finish();
    m.scale_factor_sigma =
        non_negative(w, "sigma_ppm", w.required_number("sigma_ppm"), "a 1-sigma scale-factor error in ppm") * u::ppm;
    w.finish();
  }
  r.finish();
  return m;
}

NoiseModel parse_gyro_noise(io::TableReader& gyro) {
  const toml::table* noise = gyro.table("noise");
  if (!noise) return {};
  io::TableReader r(*noise, gyro.file(), gyro.child_prefix("noise"));
  return parse_noise_table(r, gyro_noise_keys(), {});
}

}  // namespace meridian::inline model::detail
