#include "util/process_memory.h"

#include <unistd.h>

#include <algorithm>
#include <fstream>
#include <iterator>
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

double process_age_s() {
  std::ifstream stat("/proc/self/stat");
  std::string text((std::istreambuf_iterator<char>(stat)), std::istreambuf_iterator<char>());
  // Field 22 (starttime, clock ticks after boot); the command name (field 2)
  // may hold spaces, so count from its closing parenthesis.
  const size_t paren = text.rfind(')');
  if (paren == std::string::npos) return 0.0;
  std::istringstream fields(text.substr(paren + 2));
  std::string field;
  for (int i = 3; i < 22 && fields >> field; ++i) {
  }
  unsigned long long start_ticks = 0;
  double uptime = 0.0;
  if (!(fields >> start_ticks) || !(std::ifstream("/proc/uptime") >> uptime)) return 0.0;
  return std::max(0.0, uptime - static_cast<double>(start_ticks) / sysconf(_SC_CLK_TCK));
}

}  // namespace gp
