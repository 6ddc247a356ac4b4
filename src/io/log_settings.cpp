// A user's log-reading settings to reader settings (log_settings.hpp; docs/logs.md).
#include "meridian/io/log_settings.hpp"

#include <algorithm>

#include "meridian/io/text_list.hpp"

namespace meridian::inline io {

LogFormat log_format(const LogReadSettings& s) {
  LogFormat f;
  TextTableOptions& t = f.text;
  t.skip_lines = static_cast<std::size_t>(std::max<std::int64_t>(0, s.skip_lines.value_or(0)));
  if (!s.comment_prefixes.empty()) t.comment_prefixes = s.comment_prefixes;
  if (s.delimiter) t.delimiter = parse_delimiter(*s.delimiter);
  if (s.no_header.value_or(false)) t.header = TextTableOptions::Header::absent;
  if (!s.column_names.empty()) {
    t.header = TextTableOptions::Header::absent;
    t.column_names = split_comma_list(s.column_names);
  }
  if (s.format) f.format = *s.format;
  if (s.binary_layout) f.binary_layout = *s.binary_layout;
  return f;
}

std::optional<std::string> unit_setting(const std::vector<std::string>& units, const std::string& column) {
  std::optional<std::string> all;
  for (const std::string& u : split_comma_list(units)) {
    const auto eq = u.find('=');
    if (eq == std::string::npos)
      all = u;
    else if (u.substr(0, eq) == column)
      return u.substr(eq + 1);
  }
  return all;
}

}  // namespace meridian::inline io
