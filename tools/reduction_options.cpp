#include "reduction_options.hpp"

#include "cli_checks.hpp"

namespace meridian::cli {

void add_reduction_options(CLI::App* cmd, ReductionRequest& o, FieldFlags& f) {
  // The numeric inputs in arcsec or deg, each with its plausible range.
  const auto number = [&](const char* flag, const char* field, std::optional<double>& v, const char* help, double lo,
                          double hi) { cmd->add_option(f(flag, field), v, help)->check(in_range(lo, hi)); };
  number("--xp-arcsec", "xp_arcsec", o.xp_arcsec, "polar motion x_p, arcsec (with --yp-arcsec)", -10, 10);
  number("--yp-arcsec", "yp_arcsec", o.yp_arcsec, "polar motion y_p, arcsec", -10, 10);
  cmd->add_option(f("--eop", "eop_file"), o.eop_file, "IERS EOP file for x_p, y_p (or 'builtin'), with --at");
  cmd->add_option(f("--at", "epoch_utc"), o.epoch_utc, "UTC epoch of the observation, ISO 8601 (2020-01-01T00:00:00Z)");
  cmd->add_option("--bulletin", o.bulletin, "finals2000A columns: A or B")->check(CLI::IsMember({"A", "B"}));
  number("--xi-arcsec", "xi_arcsec", o.xi_arcsec, "deflection of the vertical, north component xi = P - phi, arcsec",
         -600, 600);
  number("--eta-arcsec", "eta_arcsec", o.eta_arcsec,
         "deflection of the vertical, east component eta = (L - lambda) cos phi, arcsec", -600, 600);
  number("--zenith-deg", "zenith_deg", o.zenith_deg, "zenith distance of the sight, deg (default 90: horizontal)", 0,
         180);
  cmd->add_flag(f("--utm", "utm"), o.utm, "grid azimuth in the point's UTM zone (needs --xi-arcsec/--eta-arcsec)");
  cmd->add_option(f("--utm-zone", "utm_zone"), o.utm_zone, "force this UTM zone (1..60)");
  number("--tm-lon0-deg", "tm_lon0_deg", o.tm_lon0_deg,
         "grid azimuth on a transverse Mercator with this central meridian, deg", -360, 360);
  number("--xp-sigma-arcsec", "xp_sigma_arcsec", o.xp_sigma_arcsec,
         "1 sigma of x_p, arcsec (default with --eop: the file's error column)", 0, 10);
  number("--yp-sigma-arcsec", "yp_sigma_arcsec", o.yp_sigma_arcsec, "1 sigma of y_p, arcsec", 0, 10);
  number("--xi-sigma-arcsec", "xi_sigma_arcsec", o.xi_sigma_arcsec, "1 sigma of xi, arcsec", 0, 600);
  number("--eta-sigma-arcsec", "eta_sigma_arcsec", o.eta_sigma_arcsec, "1 sigma of eta, arcsec", 0, 600);
  number("--latitude-sigma-arcsec", "latitude_sigma_arcsec", o.latitude_sigma_arcsec,
         "1 sigma of the astronomic latitude, arcsec", 0, 3600);
  number("--longitude-sigma-arcsec", "longitude_sigma_arcsec", o.longitude_sigma_arcsec,
         "1 sigma of the astronomic longitude, arcsec", 0, 3600);
  cmd->add_option(f("--calibration", "calibration_file"), o.calibration_file,
                  "instrument calibration file (meridian calibrate --write): subtract its constant, add its sigma");
  cmd->add_option(f("--tm-k0", "tm_k0"), o.tm_k0, "central scale of that TM (default 0.9996)");
}

}  // namespace meridian::cli
