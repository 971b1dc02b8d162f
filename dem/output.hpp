// What `rocklab dem run`, `dem grains` and `dem study` write, as library calls: history.csv,
// cracks.csv, the VTK series, damage.png, the virtual bar's record and shpb.toml; grains.csv,
// grains.png and grains.vtu; realisations.csv, the crack maps, weibull.png; each summary.json
// (layouts in docs/formats.md).
#pragma once

#include <cstddef>
#include <nlohmann/json.hpp>
#include <vector>

#include "core/output_folder.hpp"
#include "core/progress.hpp"
#include "dem/config.hpp"
#include "dem/scene.hpp"
#include "dem/study.hpp"

namespace rocklab::dem {

// One history row a sample: time, platen, forces, stress, strains, bonds broken, energies.
void WriteHistory(const core::OutputFolder& out, const SceneResult& r, bool uct);
// One row a broken bond: time, position, normal, mode, stress, grains, cement.
void WriteCracks(const core::OutputFolder& out, const SceneResult& r);
// The virtual bar's gauges (signals.csv: strains, compression positive) and the shpb.toml that
// reduces them with `rocklab shpb reduce`.
void WriteBarRecord(const core::OutputFolder& out, const SceneConfig& c, const BarSignals& s);

struct RunOutcome {
  SceneResult result;
  nlohmann::json results;  // summary.json's
  std::size_t broken_tension = 0, broken_shear = 0;
};

// summary.json's results of a run that took `wall` seconds.
nlohmann::json RunSummary(const SceneConfig& config, const SceneResult& r, double wall);

// Runs the scene and writes every output of `rocklab dem run` into `out` (not committed). The
// packing is not kept in the process's memory cache (PackingMemory::kDoNotKeep).
RunOutcome RunAndWrite(const SceneConfig& config, const core::OutputFolder& out,
                       core::Progress& progress);

// InputError (key grains.enabled, no file) when the scene has no grains to draw.
void RequireGrains(const SceneConfig& config);

struct GrainsOutcome {
  nlohmann::json results;
  std::size_t particles = 0, grains = 0;
  double particles_per_grain = 0, aspect_ratio = 0;
  std::size_t grain_bonds = 0, cement_bonds = 0;
  double seconds = 0;  // to build the specimen
};

// Builds the specimen and writes what `rocklab dem grains` writes into `out` (not committed).
GrainsOutcome DrawGrains(const SceneConfig& config, const core::OutputFolder& out);

struct StudyOutcome {
  nlohmann::json results;
  std::size_t succeeded = 0, realisations = 0;
  std::size_t valid_tests =
      0;  // discs whose first macro crack started in the central third (all, for cylinders)
  int contact_starts = 0;  // discs whose first macro crack started at a loading contact
};

// Runs `realisations` seeds and writes what `rocklab dem study` writes into `out` (not
// committed); RuntimeFailure when every realisation failed.
StudyOutcome StudyAndWrite(const SceneConfig& config, int realisations, int threads,
                           const core::OutputFolder& out, core::Progress& progress);

}  // namespace rocklab::dem
