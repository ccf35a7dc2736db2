#include "util/input_error.h"

namespace gp {
namespace {

std::string format_location(const std::string& file, int line, int column,
                            const std::string& reason) {
  std::string out = file;
  if (line > 0) out += ":" + std::to_string(line);
  if (line > 0 && column > 0) out += ":" + std::to_string(column);
  return out + ": " + reason;
}

}  // namespace

InputError::InputError(std::string file, int line, const std::string& reason)
    : InputError(std::move(file), line, 0, reason) {}

InputError::InputError(std::string file, int line, int column, const std::string& reason)
    : std::runtime_error(format_location(file, line, column, reason)),
      file_(std::move(file)),
      line_(line),
      column_(column),
      reason_(reason) {}

}  // namespace gp
