// What this machine can give a run: its physical memory, for the checks that refuse a run
// before it allocates more than there is (dem/plan.hpp, the frame sequences, the generators).
#pragma once

#include <string>

namespace rocklab::core {

// Bytes of physical memory (sysconf); 16 GB when the system does not say.
double PhysicalMemoryBytes();

// "437 GB", "5.6 MB", "300 kB".
std::string ByteText(double bytes);

}  // namespace rocklab::core
