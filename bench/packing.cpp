// The random packing's cost (issue 24): the 3-D disc of bench/dem_scene (D 40 mm, t 10 mm, size
// ratio 1.5, porosity 0.4) at about 5,000, 50,000 and 500,000 spheres, on the threads OpenMP
// gives, with what it reached (porosity, contacts per sphere) and where the time went (the DEM's
// growth and relaxation), wall and process CPU time, and the process's peak resident memory
// after it.
// A plain program: `build/release/bench/packing [5k] [50k] [500k]` (default 5k 50k), one row
// each, sizes in that order (the peak memory is the process's so far).
#include "dem/packing.hpp"

#include <omp.h>

#include <chrono>
#include <cstdio>
#include <map>
#include <string>

#include "bench/process_cpu.hpp"

namespace {

using rocklab::bench::ProcessCpu;

void Row(const std::string& size, double radius) {
  rocklab::dem::RandomPackingOptions o;
  o.region = rocklab::dem::Region::kDisc;
  o.size = {40e-3, 10e-3, 0};  // disc: diameter, thickness
  o.mean_radius = radius;
  o.size_ratio = 1.5;
  o.porosity = 0.4;
  rocklab::dem::PackingReport r;
  const auto w0 = std::chrono::steady_clock::now();
  const double c0 = ProcessCpu();
  const std::size_t n = rocklab::dem::RandomPacking(o, &r).size();
  const double cpu = ProcessCpu() - c0;
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count();
  std::printf("| %s | %zu | %d | %.4f | %.2f | %d | %.2f | %.2f | %.2f / %.2f | %.0f |\n",
              size.c_str(), n, omp_get_max_threads(), r.porosity, r.contact_number, r.steps,
              r.growth_s, r.relaxation_s, wall, cpu,
              rocklab::bench::PeakResidentBytes() / (1024.0 * 1024.0));
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
  const std::map<std::string, double> radius{{"5k", 720e-6}, {"50k", 335e-6}, {"500k", 151e-6}};
  std::printf(
      "| disc | spheres | threads | porosity | contacts a sphere | DEM steps | growth s | "
      "relaxation s | wall / CPU s | peak RSS MB |\n|---|---|---|---|---|---|---|---|---|---|\n");
  if (argc == 1) {
    Row("5k", radius.at("5k"));
    Row("50k", radius.at("50k"));
  }
  for (int k = 1; k < argc; ++k) {
    const auto it = radius.find(argv[k]);
    if (it == radius.end()) {
      std::fprintf(stderr, "packing: unknown size %s (5k, 50k or 500k)\n", argv[k]);
      return 2;
    }
    Row(it->first, it->second);
  }
  return 0;
}
