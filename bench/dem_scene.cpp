// The whole DEM scene, not only its kernel (issue 24): a random-packed 3-D Brazilian disc
// (D 40 mm, t 10 mm, size ratio 1.5, 4.5 bonds a sphere, curved jaws) at about 5,000 and 50,000
// spheres, on 1 and 2 threads, its set-up (packing and bonding, fresh and with the packing
// reused) and its stepping (RunScene: the engine with the scene's platens, measurement samples,
// history rows, crack clustering and energy checks; ended after a set number of steps) timed
// apart, in wall and process CPU time.
// A plain program: `build/release/bench/dem_scene [STEPS_5K] [STEPS_50K]` (0 leaves a size out);
// scripts/bench.sh records it in docs/bench/dem_scene.txt.
#include <omp.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <functional>

#include "bench/process_cpu.hpp"
#include "core/progress.hpp"
#include "dem/config.hpp"
#include "dem/packing_cache.hpp"
#include "dem/scene.hpp"

namespace {

using rocklab::dem::SceneConfig;

struct Times {
  double wall = 0, cpu = 0;  // s
};

using rocklab::bench::ProcessCpu;

Times Timed(const std::function<void()>& f) {
  const auto w0 = std::chrono::steady_clock::now();
  const double c0 = ProcessCpu();
  f();
  return {std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count(),
          ProcessCpu() - c0};
}

// The disc at mean radius r (m).
SceneConfig Disc(double r) {
  SceneConfig c = rocklab::core::LoadConfig<SceneConfig>(
      std::string(ROCKLAB_SOURCE_DIR) + "/data_synthetic/dem/bdt_random/scene.toml");
  c.specimen.diameter = 40e-3;
  c.specimen.thickness = 10e-3;
  c.specimen.particle_radius = r;
  c.specimen.porosity = 0.4;
  c.specimen.contact_number = 0;
  c.bond.interlocking_range = 0.5;
  c.loading.strain_rate = 1.0;
  c.output.vtk = false;
  c.output.history_every = 100;
  return c;
}

// Thrown by the observer to end a run after its steps (the scene is timed, not its result).
struct Enough {};

void Row(const char* size, int threads, SceneConfig c, int max_steps) {
  c.output.vtk_every = max_steps;
  omp_set_num_threads(threads);
  rocklab::dem::ClearPackingCache();
  std::size_t spheres = 0;
  const Times fresh = Timed([&] { spheres = rocklab::dem::BuildSpecimen(c).particles.size(); });
  const Times reused = Timed([&] { rocklab::dem::BuildSpecimen(c); });
  rocklab::core::NullProgress progress;
  std::uint64_t steps = 0;
  const auto stop = [&](const rocklab::dem::Engine& e) {
    steps = e.steps();
    if (steps >= static_cast<std::uint64_t>(max_steps)) throw Enough{};
  };
  const Times run = Timed([&] {
    try {
      rocklab::dem::RunScene(c, progress, stop);
    } catch (const Enough&) {
    }
  });
  const double step_wall = run.wall - reused.wall, step_cpu = run.cpu - reused.cpu;
  std::printf("| %s | %zu | %d | %.2f / %.2f | %.2f / %.2f | %llu | %.2f / %.2f | %.1f |\n", size,
              spheres, threads, fresh.wall, fresh.cpu, reused.wall, reused.cpu,
              static_cast<unsigned long long>(steps), step_wall, step_cpu,
              1e6 * step_wall / static_cast<double>(steps));
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
  const int steps_small = argc > 1 ? std::atoi(argv[1]) : 4000;
  const int steps_large = argc > 2 ? std::atoi(argv[2]) : 400;
  std::printf(
      "| disc | spheres | threads | set-up, packing fresh: wall / CPU s | set-up, packing reused | "
      "steps | stepping: wall / CPU s | us a step (wall) |\n|---|---|---|---|---|---|---|---|\n");
  for (const auto& [name, r, steps] :
       {std::tuple{"5k", 720e-6, steps_small}, std::tuple{"50k", 335e-6, steps_large}}) {
    if (steps <= 0) continue;  // 0: that size left out
    for (const int threads : {1, 2}) Row(name, threads, Disc(r), steps);
  }
  return 0;
}
