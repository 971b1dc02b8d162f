// DIC throughput: points per second matching a 512 x 512 8-bit frame with 21 x 21 subsets at
// step 5 (the peers' test case in issue 4), for each interpolation, on one and two threads;
// and the whole tracker over a short sequence.
// Each point is prepared (reference gradients, Hessian) and matched from the previous frame's
// warp, as the tracker does on every frame after the first.
#include <benchmark/benchmark.h>
#include <omp.h>

#include <memory>

#include "dic/bspline.hpp"
#include "dic/icgn.hpp"
#include "dic/speckle.hpp"
#include "dic/tracker.hpp"

namespace {

using namespace rocklab::dic;

struct Scene {
  Image ref, def;
  Scene() {
    SpeckleOptions o;
    o.width = o.height = 512;
    o.noise = 2.0;
    const SpecklePattern p(o);
    ref = p.Render(Translation(0, 0));
    def = p.Render(HomogeneousStrain(2e-3, -6e-4, 0, 256, 256), 1);
  }
};

const Scene& GetScene() {
  static const Scene scene;
  return scene;
}

template <class Spline>
void BM_MatchPoints(benchmark::State& state) {
  const Scene& s = GetScene();
  const Spline rs(s.ref), ds(s.def);
  const int threads = static_cast<int>(state.range(0));
  IcgnOptions o;
  o.subset_radius = 10;
  std::vector<std::pair<int, int>> points;
  for (int y = 20; y < 492; y += 5) {
    for (int x = 20; x < 492; x += 5) points.push_back({x, y});
  }
  const ReferenceFrame frame(s.ref, rs);
  std::int64_t iterations = 0;
  for (auto _ : state) {
#pragma omp parallel num_threads(threads) reduction(+ : iterations)
    {
      ReferenceSubset subset(frame, o);
#pragma omp for schedule(dynamic, 64)
      for (std::size_t k = 0; k < points.size(); ++k) {
        subset.Reset(points[k].first, points[k].second);
        Warp guess;
        guess.u = 2e-3 * (points[k].first - 256) + 0.3;  // the previous frame's warp, 0.3 px off
        guess.v = -6e-4 * (points[k].second - 256) - 0.2;
        const IcgnResult r = subset.Match(ds, guess);
        iterations += r.iterations;
      }
    }
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(points.size()));
  state.counters["iterations_per_point"] =
      static_cast<double>(iterations) /
      static_cast<double>(state.iterations() * static_cast<std::int64_t>(points.size()));
}
// The whole tracker with the default config (cubic B-spline, 0.8 px prefilter, fixed reference)
// on 6 frames of 512 x 512 under growing strain: points x frames per second, including the
// per-frame prefilter, spline coefficients, propagation and strains.
void BM_TrackSequence(benchmark::State& state) {
  SpeckleOptions o;
  o.width = o.height = 512;
  o.noise = 2.0;
  const SpecklePattern p(o);
  std::vector<Image> frames;
  for (int f = 0; f < 6; ++f)
    frames.push_back(p.Render(HomogeneousStrain(4e-4 * f, -1.2e-4 * f, 0, 256, 256),
                              static_cast<std::uint64_t>(f)));
  DicConfig c;
  c.images.frame_rate = 1e5;
  c.roi.shape = RoiShape::kRectangle;
  c.roi.corner = {20, 20};
  c.roi.size = {470, 470};
  omp_set_num_threads(static_cast<int>(state.range(0)));
  rocklab::core::NullProgress progress;
  std::size_t points = 0;
  for (auto _ : state) {
    const TrackResult r = Track(c, frames, progress);
    points = r.points();
    benchmark::DoNotOptimize(r.u.data());
  }
  omp_set_num_threads(2);
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(points * 5));
}
BENCHMARK(BM_TrackSequence)
    ->Name("TrackSequence/default/threads")
    ->Arg(1)
    ->Arg(2)
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

BENCHMARK(BM_MatchPoints<BSpline3>)
    ->Name("MatchPoints/bspline3/threads")
    ->Arg(1)
    ->Arg(2)
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_MatchPoints<BSpline5>)
    ->Name("MatchPoints/bspline5/threads")
    ->Arg(1)
    ->Arg(2)
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
