#include "cli/output_file.h"

#include <stdexcept>

#include "util/atomic_file.h"
#include "util/input_error.h"

namespace gp::cli {

void check_output(const std::string& path, const std::string& flag) {
  try {
    check_can_write(path);
  } catch (const std::runtime_error& e) {
    throw InputError(path, 0, flag + ": " + e.what());
  }
}

void write_output(const std::string& path, std::string_view data, const std::string& flag) {
  try {
    write_file_atomically(path, data);
  } catch (const std::runtime_error& e) {
    throw InputError(path, 0, flag + ": " + e.what());
  }
}

}  // namespace gp::cli
