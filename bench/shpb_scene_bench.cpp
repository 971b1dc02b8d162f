// The virtual Split-Hopkinson bar's cost (issue 9: the bars must cost under 5 % of the DEM):
// one step of the two 1D bars (dem/bars.hpp) against one engine step of the smallest specimen
// they load, the cylinder of data_synthetic/dem/shpb_uct (about 1,700 spheres).
#include <benchmark/benchmark.h>

#include <filesystem>

#include "core/config.hpp"
#include "dem/bars.hpp"
#include "dem/config.hpp"
#include "dem/engine.hpp"
#include "dem/scene.hpp"

namespace rocklab::dem {
namespace {

SceneConfig Scene() {
  const std::filesystem::path path =
      std::filesystem::path(ROCKLAB_SOURCE_DIR) / "data_synthetic/dem/shpb_uct/scene.toml";
  return core::LoadConfig<SceneConfig>(path);
}

// The bars' step, over a whole pulse, with the faces' forces a stiff spring's (as a specimen).
void BM_BarsStep(benchmark::State& state) {
  const SceneConfig c = Scene();
  const double dt = 2.3e-8;
  const std::int64_t steps =
      static_cast<std::int64_t>(1.25 * c.striker.PulseDuration(c.bars.WaveSpeed()) / dt);
  for (auto _ : state) {
    SplitBar bar(c.bars, c.striker, dt);
    double closing = 0, force = 0;
    for (std::int64_t k = 0; k < steps; ++k) {
      bar.Step(force, force);
      closing += (bar.front_velocity() - bar.back_velocity()) * dt;
      force = 1e7 * closing;
    }
    benchmark::DoNotOptimize(force);
  }
  state.SetItemsProcessed(state.iterations() * steps);
}
BENCHMARK(BM_BarsStep)->Name("BarsStep")->Unit(benchmark::kMillisecond);

// The engine's step of the specimen between its two platens (one thread).
void BM_SpecimenStep(benchmark::State& state) {
  const SceneConfig c = Scene();
  Specimen sp = BuildSpecimen(c);
  double top = -1e300, bottom = 1e300;
  for (std::size_t q = 0; q < sp.particles.size(); ++q) {
    top = std::max(top, sp.particles.position[q].y + sp.particles.radius[q]);
    bottom = std::min(bottom, sp.particles.position[q].y - sp.particles.radius[q]);
  }
  ContactProperties cp{c.contact.normal_stiffness,
                       c.contact.normal_stiffness / c.contact.stiffness_ratio, c.contact.friction,
                       0.0};
  EngineOptions o;
  o.local_damping = c.contact.damping;
  Engine e(std::move(sp.particles), std::move(sp.bonds), cp, o);
  e.AddWall(Wall{{0, top, 0}, {0, -1, 0}, {0, -0.1, 0}, 0.5});
  e.AddWall(Wall{{0, bottom, 0}, {0, 1, 0}, {0, 0.1, 0}, 0.5});
  const int steps = 50;
  e.Run(steps);
  for (auto _ : state) e.Run(steps);
  state.SetItemsProcessed(state.iterations() * steps);
  state.counters["spheres"] = static_cast<double>(e.particles().size());
}
BENCHMARK(BM_SpecimenStep)->Name("SpecimenStep")->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace rocklab::dem

BENCHMARK_MAIN();
