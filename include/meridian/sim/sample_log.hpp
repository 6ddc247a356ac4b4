#pragma once
/// \file sample_log.hpp
/// The sample log of `meridian simulate --log`, streamed: a SampleSink (sim/simulate.hpp) that
/// formats each block as it is simulated into an io::AtomicFileStream, so memory does not grow
/// with the sequence and an interrupted run leaves no file (docs/noise.md "Sample log").
///
/// Format: `#` comment lines (scenario, seed, the columns), then
/// t_s,position,rate_rad_s,truth_rate_rad_s,input_rate_rad_s,noise_rad_s
/// [,tilt_north_arcsec,tilt_east_arcsec with a [platform.disturbance]]. t_s with a fixed number of
/// decimals (io::time_decimals: 6 up to 1 kHz, as before); every other number the shortest decimal
/// that reads back as the same double (std::to_chars), so the log holds the simulated doubles
/// exactly.

#include <cstdint>
#include <optional>
#include <string>

#include "meridian/io/atomic_file.hpp"
#include "meridian/io/number_text.hpp"
#include "meridian/model/scenario.hpp"
#include "meridian/sim/simulate.hpp"

namespace meridian::inline sim {

class SampleLogWriter final : public SampleSink {
 public:
  /// Opens the temporary beside path and writes the comment lines and the column header; seed:
  /// the noise seed when noise is drawn.
  SampleLogWriter(const std::string& path, const Scenario& sc, std::optional<std::uint64_t> seed);
  void write(const SampleBlock& block) override;
  /// Renames the finished log into place; without it the destructor removes the temporary.
  void commit() { file_.commit(); }
  std::uint64_t bytes() const { return file_.bytes(); }

 private:
  AtomicFileStream file_;
  ShortestColumn truth_, input_;  // constant over a dwell at rest: formatted once
  bool tilt_;
  int decimals_;
};

}  // namespace meridian::inline sim
