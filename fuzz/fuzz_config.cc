// Run configurations: arbitrary text -> parse_run_config, as if read from
// fuzz/corpus/config/fuzz.textproto, so the seeds' relative paths reach the
// map and scenario seeds ("../map/...", "../scen/..."). InputError is the
// documented rejection; anything else escaping is a bug.

#include <cstdint>
#include <string>

#include "config/run_config.h"
#include "util/input_error.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const std::string path = std::string(GRAPHPROX_FUZZ_CORPUS_DIR) + "/config/fuzz.textproto";
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const gp::RunSetup setup = gp::parse_run_config(text, path);
    (void)setup.make_tasks(1);
  } catch (const gp::InputError&) {
  }
  return 0;
}
