#include "util/process_memory.h"

#include <fstream>
#include <sstream>
#include <string>

namespace gp {

ProcessMemory process_memory(pid_t pid) {
  ProcessMemory m;
  std::ifstream in("/proc/" + std::to_string(pid) + "/status");
  for (std::string line; std::getline(in, line);) {
    std::istringstream fields(line);
    std::string key;
    uint64_t kb = 0;
    fields >> key >> kb;
    if (key == "VmRSS:") m.rss_bytes = kb * 1024;
    if (key == "VmHWM:") m.peak_bytes = kb * 1024;
  }
  return m;
}

}  // namespace gp
