// Command-line parsing of every subcommand: the input is split at NUL bytes into arguments and
// parsed by the real option definitions (tools/), without running the command.
#include <CLI/CLI.hpp>
#include <cstdint>
#include <string>
#include <vector>

#include <deque>

#include "commands.hpp"
#include "options.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::vector<std::string> args{"meridian"};
  std::string cur;
  for (std::size_t i = 0; i < size && args.size() < 64; ++i) {
    if (data[i] == 0) {
      args.push_back(cur);
      cur.clear();
    } else {
      cur += static_cast<char>(data[i]);
    }
  }
  args.push_back(cur);
  CLI::App app{"meridian"};
  app.require_subcommand(1);
  // Keep every Runner: it owns the options the parsed values are written into (discarding it
  // frees them, a use-after-free this harness itself once had; fuzz/regressions/cli).
  std::vector<meridian::cli::Runner> runners;
  std::deque<meridian::cli::FieldFlags> flags;  // stable addresses: a runner keeps its command's
  for (auto reg : meridian::cli::kCommands) runners.push_back(reg(app, flags.emplace_back()));
  meridian::cli::make_numbers_strict(app);
  std::vector<const char*> argv;
  for (const auto& a : args) argv.push_back(a.c_str());
  try {
    app.parse(static_cast<int>(argv.size()), argv.data());
  } catch (const CLI::ParseError&) {
  }
  return 0;
}
