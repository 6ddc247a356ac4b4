#include "meridian/io/text_list.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>

namespace meridian::inline io {

std::vector<std::string> split_comma_list(std::string_view text) {
  std::vector<std::string> out;
  std::size_t p = 0;
  while (p <= text.size()) {
    const std::size_t c = text.find(',', p);
    const std::string_view x = text.substr(p, c == std::string_view::npos ? std::string_view::npos : c - p);
    if (!x.empty()) out.emplace_back(x);
    if (c == std::string_view::npos) break;
    p = c + 1;
  }
  return out;
}

std::vector<std::string> split_comma_list(const std::vector<std::string>& texts) {
  std::vector<std::string> out;
  for (const auto& t : texts)
    for (auto& x : split_comma_list(t)) out.push_back(std::move(x));
  return out;
}

std::optional<double> parse_finite_number(std::string_view s) {
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  double v = 0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (s.empty() || ec != std::errc() || end != s.data() + s.size() || !std::isfinite(v)) return std::nullopt;
  return v;
}

std::vector<double> parse_number_list(std::string_view text) {
  std::vector<double> v;
  for (std::size_t p = 0; p <= text.size();) {
    const std::size_t e = std::min(text.find(',', p), text.size());
    const std::optional<double> x = parse_finite_number(text.substr(p, e - p));
    if (!x) return {};
    v.push_back(*x);
    p = e + 1;
  }
  return v;
}

}  // namespace meridian::inline io
