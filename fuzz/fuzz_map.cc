// MovingAI .map files: arbitrary text -> parse_movingai_map. A map that
// parses must write back and parse to the same cells. InputError is the
// documented rejection.

#include <cstdint>
#include <cstdlib>
#include <sstream>
#include <string>

#include "util/input_error.h"
#include "warehouse/movingai.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  std::istringstream in(std::string(reinterpret_cast<const char*>(data), size));
  try {
    const gp::GridMap map = gp::parse_movingai_map(in, "fuzz.map");
    std::stringstream written;
    gp::write_movingai_map(map, written);
    const gp::GridMap again = gp::parse_movingai_map(written, "fuzz.map");
    if (again.fingerprint() != map.fingerprint() || again.num_nodes() != map.num_nodes()) {
      std::abort();
    }
  } catch (const gp::InputError&) {
  }
  return 0;
}
