// The whole DEM scene, not only its kernel (issue 24): a random-packed 3-D Brazilian disc
// (D 40 mm, t 10 mm, size ratio 1.5, 4.5 bonds a sphere, curved jaws) at about 5,000, 6,600,
// 50,000 and 500,000 spheres, on 1 and 2 threads, its set-up (packing and bonding, fresh and with
// the packing reused) and its stepping (RunScene: the engine with the scene's platens, measurement
// samples, history rows, crack clustering and energy checks; ended after a set number of steps)
// timed apart, in wall and process CPU time, with the process's resident memory a sphere while
// the engine steps and its peak after the row (the peak so far, over the rows before too).
// A plain program: `build/release/bench/dem_scene [SIZE=STEPS ...]`, SIZE 5k, 6.6k (the issue's
// held-out disc), 50k or 500k, in the order given (default 5k=4000 50k=400);
// scripts/bench.sh records it in docs/bench/dem_scene.txt.
#include <omp.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <map>
#include <string>
#include <utility>
#include <vector>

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

// The process's resident memory now (/proc/self/statm), B.
double ResidentBytes() {
  std::FILE* f = std::fopen("/proc/self/statm", "r");
  unsigned long pages = 0, resident = 0;
  if (f) {
    if (std::fscanf(f, "%lu %lu", &pages, &resident) != 2) resident = 0;
    std::fclose(f);
  }
  return static_cast<double>(resident) * static_cast<double>(sysconf(_SC_PAGESIZE));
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
  double stepping_bytes = 0;  // resident while the engine steps
  const auto stop = [&](const rocklab::dem::Engine& e, rocklab::dem::Observed) {
    steps = e.steps();
    if (steps < static_cast<std::uint64_t>(max_steps)) return;
    stepping_bytes = ResidentBytes();
    throw Enough{};
  };
  const Times run = Timed([&] {
    try {
      rocklab::dem::RunScene(c, progress, stop);
    } catch (const Enough&) {
    }
  });
  const double step_wall = run.wall - reused.wall, step_cpu = run.cpu - reused.cpu;
  const auto n = static_cast<double>(spheres);
  std::printf(
      "| %s | %zu | %d | %.2f / %.2f | %.2f / %.2f | %llu | %.2f / %.2f | %.1f | %.0f / %.0f |\n",
      size, spheres, threads, fresh.wall, fresh.cpu, reused.wall, reused.cpu,
      static_cast<unsigned long long>(steps), step_wall, step_cpu,
      1e6 * step_wall / static_cast<double>(steps), stepping_bytes / n,
      rocklab::bench::PeakResidentBytes() / n);
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
  // The sizes by their mean radii: the held-out disc (6,601 spheres) is "6.6k".
  const std::map<std::string, double> radius{
      {"5k", 720e-6}, {"6.6k", 640e-6}, {"50k", 335e-6}, {"500k", 151e-6}};
  std::vector<std::pair<std::string, int>> runs;
  for (int k = 1; k < argc; ++k) {
    const std::string arg = argv[k];
    const auto eq = arg.find('=');
    const int steps = eq == std::string::npos ? 0 : std::atoi(arg.c_str() + eq + 1);
    if (eq == std::string::npos || !radius.count(arg.substr(0, eq)) || steps <= 0) {
      std::fprintf(stderr, "dem_scene: %s is not SIZE=STEPS (SIZE 5k, 6.6k, 50k or 500k)\n",
                   arg.c_str());
      return 2;
    }
    runs.emplace_back(arg.substr(0, eq), steps);
  }
  if (runs.empty()) runs = {{"5k", 4000}, {"50k", 400}};
  std::printf(
      "| disc | spheres | threads | set-up, packing fresh: wall / CPU s | set-up, packing reused | "
      "steps | stepping: wall / CPU s | us a step (wall) | memory stepping / peak, B a sphere "
      "|\n|---|---|---|---|---|---|---|---|---|\n");
  for (const auto& [name, steps] : runs) {
    for (const int threads : {1, 2}) Row(name.c_str(), threads, Disc(radius.at(name)), steps);
  }
  return 0;
}
