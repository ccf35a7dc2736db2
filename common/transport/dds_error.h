#pragma once
// Errors from Cyclone DDS calls. Every return code is checked; a failure
// becomes a TransportError whose message names the call and carries
// dds_strretcode's text.

#include <dds/dds.h>

#include <stdexcept>
#include <string>

namespace gp::transport {

class TransportError : public std::runtime_error {
 public:
  TransportError(const std::string& what, dds_return_t code);
  dds_return_t code() const { return code_; }

 private:
  dds_return_t code_;
};

// "what: <dds_strretcode(code)> (code)".
std::string dds_error_text(const std::string& what, dds_return_t code);

// Returns ret when it is not negative, throws TransportError otherwise.
// Entity handles and counts are non-negative on success, so both pass.
inline dds_return_t check_dds(dds_return_t ret, const char* what) {
  if (ret < 0) throw TransportError(what, ret);
  return ret;
}

}  // namespace gp::transport
