#include "reduction_options.hpp"

#include "cli_checks.hpp"

namespace meridian::cli {

void add_reduction_options(CLI::App* cmd, ReductionRequest& o, FieldFlags& f) {
  cmd->add_option(f("--xp-arcsec", "xp_arcsec"), o.xp_arcsec, "polar motion x_p, arcsec (with --yp-arcsec)")
      ->check(in_range(-10, 10));
  cmd->add_option(f("--yp-arcsec", "yp_arcsec"), o.yp_arcsec, "polar motion y_p, arcsec")->check(in_range(-10, 10));
  cmd->add_option(f("--eop", "eop_file"), o.eop_file, "IERS EOP file for x_p, y_p (or 'builtin'), with --at");
  cmd->add_option(f("--at", "epoch_utc"), o.epoch_utc, "UTC epoch of the observation, ISO 8601 (2020-01-01T00:00:00Z)");
  cmd->add_option("--bulletin", o.bulletin, "finals2000A columns: A or B")->check(CLI::IsMember({"A", "B"}));
  cmd->add_option(f("--xi-arcsec", "xi_arcsec"), o.xi_arcsec,
                  "deflection of the vertical, north component xi = P - phi, arcsec")
      ->check(in_range(-600, 600));
  cmd->add_option(f("--eta-arcsec", "eta_arcsec"), o.eta_arcsec,
                  "deflection of the vertical, east component eta = (L - lambda) cos phi, arcsec")
      ->check(in_range(-600, 600));
  cmd->add_option(f("--zenith-deg", "zenith_deg"), o.zenith_deg,
                  "zenith distance of the sight, deg (default 90: horizontal)")
      ->check(in_range(0, 180));
  cmd->add_flag(f("--utm", "utm"), o.utm, "grid azimuth in the point's UTM zone (needs --xi-arcsec/--eta-arcsec)");
  cmd->add_option(f("--utm-zone", "utm_zone"), o.utm_zone, "force this UTM zone (1..60)");
  cmd->add_option(f("--tm-lon0-deg", "tm_lon0_deg"), o.tm_lon0_deg,
                  "grid azimuth on a transverse Mercator with this central meridian, deg")
      ->check(in_range(-360, 360));
  cmd->add_option(f("--xp-sigma-arcsec", "xp_sigma_arcsec"), o.xp_sigma_arcsec,
                  "1 sigma of x_p, arcsec (default with --eop: the file's error column)")
      ->check(in_range(0, 10));
  cmd->add_option(f("--yp-sigma-arcsec", "yp_sigma_arcsec"), o.yp_sigma_arcsec, "1 sigma of y_p, arcsec")
      ->check(in_range(0, 10));
  cmd->add_option(f("--xi-sigma-arcsec", "xi_sigma_arcsec"), o.xi_sigma_arcsec, "1 sigma of xi, arcsec")
      ->check(in_range(0, 600));
  cmd->add_option(f("--eta-sigma-arcsec", "eta_sigma_arcsec"), o.eta_sigma_arcsec, "1 sigma of eta, arcsec")
      ->check(in_range(0, 600));
  cmd->add_option(f("--latitude-sigma-arcsec", "latitude_sigma_arcsec"), o.latitude_sigma_arcsec,
                  "1 sigma of the astronomic latitude, arcsec")
      ->check(in_range(0, 3600));
  cmd->add_option(f("--longitude-sigma-arcsec", "longitude_sigma_arcsec"), o.longitude_sigma_arcsec,
                  "1 sigma of the astronomic longitude, arcsec")
      ->check(in_range(0, 3600));
  cmd->add_option(f("--calibration", "calibration_file"), o.calibration_file,
                  "instrument calibration file (meridian calibrate --write): subtract its constant, add its sigma");
  cmd->add_option(f("--tm-k0", "tm_k0"), o.tm_k0, "central scale of that TM (default 0.9996)");
}

}  // namespace meridian::cli
