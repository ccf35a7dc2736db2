#pragma once
// The benchmarks' --json files: the figures as one JSON document and a
// newline.

#include <fstream>
#include <string>

#include "util/input_error.h"

namespace gp::bench {

// Throws InputError naming `path` when it cannot be written.
inline void write_json_output(const std::string& path, const std::string& json) {
  std::ofstream out(path);
  if (!(out << json << "\n")) throw InputError(path, 0, "cannot write --json output");
}

}  // namespace gp::bench
