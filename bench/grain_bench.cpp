// Grain generation (dem/grains.hpp) against particle count: drawing the grains and giving the
// bonds their grain or cement properties, for one-layer discs of 40-320 spheres across and 3-D
// discs (thickness D / 4) of 26-56 across, grains of 3-6 sphere radii (the thesis' scale: tens
// of spheres a grain). `step_equivalents` is the generation's time in DEM steps of the same
// specimen on one thread: a Brazilian test runs 10,000-40,000 steps, so the generation is a
// small fraction of the test's run time when it is a few steps' worth.
#include <benchmark/benchmark.h>
#include <omp.h>

#include <chrono>

#include "dem/engine.hpp"
#include "dem/grains.hpp"
#include "dem/packing.hpp"

namespace {

using namespace rocklab::dem;

constexpr double kR = 0.25e-3;

void BM_Grains(benchmark::State& state) {
  const int across = static_cast<int>(state.range(0));
  const bool one_layer = state.range(1) == 1;
  const double diameter = 2 * kR * across;
  const Particles packing = HcpDisc(diameter, one_layer ? 2 * kR : 0.25 * diameter, kR, 2650);
  const BondProperties bond{3e13, 1.2e13, 10e6, 20e6, 1.0};
  const std::vector<Bond> bonds = BondNeighbours(packing, bond, 0.01);
  GrainSettings s;
  s.r_min = {3 * kR, 3 * kR, 3 * kR};
  s.r_max = {6 * kR, 6 * kR, 6 * kR};
  s.random_orientation = true;
  s.one_layer = one_layer;
  const GrainLaws laws{{3e13, 10}, {1.2e13, 10}, {10e6, 5}, {20e6, 5}};
  const rocklab::core::Rng rng(7);
  double seconds = 0;
  std::size_t grains = 0;
  for (auto _ : state) {
    state.PauseTiming();
    Particles p = packing;
    std::vector<Bond> b = bonds;
    state.ResumeTiming();
    const auto t0 = std::chrono::steady_clock::now();
    GrainMap map = DrawGrains(p, s, laws, rng);
    BondGrains(map, p, b, s, rng);
    seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    grains = map.grains.size();
    benchmark::DoNotOptimize(b.data());
  }
  // One DEM step of the same specimen on one thread (its bonds and contacts, no platens).
  omp_set_num_threads(1);
  Particles p = packing;
  std::vector<Bond> b = bonds;
  const double dt_seconds = [&] {
    ContactProperties c{3e13 * 3.14159 * kR * kR, 1.2e13 * 3.14159 * kR * kR, 0.5, 0.0};
    EngineOptions o;
    o.local_damping = 0.7;
    Engine e(std::move(p), std::move(b), c, o);
    e.Run(100);
    const auto t0 = std::chrono::steady_clock::now();
    e.Run(200);
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() / 200;
  }();
  omp_set_num_threads(2);
  const double per_run = seconds / static_cast<double>(state.iterations());
  state.counters["particles"] = static_cast<double>(packing.size());
  state.counters["grains"] = static_cast<double>(grains);
  state.counters["ns_per_particle"] = per_run / static_cast<double>(packing.size()) * 1e9;
  state.counters["step_equivalents"] = per_run / dt_seconds;
}
BENCHMARK(BM_Grains)
    ->Name("Grains/spheres_across/one_layer")
    ->Args({40, 1})
    ->Args({80, 1})
    ->Args({160, 1})
    ->Args({320, 1})
    ->Args({26, 0})
    ->Args({41, 0})
    ->Args({56, 0})
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
