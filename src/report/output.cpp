#include "meridian/report/output.hpp"

#include <cmath>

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
}  // namespace

std::string detail::document(json j, int indent) {
  unsign_zeros(j);
  j["meridian_version"] = version_string;
  j["schema_version"] = json_schema_version;
  return j.dump(indent);
}

}  // namespace meridian::inline report
