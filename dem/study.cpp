#include "dem/study.hpp"

#include <ceres/first_order_function.h>
#include <ceres/gradient_problem.h>
#include <ceres/gradient_problem_solver.h>
#include <fmt/format.h>
#include <omp.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <map>
#include <mutex>
#include <numbers>
#include <numeric>
#include <thread>

#include "core/error.hpp"
#include "core/machine.hpp"

namespace rocklab::dem {

namespace {

// The negative log-likelihood of y (strengths over their geometric mean, so that the numbers
// stay near 1 and sum ln y = 0) at p = (ln m, ln eta0), with its gradient: with t = ln y - ln eta0
// and w = exp(m t),
//   -l = -n ln m + n m ln eta0 + sum w,
//   d(-l)/d ln m = -n + m (n ln eta0 + sum t w),   d(-l)/d ln eta0 = n m - m sum w.
class WeibullNll final : public ceres::FirstOrderFunction {
 public:
  explicit WeibullNll(std::vector<double> log_y) : log_y_(std::move(log_y)) {}
  bool Evaluate(const double* p, double* cost, double* gradient) const override {
    const double m = std::exp(p[0]), n = static_cast<double>(log_y_.size());
    double sum_w = 0, sum_tw = 0;
    for (const double ly : log_y_) {
      const double t = ly - p[1], w = std::exp(m * t);
      sum_w += w;
      sum_tw += t * w;
    }
    if (!std::isfinite(sum_w)) return false;
    *cost = -n * p[0] + n * m * p[1] + sum_w;
    if (gradient != nullptr) {
      gradient[0] = -n + m * (n * p[1] + sum_tw);
      gradient[1] = n * m - m * sum_w;
    }
    return true;
  }
  int NumParameters() const override { return 2; }

 private:
  std::vector<double> log_y_;
};

// The chi-square (1 degree of freedom) quantile of `confidence`: z^2 with erf(z / sqrt 2) = c.
double ChiSquare1(double confidence) {
  double lo = 0, hi = 40;
  for (int it = 0; it < 200; ++it) {
    const double mid = 0.5 * (lo + hi);
    (std::erf(mid / std::numbers::sqrt2) < confidence ? lo : hi) = mid;
  }
  const double z = 0.5 * (lo + hi);
  return z * z;
}

}  // namespace

double WeibullProfileLogLikelihood(const std::vector<double>& x, double m) {
  const double n = static_cast<double>(x.size());
  double sum_log = 0, s = 0, lmax = -1e300;
  for (const double v : x) lmax = std::max(lmax, std::log(v));
  for (const double v : x) {
    sum_log += std::log(v);
    s += std::exp(m * (std::log(v) - lmax));  // sum x^m scaled by max^m
  }
  // ln(sum x^m / n) = m lmax + ln(s / n); l_p = n ln m - n ln(sum x^m / n) + (m - 1) sum ln x - n.
  return n * std::log(m) - n * (m * lmax + std::log(s / n)) + (m - 1) * sum_log - n;
}

WeibullFit FitWeibull(const std::vector<double>& x, double confidence) {
  std::vector<double> good;
  for (const double v : x) {
    if (std::isfinite(v) && v > 0) good.push_back(v);
  }
  if (good.size() < 3) {
    throw core::InputError(
        core::Error{core::Location{{}, 0, 0, "weibull fit"},
                    fmt::format("{} positive strengths of {} values", good.size(), x.size()),
                    "at least 3 positive strengths for a Weibull fit"});
  }
  ROCKLAB_CHECK(confidence > 0 && confidence < 1, "confidence must lie in (0, 1)");
  const double n = static_cast<double>(good.size());
  double log_g = 0;
  for (const double v : good) log_g += std::log(v);
  log_g /= n;
  std::vector<double> y;
  for (const double v : good) y.push_back(v / std::exp(log_g));
  double var = 0;
  for (const double v : y) var += std::log(v) * std::log(v);
  var /= n;
  WeibullFit fit;
  fit.samples = good.size();
  fit.confidence = confidence;
  if (var <= 1e-24) {
    // All equal: the law is a step, m is unbounded.
    fit.modulus = fit.modulus_low = fit.modulus_high = std::numeric_limits<double>::infinity();
    fit.scale = good[0];
    return fit;
  }
  // Start from the moment estimate: the standard deviation of ln x is pi / (m sqrt 6).
  double p[2] = {std::log(std::numbers::pi / std::sqrt(6 * var)), 0.0};
  std::vector<double> log_y;
  for (const double v : y) log_y.push_back(std::log(v));
  ceres::GradientProblem problem(new WeibullNll(std::move(log_y)));
  ceres::GradientProblemSolver::Options options;
  options.logging_type = ceres::SILENT;
  options.gradient_tolerance = 1e-12;
  options.function_tolerance = 1e-15;
  options.max_num_iterations = 200;
  ceres::GradientProblemSolver::Summary summary;
  ceres::Solve(options, problem, p, &summary);
  ROCKLAB_CHECK(summary.IsSolutionUsable(),
                "the Weibull likelihood did not converge: " + summary.BriefReport());
  fit.modulus = std::exp(p[0]);
  fit.scale = std::exp(p[1] + log_g);
  // The profile interval: l_p falls by chi2 / 2 from its maximum at m on either side.
  const double drop = 0.5 * ChiSquare1(confidence),
               top = WeibullProfileLogLikelihood(y, fit.modulus);
  const auto bound = [&](double inside, double outside) {
    for (int it = 0; it < 200; ++it) {
      const double mid = std::sqrt(inside * outside);
      (top - WeibullProfileLogLikelihood(y, mid) < drop ? inside : outside) = mid;
    }
    return std::sqrt(inside * outside);
  };
  double lo = fit.modulus, hi = fit.modulus;
  while (top - WeibullProfileLogLikelihood(y, lo) < drop && lo > 1e-6) lo *= 0.5;
  while (top - WeibullProfileLogLikelihood(y, hi) < drop && hi < 1e9) hi *= 2;
  fit.modulus_low = bound(fit.modulus, lo);
  fit.modulus_high = bound(fit.modulus, hi);
  return fit;
}

CrackStart ClassifyCrackStart(const std::optional<Vec3>& origin, double disc_radius) {
  if (!origin) return CrackStart::kNone;
  const double s = std::abs(origin->y) / disc_radius;
  if (s >= 2.0 / 3.0) return CrackStart::kContact;
  if (s <= 1.0 / 3.0) return CrackStart::kCentre;
  return CrackStart::kBetween;
}

CrackPath MainCrack(const std::vector<BreakEvent>& breaks, std::size_t particles, double diameter) {
  CrackPath path;
  if (breaks.empty()) return path;
  // Clusters of broken bonds joined through shared particles.
  std::vector<std::uint32_t> parent(particles);
  std::iota(parent.begin(), parent.end(), 0u);
  const auto find = [&parent](std::uint32_t k) {
    while (parent[k] != k) k = parent[k] = parent[parent[k]];
    return k;
  };
  for (const BreakEvent& e : breaks) {
    const std::uint32_t a = find(e.particle_i), b = find(e.particle_j);
    if (a != b) parent[b] = a;
  }
  std::map<std::uint32_t, std::size_t> size;
  for (const BreakEvent& e : breaks) ++size[find(e.particle_i)];
  const auto largest = std::max_element(
      size.begin(), size.end(), [](const auto& a, const auto& b) { return a.second < b.second; });
  const std::uint32_t root = largest->first;
  path.breaks = largest->second;
  struct Bin {
    double x = 0, y = 0, n = 0;  // sums of the breaks' x and y, and their count
  };
  std::map<long, Bin> bins;  // along y, in order
  const double w = 2 * diameter;
  for (const BreakEvent& e : breaks) {
    if (find(e.particle_i) != root) continue;
    Bin& b = bins[static_cast<long>(std::floor(e.position.y / w))];
    b.x += e.position.x;
    b.y += e.position.y;
    b.n += 1;
  }
  if (bins.size() < 3) return path;
  std::vector<std::pair<double, double>> line;
  for (const auto& [key, b] : bins) line.emplace_back(b.x / b.n, b.y / b.n);
  double length = 0;
  for (std::size_t k = 1; k < line.size(); ++k)
    length += std::hypot(line[k].first - line[k - 1].first, line[k].second - line[k - 1].second);
  const double chord =
      std::hypot(line.back().first - line.front().first, line.back().second - line.front().second);
  if (chord > 0) path.tortuosity = length / chord;
  return path;
}

std::vector<Realisation> RunStudy(const SceneConfig& config, int count, int threads,
                                  core::Progress& progress) {
  ROCKLAB_CHECK(count > 0, "a study needs at least one realisation");
  const int hardware = core::DefaultThreads();
  const int total = threads > 0 ? threads : hardware;
  const int workers = std::min(total, count);
  const int inner = std::max(1, total / workers);
  std::vector<Realisation> runs(static_cast<std::size_t>(count));
  std::atomic<int> next{0};
  progress.Start("dem study", static_cast<std::uint64_t>(count));
  const auto work = [&]() {
    omp_set_num_threads(inner);
    for (int k = next++; k < count; k = next++) {
      Realisation& r = runs[static_cast<std::size_t>(k)];
      SceneConfig c = config;
      c.output.vtk_every = 0;
      c.specimen.seed = config.specimen.seed + static_cast<std::uint64_t>(k);
      r.seed = c.specimen.seed;
      const auto t0 = std::chrono::steady_clock::now();
      try {
        core::NullProgress quiet;
        const SceneObserver keep = [&r](const Engine& e, Observed) {
          r.positions = e.particles().position;
          r.radii = e.particles().radius;
          r.damage = BondDamage(e);
        };
        r.result = RunScene(c, quiet, keep);
        r.ok = true;
      } catch (const std::exception& e) {
        r.failure = e.what();
      }
      r.wall_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      if (r.ok) {
        const bool disc = c.Disc();
        r.start = disc ? ClassifyCrackStart(r.result.crack_origin, 0.5 * c.specimen.diameter)
                       : CrackStart::kNone;
        double mean_d = 0;
        for (const double rad : r.radii) mean_d += 2 * rad;
        mean_d /= static_cast<double>(std::max<std::size_t>(1, r.radii.size()));
        r.crack = MainCrack(r.result.breaks, r.result.particles, mean_d);
        for (const BreakEvent& e : r.result.breaks)
          (e.grain_i != e.grain_j ? r.broken_cement : r.broken_grain)++;
      }
      progress.Advance();
    }
  };
  std::vector<std::thread> pool;
  for (int w = 1; w < workers; ++w) pool.emplace_back(work);
  work();
  for (std::thread& t : pool) t.join();
  progress.Finish();
  return runs;
}

}  // namespace rocklab::dem
