// meridian reduce: a gyro (astronomic, instantaneous-pole) azimuth to the conventional pole, the
// ellipsoid (Laplace) and a map grid (UTM/TM), side by side. The work is meridian::reduce().
#include "commands.hpp"
#include "meridian/report/geodesy_report.hpp"
#include "meridian/report/output.hpp"

namespace meridian::cli {

Runner register_reduce(CLI::App& app, FieldFlags& f) {
  auto* cmd = app.add_subcommand("reduce",
                                 "Reduce a gyro azimuth: instantaneous pole -> conventional pole -> geodetic -> grid");
  struct Opts {
    ReduceRequest req;
    bool json = false;
  };
  auto o = std::make_shared<Opts>();
  ReduceRequest& r = o->req;
  const FieldOptions opt{cmd, f};
  opt("--azimuth-deg", r.azimuth_deg, "observed astronomic azimuth (instantaneous pole), deg clockwise from north")
      ->check(in_range(-360, 360));
  opt("--latitude-deg", r.latitude_deg, "observed astronomic latitude, deg")->check(in_range(-90, 90));
  opt("--longitude-deg", r.longitude_deg, "observed astronomic longitude, deg east")->check(in_range(-360, 360));
  opt("--azimuth-sigma-arcsec", r.azimuth_sigma_arcsec, "1 sigma of the observed azimuth, arcsec (default 0)")
      ->check(in_range(0, 1e6));
  add_reduction_options(cmd, r.reduction, f);
  opt("--target-latitude-deg", r.target_latitude_deg, "geodetic latitude of the sighted target (arc-to-chord t-T)")
      ->check(in_range(-90, 90));
  opt("--target-longitude-deg", r.target_longitude_deg, "geodetic longitude of the sighted target")
      ->check(in_range(-360, 360));
  cmd->add_flag("--json", o->json, "print one JSON object");
  return [o]() {
    const ReduceResult res = reduce(o->req);
    std::cerr << warning_lines(res.prep.warnings);
    std::cout << (o->json ? reduce_json(res) + "\n" : reduce_table(res));
    return 0;
  };
}

}  // namespace meridian::cli
