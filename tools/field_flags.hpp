#pragma once
// The library names a setting by its field (the [log] key, e.g. gyro_bias_sigma_dph); a command
// names it by its flag. FieldFlags registers a flag with its field and rewrites library messages.
#include <CLI/CLI.hpp>
#include <map>
#include <string>

namespace meridian::cli {

class FieldFlags {
 public:
  /// Records that `flag` sets `field`; returns the flag for CLI11.
  const std::string& operator()(const std::string& flag, const std::string& field) {
    map_[field] = flag;
    return map_[field];
  }
  /// The message with every field name (a token outside '...' quotes, or the leading "key 'field'")
  /// replaced by its flag.
  std::string flags_in(const std::string& message) const {
    std::string out;
    bool quoted = false;
    for (std::size_t i = 0; i < message.size();) {
      const char c = message[i];
      // An opening quote follows a non-letter; an apostrophe inside a word (report's) is not one.
      if (c == '\'' && (quoted || i == 0 || !std::isalnum(static_cast<unsigned char>(message[i - 1])))) {
        // A message about a request field starts "key 'xp_arcsec': " (no file: a file's keys stay).
        const bool request_key = i == 4 && message.compare(0, 5, "key '") == 0;
        const std::size_t close = request_key ? message.find('\'', i + 1) : std::string::npos;
        if (close != std::string::npos) {
          const auto it = map_.find(message.substr(i + 1, close - i - 1));
          if (it != map_.end()) {
            out += "'" + it->second + "'";
            i = close + 1;
            continue;
          }
        }
        quoted = !quoted;
      }
      if (quoted || !token_char(c)) {
        out += c;
        ++i;
        continue;
      }
      std::size_t e = i;
      while (e < message.size() && token_char(message[e])) ++e;
      const std::string tok = message.substr(i, e - i);
      const auto it = map_.find(tok);
      out += it == map_.end() ? tok : it->second;
      i = e;
    }
    return out;
  }

 private:
  static bool token_char(char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '.' || c == '/' || c == '-';
  }
  std::map<std::string, std::string> map_;
};

}  // namespace meridian::cli
