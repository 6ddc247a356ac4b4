#pragma once
/// \file error.hpp
/// The one error type that Meridian's library throws for bad input.
///
/// A message names where the problem is (file, line, key) and what was expected, so that a user can
/// act on it without reading the code. The parts stay separate: `where().key` is the configuration
/// key (`site.latitude_deg`) or the request field (`xp_arcsec`) the message is about, and `fields()`
/// every field the message names (the key first), so that a front end can name them as its user
/// knows them — the CLI as flags (`--xp-arcsec`), Python as keyword arguments. The library never
/// spells a front end's names. Library code never prints; the CLI catches meridian::Error, prints
/// "meridian: error: <message>" and exits non-zero.

#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

namespace meridian::inline core {

/// Where in an input a value came from; any part may be empty/zero when unknown.
struct SourceLocation {
  std::string file;  ///< file name as the user gave it ("<embedded>" for built-in text)
  int line = 0;      ///< 1-based line, 0 if unknown
  std::string key;   ///< dotted key, e.g. "site.latitude_deg", or a request field, e.g. "xp_arcsec"
};

/// Formats "file:line: key 'key': " from the parts that are known (empty when none is).
std::string format_location(const SourceLocation& where);

class Error : public std::runtime_error {
 public:
  /// A message about no particular input.
  explicit Error(const std::string& message) : Error(SourceLocation{}, message) {}
  /// A message about the input at `where`; `also` names the other request fields the message text
  /// names (each spelled in it as a whole word), so a front end can rename them too.
  Error(SourceLocation where, const std::string& message, std::vector<std::string> also = {});
  /// A message about the request field `field` that names the field itself (a whole word, as in
  /// "latitude_deg 95: ..."), so what() is the message alone; `also` as above.
  static Error about(std::string field, const std::string& message, std::vector<std::string> also = {});

  /// Where the problem is; where().key is the field (empty when none).
  const SourceLocation& where() const noexcept { return where_; }
  /// The configuration key or request field the message is about ("" when none).
  const std::string& field() const noexcept { return where_.key; }
  /// Every field the message names: field() first (when set), then the others.
  const std::vector<std::string>& fields() const noexcept { return fields_; }
  /// The message without the location: what() is format_location(where()) + message(), or
  /// message() alone when it names its field itself (about()).
  const std::string& message() const noexcept { return message_; }
  /// Whether message() names field() itself (about()) rather than what() prefixing "key '…': ".
  bool field_in_message() const noexcept { return field_in_message_; }

 private:
  SourceLocation where_;
  std::string message_;
  std::vector<std::string> fields_;
  bool field_in_message_ = false;
};

/// A front end's spelling of a field (a CLI flag, a form label), or nullptr when it has none.
using FieldNames = std::function<const std::string*(const std::string& field)>;

/// `text` with each of `fields` (a whole word: not part of a longer name) written as names(field);
/// only the first mention of each when `first_only`.
std::string rename_fields(std::string text, const std::vector<std::string>& fields, const FieldNames& names,
                          bool first_only = false);

/// The error told in a front end's names: a request field's error (no file) starts "key 'NAME': "
/// (or names the field in its text, Error::about), and each other field it names is written as its
/// name. A file's keys stay keys (the user wrote them).
std::string message_in(const Error& e, const FieldNames& names);

/// Throws meridian::Error for the input at `where`.
[[noreturn]] void throw_input_error(const SourceLocation& where, const std::string& message);

}  // namespace meridian::inline core
