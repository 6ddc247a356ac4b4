#pragma once
// Each subcommand registers itself on the app and returns a function to run when it was chosen;
// `flags` is its field -> flag table, with which meridian.cpp tells a library error in flags.
#include <CLI/CLI.hpp>

#include <array>
#include <functional>
#include <iostream>
#include <string>
#include <string_view>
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

/// Every subcommand in --help order; the tool (meridian.cpp) and the CLI fuzzer register these.
inline constexpr Runner (*kCommands[])(CLI::App&, FieldFlags&) = {
    register_demo,         register_simulate, register_reproduce,  register_design, register_solve,
    register_simulate_imu, register_budget,   register_montecarlo, register_eop,    register_reduce,
    register_calibrate,    register_allan,    register_completion, register_man};

/// The exit statuses of every subcommand, defined once: the help footer (meridian.cpp), the man
/// page's EXIT STATUS (cmd_docs.cpp) and the README's table say the same.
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

}  // namespace meridian::cli
