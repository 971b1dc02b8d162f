// Packings reused (dem/packing_cache.hpp): a reused packing is the fresh one bit for bit, from
// memory and from disk, so a scene run on it reads the same to the last bit; the key changes
// with every option that can change the packing, and the options it does not hold (bonds,
// contacts, loading) cannot reach it by construction.
#include "dem/packing_cache.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <string>
#include <vector>

#include "core/progress.hpp"
#include "dem/config.hpp"
#include "dem/packing.hpp"
#include "dem/scene.hpp"
#include "tests/support/temp_dir.hpp"

namespace rocklab::dem {
namespace {

RandomPackingOptions Options() {
  RandomPackingOptions o;
  o.region = Region::kDisc;
  o.size = {16e-3, 0.8e-3, 0};  // one layer, as tests/dem/scene_test.cpp packs it
  o.mean_radius = 0.4e-3;
  o.size_ratio = 1.5;
  o.porosity = 0.2;
  o.seed = 7;
  return o;
}

void ExpectSame(const Particles& a, const Particles& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t k = 0; k < a.size(); ++k) {
    ASSERT_EQ(a.position[k].x, b.position[k].x) << k;
    ASSERT_EQ(a.position[k].y, b.position[k].y) << k;
    ASSERT_EQ(a.position[k].z, b.position[k].z) << k;
    ASSERT_EQ(a.radius[k], b.radius[k]) << k;
    ASSERT_EQ(a.mass[k], b.mass[k]) << k;
  }
}

TEST(PackingCache, ReusedIsFreshBitForBit) {
  ClearPackingCache();
  const RandomPackingOptions o = Options();
  PackingReport fresh_report, report;
  const Particles fresh = RandomPacking(o, &fresh_report);
  ExpectSame(CachedRandomPacking(o, &report), fresh);  // packed
  ExpectSame(CachedRandomPacking(o, &report), fresh);  // from memory
  EXPECT_EQ(report.porosity, fresh_report.porosity);
  EXPECT_EQ(PackingCacheStats().packed, 1u);
  EXPECT_EQ(PackingCacheStats().memory_hits, 1u);
  // From disk in a new "process" (memory emptied); a file cut short is packed anew and replaced.
  testing::TempDir dir;
  ClearPackingCache();
  CachedRandomPacking(o, nullptr, dir / "packings");
  ClearPackingCache();
  ExpectSame(CachedRandomPacking(o, nullptr, dir / "packings"), fresh);
  EXPECT_EQ(PackingCacheStats().disk_hits, 1u);
  for (const auto& f : std::filesystem::directory_iterator(dir / "packings")) {
    std::filesystem::resize_file(f.path(), std::filesystem::file_size(f.path()) / 2);
  }
  ClearPackingCache();
  ExpectSame(CachedRandomPacking(o, nullptr, dir / "packings"), fresh);
  EXPECT_EQ(PackingCacheStats().packed, 1u);
  ClearPackingCache();
  ExpectSame(CachedRandomPacking(o, nullptr, dir / "packings"), fresh);
  EXPECT_EQ(PackingCacheStats().disk_hits, 1u);
}

// A run that says it is the process's only one (`rocklab dem run`) leaves nothing in memory: the
// same packing asked again is packed again (counted), and kept only when asked to be.
TEST(PackingCache, NotKeptWhenTheRunSaysSo) {
  ClearPackingCache();
  const RandomPackingOptions o = Options();
  const Particles fresh = RandomPacking(o, nullptr);
  ExpectSame(CachedRandomPacking(o, nullptr, {}, PackingMemory::kDoNotKeep), fresh);
  ExpectSame(CachedRandomPacking(o, nullptr, {}, PackingMemory::kDoNotKeep), fresh);
  EXPECT_EQ(PackingCacheStats().packed, 2u);
  EXPECT_EQ(PackingCacheStats().memory_hits, 0u);
  CachedRandomPacking(o, nullptr, {}, PackingMemory::kKeep);
  ExpectSame(CachedRandomPacking(o, nullptr, {}, PackingMemory::kDoNotKeep), fresh);
  EXPECT_EQ(PackingCacheStats().packed, 3u);
  EXPECT_EQ(PackingCacheStats().memory_hits, 1u);  // a kept packing still serves
  ClearPackingCache();
}

TEST(PackingCache, KeyChangesWithEveryPackingInput) {
  const RandomPackingOptions base = Options();
  const std::string key = PackingKey(base);
  std::vector<RandomPackingOptions> changed(9, base);
  changed[0].region = Region::kCylinder;
  changed[1].size.x *= 1 + 1e-15;
  changed[2].size.y *= 1.01;
  changed[3].mean_radius *= 1.01;
  changed[4].size_ratio = 1.6;
  changed[5].porosity = 0.41;
  changed[6].contact_number = 5;
  changed[7].density = 2700;
  changed[8].seed = 8;
  for (std::size_t i = 0; i < changed.size(); ++i) EXPECT_NE(PackingKey(changed[i]), key) << i;
  EXPECT_EQ(PackingKey(Options()), key);
}

// A scene on a reused packing reads what it reads on a fresh one, to the last bit; a scene
// that differs only in its bond strength reuses the packing.
TEST(PackingCache, SceneReadingsIdentical) {
  SceneConfig c;
  c.scene.kind = SceneKind::kBdt;
  c.specimen.diameter = 12e-3;
  c.specimen.thickness = 0.96e-3;
  c.specimen.particle_radius = 0.4e-3;
  c.specimen.packing = Packing::kRandom;
  c.specimen.size_ratio = 1.5;
  c.contact.normal_stiffness = 7.5e6;
  c.bond = {1.5e13, 6e12, 10e6, 20e6, 1.0, 0.01};
  c.loading.platen_velocity = 0.2;
  c.loading.max_strain = 0.01;
  core::NullProgress progress;
  ClearPackingCache();
  const SceneResult fresh = RunScene(c, progress);
  const SceneResult reused = RunScene(c, progress);
  EXPECT_EQ(PackingCacheStats().memory_hits, 1u);
  EXPECT_EQ(reused.peak_stress, fresh.peak_stress);
  EXPECT_EQ(reused.strain_at_peak, fresh.strain_at_peak);
  EXPECT_EQ(reused.breaks.size(), fresh.breaks.size());
  EXPECT_EQ(reused.steps, fresh.steps);
  c.bond.tensile_strength *= 2;
  RunScene(c, progress);
  EXPECT_EQ(PackingCacheStats().memory_hits, 2u);
  EXPECT_EQ(PackingCacheStats().packed, 1u);
}

}  // namespace
}  // namespace rocklab::dem
