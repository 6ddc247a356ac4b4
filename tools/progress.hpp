#pragma once
// A progress line with ETA on stderr for long simulations, on a terminal only (isatty(2)): e.g.
// "simulate-imu: 42 % (4.2e6 of 1e7 samples), ETA 3 s", redrawn at most 4 times a second after the
// first second, cleared when done. Nothing at all when stderr is not a terminal (CI, pipes, files).
#include <chrono>
#include <cstdint>
#include <string>

#include "meridian/sim/progress.hpp"

namespace meridian::cli {

class TerminalProgress {
 public:
  explicit TerminalProgress(std::string label);
  ~TerminalProgress();  // clears the line
  TerminalProgress(const TerminalProgress&) = delete;
  TerminalProgress& operator=(const TerminalProgress&) = delete;
  /// The callback to hand to the library: empty (no calls at all) when stderr is not a terminal.
  SampleProgress callback();
  void update(std::uint64_t done, std::uint64_t total);
  void clear();

 private:
  std::string label_;
  bool active_;
  bool shown_ = false;
  std::chrono::steady_clock::time_point start_, last_;
};

}  // namespace meridian::cli
