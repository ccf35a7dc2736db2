// Policy files (`graphprox export`, model/policy_file.h): bytes -> what eval,
// plan and render run on --policy FILE: parse_policy_file (the zip archive,
// every tensor's dtype, shape and size, the weights, the probe check).
// InputError is the rejection. Found before it existed: a zip record shorter
// than its declared size reached ParseFromArray (a segfault).

#include <cstdint>
#include <string>

#include "fuzz_setting.h"
#include "model/policy_file.h"
#include "util/input_error.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  gp::fuzz::silence_protobuf_logs();
  try {
    const gp::PolicyFile file =
        gp::parse_policy_file(std::string(reinterpret_cast<const char*>(data), size), "fuzz.pt");
  } catch (const gp::InputError&) {
  }
  return 0;
}
