#include "transport/dds_error.h"

namespace gp::transport {

std::string dds_error_text(const std::string& what, dds_return_t code) {
  return what + ": " + dds_strretcode(code) + " (" + std::to_string(code) + ")";
}

TransportError::TransportError(const std::string& what, dds_return_t code)
    : std::runtime_error(dds_error_text(what, code)), code_(code) {}

}  // namespace gp::transport
