#include "meridian/report/output.hpp"

#include <cctype>
#include <cmath>
#include <cstdio>
#include <fmt/format.h>
#include <unistd.h>

#include "meridian/core/error.hpp"
#include "meridian/io/input_file.hpp"

#include "meridian/version.hpp"
#include "report/detail/json.hpp"

namespace meridian::inline report {

std::string warning_lines(const std::vector<std::string>& warnings) {
  std::string out;
  for (const std::string& w : warnings) {
    std::string_view rest = w;
    while (!rest.empty()) {
      const std::size_t nl = rest.find('\n');
      std::string_view line = rest.substr(0, nl);
      rest = nl == std::string_view::npos ? std::string_view() : rest.substr(nl + 1);
      while (line.substr(0, warning_prefix.size()) == warning_prefix) line.remove_prefix(warning_prefix.size());
      if (line.empty()) continue;
      out += warning_prefix;
      out += line;
      out += '\n';
    }
  }
  return out;
}

namespace {
// -0.0 prints as "-0.0": a zero is written unsigned.
void unsign_zeros(detail::json& j) {
  if (j.is_number_float()) {
    if (j.get<double>() == 0.0) j = 0.0;
  } else if (j.is_structured()) {
    for (auto& x : j) unsign_zeros(x);
  }
}
// nlohmann::json writes NaN and infinity as null: a result that is not a number must fail by its
// key instead of printing as if it were a missing optional value (docs/reliability.md).
void refuse_non_finite(const detail::json& j, const std::string& key) {
  if (j.is_number_float()) {
    if (!std::isfinite(j.get<double>())) throw_non_finite(key, j.get<double>());
  } else if (j.is_object()) {
    for (const auto& [k, v] : j.items()) refuse_non_finite(v, key.empty() ? k : key + "." + k);
  } else if (j.is_array()) {
    for (std::size_t i = 0; i < j.size(); ++i) refuse_non_finite(j[i], fmt::format("{}[{}]", key, i));
  }
}
}  // namespace

void throw_non_finite(std::string_view key, double value) {
  throw Error(fmt::format("result '{}' is {} (an input is outside the range where the computation holds)", key,
                          std::isnan(value) ? "not a number" : "infinite"));
}

namespace {
// Position of a token "nan" or "inf" (any case, optionally "infinity", not part of a word) in text.
std::size_t non_finite_token(std::string_view text) {
  auto word = [](char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; };
  auto lower = [](char c) { return static_cast<char>(std::tolower(static_cast<unsigned char>(c))); };
  for (std::size_t i = 0; i + 3 <= text.size(); ++i) {
    std::string w;
    for (std::size_t k = i; k < i + 3; ++k) w += lower(text[k]);
    if (w != "nan" && w != "inf") continue;
    std::size_t end = i + 3;
    if (w == "inf" && i + 8 <= text.size()) {
      std::string full;
      for (char c : text.substr(i, 8)) full += lower(c);
      if (full == "infinity") end = i + 8;
    }
    if ((i == 0 || !word(text[i - 1])) && (end == text.size() || !word(text[end]))) return i;
  }
  return std::string_view::npos;
}
}  // namespace

void refuse_non_finite_text(std::string_view text) {
  const std::size_t at = non_finite_token(text);
  if (at == std::string_view::npos) return;
  const std::size_t bol = text.rfind('\n', at);
  std::string_view label = text.substr(bol == std::string_view::npos ? 0 : bol + 1);
  label = label.substr(0, at - (bol == std::string_view::npos ? 0 : bol + 1));
  while (!label.empty() && (label.back() == ' ' || label.back() == ':' || label.back() == '=' || label.back() == '-' ||
                            label.back() == '+' || label.back() == '|'))
    label.remove_suffix(1);
  while (!label.empty() && (label.front() == ' ' || label.front() == '|')) label.remove_prefix(1);
  throw_non_finite(io::quote_input(label.empty() ? std::string_view("(unnamed)") : label),
                   std::tolower(static_cast<unsigned char>(text[at])) == 'n' ? NAN : INFINITY);
}

std::string detail::document(json j, int indent) {
  unsign_zeros(j);
  refuse_non_finite(j, "");
  j["meridian_version"] = version_string;
  j["schema_version"] = json_schema_version;
  return j.dump(indent);
}

namespace {
std::string count_text(std::uint64_t n) {
  if (n < 100000) return fmt::format("{}", n);
  std::string s = fmt::format("{:.2g}", static_cast<double>(n));
  const std::size_t e = s.find("e+");  // 1.3e+05 -> 1.3e5
  if (e != std::string::npos) s = s.substr(0, e + 1) + std::to_string(std::stoi(s.substr(e + 2)));
  return s;
}
}  // namespace

std::string progress_counts(std::uint64_t done, std::uint64_t total, std::string_view unit) {
  return fmt::format(" ({} of {} {})", count_text(done), count_text(total), unit);
}

std::string progress_text(std::string_view label, double f, double elapsed_s, std::string_view counts) {
  const double eta = f > 0 ? elapsed_s * (1.0 - f) / f : 0.0;
  const std::string eta_text = f < 0.02 ? std::string("?")  // too early to tell
                               : eta < 120
                                   ? fmt::format("{:.0f} s", eta)
                                   : fmt::format("{:.0f} min {:02.0f} s", std::floor(eta / 60), std::fmod(eta, 60));
  return fmt::format("{}: {:.0f} %{}, ETA {}", label, 100.0 * f, counts, eta_text);
}

ProgressLine::ProgressLine(std::string label, std::function<void(const std::string&)> draw, std::string unit)
    : label_(std::move(label)),
      unit_(std::move(unit)),
      draw_(std::move(draw)),
      start_(std::chrono::steady_clock::now()),
      last_(start_) {}

ProgressLine ProgressLine::on_terminal(std::string label, std::string unit) {
  if (::isatty(STDERR_FILENO) != 1) return ProgressLine(std::move(label), nullptr, std::move(unit));
  return ProgressLine(
      std::move(label),
      [](const std::string& text) {
        std::fputs(text.c_str(), stderr);
        std::fflush(stderr);
      },
      std::move(unit));
}

SampleProgress ProgressLine::callback() {
  if (!draw_) return {};
  return [this](std::uint64_t done, std::uint64_t total) { update(done, total); };
}

std::function<void(double)> ProgressLine::fraction_callback() {
  if (!draw_) return {};
  return [this](double f) { fraction(f); };
}

std::function<void(long)> ProgressLine::count_callback() {
  if (!draw_) return {};
  return [this](long done) { count(done < 0 ? 0 : static_cast<std::uint64_t>(done)); };
}

void ProgressLine::update(std::uint64_t done, std::uint64_t total) {
  if (total == 0 || done >= total) return;
  show(static_cast<double>(done) / static_cast<double>(total), progress_counts(done, total, unit_));
}

void ProgressLine::fraction(double f) {
  if (f >= 0 && f < 1) show(f, "");
}

void ProgressLine::count(std::uint64_t done) {
  if (due()) draw(fmt::format("{}: {} {}", label_, count_text(done), unit_));
}

void ProgressLine::show(double f, const std::string& counts) {
  if (due()) draw(progress_text(label_, f, std::chrono::duration<double>(last_ - start_).count(), counts));
}

bool ProgressLine::due() {
  using namespace std::chrono;
  const auto now = steady_clock::now();
  // Quiet for a short run; then at most 4 redraws a second.
  if (!draw_ || now - start_ < seconds(1) || (shown_ && now - last_ < milliseconds(250))) return false;
  last_ = now;
  return true;
}

void ProgressLine::draw(const std::string& text) {
  draw_("\r" + text + "\033[K");
  shown_ = true;
}

void ProgressLine::clear() {
  if (!shown_) return;
  draw_("\r\033[K");
  shown_ = false;
}

}  // namespace meridian::inline report
