// The Brazilian-disc (bdt) and uniaxial-compression (uct) scenes: a bonded packing between two
// frictional platens (or, for the disc, curved jaws) closing at a set speed, with only what the
// test needs (no gravity, no walls but the platens), stopped once the load has fallen to
// `stop_fraction` of its peak after bonds broke (a disc: after its first macro crack).
//   bdt: disc axis z, loaded along y; tensile stress 2F / (pi D t) (3.2), strain closing / D;
//        crack-damage stress at the first macro crack: the first time a cluster of broken bonds
//        joined through shared particles spans measure.crack_length x D in the disc face.
//   uct: cylinder axis y; axial stress F / A0 (3.1), axial strain closing / L; lateral strain
//        from the outer spheres of the mid-height band (their mean radial contraction over
//        their radius, compression positive); E, nu and the crack-damage stress (volumetric
//        strain reversal) read by rock/uct_curve.hpp, as the lab's UCT is.
//   shpb: the bdt disc or the uct cylinder between the faces of the virtual Split-Hopkinson bar
//        (dem/bars.hpp): the faces move as the bars' waves say, their forces are the specimen's
//        contacts with them; the readings are the ones above from the true face forces, the clock
//        the recorder's (the history's time is when the specimen is in that state, as the SHPB
//        reduction's), and the gauges' record comes with the result.
// F is the mean of the two platens' forces. A disc's reading is a tensile strength only where its
// first macro crack started in the central third of the loaded diameter (ISRM 1978, and the
// validity criterion of Fairhurst 1964 and Hudson et al. 1972): a crack that starts under a jaw
// or platen reads the crushing of the contact; the result says which it was.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "core/progress.hpp"
#include "dem/config.hpp"
#include "dem/engine.hpp"
#include "dem/grains.hpp"
#include "dem/packing_cache.hpp"

namespace rocklab::dem {

// A valid Brazilian split starts at |y| / R at most this (the middle third of the diameter).
inline constexpr double kCentralThird = 1.0 / 3.0;

struct HistoryRow {
  double time = 0;          // s
  double displacement = 0;  // m, platen closing
  double force = 0;         // N, the mean of the two faces'
  double front_force = 0,
         back_force = 0;         // N: the upper platen (shpb: incident bar), the lower one
  double stress = 0;             // Pa
  double strain = 0;             // -, axial (closing over D or L)
  double lateral_strain = 0;     // -, uct (compression positive)
  double volumetric_strain = 0;  // -, uct: axial + 2 lateral
  std::size_t broken_tension = 0, broken_shear = 0;
  Energies energies;
};

// A scene's bonded packing before the test: the spheres, their bonds and, with [grains], the
// grains (p.grain set, the bonds given their grain or cement properties).
struct Specimen {
  Particles particles;
  std::vector<Bond> bonds;
  std::optional<GrainMap> grains;
  bool one_layer = false;  // a disc no thicker than two of its largest spheres
  double porosity = 0;
  std::size_t floaters_removed = 0;  // random packing: spheres left without a bond
};

// `memory`: whether a random packing is kept in the process's packing cache.
Specimen BuildSpecimen(const SceneConfig& config, PackingMemory memory = PackingMemory::kKeep);

// The scene's contact law ([contact] model) and its parameters.
ContactProperties ContactPropertiesOf(const SceneConfig& config);

// The scene's bond law ([bond] model) and its settings ([flat_joint]; the slits drawn from the
// specimen's seed).
BondLawChoice BondLawOf(const SceneConfig& config);

// The [weibull.*] laws with their scales resolved (0: the [bond] value).
GrainLaws GrainLawsOf(const SceneConfig& config);
GrainSettings GrainSettingsOf(const SceneConfig& config);

struct SceneResult {
  std::vector<HistoryRow> history;
  std::vector<BreakEvent> breaks;
  double peak_stress = 0;  // Pa
  double strain_at_peak = 0;
  std::optional<double> crack_damage_stress;  // Pa
  std::optional<double> crack_damage_time;    // s
  std::optional<Vec3> crack_origin;           // m, bdt: the first break of the first macro crack
  std::optional<double> crack_start;  // disc: |y| / R of crack_origin along the loading axis
  // disc: a valid indirect tensile test, its first macro crack started in the central third of the
  // loaded diameter (crack_start <= kCentralThird); else the peak is crushing at the contacts.
  bool valid_split = false;
  std::optional<double> youngs_modulus;  // Pa, uct: tangent at 50 % of the peak
  std::optional<double> poisson_ratio;   // uct
  bool quasi_static =
      true;  // the loading adds at most kMaxStrainPerCrossing a wave crossing (dem/plan.hpp)
  double strain_per_wave_crossing =
      0;  // the platens' strain while a stress wave crosses the specimen once
  std::vector<std::string> notes;
  std::vector<std::string> warnings;  // readings the lab must not take as they stand
  std::size_t particles = 0, bonds = 0;
  std::size_t slit_joints =
      0;  // flat joints installed without a bonded element (flat_joint.slit_range)
  std::size_t floaters_removed = 0;  // random packing: spheres left without a bond
  std::size_t grains = 0, grain_bonds = 0, cement_bonds = 0;  // with [grains]
  double porosity = 0;                                        // of the packing
  double contact_number = 0;                                  // bonds per sphere x 2
  std::uint64_t steps = 0;
  double time_step = 0;  // s
  bool stop_rule =
      false;  // ended by the post-peak drop (else by max_strain, shpb: the pulse's end)
  bool stopped_early = false;  // the progress asked the run to end (core::Progress::Stopped)
  std::optional<BarSignals> bar_signals;  // shpb: the gauges' record
};

// Called with the engine every output.vtk_every steps (when > 0) and once at the end (kLast:
// what only the last state needs is built then, not held through the run).
enum class Observed { kDuring, kLast };
using SceneObserver = std::function<void(const Engine&, Observed)>;

SceneResult RunScene(const SceneConfig& config, core::Progress& progress,
                     const SceneObserver& observe = {},
                     PackingMemory memory = PackingMemory::kKeep);

// Each particle's fraction of its bonds that broke (0 for a particle that had none).
std::vector<double> BondDamage(const Engine& engine);

}  // namespace rocklab::dem
