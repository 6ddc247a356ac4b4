#pragma once
// The library names a setting by its field (a request field such as xp_arcsec, or a [log] key such as
// gyro_bias_sigma_dph); a command names it by its flag. FieldFlags is the command's field → flag
// table: flags register with their field, and a library error is told in flags through the fields
// the error carries (meridian::Error::fields()), not by scanning its text for names.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <map>
#include <string>
#include <vector>

#include "meridian/core/error.hpp"

namespace meridian::cli {

class FieldFlags {
 public:
  /// Records that `flag` sets `field`; returns the flag for CLI11.
  const std::string& operator()(const std::string& flag, const std::string& field) {
    map_[field] = flag;
    return map_[field];
  }
  /// Records every long option of `cmd` as setting the field of its name ("--duration-s" sets
  /// duration_s); a flag of another name registers with operator().
  void register_options(const CLI::App& cmd) {
    for (const CLI::Option* opt : cmd.get_options())
      for (std::string name : opt->get_lnames()) {
        const std::string flag = "--" + name;
        std::replace(name.begin(), name.end(), '-', '_');
        (*this)(flag, name);
      }
  }
  /// The flag of `field`, or nullptr when no flag of this command sets it.
  const std::string* flag_of(const std::string& field) const {
    const auto it = map_.find(field);
    return it == map_.end() ? nullptr : &it->second;
  }
  /// The error told in flags: a request field's error (no file) starts "key '--flag': " (or names
  /// the flag in its text, Error::about), and each other field the error names is written as its
  /// flag. A file's keys stay keys.
  std::string message(const Error& e) const {
    if (!e.where().file.empty()) return e.what();
    SourceLocation where = e.where();
    if (e.field_in_message())
      where.key.clear();
    else if (const std::string* flag = flag_of(where.key))
      where.key = *flag;
    std::string text = e.message();
    std::vector<std::string> others = e.fields();
    // A message that names its own field does so once, first ("plot: nothing to plot"): only that
    // first mention is the field; the word may recur as a word.
    if (e.field_in_message() && !others.empty()) {
      text = rename(std::move(text), {others.front()}, true);
      others.erase(others.begin());
    }
    return format_location(where) + rename(std::move(text), others);
  }
  /// `text` with each of `fields` (a whole word: not part of a longer name) written as its flag;
  /// only the first mention of each when `first_only`.
  std::string rename(std::string text, const std::vector<std::string>& fields, bool first_only = false) const {
    for (const std::string& field : fields) {
      const std::string* flag = flag_of(field);
      if (!flag) continue;
      for (std::size_t at = text.find(field); at != std::string::npos; at = text.find(field, at)) {
        const std::size_t end = at + field.size();
        if ((at > 0 && name_char(text[at - 1])) || (end < text.size() && name_char(text[end]))) {
          at = end;
          continue;
        }
        text.replace(at, field.size(), *flag);
        at += flag->size();
        if (first_only) break;
      }
    }
    return text;
  }
  /// Every field that has a flag here.
  std::vector<std::string> fields() const {
    std::vector<std::string> out;
    for (const auto& [field, flag] : map_) out.push_back(field);
    return out;
  }

 private:
  static bool name_char(char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' || c == '-' ||
           c == '.';
  }
  std::map<std::string, std::string> map_;
};

}  // namespace meridian::cli
