#include "options.hpp"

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

}  // namespace

void make_numbers_strict(CLI::App& app) {
  struct Kind {
    const char* type;  // CLI11's type name
    bool (*ok)(const std::string&);
    std::string expected;
  };
  static const Kind kinds[] = {
      {"UINT", whole_number<std::uint64_t>, fmt::format("a whole number from 0 to {}", UINT64_MAX)},
      {"INT", whole_number<std::int64_t>, fmt::format("a whole number from {} to {}", INT64_MIN, INT64_MAX)},
      {"FLOAT", finite_number, "a finite number"}};
  for (CLI::Option* opt : app.get_options()) {
    if (opt->get_type_size() == 0) continue;  // a flag
    // The type name, with any validator's description after a ':' ("FLOAT:POSITIVE").
    const std::string full = opt->get_type_name(), type = full.substr(0, full.find(':'));
    for (const Kind& k : kinds)
      if (type == k.type)
        opt->check(CLI::Validator(
            [&k](std::string& s) { return k.ok(s) ? std::string() : shown(s) + " is not " + k.expected; }, ""));
  }
  for (CLI::App* sub : app.get_subcommands({})) make_numbers_strict(*sub);
}

CLI::Validator in_range(double lo, double hi) {
  return CLI::Validator(
      [lo, hi](std::string& s) -> std::string {
        const std::optional<double> v = parse_finite_number(s);
        return v && *v >= lo && *v <= hi ? "" : fmt::format("{} is not a number in [{:g}, {:g}]", shown(s), lo, hi);
      },
      fmt::format("[{:g}, {:g}]", lo, hi));
}

CLI::Validator positive(double hi) {
  return CLI::Validator(
      [hi](std::string& s) -> std::string {
        const std::optional<double> v = parse_finite_number(s);
        return v && *v > 0 && *v <= hi ? "" : fmt::format("{} is not a number in (0, {:g}]", shown(s), hi);
      },
      fmt::format("(0, {:g}]", hi));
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

void add_log_read_flags(CLI::App* cmd, LogReadSettings& s, FieldFlags& f, const char* columns_help) {
  const std::string group = "Reading the log (docs/logs.md)";
  auto add = [&](const std::string& flag, auto& target, const std::string& help) {
    return FieldOptions{cmd, f}(flag, target, help)->group(group);
  };
  // Settings whose names are everyday words (columns, unit, names, format) are not rewritten in
  // messages (FieldFlags would turn every "columns" into "--columns"); messages name them as keys.
  auto add_plain = [&](const std::string& flag, auto& target, const std::string& help) {
    return cmd->add_option(flag, target, help)->group(group);
  };
  add_plain("--columns", s.columns, columns_help)->delimiter(',');
  add_plain("--unit", s.units,
            "unit of every sensor column, or COLUMN=UNIT (repeatable): rad/s, deg/s, deg/h, arcsec/s, meru; increments "
            "rad, deg, arcsec, counts; m/s^2, g, mg, ug; velocity increments m/s (default: from the column name)");
  add("--time-column", s.time_column, "time column (default time_s, t_s or time; 'none' = fixed rate)");
  add("--time-unit", s.time_unit, "unit of the time column: s, ms, us, ns or auto (default)")
      ->check(CLI::IsMember({"s", "ms", "us", "ns", "auto"}));
  add("--sample-rate-hz", s.sample_rate_hz, "fixed sample rate when the log has no time column")->check(positive(1e9));
  add("--from-s", s.from_s, "window start (s, log time)");
  add("--to-s", s.to_s, "window end (s, log time)");
  add_plain("--format", s.format, "auto (default), text, npy, binary")
      ->check(CLI::IsMember({"auto", "text", "npy", "binary"}));
  add("--binary-layout", s.binary_layout,
      "binary records: [name:]type[*scale],... with f32 f64 i8 i16 i32 i64 u8 u16 u32 u64, little-endian");
  add("--comment-prefix", s.comment_prefixes, "comment prefix (repeatable; default # % //)");
  add("--delimiter", s.delimiter, "comma, space or tab (default: detect)")
      ->check(CLI::IsMember({"comma", ",", "space", "tab", "whitespace"}));
  add("--no-header", s.no_header, "the file has no header line (columns are 1, 2, ...)");
  add_plain("--names", s.column_names, "column names for a file without a header (comma-separated)");
  add("--skip-lines", s.skip_lines, "lines to skip at the top of the file")->check(in_range(0, 1e9));
}

void add_reduction_options(CLI::App* cmd, ReductionRequest& o, FieldFlags& f) {
  // The numeric inputs in arcsec or deg, each with its plausible range.
  const auto number = [&](const char* flag, std::optional<double>& v, const char* help, double lo, double hi) {
    cmd->add_option(f(flag), v, help)->check(in_range(lo, hi));
  };
  number("--xp-arcsec", o.xp_arcsec, "polar motion x_p, arcsec (with --yp-arcsec)", -10, 10);
  number("--yp-arcsec", o.yp_arcsec, "polar motion y_p, arcsec", -10, 10);
  cmd->add_option(f("--eop", "eop_file"), o.eop_file, "IERS EOP file for x_p, y_p (or 'builtin'), with --at");
  cmd->add_option(f("--at", "epoch_utc"), o.epoch_utc, "UTC epoch of the observation, ISO 8601 (2020-01-01T00:00:00Z)");
  cmd->add_option("--bulletin", o.bulletin, "finals2000A columns: A or B")->check(CLI::IsMember({"A", "B"}));
  number("--xi-arcsec", o.xi_arcsec, "deflection of the vertical, north component xi = P - phi, arcsec", -600, 600);
  number("--eta-arcsec", o.eta_arcsec, "deflection of the vertical, east component eta = (L - lambda) cos phi, arcsec",
         -600, 600);
  number("--zenith-deg", o.zenith_deg, "zenith distance of the sight, deg (default 90: horizontal)", 0, 180);
  cmd->add_flag(f("--utm"), o.utm, "grid azimuth in the point's UTM zone (needs --xi-arcsec/--eta-arcsec)");
  cmd->add_option(f("--utm-zone"), o.utm_zone, "force this UTM zone (1..60)");
  number("--tm-lon0-deg", o.tm_lon0_deg, "grid azimuth on a transverse Mercator with this central meridian, deg", -360,
         360);
  number("--xp-sigma-arcsec", o.xp_sigma_arcsec, "1 sigma of x_p, arcsec (default with --eop: the file's error column)",
         0, 10);
  number("--yp-sigma-arcsec", o.yp_sigma_arcsec, "1 sigma of y_p, arcsec", 0, 10);
  number("--xi-sigma-arcsec", o.xi_sigma_arcsec, "1 sigma of xi, arcsec", 0, 600);
  number("--eta-sigma-arcsec", o.eta_sigma_arcsec, "1 sigma of eta, arcsec", 0, 600);
  number("--latitude-sigma-arcsec", o.latitude_sigma_arcsec, "1 sigma of the astronomic latitude, arcsec", 0, 3600);
  number("--longitude-sigma-arcsec", o.longitude_sigma_arcsec, "1 sigma of the astronomic longitude, arcsec", 0, 3600);
  cmd->add_option(f("--calibration", "calibration_file"), o.calibration_file,
                  "instrument calibration file (meridian calibrate --write): subtract its constant, add its sigma");
  cmd->add_option(f("--tm-k0"), o.tm_k0, "central scale of that TM (default 0.9996)");
}

}  // namespace meridian::cli
