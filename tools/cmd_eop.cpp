// meridian eop: polar motion and UT1-UTC at one UTC epoch from an IERS EOP file (14 C04, 20 C04, finals2000A).
#include <iostream>

#include "commands.hpp"
#include "meridian/report/geodesy_report.hpp"
#include "meridian/report/output.hpp"

namespace meridian::cli {

Runner register_eop(CLI::App& app) {
  auto* cmd = app.add_subcommand("eop", "Interpolate IERS Earth orientation (x_p, y_p, UT1-UTC) to a UTC epoch");
  struct Opts {
    std::string file, at, bulletin = "A";
    bool json = false;
  };
  auto o = std::make_shared<Opts>();
  cmd->add_option("file", o->file,
                  "EOP file (IERS 14 C04, 20 C04 or finals2000A; kind detected), or 'builtin' for the shipped extract")
      ->required();
  cmd->add_option("--at", o->at, "UTC epoch, ISO 8601: 2020-01-01T00:00:00Z")->required();
  cmd->add_option("--bulletin", o->bulletin, "finals2000A columns: A (with predictions) or B")
      ->check(CLI::IsMember({"A", "B"}));
  cmd->add_flag("--json", o->json, "print one JSON object");
  return [o]() {
    const UtcEpoch epoch = parse_utc_epoch(o->at, {"", 0, "--at"});
    const EopTable table =
        EopTable::load(resolve_eop_path(o->file, ""), o->bulletin == "B" ? EopBulletin::B : EopBulletin::A);
    const EopSample s = table.at(epoch);
    std::cerr << warning_lines(eop_warnings(table, s));
    if (o->json)
      std::cout << eop_json(table, epoch, s) << "\n";
    else
      std::cout << eop_table(table, epoch, s);
    return 0;
  };
}

}  // namespace meridian::cli
