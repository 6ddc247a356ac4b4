#pragma once
// The report module's JSON values (nlohmann::json, used privately: the public headers return JSON
// text, so nlohmann_json is not part of the library's interface).
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "meridian/allan/allan_request.hpp"
#include "meridian/design/error_budget.hpp"
#include "meridian/geodesy/eop.hpp"
#include "meridian/solve/alignment.hpp"

namespace meridian::inline report::detail {

using json = nlohmann::json;

/// The text of a command's JSON object: `meridian_version` and `schema_version` added (the one
/// place they are set; docs/json.md), -0.0 written as 0.0.
std::string document(json j, int indent = 2);
/// One Allan analysis as a JSON value (the object `allan_json` prints, without the version keys).
json allan_json_value(const allan::AllanAnalysis& a, const allan::AllanUnits& u, const allan::GyroNoiseFit* fit);
/// A double, or null when NaN.
json number_or_null(double v);
/// v / scale, or null when absent.
inline json optional_scaled(const std::optional<double>& v, double scale) {
  return v ? json(*v / scale) : json(nullptr);
}
/// An interpolated EOP sample (keys carry units; unknown file errors are null) with its warnings.
json eop_value(const EopTable& table, const UtcEpoch& epoch, const EopSample& s);
/// Adds the combined budget (dominant term, RSS, per-term causes) to a JSON object.
void add_error_budget(json& j, const ErrorBudget& b);
/// heading_deg / heading_sigma_deg (forward axis against time).
void add_heading(json& j, const HeadingHistory& h);

}  // namespace meridian::inline report::detail
