#include "meridian/report/output.hpp"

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

}  // namespace meridian::inline report
