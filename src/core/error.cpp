#include "meridian/core/error.hpp"

#include <utility>

namespace meridian::inline core {

std::string format_location(const SourceLocation& where) {
  std::string out;
  if (!where.file.empty()) {
    out += where.file;
    if (where.line > 0) out.append(":").append(std::to_string(where.line));
    out += ": ";
  } else if (where.line > 0) {
    out.append("line ").append(std::to_string(where.line)).append(": ");
  }
  // append() rather than "literal" + std::string: GCC 12 warns falsely (-Wrestrict) on the latter.
  if (!where.key.empty()) out.append("key '").append(where.key).append("': ");
  return out;
}

Error::Error(SourceLocation where, const std::string& message, std::vector<std::string> also)
    : std::runtime_error(format_location(where) + message), where_(std::move(where)), message_(message) {
  if (!where_.key.empty()) fields_.push_back(where_.key);
  for (std::string& f : also)
    if (!f.empty() && f != where_.key) fields_.push_back(std::move(f));
}

Error Error::about(std::string field, const std::string& message, std::vector<std::string> also) {
  Error e({}, message, std::move(also));
  e.where_.key = std::move(field);
  e.fields_.insert(e.fields_.begin(), e.where_.key);
  e.field_in_message_ = true;
  return e;
}

namespace {
bool name_char(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' || c == '-' || c == '.';
}
}  // namespace

std::string rename_fields(std::string text, const std::vector<std::string>& fields, const FieldNames& names,
                          bool first_only) {
  for (const std::string& field : fields) {
    const std::string* name = names(field);
    if (!name) continue;
    for (std::size_t at = text.find(field); at != std::string::npos; at = text.find(field, at)) {
      const std::size_t end = at + field.size();
      if ((at > 0 && name_char(text[at - 1])) || (end < text.size() && name_char(text[end]))) {
        at = end;
        continue;
      }
      text.replace(at, field.size(), *name);
      at += name->size();
      if (first_only) break;
    }
  }
  return text;
}

std::string message_in(const Error& e, const FieldNames& names) {
  if (!e.where().file.empty()) return e.what();
  SourceLocation where = e.where();
  if (e.field_in_message())
    where.key.clear();
  else if (const std::string* name = names(where.key))
    where.key = *name;
  std::string text = e.message();
  std::vector<std::string> others = e.fields();
  // A message that names its own field does so once, first ("plot: nothing to plot"): only that
  // first mention is the field; the word may recur as a word.
  if (e.field_in_message() && !others.empty()) {
    text = rename_fields(std::move(text), {others.front()}, names, true);
    others.erase(others.begin());
  }
  return format_location(where) + rename_fields(std::move(text), others, names);
}

void throw_input_error(const SourceLocation& where, const std::string& message) { throw Error(where, message); }

}  // namespace meridian::inline core
