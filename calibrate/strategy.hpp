// The calibration's search, in the unit cube of the parameters.
//
//   staged: (1) a Latin hypercube of `design_points` (2 n + 1 by default) evaluated in parallel;
//           (2) a trust region on response surfaces (calibrate/surrogate.hpp) of the evaluations
//           nearest the best point: their minimum within a box about it is evaluated, the box
//           grows after a gain and halves after none, down to 0.02 of the cube;
//           (3) NLopt BOBYQA from the best point on the true objective (trust radius the box's).
//           It stops once the best J is within its scatter (the seed noise of J there: no
//           evaluation could tell a better point) or, with stop_within_uncertainty, once the best
//           point has every target within its uncertainty (the measurement cannot tell a better
//           one), after 3 (n + 1) local evaluations without a 0.1 % gain, or at the budget;
//   bobyqa: BOBYQA from the centre of the cube (the plain peer);
//   crs2:   NLopt's controlled random search with local mutation over the cube (a global peer).
// A failed evaluation (a blow-up, a crash of the run) is recorded with its reason and given the
// objective of the worst evaluation so far times 10 (1e30 before any), so the search moves on.
// The budget counts evaluations, failed ones included; the time budget stops after the running
// evaluations finish.
//
// Every evaluation gets its index when the strategy asks for it, in a deterministic order, and
// goes to the journal when it finishes; a resumed calibration takes the journal's evaluation for
// the same index and point instead of running it again, so it follows the same path and ends at
// the same best point, with no evaluation repeated or lost.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "calibrate/problem.hpp"
#include "calibrate/surrogate.hpp"
#include "core/progress.hpp"

namespace rocklab::calibrate {

// Runs the evaluations of a batch somewhere (the default: a thread pool here; calibrate/mpi.hpp:
// OpenMPI ranks), calling `done` on this thread for each as it finishes, in any order.
using Dispatch = std::function<void(const std::vector<Evaluation*>& pending,
                                    const std::function<void(Evaluation&)>& done)>;

struct SearchOptions {
  Strategy strategy = Strategy::kStaged;
  int budget = 60;
  double time_budget = 0;  // s; 0: none
  int design_points = 0;   // 0: 2 n + 1
  int threads = 0;         // evaluations at a time; 0: the machine's
  int realisations = 3;
  std::uint64_t seed = 1;
  bool stop_within_uncertainty = true;  // staged: stop once every target is within its uncertainty
  Dispatch dispatch;                    // empty: `threads` threads here
};

// One evaluation: the simulator's realisations at e.values, their means and spreads, and the
// objective; a run that throws makes a failed evaluation with its reason.
void Evaluate(Simulator& simulator, const std::vector<Parameter>& parameters,
              const std::vector<Target>& targets, int realisations, std::uint64_t seed,
              Evaluation& e);

struct SearchResult {
  std::vector<Evaluation> evaluations;     // in index order
  std::size_t best = 0;                    // index of the best successful evaluation
  std::size_t reused = 0;                  // taken from the journal
  std::string stopped_by;                  // budget, time budget, converged, design only
  std::optional<Uncertainty> uncertainty;  // from the response surface about the best point
  std::vector<std::string> notes;          // records of the journal that were torn or unreadable
};

SearchResult Search(const std::vector<Parameter>& parameters, const std::vector<Target>& targets,
                    Simulator& simulator, const SearchOptions& options, const Journal* journal,
                    core::Progress& progress);

}  // namespace rocklab::calibrate
