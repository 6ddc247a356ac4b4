#pragma once
// Presentation of a gyrocompass run (simulate, demo): a table for people, JSON text for scripts, and
// the sample log. Units appear only here.
#include <cstdint>
#include <optional>
#include <string>

#include "meridian/design/gyrocompass.hpp"
#include "meridian/design/requests.hpp"
#include "meridian/model/scenario.hpp"

namespace meridian::inline report {

/// JSON text; seed: the noise seed when the run drew noise (shown beside e2).
std::string run_json(const Scenario& sc, const GyrocompassRun& run, std::optional<std::uint64_t> seed = {});
std::string run_table(const Scenario& sc, const GyrocompassRun& run, std::optional<std::uint64_t> seed = {});
/// What simulate and demo print of a run (run_simulation): the JSON object and a newline, or the
/// table, with the seed it drew its noise from.
std::string run_output(const SimulationOutcome& r, bool json);
/// Writes the sample stream as CSV (documented columns, docs/noise.md) atomically; seed: the noise
/// seed when noise was drawn (written in the header).
void write_sample_log(const std::string& path, const Scenario& sc, const SimulationResult& sim,
                      std::optional<std::uint64_t> seed = {});

}  // namespace meridian::inline report
