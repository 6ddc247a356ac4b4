#pragma once
// Each subcommand registers itself on the app and returns a function to run when it was chosen;
// `flags` is its field -> flag table, with which meridian.cpp tells a library error in flags.
#include <CLI/CLI.hpp>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <functional>
#include <iostream>
#include <regex>
#include <sstream>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include "options.hpp"
#include "meridian/report/output.hpp"

namespace meridian::cli {

using Runner = std::function<int()>;

Runner register_demo(CLI::App& app, FieldFlags& flags);
Runner register_simulate(CLI::App& app, FieldFlags& flags);
Runner register_reproduce(CLI::App& app, FieldFlags& flags);
Runner register_design(CLI::App& app, FieldFlags& flags);
Runner register_solve(CLI::App& app, FieldFlags& flags);
Runner register_simulate_imu(CLI::App& app, FieldFlags& flags);
Runner register_budget(CLI::App& app, FieldFlags& flags);
Runner register_montecarlo(CLI::App& app, FieldFlags& flags);
Runner register_eop(CLI::App& app, FieldFlags& flags);
Runner register_reduce(CLI::App& app, FieldFlags& flags);
Runner register_calibrate(CLI::App& app, FieldFlags& flags);
Runner register_allan(CLI::App& app, FieldFlags& flags);
Runner register_completion(CLI::App& app, FieldFlags& flags);
Runner register_man(CLI::App& app, FieldFlags& flags);

/// A progress line with ETA on stderr for a long job, when stderr is a terminal (none in CI, pipes
/// or files): "simulate-imu: 42 % (4.2e6 of 1e7 samples), ETA 3 s" (report/output.hpp).
inline ProgressLine terminal_progress(std::string label, std::string unit = "samples") {
  if (::isatty(2) != 1) return ProgressLine(std::move(label), nullptr, std::move(unit));
  return ProgressLine(
      std::move(label),
      [](const std::string& text) {
        std::fputs(text.c_str(), stderr);
        std::fflush(stderr);
      },
      std::move(unit));
}

/// The exit statuses of every subcommand, defined once: the help footer (meridian.cpp), the man
/// page's EXIT STATUS (cmd_man.cpp) and the README's table say the same.
struct ExitStatus {
  int code;
  std::string_view brief;    // the help footer's words
  std::string_view meaning;  // the man page's
};
inline constexpr std::array<ExitStatus, 7> kExitStatuses{{
    {0, "success", "success"},
    {1, "bad input or data", "bad input or data (a file, key, value or row), or a result that would not be finite"},
    {2, "usage", "usage: an unknown subcommand or option, a malformed or out-of-range option value"},
    {3, "internal error", "internal error (please report it)"},
    {4, "target not met (design)", "target not met (design)"},
    {130, "interrupted (SIGINT)",
     "interrupted by SIGINT (Ctrl-C); solve --follow first prints the estimate of what it read"},
    {143, "terminated (SIGTERM)", "terminated by SIGTERM; solve --follow first prints the estimate of what it read"},
}};

/// `meridian help [CMD]` is answered before CLI11 parses (meridian.cpp), so it is no CLI11
/// subcommand; the completion scripts and the man page list it with this description.
inline constexpr std::string_view kHelpDescription = "Describe the subcommands, or one: meridian help CMD";

/// The words joined by `sep`.
inline std::string joined(const std::vector<std::string>& words, const std::string& sep) {
  std::string s;
  for (const std::string& w : words) s += (s.empty() ? "" : sep) + w;
  return s;
}
/// The names of the subcommands, in the order registered.
inline std::vector<std::string> subcommand_names(const CLI::App& app) {
  std::vector<std::string> names;
  for (const CLI::App* sub : app.get_subcommands({})) names.push_back(sub->get_name());
  return names;
}

/// The command-line definition as the man page (cmd_man.cpp) and the completion scripts
/// (cmd_completion.cpp) render it, read from CLI11 once (cli_doc) so that they say the same.
struct OptionDoc {
  std::vector<std::string> names;  ///< dashes included ("-h", "--help"); a positional's name
  bool positional = false, required = false, help = false;
  int min = 0, max = 0;              ///< how many values it takes (0: a flag)
  std::string type, value;           ///< CLI11's type name ("FLOAT:[0, 1]") and its value's name ("FLOAT")
  std::vector<std::string> choices;  ///< the values of a set (CLI::IsMember), else none
  std::string description;
  std::vector<std::vector<std::string>> excludes;  ///< the names of each option it excludes
};
struct CommandDoc {
  std::string name, description;
  std::vector<OptionDoc> options;
};
struct CliDoc {
  CommandDoc app;                    ///< the program: its name, description and own options
  std::vector<CommandDoc> commands;  ///< the subcommands, in the order registered
  std::vector<std::string> names;    ///< theirs
};

inline std::vector<std::string> option_names(const CLI::Option& o) {
  std::vector<std::string> names;
  for (const std::string& n : o.get_snames()) names.push_back("-" + n);
  for (const std::string& n : o.get_lnames()) names.push_back("--" + n);
  return o.nonpositional() ? names : std::vector<std::string>{o.get_name()};
}
inline CommandDoc command_doc(const CLI::App& cmd) {
  CommandDoc c{cmd.get_name(), cmd.get_description(), {}};
  for (const CLI::Option* o : cmd.get_options()) {
    OptionDoc& d = c.options.emplace_back();
    d.names = option_names(*o);
    d.positional = !o->nonpositional();
    d.required = o->get_required();
    d.help = o == cmd.get_help_ptr();
    d.min = o->get_items_expected_min();
    d.max = o->get_items_expected_max();
    d.type = o->get_type_name();
    // The value's name as --help shows it, without CLI11's range or set: "FLOAT", "TEXT", "UINT".
    d.value = d.type.substr(0, d.type.find_first_of(": "));
    if (d.value.empty()) d.value = "VALUE";
    // The values of an option checked by CLI::IsMember (its type name ends ":{a,b,c}"): "," itself
    // is a choice, so empty items are kept.
    static const std::regex set(R"(:\{([^}]*)\})");
    std::smatch m;
    std::istringstream in(std::regex_search(d.type, m, set) ? m[1].str() : "");
    for (std::string v; std::getline(in, v, ',');) d.choices.push_back(v);
    d.description = o->get_description();
    for (const CLI::Option* x : o->get_excludes()) d.excludes.push_back(option_names(*x));
  }
  return c;
}
inline CliDoc cli_doc(const CLI::App& app) {
  CliDoc doc{command_doc(app), {}, subcommand_names(app)};
  for (const CLI::App* sub : app.get_subcommands({})) doc.commands.push_back(command_doc(*sub));
  return doc;
}

}  // namespace meridian::cli
