// meridian reproduce: every number of Rhoades (1972) — printed, its own formula, exact — as Markdown
// with plots. The committed docs/reproduction.md is this command's output (a test keeps it current).
#include <filesystem>
#include <iostream>

#include "commands.hpp"
#include "meridian/io/atomic_file.hpp"
#include "meridian/design/reproduction.hpp"
#include "meridian/report/reproduction_report.hpp"

namespace meridian::cli {

namespace fs = std::filesystem;

Runner register_reproduce(CLI::App& app) {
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
    const ReproductionData d = reproduce_report();
    fs::create_directories(o->output);
    write_file_atomic((fs::path(o->output) / "reproduction.md").string(), reproduction_markdown(d, o->format));
    if (!o->no_plots) {
      const fs::path dir = fs::path(o->output) / "reproduction";
      fs::create_directories(dir);
      write_reproduction_plots(dir.string(), d, o->format);
    }
    const fs::path out = fs::absolute(o->output).lexically_normal();
    std::cout << "wrote " << (out / "reproduction.md").string();
    if (!o->no_plots) std::cout << " and 4 plots in " << (out / "reproduction").string() << "/ (" << o->format << ")";
    std::cout << "\n";
    return 0;
  };
}

}  // namespace meridian::cli
