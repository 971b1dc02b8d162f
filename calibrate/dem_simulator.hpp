// The DEM behind the calibration's Simulator interface: each target's scene file with the
// parameters set (calibrate/overrides.hpp) is read by the scene's own schema and run by
// dem::RunScene for the realisations' seeds; a scene shared by several targets runs once per seed.
// A virtual Split-Hopkinson scene (kind = "shpb") is read as a lab test is: its peak and
// crack-damage stresses come from its gauges' record reduced by shpb/reduce.hpp.
//
// A run executes in this process, or (DemRunOptions::worker) in a worker process, so that a
// crash of the DEM (a signal, the out-of-memory killer) or a run that hangs fails that
// evaluation alone. Workers live as long as the simulator (a rocklab process takes 0.25 s to
// start, as long as a small DEM run) and serve one run at a time over a socket: a request line
// (the calibrated scene text, the seed, the threads, the time limit), a reply line (the readings
// or the run's error). A worker that dies or hangs is reaped (killed past the time limit), its
// run fails saying why, and the next run starts a new one. Doubles cross as JSON with 17
// digits, so both ways give the same history.
#pragma once

#include <filesystem>
#include <functional>
#include <iosfwd>
#include <memory>
#include <string>
#include <vector>

#include "calibrate/problem.hpp"

namespace rocklab::calibrate {

struct DemRunOptions {
  // s a run may take (0: none): past it the run fails with a RuntimeFailure saying so (checked
  // at every history row of the scene; a child that does not stop by itself is killed).
  double time_limit = 0;
  // Empty: runs in this process. Otherwise the command of a worker process, which reads
  // requests on stdin and replies on stdout (rocklab: {"/proc/self/exe", "calibrate-worker"}).
  std::vector<std::string> worker;
  // The scenes may run past the DEM's step and CPU-time limits (dem/plan.hpp; --allow-long).
  bool allow_long = false;
};

class WorkerPool;

class DemSimulator final : public Simulator {
 public:
  // Reads every target's scene once with the parameters at their bounds' middle, so that a
  // parameter key the scene does not know is an InputError before anything runs.
  DemSimulator(std::vector<Target> targets, const std::vector<Parameter>& parameters,
               DemRunOptions options = {});
  ~DemSimulator() override;  // ends the workers (they exit at the end of their input)
  // A failed run (the DEM's own diagnostic, the time limit, a child's death by a signal or an
  // exit without readings) throws a RuntimeFailure that says which and why.
  std::vector<std::vector<double>> Run(const Overrides& values, int realisations,
                                       std::uint64_t seed) override;
  // The planned CPU time of one realisation of every scene at the middle point (dem/plan.hpp).
  double PlannedCpuSeconds() const { return planned_cpu_; }

 private:
  double planned_cpu_ = 0;
  std::vector<Target> targets_;
  DemRunOptions options_;
  std::unique_ptr<WorkerPool> workers_;
};

// The worker's side: serves the request lines of `in` until it ends, passing one reply line each
// ({"readings": {...}} or {"error": "..."}, newline-terminated) to `reply`; a line that is not a
// request is an InputError.
void ServeDemRuns(std::istream& in, const std::function<void(const std::string&)>& reply);

// A worker process's whole life (`rocklab calibrate-worker`, `python3 -m rocklab._worker`): the
// requests of stdin served, the replies to the stdout it was started with; anything else written
// to stdout goes to stderr. It ends at the end of its input, which is when its calibration ends.
void ServeDemRunsOnStdio();

// InputError (key calibration.budget) when the budget's DEM runs are planned past a day of CPU,
// unless `allow_long`.
void CheckBudget(const CalibrationOptions& o, const DemSimulator& simulator, bool allow_long);

// The scene text of `scene` with `values`, as `rocklab dem run` reads it (InputError when the
// scene refuses a value).
std::string CalibratedScene(const std::filesystem::path& scene, const Overrides& values);

}  // namespace rocklab::calibrate
