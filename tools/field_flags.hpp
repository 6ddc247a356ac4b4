#pragma once
// The library names a setting by its field (a request field such as xp_arcsec, or a [log] key such as
// gyro_bias_sigma_dph); a command names it by its flag. FieldFlags is the command's field → flag
// table: flags register with their field, and a library error is told in flags through the fields
// the error carries (meridian::Error::fields(), core/error.hpp message_in), not by scanning its text.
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
  /// Records that `flag` sets the field of its name ("--duration-s" sets duration_s).
  const std::string& operator()(const std::string& flag) {
    std::string field = flag.substr(2);
    std::replace(field.begin(), field.end(), '-', '_');
    return (*this)(flag, field);
  }
  /// Records every long option of `cmd` as setting the field of its name ("--duration-s" sets
  /// duration_s); a flag of another name registers with operator(). App: a CLI::App.
  template <class App>
  void register_options(const App& cmd) {
    for (const auto* opt : cmd.get_options())
      for (const std::string& name : opt->get_lnames()) (*this)("--" + name);
  }
  /// The flag of `field`, or nullptr when no flag of this command sets it.
  const std::string* flag_of(const std::string& field) const {
    const auto it = map_.find(field);
    return it == map_.end() ? nullptr : &it->second;
  }
  /// The error told in flags (message_in): "key '--flag': ...", each field it names as its flag.
  std::string message(const Error& e) const { return message_in(e, names()); }
  /// `text` with every field that has a flag here written as its flag (rename_fields).
  std::string rename(std::string text) const {
    std::vector<std::string> fields;
    for (const auto& [field, flag] : map_) fields.push_back(field);
    return rename_fields(std::move(text), fields, names());
  }

 private:
  FieldNames names() const {
    return [this](const std::string& field) { return flag_of(field); };
  }
  std::map<std::string, std::string> map_;
};

}  // namespace meridian::cli
