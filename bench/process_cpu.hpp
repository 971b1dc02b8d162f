// The process's CPU time, every thread's summed, for the plain benchmark programs of bench/.
#pragma once

#include <ctime>

namespace rocklab::bench {

// Seconds of CPU the process has used (CLOCK_PROCESS_CPUTIME_ID).
inline double ProcessCpu() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

}  // namespace rocklab::bench
