// meridian eop: flags -> lookup_eop (geodesy/reduction_request.hpp) -> print: polar motion and
// UT1-UTC at one UTC epoch from an IERS EOP file (14 C04, 20 C04, finals2000A).
#include "commands.hpp"
#include "meridian/report/geodesy_report.hpp"
#include "meridian/report/output.hpp"

namespace meridian::cli {

Runner register_eop(CLI::App& app, FieldFlags& flags) {
  auto* cmd = app.add_subcommand("eop", "Interpolate IERS Earth orientation (x_p, y_p, UT1-UTC) to a UTC epoch");
  struct Opts {
    std::string file, at, bulletin = "A";
    bool json = false;
  };
  auto o = std::make_shared<Opts>();
  cmd->add_option("file", o->file,
                  "EOP file (IERS 14 C04, 20 C04 or finals2000A; kind detected), or 'builtin' for the shipped extract")
      ->required();
  cmd->add_option(flags("--at", "epoch_utc"), o->at, "UTC epoch, ISO 8601: 2020-01-01T00:00:00Z")->required();
  cmd->add_option("--bulletin", o->bulletin, "finals2000A columns: A (with predictions) or B")
      ->check(CLI::IsMember({"A", "B"}));
  cmd->add_flag("--json", o->json, "print one JSON object");
  return [o]() {
    const EopLookup e = lookup_eop(o->file, o->at, o->bulletin);
    std::cerr << warning_lines(e.warnings);
    std::cout << (o->json ? eop_json(*e.table, e.epoch, e.sample) + "\n" : eop_table(*e.table, e.epoch, e.sample));
    return 0;
  };
}

}  // namespace meridian::cli
