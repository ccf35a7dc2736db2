#pragma once
// Resident memory and age of a process from /proc (Linux), for the load and
// soak benchmarks and the actors' rejoin time.

#include <sys/types.h>

#include <cstdint>

namespace gp {

struct ProcessMemory {
  uint64_t rss_bytes = 0;   // VmRSS: resident now
  uint64_t peak_bytes = 0;  // VmHWM: the most it has been resident
};

// Zeros when the process is gone or /proc cannot be read.
ProcessMemory process_memory(pid_t pid);

// Seconds since this process was started (exec included, 10 ms resolution);
// 0 when /proc cannot be read.
double process_age_s();

}  // namespace gp
