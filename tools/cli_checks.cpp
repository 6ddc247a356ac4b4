#include "cli_checks.hpp"

#include <charconv>
#include <cstdint>
#include <fmt/format.h>

#include "meridian/io/input_file.hpp"

namespace meridian::cli {

namespace {

std::string shown(const std::string& s) { return "'" + io::quote_input(s, 60) + "'"; }

// Digits that fit T, the whole text; a sign only where T has one ('+' too).
template <class T>
bool whole_number(const std::string& s) {
  T v = 0;
  const char* b = s.data() + (std::is_signed_v<T> && !s.empty() && s.front() == '+' ? 1 : 0);
  const auto [p, ec] = std::from_chars(b, s.data() + s.size(), v);
  return !s.empty() && (std::is_signed_v<T> || (s.front() != '-' && s.front() != '+')) && ec == std::errc() &&
         p == s.data() + s.size();
}

bool finite_number(const std::string& s) { return parse_finite_number(s).has_value(); }

void strict(CLI::App& app) {
  struct Kind {
    const char* type;  // CLI11's type name
    bool (*ok)(const std::string&);
    std::string expected;
    const char* name;
  };
  static const Kind kinds[] = {
      {"UINT", whole_number<std::uint64_t>, fmt::format("a whole number from 0 to {}", UINT64_MAX), "strict unsigned"},
      {"INT", whole_number<std::int64_t>, fmt::format("a whole number from {} to {}", INT64_MIN, INT64_MAX),
       "strict integer"},
      {"FLOAT", finite_number, "a finite number", "finite number"}};
  for (CLI::Option* opt : app.get_options()) {
    if (opt->get_type_size() == 0) continue;  // a flag
    // The type name, with any validator's description after a ':' ("FLOAT:POSITIVE").
    const std::string full = opt->get_type_name(), type = full.substr(0, full.find(':'));
    for (const Kind& k : kinds)
      if (type == k.type)
        opt->check(CLI::Validator(
            [&k](std::string& s) { return k.ok(s) ? std::string() : shown(s) + " is not " + k.expected; }, "", k.name));
  }
  for (CLI::App* sub : app.get_subcommands({})) strict(*sub);
}

}  // namespace

void make_numbers_strict(CLI::App& app) { strict(app); }

CLI::Validator in_range(double lo, double hi) {
  return CLI::Validator(
      [lo, hi](std::string& s) -> std::string {
        const std::optional<double> v = parse_finite_number(s);
        return v && *v >= lo && *v <= hi ? "" : fmt::format("{} is not a number in [{:g}, {:g}]", shown(s), lo, hi);
      },
      fmt::format("[{:g}, {:g}]", lo, hi));
}

CLI::Validator positive(double hi) {
  const bool bounded = hi < std::numeric_limits<double>::max();
  return CLI::Validator(
      [hi, bounded](std::string& s) -> std::string {
        const std::optional<double> v = parse_finite_number(s);
        if (v && *v > 0 && *v <= hi) return "";
        return bounded ? fmt::format("{} is not a number in (0, {:g}]", shown(s), hi)
                       : shown(s) + " is not a positive number";
      },
      bounded ? fmt::format("(0, {:g}]", hi) : std::string("> 0"));
}

CLI::Validator number_list(double lo, double hi, std::vector<std::size_t> counts, std::string form) {
  return CLI::Validator(
      [lo, hi, counts, form](std::string& s) -> std::string {
        const std::vector<double> v = parse_number_list(s);
        bool ok = std::find(counts.begin(), counts.end(), v.size()) != counts.end();
        for (double x : v) ok = ok && x >= lo && x <= hi;
        return ok ? "" : fmt::format("{} is not {} (numbers in [{:g}, {:g}])", shown(s), form, lo, hi);
      },
      form);
}

}  // namespace meridian::cli
