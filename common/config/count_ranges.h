#pragma once
// The allowed values of every whole-number field of a run config, by its
// dotted path ("actor.envs"). The loader checks values against them, and a
// value protobuf itself cannot read into the field (a negative count, one
// past the field's type) is reported with the same range.

#include <cstdint>
#include <optional>
#include <string>

namespace gp {

struct CountRange {
  uint64_t lo = 0;
  uint64_t hi = 0;
  bool open_hi = false;   // no fixed upper bound (robots: the map decides)
  const char* unit = "";  // " bytes"

  bool contains(uint64_t v) const { return v >= lo && (open_hi || v <= hi); }
  // "must be in 1..4096", "must be in 64..1073741824 bytes" or "must be at least 1".
  std::string describe() const;
};

// The range of the field at `path`; nullopt for a path that is no
// whole-number field with a range (seeds and budgets take any value).
std::optional<CountRange> count_range(const std::string& path);

}  // namespace gp
