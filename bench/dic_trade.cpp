// The DIC trade table of issue 4: for subset radius 7/10/15/20, step 1/5/10, shape order 1/2,
// interpolation bilinear/bicubic/bspline3/bspline5 and prefilter off/on, the bias, the random
// error against the theoretical one, and points per second on one and two threads.
//
// Frames: 8-bit, rendered exactly by the analytic speckle generator (dot sigma 1.6 px).
//  - bias: noise-free frames shifted by 0, 0.1, ..., 1.0 px in x and y; for each shift the mean
//    error over every point of a 384 x 384 frame (step 6, 2916 points), the worst |mean| over the
//    shifts and components;
//  - random error: the same shifts with independent Gaussian noise of 2 grey levels in both
//    frames; the standard deviation of the errors about their mean, pooled over the shifts,
//    against the theoretical sigma_u = sqrt(2) sigma_noise / sqrt(sum over the subset of the
//    squared intensity gradients) (the RMS of that over the points, gradients from the
//    noise-free reference), as the ratio measured / theory. That formula is the translation-
//    only estimator's; the matched shape function and the ZNSSD's offset and scale add
//    parameters, whose least-squares covariance gives the exact value for the estimator used,
//    sigma_u = sqrt(2) sigma_noise sqrt([H^-1]_uu) with H = sum J J^T over
//    J = (grad f . dW/dp, 1, f - f_m) (the "exact" column, and the ratio to it);
//  - speed: 512 x 512 frames, a small homogeneous strain, every point matched from its warp
//    0.36 px off (as the tracker does from the previous frame), over a square holding about
//    1600 points at the given step, median of 3 runs, on 1 and 2 threads.
// Bias and random error do not depend on the step (each point is matched alone); the step
// changes only the points per second. Usage: dic_trade [--quick] [--prefilter SIGMA]
// (--quick: radius 10 only; SIGMA: the "on" prefilter, 0.8 px by default).
#include <omp.h>

#include <Eigen/Dense>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "dic/bspline.hpp"
#include "dic/config.hpp"
#include "dic/icgn.hpp"
#include "dic/speckle.hpp"
#include "dic/tracker.hpp"

namespace {

using namespace rocklab::dic;

constexpr double kNoise = 2.0;  // grey levels

const char* Name(Interpolation kind) {
  switch (kind) {
    case Interpolation::kBilinear:
      return "bilinear";
    case Interpolation::kBicubic:
      return "bicubic";
    case Interpolation::kBSpline3:
      return "bspline3";
    case Interpolation::kBSpline5:
      break;
  }
  return "bspline5";
}

struct Frames {
  Image ref, ref_noisy;
  std::vector<Image> clean, noisy;  // shift s = 0.1 i
};

Frames RenderShifts(int size) {
  SpeckleOptions o;
  o.width = o.height = size;
  const SpecklePattern pattern(o);
  SpeckleOptions on = o;
  on.noise = kNoise;
  const SpecklePattern noisy(on);  // same seed: the same dots, with noise
  Frames f;
  f.ref = pattern.Render(Translation(0, 0));
  f.ref_noisy = noisy.Render(Translation(0, 0), 1000);
  for (int i = 0; i <= 10; ++i) {
    const double s = 0.1 * i;
    f.clean.push_back(pattern.Render(Translation(s, s), static_cast<std::uint64_t>(i)));
    f.noisy.push_back(noisy.Render(Translation(s, s), static_cast<std::uint64_t>(i) + 1));
  }
  return f;
}

struct Accuracy {
  double bias = 0, random = 0, theory = 0, exact = 0;
};

// [H^-1]_uu and [H^-1]_vv of the least-squares problem of IC-GN with ZNSSD at one subset:
// the shape-function parameters plus the intensity offset and scale.
template <int kOrder>
std::pair<double, double> ExactVariances(const ReferenceFrame& ref, int x, int y, int r) {
  constexpr int kM = kOrder == 1 ? 3 : 6, kN = 2 * kM + 2;
  Eigen::Matrix<double, kN, kN> h = Eigen::Matrix<double, kN, kN>::Zero();
  double mean = 0;
  for (int dy = -r; dy <= r; ++dy) {
    for (int dx = -r; dx <= r; ++dx) mean += ref.f()[ref.Index(x + dx, y + dy)];
  }
  mean /= (2 * r + 1) * (2 * r + 1);
  for (int dy = -r; dy <= r; ++dy) {
    for (int dx = -r; dx <= r; ++dx) {
      const std::size_t k = ref.Index(x + dx, y + dy);
      double m[6] = {1,
                     static_cast<double>(dx),
                     static_cast<double>(dy),
                     0.5 * dx * dx,
                     static_cast<double>(dx) * dy,
                     0.5 * dy * dy};
      Eigen::Matrix<double, kN, 1> j;
      for (int a = 0; a < kM; ++a) {
        j(a) = ref.gx()[k] * m[a];
        j(kM + a) = ref.gy()[k] * m[a];
      }
      j(2 * kM) = 1.0;
      j(2 * kM + 1) = ref.f()[k] - mean;
      h += j * j.transpose();
    }
  }
  const Eigen::Matrix<double, kN, kN> inv = h.inverse();
  return {inv(0, 0), inv(kM, kM)};
}

// Matches every point (step 6, 30 px from the edges) of each shifted frame against the reference.
Accuracy Measure(const Frames& fr, int radius, int order, Interpolation kind, double prefilter) {
  IcgnOptions o;
  o.subset_radius = radius;
  o.shape_order = order;
  o.min_zncc = 0.0;
  const int size = fr.ref.width, margin = 30;
  std::vector<std::pair<int, int>> points;
  for (int y = margin; y < size - margin; y += 6) {
    for (int x = margin; x < size - margin; x += 6) points.push_back({x, y});
  }
  Accuracy a;
  // Theory from the noise-free, unfiltered reference gradients.
  {
    const BSpline5 spline(fr.ref);
    const ReferenceFrame ref(fr.ref, spline);
    double sum = 0;
    for (const auto& [x, y] : points) {
      double sx = 0, sy = 0;
      for (int dy = -radius; dy <= radius; ++dy) {
        for (int dx = -radius; dx <= radius; ++dx) {
          sx += ref.gx()[ref.Index(x + dx, y + dy)] * ref.gx()[ref.Index(x + dx, y + dy)];
          sy += ref.gy()[ref.Index(x + dx, y + dy)] * ref.gy()[ref.Index(x + dx, y + dy)];
        }
      }
      sum += 2 * kNoise * kNoise / sx + 2 * kNoise * kNoise / sy;
    }
    a.theory = std::sqrt(sum / (2.0 * static_cast<double>(points.size())));
    double exact = 0;
    for (const auto& [x, y] : points) {
      const auto [vu, vv] =
          order == 1 ? ExactVariances<1>(ref, x, y, radius) : ExactVariances<2>(ref, x, y, radius);
      exact += 2 * kNoise * kNoise * (vu + vv);
    }
    a.exact = std::sqrt(exact / (2.0 * static_cast<double>(points.size())));
  }
  double var = 0;
  int var_n = 0;
  for (int noisy = 0; noisy < 2; ++noisy) {
    const Image ref_image = Prefiltered(noisy ? fr.ref_noisy : fr.ref, prefilter);
    const auto ref_spline = MakeInterpolator(ref_image, kind);
    const ReferenceFrame ref(ref_image, *ref_spline);
    for (std::size_t i = 0; i < fr.clean.size(); ++i) {
      const double s = 0.1 * static_cast<double>(i);
      const Image target = Prefiltered(noisy ? fr.noisy[i] : fr.clean[i], prefilter);
      const auto spline = MakeInterpolator(target, kind);
      double su = 0, sv = 0, suu = 0, svv = 0;
      int n = 0;
#pragma omp parallel reduction(+ : su, sv, suu, svv, n)
      {
        ReferenceSubset subset(ref, o);
#pragma omp for schedule(dynamic, 64)
        for (std::size_t k = 0; k < points.size(); ++k) {
          subset.Reset(points[k].first, points[k].second);
          Warp guess;
          guess.u = guess.v = std::round(s);
          const IcgnResult r = subset.Match(*spline, guess);
          if (r.status != PointStatus::kOk) continue;
          const double eu = r.warp.u - s, ev = r.warp.v - s;
          su += eu;
          sv += ev;
          suu += eu * eu;
          svv += ev * ev;
          ++n;
        }
      }
      const double mu = su / n, mv = sv / n;
      if (noisy) {
        var += (suu / n - mu * mu) + (svv / n - mv * mv);
        var_n += 2;
      } else {
        a.bias = std::max({a.bias, std::abs(mu), std::abs(mv)});
      }
    }
  }
  a.random = std::sqrt(var / var_n);
  return a;
}

struct SpeedScene {
  Image ref, def;
};

// Points per second, median of 3 runs.
double Speed(const SpeedScene& sc, int radius, int step, int order, Interpolation kind,
             double prefilter, int threads) {
  IcgnOptions o;
  o.subset_radius = radius;
  o.shape_order = order;
  const Image ref_image = Prefiltered(sc.ref, prefilter),
              def_image = Prefiltered(sc.def, prefilter);
  const auto rs = MakeInterpolator(ref_image, kind);
  const auto ds = MakeInterpolator(def_image, kind);
  const ReferenceFrame ref(ref_image, *rs);
  const int side = std::min(400, 40 * step), x0 = 256 - side / 2;
  std::vector<std::pair<int, int>> points;
  for (int y = x0; y < x0 + side; y += step) {
    for (int x = x0; x < x0 + side; x += step) points.push_back({x, y});
  }
  std::vector<double> rates;
  for (int rep = 0; rep < 3; ++rep) {
    const auto t0 = std::chrono::steady_clock::now();
#pragma omp parallel num_threads(threads)
    {
      ReferenceSubset subset(ref, o);
#pragma omp for schedule(dynamic, 64)
      for (std::size_t k = 0; k < points.size(); ++k) {
        subset.Reset(points[k].first, points[k].second);
        Warp guess;
        guess.u = 2e-3 * (points[k].first - 256) + 0.3;
        guess.v = -6e-4 * (points[k].second - 256) - 0.2;
        subset.Match(*ds, guess);
      }
    }
    const double dt = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    rates.push_back(static_cast<double>(points.size()) / dt);
  }
  std::nth_element(rates.begin(), rates.begin() + 1, rates.end());
  return rates[1];
}

}  // namespace

int main(int argc, char** argv) {
  bool quick = false;
  double on = 0.8;  // px, the "on" prefilter
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--quick") == 0) quick = true;
    if (std::strcmp(argv[i], "--prefilter") == 0 && i + 1 < argc) on = std::atof(argv[++i]);
  }
  const Frames frames = RenderShifts(384);
  SpeedScene speed;
  {
    SpeckleOptions o;
    o.width = o.height = 512;
    o.noise = kNoise;
    const SpecklePattern p(o);
    speed.ref = p.Render(Translation(0, 0));
    speed.def = p.Render(HomogeneousStrain(2e-3, -6e-4, 0, 256, 256), 1);
  }
  const std::vector<int> radii = quick ? std::vector<int>{10} : std::vector<int>{7, 10, 15, 20};
  std::printf(
      "| radius | order | interpolation | prefilter | max bias (px) | random (px) | theory (px) | "
      "ratio |"
      " exact (px) | ratio | step 1: 1 / 2 threads (points/s) | step 5 | step 10 |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  for (const int radius : radii) {
    for (const int order : {1, 2}) {
      for (const Interpolation kind : {Interpolation::kBilinear, Interpolation::kBicubic,
                                       Interpolation::kBSpline3, Interpolation::kBSpline5}) {
        for (const double prefilter : {0.0, on}) {
          const Accuracy a = Measure(frames, radius, order, kind, prefilter);
          std::printf("| %d | %d | %s | %s | %.5f | %.5f | %.5f | %.2f | %.5f | %.2f |", radius,
                      order, Name(kind),
                      prefilter > 0 ? std::to_string(prefilter).substr(0, 4).c_str() : "off",
                      a.bias, a.random, a.theory, a.random / a.theory, a.exact, a.random / a.exact);
          for (const int step : {1, 5, 10}) {
            const double one = Speed(speed, radius, step, order, kind, prefilter, 1);
            const double two = Speed(speed, radius, step, order, kind, prefilter, 2);
            std::printf(" %.1fk / %.1fk |", one / 1e3, two / 1e3);
          }
          std::printf("\n");
          std::fflush(stdout);
        }
      }
    }
  }
  return 0;
}
