// Packings reused. A random packing depends only on its RandomPackingOptions (geometry, size
// distribution, porosity or contact number, density, seed); the strengths, stiffnesses, Weibull
// laws and cement a calibration or a study varies cannot change it. So each packing is kept in
// memory within the process (up to kPackingCacheBytes, oldest dropped first) and, given a
// folder (`[specimen] packing_cache`), on disk, under a key that spells every option exactly:
// a study or a calibration packs each seed once, and a reused packing is the fresh one bit for
// bit (the packing is deterministic; tests/dem/packing_cache_test.cpp checks both).
#pragma once

#include <cstddef>
#include <filesystem>
#include <string>

#include "dem/packing.hpp"

namespace rocklab::dem {

inline constexpr std::size_t kPackingCacheBytes = std::size_t{512} << 20;

// Every option that can change the packing, exactly (hexadecimal floats), with the packing
// algorithm's version: equal keys, equal packings.
std::string PackingKey(const RandomPackingOptions& options);

// Whether a packing read or made is kept in the memory cache: kKeep in a process that runs the
// specimen again (a study, a calibration, Python); kDoNotKeep where one run is all (`rocklab dem
// run`: the copy would cost 32 B a sphere for the whole run and never be read).
enum class PackingMemory { kKeep, kDoNotKeep };

// RandomPacking, from the memory cache, else from `folder` (when not empty), else packed anew
// and kept in both (in memory as `memory` says). A cache file that is cut short or holds another
// key is packed anew and replaced.
Particles CachedRandomPacking(const RandomPackingOptions& options, PackingReport* report,
                              const std::filesystem::path& folder = {},
                              PackingMemory memory = PackingMemory::kKeep);

struct PackingCacheCounters {
  std::size_t memory_hits = 0, disk_hits = 0, packed = 0;
};
PackingCacheCounters PackingCacheStats();
// Empties the memory cache (and zeroes the counters).
void ClearPackingCache();

}  // namespace rocklab::dem
