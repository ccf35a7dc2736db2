#include "config/field_checks.h"

#include <cmath>
#include <filesystem>
#include <optional>
#include <sstream>
#include <stdexcept>

#include "config/count_ranges.h"

namespace gp {

std::string resolve_path(const std::string& config_path, const std::string& path) {
  namespace fs = std::filesystem;
  if (path.empty() || fs::path(path).is_absolute() || config_path.empty()) return path;
  return (fs::path(config_path).parent_path() / path).lexically_normal().string();
}

void require_file(const FieldLocator& loc, const std::string& field, const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    loc.fail(field, "no such file '" + path + "'");
  }
}

std::string config_number(double v) {
  std::ostringstream out;
  out << v;
  return out.str();
}

int checked_uint(const FieldLocator& loc, const std::string& field, uint64_t value) {
  const std::optional<CountRange> range = count_range(field);
  if (!range) throw std::logic_error("no range for " + field + " in config/count_ranges.cc");
  if (!range->contains(value))
    loc.fail(field, range->describe() + ", got " + std::to_string(value));
  return static_cast<int>(value);
}

double checked_real(const FieldLocator& loc, const std::string& field, double v, double lo,
                    double hi, bool open_lo, bool open_hi) {
  const bool ok = std::isfinite(v) && (open_lo ? v > lo : v >= lo) && (open_hi ? v < hi : v <= hi);
  if (!ok) {
    loc.fail(field, "must be in " + std::string(open_lo ? "(" : "[") + config_number(lo) + ", " +
                        config_number(hi) + (open_hi ? ")" : "]") + ", got " + config_number(v));
  }
  return v;
}

double checked_seconds(const FieldLocator& loc, const std::string& field, double v, double lo,
                       double hi) {
  if (!(v >= lo && v <= hi)) {
    loc.fail(field, "must be in [" + config_number(lo) + ", " + config_number(hi) +
                        "] seconds, got " + std::to_string(v));
  }
  return v;
}

}  // namespace gp
