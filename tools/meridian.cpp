// meridian: multiple-position gyrocompassing. A thin front end; the work is in libmeridian.
//
// Exit status (README, docs/reliability.md): 0 success, 1 bad input or data, 2 usage (unknown
// subcommand or option, a malformed or out-of-range option value), 3 internal error, 4 target not
// met (design). stdout is held until the command has finished: a command that fails prints nothing
// there. A result that is not finite is an error (1), raised by the report writers (report/output.hpp).
#include <fmt/format.h>

#include <deque>
#include <exception>
#include <new>
#include <sstream>

#include "commands.hpp"
#include "meridian/version.hpp"
#include "meridian/io/atomic_file.hpp"
#include "meridian/io/input_file.hpp"

constexpr int kExitInput = 1, kExitUsage = 2, kExitInternal = 3;

int main(int argc, char** argv) {
  namespace cli = meridian::cli;
  CLI::App app{"meridian — multiple-position gyrocompassing: simulate, solve, reduce, budget, characterise",
               "meridian"};
  app.set_version_flag("--version", std::string("meridian ") + meridian::version_string);
  app.require_subcommand(1);
  std::string exit_statuses;
  for (const cli::ExitStatus& s : cli::kExitStatuses)
    exit_statuses += fmt::format("{}{} {}", exit_statuses.empty() ? "" : ", ", s.code, s.brief);
  app.footer("Exit status: " + exit_statuses +
             ".\nmeridian help CMD (or meridian CMD --help) describes one subcommand.");
  struct Command {
    CLI::App* sub;
    cli::Runner run;
    cli::FieldFlags flags;  // a library error is told in the command's flags
  };
  std::deque<Command> commands;  // stable addresses: a runner keeps its flags
  for (auto reg : cli::kCommands) {
    Command& c = commands.emplace_back();
    c.run = reg(app, c.flags);
    c.sub = app.get_subcommands({}).back();
  }
  cli::make_numbers_strict(app);

  // meridian help [CMD]; an unknown subcommand is named as such.
  const bool help = argc >= 2 && std::string_view(argv[1]) == "help";
  if (help && argc == 2) {
    std::cout << app.help();
    return 0;
  }
  if (const char* name = help ? argv[2] : argc >= 2 && argv[1][0] != '-' ? argv[1] : nullptr) {
    CLI::App* sub = nullptr;
    for (CLI::App* s : app.get_subcommands({}))
      if (s->get_name() == name) sub = s;
    if (sub && help) {
      std::cout << sub->help(app.get_name());
      return 0;
    }
    if (!sub) {
      std::cerr << "meridian: error: unknown subcommand '" << meridian::io::quote_input(name)
                << "'; the subcommands are: " << cli::joined(cli::subcommand_names(app), ", ")
                << (help ? "" : " (meridian help)") << "\n";
      return kExitUsage;
    }
  }

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);  // prints help, the version or the error
    return rc == 0 ? 0 : kExitUsage;
  }

  std::ostringstream held;
  std::streambuf* const console = std::cout.rdbuf(held.rdbuf());
  const auto fail = [console](int status, const std::string& message) {
    std::cout.rdbuf(console);  // what was held is dropped
    std::cerr << "meridian: " << message << "\n";
    return status;
  };
  int rc = 0;
  const Command* ran = nullptr;
  try {
    meridian::io::OutputGroup outputs;  // a command's files are renamed into place together, at its end
    for (const Command& c : commands)
      if (c.sub->parsed()) rc = (ran = &c)->run();
    outputs.commit();
  } catch (const meridian::Error& e) {
    // Messages quote at most ~120 bytes of input (io::quote_input); this cap catches any that do not.
    std::string msg = ran ? ran->flags.message(e) : e.what();
    if (msg.size() > 2000) msg = msg.substr(0, 2000) + fmt::format("… ({} bytes)", msg.size());
    return fail(kExitInput, "error: " + msg);
  } catch (const std::bad_alloc&) {
    return fail(kExitInternal, "internal error: out of memory (an input limit is missing: please report it)");
  } catch (const std::exception& e) {
    return fail(kExitInternal, std::string("internal error: ") + e.what());
  }
  std::cout.rdbuf(console);
  const std::string out = std::move(held).str();
  std::cout << out << std::flush;
  return rc;
}
