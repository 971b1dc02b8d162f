#include "calibrate/strategy.hpp"

#include <fmt/format.h>
#include <omp.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>
#include <map>
#include <mutex>
#include <nlopt.hpp>
#include <thread>

#include "calibrate/surrogate.hpp"
#include "core/error.hpp"
#include "core/machine.hpp"

namespace rocklab::calibrate {

namespace {

class Runner {
 public:
  Runner(const std::vector<Parameter>& parameters, const std::vector<Target>& targets,
         Simulator& simulator, const SearchOptions& o, const Journal* journal,
         core::Progress& progress)
      : parameters_(parameters),
        targets_(targets),
        simulator_(simulator),
        o_(o),
        journal_(journal),
        progress_(progress),
        start_(std::chrono::steady_clock::now()) {
    if (journal_ != nullptr) {
      for (Evaluation& e : journal_->Load(&notes_)) done_[e.index] = std::move(e);
    }
    const int hardware = core::DefaultThreads();
    threads_ = o.threads > 0 ? o.threads : hardware;
  }

  bool Exhausted() const {
    if (static_cast<int>(evaluations_.size()) >= o_.budget) return true;
    return o_.time_budget > 0 && Elapsed() >= o_.time_budget;
  }
  std::string WhyExhausted() const {
    return static_cast<int>(evaluations_.size()) >= o_.budget ? "budget" : "time budget";
  }

  // Evaluates the points (unit cube) at once, as many in parallel as there are threads; returns
  // their objectives. Stops short (fewer results) when the budget runs out.
  std::vector<double> Batch(const std::vector<std::vector<double>>& points, Stage stage) {
    std::vector<Evaluation> batch;
    for (const auto& u : points) {
      if (static_cast<int>(evaluations_.size() + batch.size()) >= o_.budget) break;
      Evaluation e;
      e.index = evaluations_.size() + batch.size();
      e.stage = stage;
      e.unit = u;
      for (std::size_t k = 0; k < parameters_.size(); ++k)
        e.values.push_back(parameters_[k].FromUnit(u[k]));
      batch.push_back(std::move(e));
    }
    std::vector<std::size_t> pending;
    for (std::size_t k = 0; k < batch.size(); ++k) {
      const auto it = done_.find(batch[k].index);
      if (it != done_.end() && it->second.unit == batch[k].unit) {
        batch[k] = it->second;
        ++reused_;
        progress_.Advance();
      } else {
        pending.push_back(k);
      }
    }
    std::mutex journal_mutex;
    const auto done = [&](Evaluation& e) {
      if (journal_ != nullptr) {
        const std::lock_guard<std::mutex> lock(journal_mutex);
        journal_->Append(e);
      }
      progress_.Advance();
    };
    if (o_.dispatch) {
      std::vector<Evaluation*> remote;
      for (const std::size_t k : pending) remote.push_back(&batch[k]);
      if (!remote.empty()) o_.dispatch(remote, done);
    } else {
      const int workers = std::max(1, std::min<int>(threads_, static_cast<int>(pending.size())));
      const int inner = std::max(1, threads_ / workers);
      std::atomic<std::size_t> next{0};
      const auto work = [&]() {
        omp_set_num_threads(inner);
        for (std::size_t q = next++; q < pending.size(); q = next++) {
          Evaluation& e = batch[pending[q]];
          Evaluate(simulator_, parameters_, targets_, o_.realisations, o_.seed, e);
          done(e);
        }
      };
      std::vector<std::thread> pool;
      for (int w = 1; w < workers; ++w) pool.emplace_back(work);
      work();
      for (std::thread& t : pool) t.join();
    }
    std::vector<double> out;
    for (Evaluation& e : batch) {
      out.push_back(e.ok ? e.objective : Penalty());
      evaluations_.push_back(std::move(e));
    }
    return out;
  }

  std::size_t Best() const {
    std::size_t best = evaluations_.size();
    for (std::size_t k = 0; k < evaluations_.size(); ++k) {
      if (evaluations_[k].ok &&
          (best == evaluations_.size() || evaluations_[k].objective < evaluations_[best].objective))
        best = k;
    }
    return best;
  }
  // Why the search may stop at the best point: its objective within its scatter, or (with
  // stop_within_uncertainty) every target within its uncertainty; empty when neither holds.
  std::string Converged() const {
    const std::size_t b = Best();
    if (b == evaluations_.size()) return {};
    const Evaluation& e = evaluations_[b];
    if (e.objective <= e.scatter) return "converged (the objective is within its scatter)";
    bool within = o_.stop_within_uncertainty;
    for (std::size_t t = 0; t < targets_.size() && within; ++t) {
      within = std::abs(e.mean[t] - targets_[t].value) <= targets_[t].uncertainty;
    }
    return within ? "converged (every target within its uncertainty)" : std::string();
  }
  std::vector<Evaluation>& evaluations() { return evaluations_; }
  std::size_t reused() const { return reused_; }
  const std::vector<std::string>& notes() const { return notes_; }

 private:
  double Elapsed() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }

  double Penalty() const {
    double worst = 0;
    bool any = false;
    for (const Evaluation& e : evaluations_) {
      if (e.ok) worst = std::max(worst, e.objective), any = true;
    }
    return any ? 10 * std::max(worst, 1.0) : 1e30;
  }

  const std::vector<Parameter>& parameters_;
  const std::vector<Target>& targets_;
  Simulator& simulator_;
  const SearchOptions& o_;
  const Journal* journal_;
  core::Progress& progress_;
  std::chrono::steady_clock::time_point start_;
  std::map<std::size_t, Evaluation> done_;
  std::vector<Evaluation> evaluations_;
  std::size_t reused_ = 0;
  std::vector<std::string> notes_;  // what the journal's reading had to say
  int threads_ = 1;
};

}  // namespace

void Evaluate(Simulator& simulator, const std::vector<Parameter>& parameters,
              const std::vector<Target>& targets, int realisations, std::uint64_t seed,
              Evaluation& e) {
  const auto t0 = std::chrono::steady_clock::now();
  e.mean.clear();
  e.spread.clear();
  e.failure.clear();
  try {
    const Overrides values = SceneValues(parameters, e.values);
    const std::vector<std::vector<double>> runs = simulator.Run(values, realisations, seed);
    for (std::size_t t = 0; t < targets.size(); ++t) {
      double sum = 0, sq = 0;
      int n = 0;
      for (const double v : runs[t]) {
        if (!std::isfinite(v)) continue;
        sum += v;
        sq += v * v;
        ++n;
      }
      if (n == 0)
        throw core::RuntimeFailure(fmt::format("no realisation gave {}", targets[t].name));
      const double mean = sum / n;
      e.mean.push_back(mean);
      e.spread.push_back(n > 1 ? std::sqrt(std::max(0.0, (sq - n * mean * mean) / (n - 1))) : 0.0);
    }
    Score(targets, realisations, e);
    e.ok = true;
  } catch (const std::exception& ex) {
    e.ok = false;
    e.failure = ex.what();
    e.mean.assign(targets.size(), std::numeric_limits<double>::quiet_NaN());
    e.spread = e.mean;
    e.objective = e.scatter = std::numeric_limits<double>::quiet_NaN();
  }
  e.wall_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

namespace {

// NLopt on the true objective, one evaluation at a time, from `x0`; returns why it stopped. With
// `noise_stop`, it stops once the best objective is within its own scatter (what seed noise
// leaves in J there: no evaluation could tell a better point from it), or once `patience`
// evaluations in a row have not improved it by 0.1 %.
std::string Local(Runner& runner, nlopt::algorithm algorithm, std::vector<double> x0, double step,
                  Stage stage, bool noise_stop, int patience) {
  const unsigned n = static_cast<unsigned>(x0.size());
  nlopt::opt opt(algorithm, n);
  opt.set_lower_bounds(std::vector<double>(n, 0.0));
  opt.set_upper_bounds(std::vector<double>(n, 1.0));
  opt.set_initial_step(std::vector<double>(n, step));
  opt.set_xtol_abs(std::vector<double>(n, 1e-5));
  struct Context {
    Runner* runner;
    Stage stage;
    bool noise_stop;
    int patience;
    int stale = 0;
    std::string why;
  } c{&runner, stage, noise_stop, patience, 0, {}};
  opt.set_min_objective(
      [](const std::vector<double>& x, std::vector<double>&, void* data) {
        auto* ctx = static_cast<Context*>(data);
        if (ctx->runner->Exhausted()) {
          ctx->why = ctx->runner->WhyExhausted();
          throw nlopt::forced_stop();
        }
        const std::size_t before = ctx->runner->Best();
        const bool had = before < ctx->runner->evaluations().size();
        const double best = had ? ctx->runner->evaluations()[before].objective
                                : std::numeric_limits<double>::infinity();
        const double f = ctx->runner->Batch({x}, ctx->stage).at(0);
        ctx->stale = f < best - 1e-3 * std::abs(best) ? 0 : ctx->stale + 1;
        if (ctx->noise_stop) {
          ctx->why = ctx->runner->Converged();
          if (!ctx->why.empty()) throw nlopt::forced_stop();
          if (ctx->stale >= ctx->patience) {
            ctx->why = "converged (no gain in the last evaluations)";
            throw nlopt::forced_stop();
          }
        }
        return f;
      },
      &c);
  double f = 0;
  try {
    opt.optimize(x0, f);
  } catch (const nlopt::forced_stop&) {
  } catch (const std::runtime_error&) {
    // NLopt's own failure (a roundoff-limited stop): the evaluations so far stand.
  }
  return c.why.empty() ? "converged (NLopt's tolerances)" : c.why;
}

// Stage 2 of the staged search, a trust region on response surfaces: the surfaces of the
// evaluations nearest the best point, minimised within a box of half-width `radius` about it; the
// minimum is evaluated, and the box grows by half after a gain and halves after none, until it is
// smaller than 0.02 of the cube or the best J is within its scatter (then `converged` says so).
// Returns the radius reached.
double TrustRegion(Runner& runner, const std::vector<Target>& targets, int realisations, int n,
                   std::string& converged) {
  const std::size_t fit_points = 2 * static_cast<std::size_t>(Quadratic::Terms(n, true));
  double radius = 0.25;
  while (!runner.Exhausted() && radius >= 0.02) {
    const Evaluation& best = runner.evaluations()[runner.Best()];
    converged = runner.Converged();
    if (!converged.empty()) break;
    std::vector<double> lo(static_cast<std::size_t>(n)), hi(static_cast<std::size_t>(n));
    for (std::size_t k = 0; k < lo.size(); ++k) {
      lo[k] = std::max(0.0, best.unit[k] - radius);
      hi[k] = std::min(1.0, best.unit[k] + radius);
    }
    const Surrogate s =
        FitSurrogate(Nearest(runner.evaluations(), best.unit, fit_points), targets, realisations);
    const std::vector<double> x = MinimiseSurrogate(s, targets, best.unit, lo, hi);
    bool repeat = false;
    for (const Evaluation& e : runner.evaluations()) {
      double d2 = 0;
      for (std::size_t k = 0; k < x.size(); ++k) d2 += (x[k] - e.unit[k]) * (x[k] - e.unit[k]);
      repeat = repeat || d2 < 1e-8;
    }
    if (repeat) {
      radius *= 0.5;
      continue;
    }
    const double before = best.objective;
    const double f = runner.Batch({x}, Stage::kSurrogate).at(0);
    radius = f < before - 1e-3 * before ? std::min(0.5, 1.5 * radius) : 0.5 * radius;
  }
  return radius;
}

// The staged search: a Latin-hypercube design, the trust region on its response surfaces, then
// BOBYQA on the true objective from the best point, with a trust radius that the surrogate's work
// has already narrowed. Returns why it stopped.
std::string Staged(Runner& runner, const std::vector<Target>& targets, const SearchOptions& o,
                   int n) {
  const int points = o.design_points > 0 ? o.design_points : 2 * n + 1;
  runner.Batch(LatinHypercube(points, n, core::Rng(o.seed).Stream("calibration design")),
               Stage::kDesign);
  if (runner.Exhausted() || runner.Best() == runner.evaluations().size())
    return runner.Exhausted() ? runner.WhyExhausted() : "every design point failed";
  std::string converged;
  const double radius = TrustRegion(runner, targets, o.realisations, n, converged);
  if (!converged.empty()) return converged;
  if (runner.Exhausted()) return runner.WhyExhausted();
  return Local(runner, nlopt::LN_BOBYQA, runner.evaluations()[runner.Best()].unit,
               std::max(radius, 0.02), Stage::kLocal, true, 3 * (n + 1));
}

}  // namespace

SearchResult Search(const std::vector<Parameter>& parameters, const std::vector<Target>& targets,
                    Simulator& simulator, const SearchOptions& o, const Journal* journal,
                    core::Progress& progress) {
  ROCKLAB_CHECK(!parameters.empty() && !targets.empty(),
                "a calibration needs parameters and targets");
  const int n = static_cast<int>(parameters.size());
  progress.Start("calibrate", static_cast<std::uint64_t>(o.budget));
  Runner runner(parameters, targets, simulator, o, journal, progress);
  SearchResult result;
  const std::vector<double> centre(static_cast<std::size_t>(n), 0.5);
  switch (o.strategy) {
    case Strategy::kStaged:
      result.stopped_by = Staged(runner, targets, o, n);
      break;
    case Strategy::kBobyqa:
      result.stopped_by = Local(runner, nlopt::LN_BOBYQA, centre, 0.25, Stage::kLocal, false, 0);
      break;
    case Strategy::kCrs2:
      result.stopped_by = Local(runner, nlopt::GN_CRS2_LM, centre, 0.25, Stage::kGlobal, false, 0);
      break;
  }
  progress.Finish();
  result.best = runner.Best();
  result.evaluations = std::move(runner.evaluations());
  result.reused = runner.reused();
  result.notes = runner.notes();
  if (result.best == result.evaluations.size()) {
    throw core::RuntimeFailure(fmt::format(
        "no evaluation of the calibration succeeded ({} tried){}", result.evaluations.size(),
        result.evaluations.empty() ? "" : ": " + result.evaluations[0].failure));
  }
  // Confidence intervals and sensitivities from a response surface of every evaluation, fitted
  // about the best point (the evaluations nearest it, enough for the full quadratic if there are).
  const std::vector<double>& b = result.evaluations[result.best].unit;
  const std::vector<Evaluation> near =
      Nearest(result.evaluations, b, 2 * static_cast<std::size_t>(Quadratic::Terms(n, true)));
  if (near.size() >= 3)
    result.uncertainty =
        UncertaintyAt(FitSurrogate(near, targets, o.realisations), targets, parameters, b);
  return result;
}

}  // namespace rocklab::calibrate
