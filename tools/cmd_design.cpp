// meridian design: flags -> DesignRequest -> run_design (design/requests.hpp) -> report: the
// shortest schedule that meets an azimuth-uncertainty target for the scenario's gyro noise.
#include "commands.hpp"
#include "meridian/report/design_report.hpp"

namespace meridian::cli {

Runner register_design(CLI::App& app, FieldFlags& flags) {
  auto* cmd = app.add_subcommand("design",
                                 "Compare 2-, 4-, 8-position schedules and carouseling for the scenario's noise model; "
                                 "return the shortest that meets a target");
  struct Opts {
    DesignRequest req;
    std::string plot;
    bool json = false;
  };
  auto o = std::make_shared<Opts>();
  DesignRequest& r = o->req;
  cmd->add_option("scenario", r.scenario, "scenario file with [gyro.noise] (site, slew and sample rate are used)")
      ->required();
  cmd->add_option("--target-arcsec", r.target_arcsec, "azimuth 1σ to reach (arcsec)")
      ->required()
      ->check(CLI::PositiveNumber);
  cmd->add_option("--estimator", r.estimator,
                  "ols (plain least squares = the report's difference) or gls (noise-weighted)")
      ->check(CLI::IsMember({"ols", "gls"}));
  cmd->add_option("--families", r.families, "subset of: two-position four-position eight-position carousel")
      ->delimiter(',');
  cmd->add_option("--max-total-s", r.max_total_s, "longest sequence considered (s)")->check(CLI::PositiveNumber);
  cmd->add_option("--total-s", r.total_s, "fix the total time (s): every family at this length, lowest 1σ wins")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--carousel-period-s", r.carousel_period_s, "nominal carousel revolution time (s)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--plot", o->plot, "variance-versus-time curves (SVG or PNG, gnuplot)");
  cmd->add_flag("--optimize", r.optimize,
                "search positions, order, table angles and dwell split for the lowest 1σ in --total-s (default: the "
                "scenario's length)");
  cmd->add_option("--write-scenario", r.write_scenario, "with --optimize: write the scenario with the winner")
      ->needs(cmd->get_option("--optimize"));
  cmd->add_flag("--json", o->json, "print one JSON object");
  flags.register_options(*cmd);
  return [o]() {
    const DesignOutcome d = run_design(o->req);
    std::cout << design_output(d, o->req.estimator, o->plot, o->json);
    return d.result.best ? 0 : 4;  // exit status 4: target not met
  };
}

}  // namespace meridian::cli
