// What this machine can give a run: its physical memory, for the checks that refuse a run
// before it allocates more than there is (dem/plan.hpp, the frame sequences, the generators), and
// the threads the parallel work takes.
#pragma once

#include <string>

namespace rocklab::core {

// Bytes of physical memory (sysconf); 16 GB when the system does not say.
double PhysicalMemoryBytes();

// "437 GB", "5.6 MB", "300 kB".
std::string ByteText(double bytes);

// The threads parallel work takes when a call is not told (the DEM's steps, DIC matching, study
// realisations and calibration evaluations at a time): OMP_NUM_THREADS, else one per core, until
// SetDefaultThreads says otherwise (n >= 1).
int DefaultThreads();
void SetDefaultThreads(int n);

}  // namespace rocklab::core
