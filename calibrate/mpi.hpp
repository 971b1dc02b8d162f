// Calibrations over OpenMPI ranks: `mpirun -n N rocklab calibrate CONFIG --out DIR`. Rank 0 drives
// the search (and alone writes the folder); ranks 1..N-1 each run whole evaluations on their
// own simulator: rank 0 sends an evaluation (its index and parameter values, as JSON) to a free
// rank, which sends it back with its readings. An evaluation depends only on its values and the
// seeds, so the history is the thread pool's, evaluation for evaluation (its wall times aside).
// Built with ROCKLAB_WITH_MPI (cmake/Dependencies.cmake).
#pragma once

#include "calibrate/problem.hpp"
#include "calibrate/strategy.hpp"

namespace rocklab::calibrate {

class MpiSession {
 public:
  // Whether this process was started by mpirun (OpenMPI's or another's launcher variables).
  static bool Launched();
  MpiSession();
  ~MpiSession();
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;
  int rank() const { return rank_; }
  int size() const { return size_; }
  // Rank 0: a dispatch to ranks 1..size-1 (size must be >= 2).
  Dispatch Driver() const;
  // Rank 0, at the end (also on an error): tells the other ranks to stop.
  void StopWorkers() const;
  // Ranks > 0: serves evaluations until rank 0 says stop.
  void Serve(Simulator& simulator, const std::vector<Parameter>& parameters,
             const std::vector<Target>& targets, int realisations, std::uint64_t seed) const;

 private:
  int rank_ = 0, size_ = 1;
};

}  // namespace rocklab::calibrate
