#include "progress.hpp"

#include <cmath>
#include <cstdio>
#include <fmt/format.h>
#include <unistd.h>

namespace meridian::cli {

namespace {
// 98304, then 1.3e5, 4.2e6, 1e7 (two significant digits, exponent without sign or zeros).
std::string count(std::uint64_t n) {
  if (n < 100000) return fmt::format("{}", n);
  std::string s = fmt::format("{:.2g}", static_cast<double>(n));
  const std::size_t e = s.find("e+");
  if (e != std::string::npos) s = s.substr(0, e + 1) + std::to_string(std::stoi(s.substr(e + 2)));
  return s;
}
}  // namespace

TerminalProgress::TerminalProgress(std::string label, std::string unit)
    : label_(std::move(label)),
      unit_(std::move(unit)),
      active_(::isatty(2) == 1),
      start_(std::chrono::steady_clock::now()),
      last_(start_) {}

TerminalProgress::~TerminalProgress() { clear(); }

SampleProgress TerminalProgress::callback() {
  if (!active_) return {};
  return [this](std::uint64_t done, std::uint64_t total) { update(done, total); };
}

void TerminalProgress::update(std::uint64_t done, std::uint64_t total) {
  if (total == 0 || done >= total) return;
  draw(static_cast<double>(done) / static_cast<double>(total),
       fmt::format(" ({} of {} {})", count(done), count(total), unit_));
}

void TerminalProgress::fraction(double f) {
  if (f >= 0 && f < 1) draw(f, "");
}

void TerminalProgress::draw(double f, const std::string& counts) {
  using namespace std::chrono;
  const auto now = steady_clock::now();
  const double elapsed = duration<double>(now - start_).count();
  // Quiet for a short run; then at most 4 redraws a second.
  if (!active_ || elapsed < 1.0 || (shown_ && now - last_ < milliseconds(250))) return;
  last_ = now;
  const double eta = f > 0 ? elapsed * (1.0 - f) / f : 0.0;
  const std::string eta_text = f < 0.02 ? std::string("?")  // too early to tell
                               : eta < 120
                                   ? fmt::format("{:.0f} s", eta)
                                   : fmt::format("{:.0f} min {:02.0f} s", std::floor(eta / 60), std::fmod(eta, 60));
  const std::string line = fmt::format("\r{}: {:.0f} %{}, ETA {}\033[K", label_, 100.0 * f, counts, eta_text);
  std::fputs(line.c_str(), stderr);
  std::fflush(stderr);
  shown_ = true;
}

void TerminalProgress::clear() {
  if (!shown_) return;
  std::fputs("\r\033[K", stderr);
  std::fflush(stderr);
  shown_ = false;
}

}  // namespace meridian::cli
