// meridian reproduce: flags -> write_reproduction (report/reproduction_report.hpp) -> print: every
// number of Rhoades (1972) — printed, its own formula, exact — as Markdown with plots. The committed docs/reproduction.md is this command's output (a test keeps it current).
#include "commands.hpp"
#include "meridian/report/reproduction_report.hpp"

namespace meridian::cli {

Runner register_reproduce(CLI::App& app, FieldFlags&) {
  auto* cmd = app.add_subcommand(
      "reproduce", "Regenerate every number of the 1972 report (printed / own formula / exact) as Markdown with plots");
  struct Opts {
    std::string output = "meridian-reproduction";
    bool no_plots = false;
    std::string format = "svg";
  };
  auto o = std::make_shared<Opts>();
  cmd->add_option("--output", o->output,
                  "folder for reproduction.md and reproduction/*.svg|png (default: ./meridian-reproduction; the "
                  "repository's page is --output docs)");
  cmd->add_flag("--no-plots", o->no_plots, "write only the Markdown");
  cmd->add_option("--format", o->format, "plot format: svg (default, linked from the Markdown) or png")
      ->check(CLI::IsMember({"svg", "png"}));
  return [o]() {
    std::cout << write_reproduction(o->output, o->format, !o->no_plots) << "\n";
    return 0;
  };
}

}  // namespace meridian::cli
