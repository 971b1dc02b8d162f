// The machine's limits and the parallel work's default threads (core/machine.hpp).
#include "core/machine.hpp"

#include <gtest/gtest.h>
#include <omp.h>

namespace rocklab::core {
namespace {

// `rocklab --threads N` sets what every parallel call takes when not told: the OpenMP default
// (so the DEM's and DIC's loops follow it) and the count studies and calibrations split.
TEST(Machine, DefaultThreadsFollowSetDefaultThreads) {
  const int before = DefaultThreads();
  EXPECT_GE(before, 1);
  SetDefaultThreads(1);
  EXPECT_EQ(DefaultThreads(), 1);
  EXPECT_EQ(omp_get_max_threads(), 1);
  SetDefaultThreads(3);
  EXPECT_EQ(DefaultThreads(), 3);
  SetDefaultThreads(0);  // below one: one
  EXPECT_EQ(DefaultThreads(), 1);
  SetDefaultThreads(before);
}

TEST(Machine, ByteTextNamesTheUnit) {
  EXPECT_EQ(ByteText(5.6e6), "5.6 MB");
  EXPECT_GT(PhysicalMemoryBytes(), 1e8);
}

}  // namespace
}  // namespace rocklab::core
