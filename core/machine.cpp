#include "core/machine.hpp"

#include <fmt/format.h>
#include <omp.h>
#include <unistd.h>

#include <algorithm>

namespace rocklab::core {

double PhysicalMemoryBytes() {
  const long pages = ::sysconf(_SC_PHYS_PAGES), size = ::sysconf(_SC_PAGE_SIZE);
  return pages > 0 && size > 0 ? static_cast<double>(pages) * static_cast<double>(size) : 16e9;
}

std::string ByteText(double b) {
  if (b >= 1e9) return fmt::format("{:.3g} GB", b * 1e-9);
  if (b >= 1e6) return fmt::format("{:.3g} MB", b * 1e-6);
  return fmt::format("{:.3g} kB", b * 1e-3);
}

int DefaultThreads() { return std::max(1, omp_get_max_threads()); }

void SetDefaultThreads(int n) { omp_set_num_threads(std::max(1, n)); }

}  // namespace rocklab::core
