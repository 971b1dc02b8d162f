// DEM engine throughput: bond-steps and particle-steps per second for a bonded disc of about
// 5,000, 20,000 and 50,000 spheres on one and two threads, with the memory per sphere; the same
// disc under flat joints (FlatJointDiscSteps: element-steps per second and bytes per bond).
// DiscSteps: an hcp lattice of equal spheres (D x T with T = D / 4), every neighbour pair within
// 1 % of contact bonded (about 6 bonds per sphere), contacts on, the spheres given small random
// velocities: the per-step work of a Brazilian test before cracking. RandomDiscSteps: the same
// on a random packing (below).
#include <benchmark/benchmark.h>
#include <omp.h>

#include <cmath>
#include <map>
#include <memory>

#include "dem/engine.hpp"
#include "dem/packing.hpp"

namespace {

using namespace rocklab::dem;

struct Disc {
  Particles particles;
  std::vector<Bond> bonds;
};

// hcp lattice inside a disc of `spheres_across` spheres per diameter, thickness a quarter of D.
Disc MakeDisc(int spheres_across) {
  const double r = 0.2e-3, d = 2 * r;
  const double radius = spheres_across * r, thick = 0.5 * radius;
  Disc disc;
  const int nx = spheres_across + 2, ny = static_cast<int>(spheres_across / std::sqrt(0.75)) + 2,
            nz = static_cast<int>(thick / (d * std::sqrt(2.0 / 3.0))) + 1;
  for (int k = 0; k < nz; ++k) {
    for (int j = 0; j < ny; ++j) {
      for (int i = 0; i < nx; ++i) {
        const double x = (i + 0.5 * ((j + k) % 2)) * d - radius;
        const double y = (j + (k % 2) / 3.0) * d * std::sqrt(0.75) - radius;
        const double z = k * d * std::sqrt(2.0 / 3.0);
        if (x * x + y * y > (radius - r) * (radius - r)) continue;
        disc.particles.Add({x, y, z}, r, 2650);
      }
    }
  }
  BondProperties props{1.5e13, 0.6e13, 20e6, 40e6, 1.0};
  // Neighbours by a coarse hash of cells of size d.
  std::map<std::tuple<long, long, long>, std::vector<std::uint32_t>> cells;
  const auto key = [d](const Vec3& p) {
    return std::tuple<long, long, long>{std::lround(std::floor(p.x / d)),
                                        std::lround(std::floor(p.y / d)),
                                        std::lround(std::floor(p.z / d))};
  };
  for (std::uint32_t q = 0; q < disc.particles.size(); ++q)
    cells[key(disc.particles.position[q])].push_back(q);
  for (std::uint32_t a = 0; a < disc.particles.size(); ++a) {
    const auto [ci, cj, ck] = key(disc.particles.position[a]);
    for (long dk = -1; dk <= 1; ++dk) {
      for (long dj = -1; dj <= 1; ++dj) {
        for (long di = -1; di <= 1; ++di) {
          const auto it = cells.find({ci + di, cj + dj, ck + dk});
          if (it == cells.end()) continue;
          for (const std::uint32_t b : it->second) {
            if (b <= a) continue;
            const Vec3 v = disc.particles.position[b] - disc.particles.position[a];
            const double dist = Norm(v);
            if (dist < 1.01 * d) disc.bonds.push_back(Bond::Make(a, b, r, r, props));
          }
        }
      }
    }
  }
  for (std::size_t q = 0; q < disc.particles.size(); ++q) {
    const double s = static_cast<double>(q);
    disc.particles.velocity[q] = {1e-3 * std::sin(s), 1e-3 * std::cos(1.3 * s),
                                  1e-3 * std::sin(0.7 * s)};
  }
  return disc;
}

// Advances the disc 100 steps a run on `threads` threads (after 100 steps of warm-up: the engine
// checks its energy book every step for its first 64 steps, then every 64th, and the first steps
// warm the caches) and reports the rates and the memory per sphere.
void Advance(benchmark::State& state, Particles particles, std::vector<Bond> bonds,
             const ContactProperties& c, int threads, const BondLawChoice& law = {}) {
  EngineOptions o;
  o.local_damping = 0.7;
  o.bond_law = law;
  omp_set_num_threads(threads);
  Engine e(std::move(particles), std::move(bonds), c, o);
  const int steps = 100;
  e.Run(steps);
  for (auto _ : state) e.Run(steps);
  omp_set_num_threads(2);
  const auto runs = state.iterations() * steps;
  state.counters["spheres"] = static_cast<double>(e.particles().size());
  state.counters["bonds_per_sphere"] =
      static_cast<double>(e.bond_count()) / static_cast<double>(e.particles().size());
  state.counters["bond_steps_per_s"] =
      benchmark::Counter(static_cast<double>(runs * e.bond_count()), benchmark::Counter::kIsRate);
  state.counters["particle_steps_per_s"] = benchmark::Counter(
      static_cast<double>(runs * e.particles().size()), benchmark::Counter::kIsRate);
  state.counters["bytes_per_sphere"] =
      static_cast<double>(e.MemoryBytes()) / static_cast<double>(e.particles().size());
  state.counters["contact_pairs_per_sphere"] =
      static_cast<double>(e.candidate_pairs()) / static_cast<double>(e.particles().size());
  state.counters["bond_bytes"] =
      static_cast<double>(e.bond_law().MemoryBytes()) / static_cast<double>(e.bond_count());
  if (law.model == "flat_joint") {
    const double elements =
        static_cast<double>(law.flat_joint.radial_elements * law.flat_joint.angular_elements);
    state.counters["element_steps_per_s"] = benchmark::Counter(
        static_cast<double>(runs) * static_cast<double>(e.bond_count()) * elements,
        benchmark::Counter::kIsRate);
  }
}

void BM_DiscSteps(benchmark::State& state) {
  Disc disc = MakeDisc(static_cast<int>(state.range(0)));
  const ContactProperties c{1.5e13 * 3.14159 * 0.04e-6, 0.6e13 * 3.14159 * 0.04e-6, 0.5, 0.05};
  Advance(state, std::move(disc.particles), std::move(disc.bonds), c,
          static_cast<int>(state.range(1)));
}
BENCHMARK(BM_DiscSteps)
    ->Name("DiscSteps/spheres_across/threads")
    ->Args({26, 1})
    ->Args({26, 2})
    ->Args({41, 1})
    ->Args({41, 2})
    ->Args({56, 1})
    ->Args({56, 2})
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

// The same disc under flat joints of one ring of four elements (the default) and two rings of
// eight (16 elements).
void BM_FlatJointDiscSteps(benchmark::State& state) {
  Disc disc = MakeDisc(static_cast<int>(state.range(0)));
  const ContactProperties c{1.5e13 * 3.14159 * 0.04e-6, 0.6e13 * 3.14159 * 0.04e-6, 0.5, 0.05};
  BondLawChoice law;
  law.model = "flat_joint";
  law.flat_joint.radial_elements = static_cast<int>(state.range(2));
  law.flat_joint.angular_elements = state.range(2) == 1 ? 4 : 8;
  Advance(state, std::move(disc.particles), std::move(disc.bonds), c,
          static_cast<int>(state.range(1)), law);
}
BENCHMARK(BM_FlatJointDiscSteps)
    ->Name("FlatJointDiscSteps/spheres_across/threads/rings")
    ->Args({26, 1, 1})
    ->Args({26, 2, 1})
    ->Args({56, 1, 1})
    ->Args({56, 2, 1})
    ->Args({26, 1, 2})
    ->Args({56, 2, 2})
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

// The set-up of the Yade figures: a random packing of a disc D 40 mm x T 10 mm (radius
// expansion, size ratio 1.5, porosity 0.4), bonds across gaps up to half the smaller radius
// (about 4.5 bonds a sphere, as in the Yade runs), built once (its packing takes longer than the
// runs) and advanced as above.
const Disc& RandomDisc(double mean_radius) {
  static std::map<double, Disc> made;
  auto it = made.find(mean_radius);
  if (it != made.end()) return it->second;
  RandomPackingOptions o;
  o.region = Region::kDisc;
  o.size = {40e-3, 10e-3, 0};
  o.mean_radius = mean_radius;
  o.size_ratio = 1.5;
  o.porosity = 0.4;
  o.seed = 3;
  Disc disc;
  disc.particles = RandomPacking(o);
  disc.bonds = BondNeighbours(disc.particles, BondProperties{1.5e13, 0.6e13, 20e6, 40e6, 1.0}, 0.5);
  for (std::size_t q = 0; q < disc.particles.size(); ++q) {
    const double s = static_cast<double>(q);
    disc.particles.velocity[q] = {1e-3 * std::sin(s), 1e-3 * std::cos(1.3 * s),
                                  1e-3 * std::sin(0.7 * s)};
  }
  return made.emplace(mean_radius, std::move(disc)).first->second;
}

void BM_RandomDiscSteps(benchmark::State& state) {
  const double r = 1e-6 * static_cast<double>(state.range(0));
  const Disc& disc = RandomDisc(r);
  const ContactProperties c{1.5e13 * 3.14159 * r * r, 0.6e13 * 3.14159 * r * r, 0.5, 0.05};
  Advance(state, disc.particles, disc.bonds, c, static_cast<int>(state.range(1)));
}
// Mean radii 720 and 335 um: about 5,000 and 50,000 spheres.
BENCHMARK(BM_RandomDiscSteps)
    ->Name("RandomDiscSteps/mean_radius_um/threads")
    ->Args({720, 1})
    ->Args({720, 2})
    ->Args({335, 1})
    ->Args({335, 2})
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
