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
  /// unit names what update() counts ("samples", "trials").
  explicit TerminalProgress(std::string label, std::string unit = "samples");
  ~TerminalProgress();  // clears the line
  TerminalProgress(const TerminalProgress&) = delete;
  TerminalProgress& operator=(const TerminalProgress&) = delete;
  /// The callback to hand to the library: empty (no calls at all) when stderr is not a terminal.
  SampleProgress callback();
  void update(std::uint64_t done, std::uint64_t total);
  /// The same for work known only as a fraction done (0..1): "allan: 42 %, ETA 3 s".
  void fraction(double f);
  void clear();

 private:
  void draw(double f, const std::string& counts);
  std::string label_, unit_;
  bool active_;
  bool shown_ = false;
  std::chrono::steady_clock::time_point start_, last_;
};

}  // namespace meridian::cli
