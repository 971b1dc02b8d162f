#include "calibrate/dem_simulator.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <omp.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstring>
#include <fstream>
#include <functional>
#include <iostream>
#include <limits>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <system_error>
#include <thread>

#include "core/atomic_file.hpp"
#include "core/config.hpp"
#include "core/error.hpp"
#include "core/progress.hpp"
#include "dem/config.hpp"
#include "dem/plan.hpp"
#include "dem/scene.hpp"
#include "dem/shpb_reduction.hpp"
#include "shpb/config.hpp"
#include "shpb/record.hpp"
#include "shpb/reduce.hpp"

namespace rocklab::calibrate {

namespace {

dem::SceneConfig ParseScene(const std::filesystem::path& scene, const std::string& text) {
  const std::filesystem::path dir =
      scene.parent_path().empty() ? std::filesystem::path(".") : scene.parent_path();
  return core::ParseConfig<dem::SceneConfig>(
      core::ConfigDocument::Parse(text, scene.string() + " (with the calibrated keys)", dir));
}

// The calibrated text is laid out anew, so its lines are not the scene file's: each problem is
// put back at its key's line in the scene file, and a calibrated key says the value it was given.
core::InputError AtSceneLines(const core::InputError& e, const std::filesystem::path& scene,
                              const Overrides& values) {
  const core::ConfigDocument original = core::ConfigDocument::Load(scene);
  std::vector<core::Error> errors;
  for (core::Error error : e.errors()) {
    error.where.file = scene.string();
    error.where.line = 0;
    error.where.column = 0;
    const std::string& key = error.where.key;
    const auto set =
        std::find_if(values.begin(), values.end(), [&](const auto& v) { return v.first == key; });
    if (set != values.end()) {
      error.what += fmt::format(" (the calibration set {} = {:.6g})", key, set->second);
    } else if (!key.empty()) {
      error.where.line = core::LineOf(original.root(), key);
    }
    errors.push_back(std::move(error));
  }
  return core::InputError(std::move(errors));
}

dem::SceneConfig ParseCalibrated(const std::filesystem::path& scene, const std::string& text,
                                 const Overrides& values) {
  try {
    return ParseScene(scene, text);
  } catch (const core::InputError& e) {
    throw AtSceneLines(e, scene, values);
  }
}

dem::SceneConfig ReadScene(const std::filesystem::path& scene, const Overrides& values) {
  return ParseCalibrated(scene, OverrideScene(scene, values), values);
}

}  // namespace

void CheckBudget(const CalibrationOptions& o, const DemSimulator& simulator, bool allow_long) {
  constexpr double kDay = 86400.0;
  const double total = simulator.PlannedCpuSeconds() * o.budget * o.realisations;
  if (allow_long || total <= kDay) return;
  throw core::InputError(core::Error{
      core::Location{{}, 0, 0, "calibration.budget"},
      fmt::format("calibration.budget = {} evaluations of {} realisations, each planned at {:.3g} "
                  "s of CPU: {:.3g} days in all",
                  o.budget, o.realisations, simulator.PlannedCpuSeconds(), total / kDay),
      "a smaller budget or fewer realisations, or --allow-long to run it anyway"});
}

std::string CalibratedScene(const std::filesystem::path& scene, const Overrides& values) {
  std::string text = OverrideScene(scene, values);
  ParseCalibrated(scene, text, values);
  return text;
}

namespace {

// Progress that stops a run past its wall-time limit (the scene reports at every history row).
class Deadline final : public core::Progress {
 public:
  explicit Deadline(double limit) : limit_(limit), start_(std::chrono::steady_clock::now()) {}
  void Start(std::string, std::uint64_t) override {}
  void Advance(std::uint64_t) override {
    if (limit_ <= 0) return;
    const double s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    if (s > limit_)
      throw core::RuntimeFailure(
          fmt::format("the DEM run passed its time limit of {:.4g} s", limit_));
  }
  void Finish() override {}

 private:
  double limit_;
  std::chrono::steady_clock::time_point start_;
};

}  // namespace

namespace {

// What a run gives the targets; NaN where the run has no such reading.
struct Reading {
  double peak = 0, crack_damage = 0, youngs_modulus = 0, poisson_ratio = 0;
};

double Nan() { return std::numeric_limits<double>::quiet_NaN(); }

Reading ReadingOf(const dem::SceneResult& r) {
  return {r.peak_stress, r.crack_damage_stress.value_or(Nan()), r.youngs_modulus.value_or(Nan()),
          r.poisson_ratio.value_or(Nan())};
}

nlohmann::json ToJson(const Reading& r) {
  const auto value = [](double v) {
    return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
  };
  return {{"peak_stress_Pa", value(r.peak)},
          {"crack_damage_stress_Pa", value(r.crack_damage)},
          {"youngs_modulus_Pa", value(r.youngs_modulus)},
          {"poisson_ratio", value(r.poisson_ratio)}};
}

Reading ReadingFromJson(const nlohmann::json& j) {
  const auto value = [&j](const char* key) {
    return j.at(key).is_null() ? Nan() : j.at(key).get<double>();
  };
  return {value("peak_stress_Pa"), value("crack_damage_stress_Pa"), value("youngs_modulus_Pa"),
          value("poisson_ratio")};
}

// A virtual Split-Hopkinson test is read as the lab's is: its gauges' record reduced by
// shpb/reduce.hpp (1-wave stress unless the reduce config says otherwise), with the DEM's first
// macro crack as the crack time; the cylinder's E and nu stay the DEM's.
Reading ReduceBars(const dem::SceneConfig& c, const dem::SceneResult& r) {
  const dem::BarSignals& s = *r.bar_signals;
  const shpb::BarRecord record = shpb::StrainRecord("the virtual bar's gauges", s.time.front(),
                                                    s.time.size() > 1 ? s.time[1] - s.time[0] : 1.0,
                                                    s.incident, s.transmitted);
  Reading reading = ReadingOf(r);
  try {
    shpb::ShpbConfig config = dem::ShpbReduction(c, "signals.csv");
    shpb::ReduceResult first = shpb::Reduce(config, record);
    reading.peak = first.peak_stress;
    reading.crack_damage = Nan();
    if (r.crack_damage_time && *r.crack_damage_time >= first.time.front() &&
        *r.crack_damage_time <= first.time.back()) {
      config.crack = shpb::CrackOptions{*r.crack_damage_time};
      reading.crack_damage = shpb::Reduce(config, record).crack_damage_stress.value_or(Nan());
    }
  } catch (const core::InputError& e) {
    throw core::RuntimeFailure(
        fmt::format("the virtual bar's gauges cannot be reduced: {}", e.what()));
  }
  return reading;
}

Reading RunHere(const std::filesystem::path& scene, const std::string& text, std::uint64_t seed,
                double time_limit) {
  dem::SceneConfig c = ParseScene(scene, text);
  c.output.vtk_every = 0;
  c.specimen.seed = seed;
  Deadline deadline(time_limit);
  const dem::SceneResult r = dem::RunScene(c, deadline);
  return r.bar_signals ? ReduceBars(c, r) : ReadingOf(r);
}

// One worker process and its end of the socket.
class Worker {
 public:
  Worker(const std::vector<std::string>& command, std::filesystem::path log)
      : log_(std::move(log)) {
    int sv[2];
    if (::socketpair(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0, sv) != 0) {
      throw core::RuntimeFailure(
          fmt::format("cannot make a socket for a DEM worker: {}", std::strerror(errno)));
    }
    std::vector<std::string> args = command;
    std::vector<char*> argv;
    for (std::string& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    const std::string log_path = log_.string();
    posix_spawn_file_actions_t files;
    posix_spawn_file_actions_init(&files);
    posix_spawn_file_actions_adddup2(&files, sv[1], STDIN_FILENO);
    posix_spawn_file_actions_adddup2(&files, sv[1], STDOUT_FILENO);
    posix_spawn_file_actions_addopen(&files, STDERR_FILENO, log_path.c_str(),
                                     O_WRONLY | O_CREAT | O_TRUNC | O_APPEND, 0644);
    const int spawned = posix_spawnp(&pid_, argv[0], &files, nullptr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&files);
    ::close(sv[1]);
    fd_ = sv[0];
    if (spawned != 0) {
      pid_ = 0;
      throw core::RuntimeFailure(
          fmt::format("cannot start a DEM worker {}: {}", args[0],
                      std::error_code(spawned, std::generic_category()).message()));
    }
  }
  Worker(const Worker&) = delete;
  Worker& operator=(const Worker&) = delete;
  // Closing its input ends a healthy worker; one that does not end within seconds is killed.
  ~Worker() {
    if (fd_ >= 0) ::close(fd_);
    if (pid_ > 0 && !Wait(5.0)) {
      ::kill(pid_, SIGKILL);
      Wait(-1);
    }
    std::error_code ec;
    std::filesystem::remove(log_, ec);
  }

  // Sends the request and returns the reply line; throws a RuntimeFailure that says why when the
  // worker dies, or when it has not replied after `patience` s (> 0), having killed it.
  std::string Ask(const std::string& request, double patience, const std::string& what) {
    std::error_code ec;
    log_offset_ = std::filesystem::file_size(log_, ec);
    if (ec) log_offset_ = 0;
    for (std::size_t sent = 0; sent < request.size();) {
      const ssize_t n = ::send(fd_, request.data() + sent, request.size() - sent, MSG_NOSIGNAL);
      if (n < 0 && errno == EINTR) continue;
      if (n < 0) Died(what);
      sent += static_cast<std::size_t>(n);
    }
    const auto start = std::chrono::steady_clock::now();
    char chunk[4096];
    while (true) {
      const std::size_t end = buffer_.find('\n');
      if (end != std::string::npos) {
        std::string line = buffer_.substr(0, end);
        buffer_.erase(0, end + 1);
        return line;
      }
      int wait_ms = -1;
      if (patience > 0) {
        const double left =
            patience -
            std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        if (left <= 0) {
          ::kill(pid_, SIGKILL);
          Wait(-1);
          throw core::RuntimeFailure(
              fmt::format("the DEM run did not stop at its time limit: its worker was killed after "
                          "{:.3g} s ({})",
                          patience, what));
        }
        wait_ms = static_cast<int>(std::ceil(1e3 * left));
      }
      pollfd p{fd_, POLLIN, 0};
      const int ready = ::poll(&p, 1, wait_ms);
      if (ready < 0 && errno == EINTR) continue;
      if (ready <= 0) continue;
      const ssize_t n = ::recv(fd_, chunk, sizeof chunk, 0);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) Died(what);
      buffer_.append(chunk, static_cast<std::size_t>(n));
    }
  }

 private:
  // True once the worker has ended (within `seconds`; < 0: however long it takes).
  bool Wait(double seconds) {
    const auto start = std::chrono::steady_clock::now();
    auto pause = std::chrono::microseconds(200);
    while (true) {
      const pid_t w = ::waitpid(pid_, &status_, seconds < 0 ? 0 : WNOHANG);
      if (w == pid_ || (w < 0 && errno != EINTR)) {
        pid_ = 0;
        return true;
      }
      if (seconds >= 0 &&
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() > seconds)
        return false;
      std::this_thread::sleep_for(pause);
      pause = std::min(2 * pause, std::chrono::microseconds(20000));
    }
  }

  // The worker closed its end: reaps it and throws what its end says.
  [[noreturn]] void Died(const std::string& what) {
    if (!Wait(5.0)) {
      ::kill(pid_, SIGKILL);
      Wait(-1);
    }
    const std::string last = LastWords();
    const std::string said = last.empty() ? "" : "; it last said: " + last;
    if (WIFSIGNALED(status_)) {
      const int sig = WTERMSIG(status_);
      const char* name = sigdescr_np(sig);
      throw core::RuntimeFailure(fmt::format("the DEM run's process died of signal {} ({}) ({}){}",
                                             sig, name != nullptr ? name : "unknown", what, said));
    }
    throw core::RuntimeFailure(
        fmt::format("the DEM run's process exited with status {} without its readings ({}){}",
                    WIFEXITED(status_) ? WEXITSTATUS(status_) : -1, what, said));
  }

  // The last line the worker wrote to stderr since the request began.
  std::string LastWords() const {
    std::ifstream in(log_);
    in.seekg(static_cast<std::streamoff>(log_offset_));
    std::string line, last;
    while (std::getline(in, line)) {
      if (!line.empty()) last = line;
    }
    constexpr std::string_view kPrefix = "rocklab: error: ";
    if (last.starts_with(kPrefix)) last.erase(0, kPrefix.size());
    return last;
  }

  std::filesystem::path log_;
  std::uintmax_t log_offset_ = 0;
  pid_t pid_ = 0;
  int fd_ = -1;
  int status_ = 0;
  std::string buffer_;
};

}  // namespace

// Idle workers, taken by the runs of whichever threads need one; started on demand.
class WorkerPool {
 public:
  explicit WorkerPool(std::vector<std::string> command) : command_(std::move(command)) {}

  Reading Run(const std::filesystem::path& scene, const std::string& text, std::uint64_t seed,
              double time_limit) {
    std::unique_ptr<Worker> w = Take();
    const nlohmann::json q = {{"scene", std::filesystem::absolute(scene).string()},
                              {"text", text},
                              {"seed", seed},
                              {"threads", omp_get_max_threads()},
                              {"time_limit_s", time_limit}};
    const std::string what = fmt::format("seed {}", seed);
    // The worker checks the time limit itself at every history row; one that has not replied
    // well past it is stuck inside a step.
    const std::string line =
        w->Ask(q.dump() + "\n", time_limit > 0 ? 1.1 * time_limit + 2.0 : 0.0, what);
    nlohmann::json reply;
    try {
      reply = nlohmann::json::parse(line);
    } catch (const nlohmann::json::exception&) {
      throw core::RuntimeFailure(fmt::format(
          "the DEM worker replied with something else than readings ({}): {:.200}", what, line));
    }
    Give(std::move(w));
    if (reply.contains("error"))
      throw core::RuntimeFailure(
          fmt::format("{} ({})", reply.at("error").get<std::string>(), what));
    try {
      return ReadingFromJson(reply.at("readings"));
    } catch (const nlohmann::json::exception&) {
      throw core::RuntimeFailure(fmt::format(
          "the DEM worker replied with something else than readings ({}): {:.200}", what, line));
    }
  }

 private:
  std::unique_ptr<Worker> Take() {
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      if (!idle_.empty()) {
        std::unique_ptr<Worker> w = std::move(idle_.back());
        idle_.pop_back();
        return w;
      }
    }
    const std::filesystem::path log =
        std::filesystem::temp_directory_path() /
        fmt::format("rocklab-worker-{}-{}.log", ::getpid(), started_++);
    return std::make_unique<Worker>(command_, log);
  }
  void Give(std::unique_ptr<Worker> w) {
    const std::lock_guard<std::mutex> lock(mutex_);
    idle_.push_back(std::move(w));
  }

  std::vector<std::string> command_;
  std::mutex mutex_;
  std::vector<std::unique_ptr<Worker>> idle_;
  std::atomic<std::uint64_t> started_{0};
};

DemSimulator::DemSimulator(std::vector<Target> targets, const std::vector<Parameter>& parameters,
                           DemRunOptions options)
    : targets_(std::move(targets)), options_(std::move(options)) {
  if (!options_.worker.empty()) workers_ = std::make_unique<WorkerPool>(options_.worker);
  std::vector<double> centre;
  for (const Parameter& p : parameters) centre.push_back(p.FromUnit(0.5));
  const Overrides middle = SceneValues(parameters, centre);
  std::vector<std::filesystem::path> planned;
  for (const Target& t : targets_) {
    const dem::SceneConfig scene = ReadScene(t.scene, middle);
    try {
      dem::CostLimits limits;
      limits.allow_long = options_.allow_long;
      const dem::ScenePlan plan = dem::CheckedPlan(scene, limits);
      if (std::find(planned.begin(), planned.end(), t.scene) == planned.end()) {
        planned.push_back(t.scene);
        planned_cpu_ += plan.cpu_seconds;
      }
    } catch (const core::InputError& e) {
      throw AtSceneLines(e, t.scene, middle);
    }
  }
}

DemSimulator::~DemSimulator() = default;

std::vector<std::vector<double>> DemSimulator::Run(const Overrides& values, int realisations,
                                                   std::uint64_t seed) {
  // Each scene once per seed.
  std::map<std::filesystem::path, std::vector<Reading>> runs;
  for (const Target& t : targets_) {
    if (runs.count(t.scene) != 0) continue;
    const std::string text = CalibratedScene(t.scene, values);
    std::vector<Reading>& readings = runs[t.scene];
    for (int r = 0; r < realisations; ++r) {
      const std::uint64_t s = seed + static_cast<std::uint64_t>(r);
      readings.push_back(options_.worker.empty()
                             ? RunHere(t.scene, text, s, options_.time_limit)
                             : workers_->Run(t.scene, text, s, options_.time_limit));
    }
  }
  std::vector<std::vector<double>> out;
  for (const Target& t : targets_) {
    const std::vector<Reading>& readings = runs[t.scene];
    std::vector<double> v;
    if (t.field == "peak_stress_std_Pa") {
      // One value: the standard deviation of the peak across the realisations.
      double mean = 0, sq = 0;
      for (const Reading& r : readings) mean += r.peak;
      mean /= static_cast<double>(readings.size());
      for (const Reading& r : readings) sq += (r.peak - mean) * (r.peak - mean);
      v.push_back(readings.size() > 1 ? std::sqrt(sq / static_cast<double>(readings.size() - 1))
                                      : Nan());
    } else {
      for (const Reading& r : readings) {
        if (t.field == "peak_stress_Pa") {
          v.push_back(r.peak);
        } else if (t.field == "crack_damage_stress_Pa") {
          v.push_back(r.crack_damage);
        } else if (t.field == "crack_damage_over_peak") {
          v.push_back(std::isfinite(r.crack_damage) && r.peak > 0 ? r.crack_damage / r.peak
                                                                  : Nan());
        } else if (t.field == "youngs_modulus_Pa") {
          v.push_back(r.youngs_modulus);
        } else if (t.field == "poisson_ratio") {
          v.push_back(r.poisson_ratio);
        } else {
          ROCKLAB_CHECK(false, "unknown target field " + t.field);
        }
      }
    }
    out.push_back(std::move(v));
  }
  return out;
}

void ServeDemRuns(std::istream& in, const std::function<void(const std::string&)>& reply_line) {
  std::string line;
  for (std::size_t k = 1; std::getline(in, line); ++k) {
    if (line.empty()) continue;
    nlohmann::json q;
    try {
      q = nlohmann::json::parse(line);
      omp_set_num_threads(std::max(1, q.at("threads").get<int>()));
      q.at("scene").get<std::string>();
      q.at("text").get<std::string>();
      q.at("seed").get<std::uint64_t>();
      q.at("time_limit_s").get<double>();
    } catch (const nlohmann::json::exception& e) {
      throw core::InputError(
          core::Error{core::Location{"calibrate-worker input", static_cast<int>(k), 0, {}},
                      fmt::format("not a DEM run request ({})", e.what()),
                      "the request lines rocklab calibrate sends"});
    }
    nlohmann::json reply;
    try {
      reply["readings"] =
          ToJson(RunHere(q["scene"].get<std::string>(), q["text"].get<std::string>(),
                         q["seed"].get<std::uint64_t>(), q["time_limit_s"].get<double>()));
    } catch (const core::InputError& e) {
      std::string message;
      for (const auto& error : e.errors())
        message += (message.empty() ? "" : "; ") + error.ToString();
      reply["error"] = message;
    } catch (const std::exception& e) {
      reply["error"] = e.what();
    }
    reply_line(reply.dump() + '\n');
  }
}

void ServeDemRunsOnStdio() {
  const int replies = ::dup(STDOUT_FILENO);
  ::dup2(STDERR_FILENO, STDOUT_FILENO);
  ServeDemRuns(std::cin, [replies](const std::string& line) {
    for (std::size_t sent = 0; sent < line.size();) {
      const ssize_t n = ::write(replies, line.data() + sent, line.size() - sent);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) throw core::RuntimeFailure("the calibration that started this worker has gone");
      sent += static_cast<std::size_t>(n);
    }
  });
}

}  // namespace rocklab::calibrate
