// The Brazilian-disc (bdt) and uniaxial-compression (uct) scenes: a bonded packing between two
// frictional platens closing at a set speed, with only what the test needs (no gravity, no
// walls but the platens), stopped once the load has fallen to `stop_fraction` of its peak.
//   bdt: disc axis z, loaded along y; tensile stress 2F / (pi D t) (3.2), strain closing / D.
//   uct: cylinder axis y; axial stress F / A0 (3.1), strain closing / L.
// F is the mean of the two platens' forces.
#pragma once

#include <cstdint>
#include <vector>

#include "core/progress.hpp"
#include "dem/config.hpp"
#include "dem/engine.hpp"

namespace rocklab::dem {

struct HistoryRow {
  double time = 0;          // s
  double displacement = 0;  // m, platen closing
  double force = 0;         // N
  double stress = 0;        // Pa
  double strain = 0;        // -
  std::size_t broken_tension = 0, broken_shear = 0;
  Energies energies;
};

struct SceneResult {
  std::vector<HistoryRow> history;
  std::vector<BreakEvent> breaks;
  double peak_stress = 0;   // Pa
  double strain_at_peak = 0;
  std::size_t particles = 0, bonds = 0;
  std::uint64_t steps = 0;
  double time_step = 0;     // s
  bool stop_rule = false;   // ended by the post-peak drop (else by max_strain)
};

SceneResult RunScene(const SceneConfig& config, core::Progress& progress);

}  // namespace rocklab::dem
