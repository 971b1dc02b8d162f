#include "calibrate/strategy.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <limits>
#include <nlopt.hpp>
#include <optional>

#include "calibrate/runner.hpp"
#include "calibrate/surrogate.hpp"
#include "core/error.hpp"

namespace rocklab::calibrate {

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

// What a local search minimises at x in its own coordinates (each call one evaluation or more).
using LocalObjective = std::function<double(const std::vector<double>&)>;

// NLopt on `objective`, from `x0`; returns why it stopped. With `noise_stop`, it stops once the
// best point is converged (Runner::Converged: its objective within its own scatter, what seed
// noise leaves in J there, or every target within its uncertainty), or once `patience`
// evaluations in a row have not improved on the best objective by 0.1 %.
std::string Local(Runner& runner, nlopt::algorithm algorithm, std::vector<double> x0, double step,
                  const LocalObjective& objective, bool noise_stop, int patience) {
  const unsigned n = static_cast<unsigned>(x0.size());
  nlopt::opt opt(algorithm, n);
  opt.set_lower_bounds(std::vector<double>(n, 0.0));
  opt.set_upper_bounds(std::vector<double>(n, 1.0));
  opt.set_initial_step(std::vector<double>(n, step));
  opt.set_xtol_abs(std::vector<double>(n, 1e-5));
  const std::size_t first = runner.Best();
  struct Context {
    Runner* runner;
    const LocalObjective* objective;
    bool noise_stop;
    int patience;
    double best;
    int stale = 0;
    std::string why;
  } c{&runner,
      &objective,
      noise_stop,
      patience,
      first < runner.evaluations().size() ? runner.evaluations()[first].objective
                                          : std::numeric_limits<double>::infinity(),
      0,
      {}};
  opt.set_min_objective(
      [](const std::vector<double>& x, std::vector<double>&, void* data) {
        auto* ctx = static_cast<Context*>(data);
        if (ctx->runner->Exhausted()) {
          ctx->why = ctx->runner->WhyExhausted();
          throw nlopt::forced_stop();
        }
        const double f = (*ctx->objective)(x);
        ctx->stale = f < ctx->best - 1e-3 * std::abs(ctx->best) ? 0 : ctx->stale + 1;
        ctx->best = std::min(ctx->best, f);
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

// The true objective of each point, one evaluation a call.
LocalObjective Plain(Runner& runner, Stage stage) {
  return [&runner, stage](const std::vector<double>& x) { return runner.Batch({x}, stage).at(0); };
}

// The closed-form move along the proportional parameters (Parameter::scales) of an evaluated
// point whose readings are r_t: each such parameter's factor f minimises its targets' share of J,
// sum_t w_t ((f r_t - v_t) / u_t)^2, so f = sum_t w_t r_t v_t / u_t^2 / sum_t w_t r_t^2 / u_t^2,
// held within the parameter's bounds; the move predicts f r_t for those targets and the same
// readings for the others.
struct Move {
  std::vector<double> unit;
  double predicted = 0;          // J of the predicted readings
  std::vector<double> readings;  // per target
};

std::optional<Move> ScaledMove(const Evaluation& e, const std::vector<Parameter>& parameters,
                               const std::vector<Target>& targets) {
  std::vector<double> predicted = e.mean;
  Move m{e.unit, 0, {}};
  bool any = false;
  for (std::size_t k = 0; k < parameters.size(); ++k) {
    const Parameter& p = parameters[k];
    double rv = 0, rr = 0;
    std::vector<std::size_t> scaled;
    for (std::size_t t = 0; t < targets.size(); ++t) {
      if (std::find(p.scales.begin(), p.scales.end(), targets[t].name) == p.scales.end()) continue;
      const double u2 = targets[t].uncertainty * targets[t].uncertainty;
      rv += targets[t].weight * e.mean[t] * targets[t].value / u2;
      rr += targets[t].weight * e.mean[t] * e.mean[t] / u2;
      scaled.push_back(t);
    }
    if (scaled.empty() || !(rr > 0) || !(rv > 0)) continue;
    const double value = std::clamp(e.values[k] * rv / rr, p.min, p.max);
    m.unit[k] = p.ToUnit(value);
    for (const std::size_t t : scaled) predicted[t] *= value / e.values[k];
    any = true;
  }
  if (!any) return std::nullopt;
  for (std::size_t t = 0; t < targets.size(); ++t) {
    const double r = (predicted[t] - targets[t].value) / targets[t].uncertainty;
    m.predicted += targets[t].weight * r * r;
  }
  m.readings = std::move(predicted);
  return m;
}

// The coordinates no target is proportional to (the ratios), in order.
std::vector<std::size_t> FreeCoordinates(const std::vector<Parameter>& parameters) {
  std::vector<std::size_t> free;
  for (std::size_t k = 0; k < parameters.size(); ++k) {
    if (parameters[k].scales.empty()) free.push_back(k);
  }
  return free;
}

// The successful evaluations as points of the reduced problem: at their free coordinates, with
// the readings and the J their moves predict (their own where no move applies); `full` receives
// each one's moved point in the whole cube. Of the evaluations at the same free coordinates (a
// point and its moves) only the one nearest the targets counts: its move is the shortest, and
// the DEM is proportional only over short moves (its contacts' geometry changes with the strain
// at the peak, which a move of the strength over the stiffness changes).
std::vector<Evaluation> Reduced(const std::vector<Evaluation>& all,
                                const std::vector<Parameter>& parameters,
                                const std::vector<Target>& targets,
                                const std::vector<std::size_t>& free,
                                std::vector<std::vector<double>>& full) {
  std::vector<std::vector<double>> at(all.size());
  for (std::size_t k = 0; k < all.size(); ++k) {
    for (const std::size_t i : free) at[k].push_back(all[k].unit[i]);
  }
  std::vector<Evaluation> out;
  full.clear();
  for (std::size_t k = 0; k < all.size(); ++k) {
    const Evaluation& e = all[k];
    bool nearer = !e.ok;
    for (std::size_t q = 0; q < all.size() && !nearer; ++q)
      nearer = all[q].ok && all[q].objective < e.objective && at[q] == at[k];
    if (nearer) continue;
    Evaluation r = e;
    r.unit = at[k];
    const std::optional<Move> m = ScaledMove(e, parameters, targets);
    if (m) {
      r.mean = m->readings;
      r.objective = m->predicted;
    }
    full.push_back(m ? m->unit : e.unit);
    out.push_back(std::move(r));
  }
  return out;
}

// Evaluates the moves of the evaluations not moved before that predict a tenth less than the best
// J, the best predictions first, as many at once as evaluations run in parallel; false when no
// move is worth an evaluation. `moved` marks the evaluations whose move was considered.
bool Rescale(Runner& runner, const std::vector<Parameter>& parameters,
             const std::vector<Target>& targets, std::vector<bool>& moved) {
  const std::vector<Evaluation>& all = runner.evaluations();
  const double best = all[runner.Best()].objective;
  moved.resize(all.size(), false);
  std::vector<Move> moves;
  for (std::size_t k = 0; k < all.size(); ++k) {
    if (moved[k] || !all[k].ok) continue;
    moved[k] = true;
    std::optional<Move> m = ScaledMove(all[k], parameters, targets);
    if (m && m->predicted < 0.9 * best) moves.push_back(std::move(*m));
  }
  std::sort(moves.begin(), moves.end(),
            [](const Move& a, const Move& b) { return a.predicted < b.predicted; });
  std::vector<std::vector<double>> points;
  for (const Move& m : moves) {
    const bool seen =
        std::any_of(all.begin(), all.end(), [&m](const Evaluation& e) { return e.unit == m.unit; });
    if (!seen && static_cast<int>(points.size()) < runner.threads()) points.push_back(m.unit);
  }
  if (points.empty()) return false;
  runner.Batch(points, Stage::kScaled);
  return true;
}

// One step's proposal of a trust region: the surrogate of the successful `points` nearest
// `centre` (twice the full quadratic's terms at most) minimised within the box of half-width
// `radius` about it; nullopt when that minimum is one of the points already.
std::optional<std::vector<double>> Propose(const std::vector<Evaluation>& points,
                                           const std::vector<double>& centre, double radius,
                                           const std::vector<Target>& targets, int realisations) {
  const std::size_t fit_points =
      2 * static_cast<std::size_t>(Quadratic::Terms(static_cast<int>(centre.size()), true));
  std::vector<double> lo(centre.size()), hi(centre.size());
  for (std::size_t k = 0; k < centre.size(); ++k) {
    lo[k] = std::max(0.0, centre[k] - radius);
    hi[k] = std::min(1.0, centre[k] + radius);
  }
  const Surrogate s = FitSurrogate(Nearest(points, centre, fit_points), targets, realisations);
  std::vector<double> x = MinimiseSurrogate(s, targets, centre, lo, hi);
  const bool repeat = std::any_of(points.begin(), points.end(), [&x](const Evaluation& e) {
    double d2 = 0;
    for (std::size_t k = 0; k < x.size(); ++k) d2 += (x[k] - e.unit[k]) * (x[k] - e.unit[k]);
    return d2 < 1e-8;
  });
  if (repeat) return std::nullopt;
  return x;
}

// The trust region's next half-width: grown by half (to 0.5 at most) after a gain of 0.1 % in J,
// halved after none.
double NextRadius(double radius, double before, double after) {
  return after < before - 1e-3 * before ? std::min(0.5, 1.5 * radius) : 0.5 * radius;
}

// Stage 2 of the staged search, a trust region on response surfaces: the surfaces of the
// evaluations nearest the best point, minimised within a box of half-width `radius` about it; the
// minimum is evaluated, and the box grows by half after a gain and halves after none, until it is
// smaller than 0.02 of the cube or the best J is within its scatter (then `converged` says so).
// Before each step, the moves along the proportional parameters that promise a gain are
// evaluated (`rescale`). Returns the radius reached.
double TrustRegion(Runner& runner, const std::vector<Target>& targets, int realisations,
                   const std::function<bool()>& rescale, std::string& converged) {
  double radius = 0.25;
  while (!runner.Exhausted() && radius >= 0.02) {
    converged = runner.Converged();
    if (!converged.empty()) break;
    if (rescale()) continue;
    const Evaluation& best = runner.evaluations()[runner.Best()];
    const double before = best.objective;
    const std::optional<std::vector<double>> x =
        Propose(runner.evaluations(), best.unit, radius, targets, realisations);
    if (!x) {
      radius *= 0.5;
      continue;
    }
    radius = NextRadius(radius, before, runner.Batch({*x}, Stage::kSurrogate).at(0));
  }
  return radius;
}

// Stage 2 with proportional parameters: the trust region above in the free coordinates alone, on
// what every evaluation's move predicts (Reduced), so that each evaluation, wherever its
// proportional parameters lay, is a point of the reduced problem and the design is one in the
// ratios, an evaluation a point. The box is about the point whose move predicts the least J and
// starts at half the cube (the reduced problem is small and the design spans it). Its surrogate's
// minimum is evaluated with the proportional coordinates of that point's move, and the minimum's
// own move follows through `rescale` when it promises a gain; the box grows by half after a
// predicted gain and halves after none.
double ReducedTrustRegion(Runner& runner, const std::vector<Parameter>& parameters,
                          const std::vector<Target>& targets, int realisations,
                          const std::function<bool()>& rescale, std::string& converged) {
  const std::vector<std::size_t> free = FreeCoordinates(parameters);
  double radius = 0.5;
  while (!runner.Exhausted() && radius >= 0.02) {
    converged = runner.Converged();
    if (!converged.empty()) break;
    if (rescale()) continue;
    std::vector<std::vector<double>> full;
    const std::vector<Evaluation> reduced =
        Reduced(runner.evaluations(), parameters, targets, free, full);
    std::size_t b = 0;
    for (std::size_t k = 1; k < reduced.size(); ++k) {
      if (reduced[k].objective < reduced[b].objective) b = k;
    }
    const std::optional<std::vector<double>> y =
        Propose(reduced, reduced[b].unit, radius, targets, realisations);
    if (!y) {
      radius *= 0.5;
      continue;
    }
    std::vector<double> u = full[b];
    for (std::size_t i = 0; i < free.size(); ++i) u[free[i]] = (*y)[i];
    const double before = reduced[b].objective;
    runner.Batch({u}, Stage::kSurrogate);
    const Evaluation& e = runner.evaluations().back();
    const std::optional<Move> m = e.ok ? ScaledMove(e, parameters, targets) : std::nullopt;
    radius = NextRadius(radius, before, m ? m->predicted : (e.ok ? e.objective : before));
  }
  return radius;
}

// Stage 3 of the staged search: BOBYQA from the best point with a trust radius `step`. With
// proportional parameters, over the other coordinates alone (the proportional ones held at the
// best point's) and on the objective their moves predict, ScaledMove's J, which is what the
// point would give with each proportional parameter at its factor: a move that predicts a tenth
// less than the best J is evaluated as well, so the search stops when one meets the targets. The
// reduced search starts with a step of at least a quarter of the cube: the radius the trust region
// narrowed was set by the scales, which the moves have taken out.
std::string Polish(Runner& runner, const std::vector<Parameter>& parameters,
                   const std::vector<Target>& targets, double step) {
  const std::vector<double> anchor = runner.evaluations()[runner.Best()].unit;
  const std::vector<std::size_t> free = FreeCoordinates(parameters);
  const int patience = 3 * (static_cast<int>(free.size()) + 1);
  if (free.size() == parameters.size())
    return Local(runner, nlopt::LN_BOBYQA, anchor, step, Plain(runner, Stage::kLocal), true,
                 patience);
  if (free.empty()) return "converged (every parameter proportional: the moves are the search)";
  const LocalObjective predicted = [&](const std::vector<double>& y) {
    std::vector<double> u = anchor;
    for (std::size_t i = 0; i < free.size(); ++i) u[free[i]] = y[i];
    const double f = runner.Batch({u}, Stage::kLocal).at(0);
    const Evaluation& e = runner.evaluations().back();
    const std::optional<Move> m = e.ok ? ScaledMove(e, parameters, targets) : std::nullopt;
    if (!m) return f;
    const double best = runner.evaluations()[runner.Best()].objective;
    if (m->predicted < 0.9 * best && !runner.Exhausted()) runner.Batch({m->unit}, Stage::kScaled);
    return m->predicted;
  };
  std::vector<double> y0;
  for (const std::size_t k : free) y0.push_back(anchor[k]);
  return Local(runner, nlopt::LN_BOBYQA, y0, std::max(step, 0.25), predicted, true, patience);
}

// The staged search: a Latin-hypercube design, the trust region on its response surfaces, then
// BOBYQA on the true objective from the best point, with a trust radius that the surrogate's work
// has already narrowed; the moves along proportional parameters before each surrogate step and
// after BOBYQA. Returns why it stopped.
std::string Staged(Runner& runner, const std::vector<Parameter>& parameters,
                   const std::vector<Target>& targets, const SearchOptions& o, int n) {
  const int points = o.design_points > 0 ? o.design_points : 2 * n + 1;
  runner.Batch(LatinHypercube(points, n, core::Rng(o.seed).Stream("calibration design")),
               Stage::kDesign);
  if (runner.Exhausted() || runner.Best() == runner.evaluations().size())
    return runner.Exhausted() ? runner.WhyExhausted() : "every design point failed";
  std::vector<bool> moved;
  const auto rescale = [&]() {
    return !runner.Exhausted() && Rescale(runner, parameters, targets, moved);
  };
  std::string converged;
  const std::size_t free = FreeCoordinates(parameters).size();
  const double radius =
      free > 0 && free < parameters.size()
          ? ReducedTrustRegion(runner, parameters, targets, o.realisations, rescale, converged)
          : TrustRegion(runner, targets, o.realisations, rescale, converged);
  if (!converged.empty()) return converged;
  if (runner.Exhausted()) return runner.WhyExhausted();
  const std::string why = Polish(runner, parameters, targets, std::max(radius, 0.02));
  while (runner.Converged().empty() && rescale()) {
  }
  const std::string after = runner.Converged();
  return after.empty() ? (runner.Exhausted() ? runner.WhyExhausted() : why) : after;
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
      result.stopped_by = Staged(runner, parameters, targets, o, n);
      break;
    case Strategy::kBobyqa:
      result.stopped_by =
          Local(runner, nlopt::LN_BOBYQA, centre, 0.25, Plain(runner, Stage::kLocal), false, 0);
      break;
    case Strategy::kCrs2:
      result.stopped_by =
          Local(runner, nlopt::GN_CRS2_LM, centre, 0.25, Plain(runner, Stage::kGlobal), false, 0);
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
