#include "progress.hpp"

#include <cstdio>
#include <unistd.h>

#include "meridian/report/output.hpp"

namespace meridian::cli {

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
  draw(static_cast<double>(done) / static_cast<double>(total), progress_counts(done, total, unit_));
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
  std::fputs(("\r" + progress_text(label_, f, elapsed, counts) + "\033[K").c_str(), stderr);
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
