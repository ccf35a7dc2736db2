#include "config/parse_error.h"

#include <cctype>
#include <optional>
#include <set>
#include <vector>

#include "config/count_ranges.h"
#include "config/text_scan.h"
#include "util/closest_name.h"

namespace gp {
namespace {

using google::protobuf::Descriptor;
using google::protobuf::DescriptorPool;
using google::protobuf::FieldDescriptor;

std::string join(const std::vector<std::string>& parts, const std::string& sep) {
  std::string out;
  for (const std::string& p : parts) out += (out.empty() ? "" : sep) + p;
  return out;
}

std::vector<std::string> block_path(const TextPlace& place) {
  std::vector<std::string> path;
  for (const OpenBlock& b : place.blocks) path.push_back(b.field);
  return path;
}

// The field at `path` below `root`, or nullptr.
const FieldDescriptor* field_at(const Descriptor& root, const std::vector<std::string>& path) {
  const Descriptor* d = &root;
  const FieldDescriptor* f = nullptr;
  for (const std::string& part : path) {
    if (!d) return nullptr;
    f = d->FindFieldByName(part);
    if (!f) return nullptr;
    d = f->message_type();
  }
  return f;
}

// Text between `before` and the next `after` in `s` (from `from`), or "" with *ok false.
std::string between(const std::string& s, const std::string& before, const std::string& after,
                    size_t from, size_t* end, bool* ok) {
  const size_t b = s.find(before, from);
  const size_t e = b == std::string::npos ? b : s.find(after, b + before.size());
  *ok = e != std::string::npos;
  if (!*ok) return {};
  *end = e + after.size();
  return s.substr(b + before.size(), e - b - before.size());
}

// Dotted paths of every field named `name` reachable from `root`.
void find_fields(const Descriptor& d, const std::string& name, const std::string& prefix,
                 std::set<const Descriptor*>& seen, std::vector<std::string>& out) {
  if (!seen.insert(&d).second) return;
  for (int i = 0; i < d.field_count(); ++i) {
    const FieldDescriptor* f = d.field(i);
    const std::string path = prefix.empty() ? f->name() : prefix + "." + f->name();
    if (f->name() == name) out.push_back(path);
    if (f->message_type()) find_fields(*f->message_type(), name, path, seen, out);
  }
}

// How `path` ("eval.episodes") is written: "eval { episodes: ... }".
std::string written(const std::string& path) {
  const size_t dot = path.find('.');
  if (dot == std::string::npos) return path + ": ...";
  return path.substr(0, dot) + " { " + written(path.substr(dot + 1)) + " }";
}

// 'Message type "graphprox.proto.SimulatorConfig" has no field named "max_step".'
bool explain_unknown_field(const std::string& message, const Descriptor& root,
                           const TextPlace& place, std::string* reason) {
  bool ok = false;
  size_t end = 0;
  const std::string type = between(message, "Message type \"", "\"", 0, &end, &ok);
  if (!ok) return false;
  const std::string name = between(message, "has no field named \"", "\"", end, &end, &ok);
  if (!ok) return false;
  const Descriptor* d = DescriptorPool::generated_pool()->FindMessageTypeByName(type);
  if (!d) return false;

  const std::vector<std::string> blocks = block_path(place);
  const std::string where = blocks.empty() ? "at the top level" : "in " + join(blocks, ".");
  std::vector<std::string> fields;
  for (int i = 0; i < d->field_count(); ++i) fields.push_back(d->field(i)->name());
  std::vector<std::string> path = blocks;
  path.push_back(name);
  *reason = join(path, ".") + ": no such field " + where + " (" + d->name() + ")";

  const std::string near = closest_name(name, fields);
  if (!near.empty()) {
    *reason += "; did you mean `" + near + "`?";
    return true;
  }
  std::vector<std::string> elsewhere;
  std::set<const Descriptor*> seen;
  find_fields(root, name, "", seen, elsewhere);
  if (!elsewhere.empty()) {
    *reason +=
        "; did you mean `" + elsewhere.front() + "`, written `" + written(elsewhere.front()) + "`?";
    return true;
  }
  *reason +=
      fields.empty() ? "; it takes no fields" : "; the fields here are " + join(fields, ", ");
  return true;
}

bool is_integer(const FieldDescriptor& f) {
  switch (f.cpp_type()) {
    case FieldDescriptor::CPPTYPE_INT32:
    case FieldDescriptor::CPPTYPE_INT64:
    case FieldDescriptor::CPPTYPE_UINT32:
    case FieldDescriptor::CPPTYPE_UINT64:
      return true;
    default:
      return false;
  }
}

std::string type_max(const FieldDescriptor& f) {
  switch (f.cpp_type()) {
    case FieldDescriptor::CPPTYPE_UINT32:
      return "4294967295";
    case FieldDescriptor::CPPTYPE_UINT64:
      return "18446744073709551615";
    case FieldDescriptor::CPPTYPE_INT32:
      return "2147483647";
    default:
      return "9223372036854775807";
  }
}

// A count protobuf cannot store ("-3" in a uint32, or past its type), or not
// a whole number: the field's allowed range.
bool explain_integer(const std::string& message, const Descriptor& root, const TextPlace& place,
                     std::string* reason) {
  std::vector<std::string> path = block_path(place);
  path.push_back(place.field);
  const FieldDescriptor* f = field_at(root, path);
  if (!f || !is_integer(*f)) return false;
  const bool unsigned_field = f->cpp_type() == FieldDescriptor::CPPTYPE_UINT32 ||
                              f->cpp_type() == FieldDescriptor::CPPTYPE_UINT64;
  const std::string dotted = join(path, ".");
  const std::optional<CountRange> range = count_range(dotted);
  const std::string allowed = range ? range->describe()
                                    : "must be a whole number in " +
                                          std::string(unsigned_field ? "0" : "-" + type_max(*f)) +
                                          ".." + type_max(*f);
  const bool negative = place.token.size() > 1 && place.token[0] == '-' &&
                        std::isdigit(static_cast<unsigned char>(place.token[1]));
  if ((negative && unsigned_field) || message.rfind("Integer out of range", 0) == 0) {
    *reason = dotted + ": " + allowed + ", got " + place.token;
    return true;
  }
  if (message.rfind("Expected integer", 0) == 0) {
    *reason = dotted + ": " + message + " (" + allowed + ")";
    return true;
  }
  return false;
}

}  // namespace

ConfigParseError explain_parse_error(const std::string& text, const Descriptor& root, int line,
                                     int column, const std::string& message) {
  const TextPlace place = scan_text(text, line, column);
  // A `{` never closed makes protobuf read on inside it and fail later, on
  // the next section's field or at the end of the file: the brace is the error.
  const TextPlace end = scan_to_end(text);
  const bool read_on =
      place.token.empty() || message.find("has no field named") != std::string::npos;
  if (!end.blocks.empty() && read_on) {
    const OpenBlock& open = end.blocks.back();
    if (line + 1 > open.line || (line + 1 == open.line && column + 1 >= open.column)) {
      const std::string what = open.field.empty() ? "" : open.field + ": ";
      const std::string then = place.token.empty() ? "the file ends inside it"
                                                   : "reading on inside it, line " +
                                                         std::to_string(line + 1) + ": " + message;
      return {open.line, open.column,
              what + "`{` opened at line " + std::to_string(open.line) + " is never closed (" +
                  then + ")"};
    }
  }
  ConfigParseError e{line + 1, column + 1, ""};
  if ((place.token == "}" || place.token == ">") && place.blocks.empty()) {
    e.reason = "`" + place.token + "` closes no block (every `{` before it is closed already)";
    return e;
  }
  if (explain_unknown_field(message, root, place, &e.reason)) {
    // Protobuf reports it after the name; point at the name.
    if (place.field_line > 0) e = {place.field_line, place.field_column, e.reason};
    return e;
  }
  if (explain_integer(message, root, place, &e.reason)) return e;
  std::vector<std::string> path = block_path(place);
  const std::string& field = place.at_name ? place.token : place.field;
  if (!field.empty()) path.push_back(field);
  e.reason = path.empty() ? message : join(path, ".") + ": " + message;
  return e;
}

}  // namespace gp
