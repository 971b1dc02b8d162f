#include "calibrate/mpi.hpp"

#include <mpi.h>

#include <chrono>
#include <cstdlib>
#include <deque>
#include <string>
#include <thread>

#include "core/error.hpp"

namespace rocklab::calibrate {

namespace {

constexpr int kWork = 1, kStop = 2, kResult = 3;

void SendText(const std::string& text, int to, int tag) {
  MPI_Send(text.data(), static_cast<int>(text.size()), MPI_CHAR, to, tag, MPI_COMM_WORLD);
}

// Waits for a message without spinning a core (rank 0 shares the machine with its workers).
std::string ReceiveText(int from, int tag, MPI_Status& status) {
  int flag = 0;
  while (true) {
    MPI_Iprobe(from, tag, MPI_COMM_WORLD, &flag, &status);
    if (flag) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  int count = 0;
  MPI_Get_count(&status, MPI_CHAR, &count);
  std::string text(static_cast<std::size_t>(count), '\0');
  MPI_Recv(text.data(), count, MPI_CHAR, status.MPI_SOURCE, status.MPI_TAG, MPI_COMM_WORLD,
           MPI_STATUS_IGNORE);
  return text;
}

}  // namespace

bool MpiSession::Launched() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_RANK"}) {
    if (std::getenv(v) != nullptr) return true;
  }
  return false;
}

MpiSession::MpiSession() {
  int provided = 0;
  MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
}

MpiSession::~MpiSession() { MPI_Finalize(); }

Dispatch MpiSession::Driver() const {
  ROCKLAB_CHECK(size_ >= 2,
                "an MPI calibration needs a rank to drive and at least one to evaluate");
  const int workers = size_ - 1;
  return [workers](const std::vector<Evaluation*>& pending,
                   const std::function<void(Evaluation&)>& done) {
    std::deque<std::size_t> queue;
    for (std::size_t k = 0; k < pending.size(); ++k) queue.push_back(k);
    std::vector<long> busy(static_cast<std::size_t>(workers) + 1,
                           -1);  // per rank: the evaluation it runs
    std::size_t running = 0;
    while (!queue.empty() || running > 0) {
      for (int r = 1; r <= workers && !queue.empty(); ++r) {
        if (busy[static_cast<std::size_t>(r)] >= 0) continue;
        const std::size_t k = queue.front();
        queue.pop_front();
        SendText(ToJson(*pending[k]).dump(), r, kWork);
        busy[static_cast<std::size_t>(r)] = static_cast<long>(k);
        ++running;
      }
      MPI_Status status;
      const std::string text = ReceiveText(MPI_ANY_SOURCE, kResult, status);
      const auto r = static_cast<std::size_t>(status.MPI_SOURCE);
      Evaluation& e = *pending[static_cast<std::size_t>(busy[r])];
      e = EvaluationFromJson(nlohmann::json::parse(text));
      busy[r] = -1;
      --running;
      done(e);
    }
  };
}

void MpiSession::StopWorkers() const {
  for (int r = 1; r < size_; ++r) SendText("", r, kStop);
}

void MpiSession::Serve(Simulator& simulator, const std::vector<Parameter>& parameters,
                       const std::vector<Target>& targets, int realisations,
                       std::uint64_t seed) const {
  while (true) {
    MPI_Status status;
    const std::string text = ReceiveText(0, MPI_ANY_TAG, status);
    if (status.MPI_TAG == kStop) return;
    Evaluation e = EvaluationFromJson(nlohmann::json::parse(text));
    Evaluate(simulator, parameters, targets, realisations, seed, e);
    SendText(ToJson(e).dump(), 0, kResult);
  }
}

}  // namespace rocklab::calibrate
