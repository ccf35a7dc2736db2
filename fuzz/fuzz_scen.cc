// MovingAI .scen files: arbitrary text -> parse_movingai_scen, then
// validate_scenario against the map seed random-32-32-20.map (the seeds'
// map), as the config loader does. InputError is the documented rejection.

#include <cstdint>
#include <sstream>
#include <string>

#include "util/input_error.h"
#include "warehouse/movingai.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const gp::GridMap map =
      gp::read_movingai_map(std::string(GRAPHPROX_FUZZ_CORPUS_DIR) + "/map/random-32-32-20.map");
  std::istringstream in(std::string(reinterpret_cast<const char*>(data), size));
  try {
    const gp::Scenario scen = gp::parse_movingai_scen(in, "fuzz.scen");
    gp::validate_scenario(scen, map);
    std::ostringstream written;
    gp::write_movingai_scen(scen, written);
  } catch (const gp::InputError&) {
  }
  return 0;
}
