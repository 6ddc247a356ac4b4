#include "meridian/geodesy/reduction_request.hpp"

#include <fmt/format.h>

#include <cmath>
#include <utility>
#include <vector>

#include "meridian/core/error.hpp"
#include "meridian/core/units.hpp"
#include "meridian/geodesy/grid.hpp"

namespace meridian::inline geodesy {

namespace u = units;

namespace {

// An error about request field `field`; `also` names the other fields its message names (so a front
// end can spell them as its own flags or keywords, core/error.hpp).
[[noreturn]] void bad(const char* field, const std::string& message, std::vector<std::string> also = {}) {
  throw Error({"", 0, field}, message, std::move(also));
}

double need(const std::optional<double>& v, const char* field, const char* what, std::vector<std::string> also = {}) {
  if (!v) bad(field, fmt::format("missing: {}", what), std::move(also));
  if (!std::isfinite(*v)) bad(field, "expected a finite number");
  return *v;
}

void set_polar_motion(const ReductionRequest& o, bool require, const std::optional<PolarMotion>& fallback,
                      PreparedReduction& p) {
  ReductionInputs& in = p.in;
  const bool fixed = o.xp_arcsec || o.yp_arcsec, from_eop = !o.eop_file.empty() || !o.epoch_utc.empty();
  if (fixed && from_eop)
    bad("eop_file", "give either xp_arcsec and yp_arcsec or eop_file and epoch_utc, not both",
        {"xp_arcsec", "yp_arcsec", "epoch_utc"});
  if (fixed) {
    in.polar_motion = {need(o.xp_arcsec, "xp_arcsec", "x_p in arcsec (with yp_arcsec)", {"yp_arcsec"}) * u::arcsec,
                       need(o.yp_arcsec, "yp_arcsec", "y_p in arcsec (with xp_arcsec)", {"xp_arcsec"}) * u::arcsec};
    // The pole wanders within ~1 arcsec of the CIO (IERS C04 since 1962): 10 arcsec is generous.
    for (const auto& [field, v] :
         {std::pair<const char*, double>{"xp_arcsec", *o.xp_arcsec}, {"yp_arcsec", *o.yp_arcsec}})
      if (!(std::abs(v) <= 10.0))
        bad(field, fmt::format("expected a polar motion coordinate within +-10 arcsec, got {}", v));
    p.have_polar_motion = true;
    p.polar_motion_source = "fixed";
  } else if (from_eop) {
    if (o.eop_file.empty()) bad("eop_file", "epoch_utc needs eop_file FILE (or eop_file builtin)", {"epoch_utc"});
    if (o.epoch_utc.empty())
      bad("epoch_utc", "eop_file needs the UTC epoch epoch_utc, e.g. 2020-01-01T00:00:00Z", {"eop_file"});
    if (o.bulletin != "A" && o.bulletin != "B") bad("bulletin", "expected A or B");
    p.eop = lookup_eop(o.eop_file, o.epoch_utc, o.bulletin);
    const EopSample& s = p.eop->sample;
    in.polar_motion = {s.xp_rad, s.yp_rad};
    if (std::isfinite(s.xp_sigma_rad)) p.sigmas.xp_rad = s.xp_sigma_rad;  // the file's own errors
    if (std::isfinite(s.yp_sigma_rad)) p.sigmas.yp_rad = s.yp_sigma_rad;
    p.warnings = p.eop->warnings;
    p.have_polar_motion = true;
    p.polar_motion_source = "eop";
  } else if (fallback) {
    in.polar_motion = *fallback;
    p.have_polar_motion = true;
    p.polar_motion_source = "scenario";
  } else {
    if (require)
      bad("xp_arcsec", "polar motion is required: xp_arcsec X yp_arcsec Y, or eop_file FILE epoch_utc EPOCH",
          {"yp_arcsec", "eop_file", "epoch_utc"});
    p.polar_motion_source = "none";
  }
}

void set_geometry(const ReductionRequest& o, ReductionInputs& in) {
  if (o.xi_arcsec.has_value() != o.eta_arcsec.has_value())
    bad(o.xi_arcsec ? "eta_arcsec" : "xi_arcsec", "give both components of the deflection of the vertical");
  if (o.xi_arcsec)
    in.deflection = DeflectionOfVertical{need(o.xi_arcsec, "xi_arcsec", "xi") * u::arcsec,
                                         need(o.eta_arcsec, "eta_arcsec", "eta") * u::arcsec};
  if (o.zenith_deg) {
    const double z = need(o.zenith_deg, "zenith_deg", "zenith distance");
    if (!(z > 0.0 && z < 180.0))
      bad("zenith_deg", fmt::format("expected a zenith distance in (0, 180) deg, got {}", z));
    in.zenith_rad = z * u::deg;
  }
  if (o.utm && o.tm_lon0_deg) bad("utm", "give either utm or tm_lon0_deg, not both", {"tm_lon0_deg"});
  if ((o.utm_zone && !o.utm) || (o.tm_k0 && !o.tm_lon0_deg))
    bad(o.utm_zone ? "utm_zone" : "tm_k0", o.utm_zone ? "utm_zone needs utm" : "tm_k0 needs tm_lon0_deg",
        {"utm", "tm_lon0_deg"});
  if (!o.utm && !o.tm_lon0_deg) return;
  if (!in.deflection)
    bad(o.utm ? "utm" : "tm_lon0_deg",
        "a grid azimuth needs the geodetic one: give xi_arcsec and eta_arcsec (0 0 to neglect the deflection)",
        {"xi_arcsec", "eta_arcsec"});
  GridProjection g;
  if (o.utm) {
    g.kind = GridProjection::Kind::Utm;
    if (o.utm_zone) {
      if (!(*o.utm_zone >= 1 && *o.utm_zone <= 60))
        bad("utm_zone", fmt::format("expected a UTM zone 1..60, got {}", *o.utm_zone));
      g.utm_zone = *o.utm_zone;
    }
  } else {
    g.kind = GridProjection::Kind::TransverseMercator;
    g.lon0_rad = need(o.tm_lon0_deg, "tm_lon0_deg", "central meridian") * u::deg;
    g.k0 = o.tm_k0.value_or(0.9996);
  }
  in.grid = g;
}

void set_sigmas(const ReductionRequest& o, PreparedReduction& p) {
  auto set = [](const std::optional<double>& v, double& out) {
    if (v) out = *v * u::arcsec;
  };
  set(o.xp_sigma_arcsec, p.sigmas.xp_rad);
  set(o.yp_sigma_arcsec, p.sigmas.yp_rad);
  set(o.xi_sigma_arcsec, p.sigmas.xi_rad);
  set(o.eta_sigma_arcsec, p.sigmas.eta_rad);
  set(o.latitude_sigma_arcsec, p.sigmas.latitude_rad);
  set(o.longitude_sigma_arcsec, p.sigmas.longitude_rad);
  if ((o.xi_sigma_arcsec || o.eta_sigma_arcsec) && !p.in.deflection)
    bad("xi_sigma_arcsec", "a deflection sigma needs the deflection (xi_arcsec, eta_arcsec)",
        {"xi_arcsec", "eta_arcsec"});
}

}  // namespace

bool ReductionRequest::any() const {
  return xp_arcsec || yp_arcsec || xi_arcsec || eta_arcsec || zenith_deg || tm_lon0_deg || tm_k0 || utm_zone ||
         !eop_file.empty() || !epoch_utc.empty() || utm;
}

EopLookup lookup_eop(const std::string& eop_file, const std::string& epoch_utc, const std::string& bulletin) {
  if (bulletin != "A" && bulletin != "B") bad("bulletin", "expected A or B");
  EopLookup e;
  e.epoch = parse_utc_epoch(epoch_utc, {"", 0, "epoch_utc"});
  e.table = std::make_shared<const EopTable>(
      EopTable::load(resolve_eop_path(eop_file, ""), bulletin == "B" ? EopBulletin::B : EopBulletin::A));
  e.sample = e.table->at(e.epoch);
  e.warnings = eop_warnings(*e.table, e.sample);
  return e;
}

PreparedReduction prepare_reduction(const ReductionRequest& o, double azimuth_rad, double latitude_rad,
                                    double longitude_rad, bool require_polar_motion,
                                    std::optional<PolarMotion> fallback) {
  PreparedReduction p;
  p.in.azimuth_rad = azimuth_rad;
  p.in.latitude_rad = latitude_rad;
  p.in.longitude_rad = longitude_rad;
  set_polar_motion(o, require_polar_motion, fallback, p);
  set_geometry(o, p.in);
  set_sigmas(o, p);
  if (!o.calibration_file.empty()) {
    p.calibration = load_instrument_calibration(o.calibration_file);
    p.in.instrument_constant_rad = p.calibration->constant_rad;
    p.sigmas.instrument_constant_rad = p.calibration->sigma_rad;
  }
  if ((p.in.deflection || p.in.grid) && !p.have_polar_motion)
    bad("xi_arcsec",
        "the geodetic and grid azimuths start from the conventional pole: give polar motion too "
        "(xp_arcsec and yp_arcsec, eop_file and epoch_utc, or 0 0 to neglect it)",
        {"xp_arcsec", "yp_arcsec", "eop_file", "epoch_utc"});
  return p;
}

double ReduceResult::observed_sigma_rad() const {
  return std::hypot(prep.sigmas.azimuth_rad, prep.sigmas.instrument_constant_rad);
}

ReduceResult reduce(const ReduceRequest& q) {
  ReduceResult res;
  const double az = need(q.azimuth_deg, "azimuth_deg", "the observed azimuth in degrees") * u::deg;
  const double lat = need(q.latitude_deg, "latitude_deg", "the astronomic latitude in degrees");
  if (!(std::abs(lat) < kMaxLatitudeDeg))
    bad("latitude_deg",
        fmt::format("expected |latitude| < {} deg (sec P diverges at the poles), got {}", kMaxLatitudeDeg, lat));
  const double lon = need(q.longitude_deg, "longitude_deg", "the astronomic longitude in degrees east");
  if (!(std::abs(lon) <= 360.0)) bad("longitude_deg", fmt::format("expected degrees in [-360, 360], got {}", lon));
  if (!(std::isfinite(q.azimuth_sigma_arcsec) && q.azimuth_sigma_arcsec >= 0.0))
    bad("azimuth_sigma_arcsec", "expected a finite sigma >= 0");
  res.latitude_deg = lat;
  res.longitude_deg = lon;
  res.prep = prepare_reduction(q.reduction, az, lat * u::deg, lon * u::deg, true);
  res.prep.sigmas.azimuth_rad = q.azimuth_sigma_arcsec * u::arcsec;
  const ReductionInputs& in = res.prep.in;
  if (q.target_latitude_deg.has_value() != q.target_longitude_deg.has_value())
    bad("target_latitude_deg", "give both target_latitude_deg and target_longitude_deg", {"target_longitude_deg"});
  if (q.target_latitude_deg && !in.grid)
    bad("target_latitude_deg", "the arc-to-chord correction needs a grid (utm or tm_lon0_deg)", {"utm", "tm_lon0_deg"});
  try {
    res.azimuths = reduce_azimuth(in);
  } catch (const Error& e) {
    bad(q.reduction.utm ? "utm" : "tm_lon0_deg", e.what(), e.fields());
  }
  res.sigmas = propagate_reduction_uncertainty(in, res.prep.sigmas);
  if (q.target_latitude_deg && res.azimuths.grid)
    res.arc_to_chord_rad =
        arc_to_chord(*in.grid, res.azimuths.geodetic->latitude_rad, res.azimuths.geodetic->longitude_rad,
                     *q.target_latitude_deg * u::deg, *q.target_longitude_deg * u::deg);
  return res;
}

}  // namespace meridian::inline geodesy
