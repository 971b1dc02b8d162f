// The process's CPU time, every thread's summed, and its peak resident memory, for the plain
// benchmark programs of bench/.
#pragma once

#include <sys/resource.h>

#include <ctime>

namespace rocklab::bench {

// Seconds of CPU the process has used (CLOCK_PROCESS_CPUTIME_ID).
inline double ProcessCpu() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

// The process's peak resident memory so far (getrusage's ru_maxrss), bytes.
inline double PeakResidentBytes() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return 1024.0 * static_cast<double>(u.ru_maxrss);
}

}  // namespace rocklab::bench
