#include "cli_checks.hpp"

#include <charconv>
#include <cmath>
#include <cstdint>
#include <fmt/format.h>
#include <string>

#include "meridian/io/input_file.hpp"

namespace meridian::cli {

namespace {

std::string shown(const std::string& s) { return "'" + io::quote_input(s, 60) + "'"; }

bool parse_double(const std::string& s, double& v) {
  const char* b = s.data();
  const char* e = b + s.size();
  if (b != e && *b == '+') ++b;
  auto [p, ec] = std::from_chars(b, e, v);
  return b != e && ec == std::errc() && p == e;
}

std::string check_uint(std::string& s) {
  std::uint64_t v = 0;
  auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (s.empty() || s.front() == '-' || s.front() == '+' || ec != std::errc() || p != s.data() + s.size())
    return fmt::format("{} is not a whole number from 0 to {}", shown(s), UINT64_MAX);
  return {};
}

std::string check_int(std::string& s) {
  std::int64_t v = 0;
  const char* b = s.data() + (!s.empty() && s.front() == '+' ? 1 : 0);
  auto [p, ec] = std::from_chars(b, s.data() + s.size(), v);
  if (s.empty() || ec != std::errc() || p != s.data() + s.size())
    return fmt::format("{} is not a whole number from {} to {}", shown(s), INT64_MIN, INT64_MAX);
  return {};
}

std::string check_float(std::string& s) {
  double v = 0;
  if (!parse_double(s, v) || !std::isfinite(v)) return fmt::format("{} is not a finite number", shown(s));
  return {};
}

void strict(CLI::App& app) {
  for (CLI::Option* opt : app.get_options()) {
    if (opt->get_type_size() == 0) continue;  // a flag
    // The type name, with any validator's description after a ':' ("FLOAT:POSITIVE").
    const std::string full = opt->get_type_name();
    const std::string type = full.substr(0, full.find(':'));
    if (type == "UINT")
      opt->check(CLI::Validator(check_uint, "", "strict unsigned"));
    else if (type == "INT")
      opt->check(CLI::Validator(check_int, "", "strict integer"));
    else if (type == "FLOAT")
      opt->check(CLI::Validator(check_float, "", "finite number"));
  }
  for (CLI::App* sub : app.get_subcommands({})) strict(*sub);
}

}  // namespace

void make_numbers_strict(CLI::App& app) { strict(app); }

CLI::Validator in_range(double lo, double hi) {
  return CLI::Validator(
      [lo, hi](std::string& s) -> std::string {
        double v = 0;
        if (!parse_double(s, v) || !(v >= lo && v <= hi))
          return fmt::format("{} is not a number in [{:g}, {:g}]", shown(s), lo, hi);
        return {};
      },
      fmt::format("[{:g}, {:g}]", lo, hi));
}

CLI::Validator positive(double hi) {
  return CLI::Validator(
      [hi](std::string& s) -> std::string {
        double v = 0;
        if (!parse_double(s, v) || !(v > 0 && v <= hi))
          return hi < std::numeric_limits<double>::max() ? fmt::format("{} is not a number in (0, {:g}]", shown(s), hi)
                                                         : fmt::format("{} is not a positive number", shown(s));
        return {};
      },
      hi < std::numeric_limits<double>::max() ? fmt::format("(0, {:g}]", hi) : std::string("> 0"));
}

std::vector<double> parse_number_list(const std::string& text) {
  std::vector<double> v;
  std::size_t p = 0;
  while (p <= text.size()) {
    const std::size_t e = std::min(text.find(',', p), text.size());
    double x = 0;
    if (!parse_double(text.substr(p, e - p), x) || !std::isfinite(x)) return {};
    v.push_back(x);
    p = e + 1;
  }
  return v;
}

CLI::Validator number_list(double lo, double hi, std::vector<std::size_t> counts, std::string form) {
  return CLI::Validator(
      [lo, hi, counts, form](std::string& s) -> std::string {
        const std::vector<double> v = parse_number_list(s);
        bool count_ok = false;
        for (std::size_t c : counts) count_ok = count_ok || v.size() == c;
        bool range_ok = count_ok;
        for (double x : v) range_ok = range_ok && x >= lo && x <= hi;
        if (!range_ok) return fmt::format("{} is not {} (numbers in [{:g}, {:g}])", shown(s), form, lo, hi);
        return {};
      },
      form);
}

}  // namespace meridian::cli
