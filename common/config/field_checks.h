#pragma once
// The checks the sections of a run config share (config/sections.h): paths
// relative to the config's folder, files that must exist, whole numbers
// against their ranges (config/count_ranges.h) and real numbers against
// theirs. A failed check throws InputError at the field's line.

#include <cstdint>
#include <string>

#include "config/field_locator.h"

namespace gp {

// `path` relative to the folder of `config_path` (unchanged when absolute,
// empty, or when there is no config file).
std::string resolve_path(const std::string& config_path, const std::string& path);

void require_file(const FieldLocator& loc, const std::string& field, const std::string& path);

// A number as written in a config ("2", "0.0003"), not std::to_string's "2.000000".
std::string config_number(double v);

// A whole-number field, checked against its range in config/count_ranges.cc.
int checked_uint(const FieldLocator& loc, const std::string& field, uint64_t value);

// Checks lo <= v <= hi (or lo < v when open_lo, v < hi when open_hi).
double checked_real(const FieldLocator& loc, const std::string& field, double v, double lo,
                    double hi, bool open_lo, bool open_hi);

// Checks lo <= v <= hi, a duration ("must be in [0.01, 3600] seconds").
double checked_seconds(const FieldLocator& loc, const std::string& field, double v, double lo,
                       double hi);

}  // namespace gp
