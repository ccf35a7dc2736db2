#include "util/machine.h"

#include <unistd.h>

#include <cstdio>
#include <ctime>
#include <fstream>

namespace gp {

std::string machine_description() {
  std::string cpu;
  std::ifstream cpuinfo("/proc/cpuinfo");
  for (std::string line; std::getline(cpuinfo, line);) {
    if (line.rfind("model name", 0) == 0) {
      const size_t colon = line.find(':');
      if (colon != std::string::npos) cpu = line.substr(line.find_first_not_of(" \t", colon + 1));
      break;
    }
  }
  std::string out = cpu.empty() ? "unknown CPU" : cpu;
  const long cores = sysconf(_SC_NPROCESSORS_ONLN);
  if (cores > 0) out += ", " + std::to_string(cores) + (cores == 1 ? " core" : " cores");
  const long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGE_SIZE);
  if (pages > 0 && page > 0) {
    char gib[32];
    std::snprintf(gib, sizeof gib, ", %.0f GiB", static_cast<double>(pages) * page / (1 << 30));
    out += gib;
  }
  return out;
}

std::string host_name() {
  char buf[256] = {};
  if (gethostname(buf, sizeof buf - 1) != 0 || buf[0] == '\0') return "unknown";
  return buf;
}

std::string utc_timestamp() {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&now, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

}  // namespace gp
