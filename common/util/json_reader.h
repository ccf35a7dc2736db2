#pragma once
// A small JSON reader for what the project itself writes (eval results,
// metrics logs, run summaries): `graphprox report` and the tests read them
// back. Numbers are doubles; duplicate keys, trailing text and malformed
// input throw JsonError with the offset.

#include <map>
#include <stdexcept>
#include <string>
#include <vector>

namespace gp {

struct JsonError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct Json {
  enum class Type { kNull, kBool, kNumber, kString, kArray, kObject };
  Type type = Type::kNull;
  bool boolean = false;
  double number = 0.0;
  std::string string;
  std::vector<Json> array;
  std::map<std::string, Json> object;

  bool has(const std::string& k) const { return type == Type::kObject && object.count(k) > 0; }
  // Throws JsonError when this is not an object or has no such key.
  const Json& operator[](const std::string& k) const;
};

// Throws JsonError.
Json parse_json(const std::string& text);

// The file at `path`, parsed. Throws InputError naming the path when it cannot
// be read or is not JSON.
Json read_json_file(const std::string& path);

}  // namespace gp
