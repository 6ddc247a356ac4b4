// [platform.disturbance] of a scenario file: sway, bumps and seismic tilt, keys carrying their units
// (model/disturbance.hpp; docs/disturbances.md).
#include "model/detail/disturbance_config.hpp"

#include <cmath>
#include <fmt/format.h>
#include <string>

#include "meridian/core/units.hpp"

namespace meridian::inline model::detail {

namespace u = units;

namespace {

constexpr const char* kAxis[3] = {"north", "east", "azimuth"};
constexpr double kMaxAngleDeg = 10.0;  // a disturbance, not an attitude: far beyond any site

void parse_sway(io::TableReader& r, double fs, TiltSway& s) {
  for (int i = 0; i < 3; ++i) {
    const std::string a = fmt::format("sway_{}_arcsec", kAxis[i]), ad = fmt::format("sway_{}_deg", kAxis[i]);
    const std::string p = fmt::format("sway_{}_period_s", kAxis[i]), ph = fmt::format("sway_{}_phase_deg", kAxis[i]);
    const auto amp = r.quantity({{a.c_str(), u::arcsec}, {ad.c_str(), u::deg}}, kMaxAngleDeg * u::deg);
    const auto period = r.number(p);
    const auto phase = r.number_in(ph, -360.0, 360.0);
    if (!amp) {
      if (period || phase) r.fail(period ? p : ph, fmt::format("given without the sway amplitude {} (or {})", a, ad));
      continue;
    }
    if (!period) r.fail(a, fmt::format("a sway needs its period: missing key {}", p));
    // The sway must be sampled: its frequency below the schedule's Nyquist frequency.
    if (!(*period > 2.0 / fs) || !(*period <= 1e7))
      r.fail(p, fmt::format("expected a period in ({:g}, 1e7] s (above two sample intervals of the schedule's "
                            "{:g} Hz), got {}",
                            2.0 / fs, fs, *period));
    s.amplitude_rad[i] = *amp;
    s.period_s[i] = *period;
    s.phase_rad[i] = phase.value_or(0.0) * u::deg;
  }
}

std::vector<TiltBump> read_bumps(io::TableReader& r) {
  std::vector<TiltBump> out;
  const toml::node* n = r.node("bump");
  if (!n) return out;
  const toml::array* a = n->as_array();
  if (!a || a->empty()) r.fail("bump", "expected an array of tables [[platform.disturbance.bump]]");
  std::size_t i = 0;
  for (auto&& e : *a) {
    const toml::table* t = e.as_table();
    const std::string prefix = r.child_prefix(fmt::format("bump[{}]", i++));
    if (!t) throw_input_error({r.file(), static_cast<int>(e.source().begin.line), prefix}, "expected a table");
    io::TableReader b(*t, r.file(), prefix);
    TiltBump bump;
    const auto t_s = b.number("t_s");
    if (!t_s) throw_input_error(b.where_table(), "missing required key: t_s (onset, s from the start of the sequence)");
    if (!(std::abs(*t_s) <= 1e9)) b.fail("t_s", fmt::format("expected an onset time in s within 1e9, got {}", *t_s));
    bump.t_s = *t_s;
    bump.step_rad[0] =
        b.quantity({{"tilt_north_arcsec", u::arcsec}, {"tilt_north_deg", u::deg}}, kMaxAngleDeg * u::deg).value_or(0);
    bump.step_rad[1] =
        b.quantity({{"tilt_east_arcsec", u::arcsec}, {"tilt_east_deg", u::deg}}, kMaxAngleDeg * u::deg).value_or(0);
    bump.step_rad[2] =
        b.quantity({{"azimuth_arcsec", u::arcsec}, {"azimuth_deg", u::deg}}, kMaxAngleDeg * u::deg).value_or(0);
    bump.relax_s = b.number("relax_s").value_or(bump.relax_s);
    bump.rise_s = b.number("rise_s").value_or(bump.rise_s);
    if (!(bump.relax_s > 0 && bump.relax_s <= 1e7))
      b.fail("relax_s", fmt::format("expected a relaxation time in (0, 1e7] s, got {}", bump.relax_s));
    if (!(bump.rise_s >= 1e-6 && bump.rise_s < bump.relax_s))
      b.fail("rise_s",
             fmt::format("expected a rise time in [1e-6 s, relax_s = {} s), got {}", bump.relax_s, bump.rise_s));
    b.finish();
    out.push_back(bump);
  }
  return out;
}

SeismicTilt read_seismic(io::TableReader& r, double fs) {
  SeismicTilt s;
  const std::string spectrum = r.string("spectrum").value_or("nlnm");
  const bool has_db = r.has("db_above_nlnm"), has_table = r.has("psd_table_arcsec2_per_hz");
  if (spectrum == "nlnm") {
    s.spectrum = SeismicSpectrum::nlnm;
    if (has_table) r.fail("psd_table_arcsec2_per_hz", "belongs to spectrum = \"table\" (the spectrum is \"nlnm\")");
    s.db_above_nlnm = r.number_in("db_above_nlnm", -100.0, 200.0).value_or(0.0);
  } else if (spectrum == "table") {
    s.spectrum = SeismicSpectrum::table;
    if (has_db) r.fail("db_above_nlnm", "belongs to spectrum = \"nlnm\" (the spectrum is \"table\")");
    const toml::node* n = r.node("psd_table_arcsec2_per_hz");
    const toml::array* a = n ? n->as_array() : nullptr;
    if (!a || a->empty())
      r.fail("psd_table_arcsec2_per_hz",
             "spectrum = \"table\" needs psd_table_arcsec2_per_hz = [[f_hz, psd], ...] (tilt PSD in arcsec^2/Hz at "
             "increasing frequencies)");
    std::size_t i = 0;
    for (auto&& e : *a) {
      SourceLocation w = r.where("psd_table_arcsec2_per_hz");
      w.key += fmt::format("[{}]", i++);
      const toml::array* pair = e.as_array();
      if (!pair || pair->size() != 2) throw_input_error(w, "expected a pair [f_hz, psd_arcsec2_per_hz]");
      const double f = io::node_number(*pair->get(0), w), p = io::node_number(*pair->get(1), w);
      if (!(f > 0 && f < 1e6)) throw_input_error(w, fmt::format("expected a frequency in (0, 1e6) Hz, got {}", f));
      if (!(p >= 0 && p <= 1e12))
        throw_input_error(w, fmt::format("expected a PSD in [0, 1e12] arcsec^2/Hz, got {}", p));
      if (!s.table_f_hz.empty() && !(f > s.table_f_hz.back()))
        throw_input_error(w, fmt::format("frequencies must increase: {} Hz after {} Hz", f, s.table_f_hz.back()));
      s.table_f_hz.push_back(f);
      s.table_psd_rad2_hz.push_back(p * u::arcsec * u::arcsec);
    }
    s.f_min_hz = s.table_f_hz.front();
    s.f_max_hz = s.table_f_hz.back();
  } else {
    r.fail("spectrum", "expected \"nlnm\" or \"table\", got '" + spectrum + "'");
  }
  s.f_min_hz = r.number("f_min_hz").value_or(s.f_min_hz);
  s.f_max_hz = r.number("f_max_hz").value_or(s.f_max_hz);
  if (!(s.f_min_hz > 0 && s.f_min_hz < 1e6))
    r.fail("f_min_hz", fmt::format("expected a frequency in (0, 1e6) Hz, got {}", s.f_min_hz));
  if (!(s.f_max_hz > s.f_min_hz))
    r.fail("f_max_hz", fmt::format("expected f_max_hz > f_min_hz = {} Hz, got {}", s.f_min_hz, s.f_max_hz));
  if (!(s.f_max_hz < 0.5 * fs))
    r.fail(r.has("f_max_hz") ? "f_max_hz" : "psd_table_arcsec2_per_hz",
           fmt::format("the seismic band must end below the schedule's Nyquist frequency {:g} Hz, got {} Hz", 0.5 * fs,
                       s.f_max_hz));
  if (const auto k = r.integer("components")) {
    if (!(*k >= 1 && *k <= 4096)) r.fail("components", fmt::format("expected 1 .. 4096 sinusoids, got {}", *k));
    s.components = static_cast<int>(*k);
  }
  if (const auto seed = r.integer("seed")) {
    if (*seed < 0) r.fail("seed", fmt::format("expected a seed >= 0, got {}", *seed));
    s.seed = static_cast<std::uint64_t>(*seed);
  }
  if (const toml::node* n = r.node("axes")) {
    const toml::array* a = n->as_array();
    if (!a || a->empty()) r.fail("axes", "expected a non-empty array of \"north\", \"east\", \"azimuth\"");
    s.axes = {false, false, false};
    for (auto&& e : *a) {
      const auto* v = e.as_string();
      bool ok = false;
      for (int i = 0; v && i < 3; ++i)
        if (v->get() == kAxis[i]) ok = s.axes[i] = true;
      if (!ok) r.fail("axes", "expected a non-empty array of \"north\", \"east\", \"azimuth\"");
    }
  }
  r.finish();
  return s;
}

}  // namespace

PlatformDisturbance parse_disturbance(io::TableReader& r, double fs) {
  PlatformDisturbance d;
  r.allow({"bump", "seismic"});
  parse_sway(r, fs, d.sway);
  d.bumps = read_bumps(r);
  if (const toml::table* t = r.table("seismic")) {
    io::TableReader s(*t, r.file(), r.child_prefix("seismic"));
    d.seismic = read_seismic(s, fs);
  }
  r.finish();
  return d;
}

}  // namespace meridian::inline model::detail
