// The staged search's bookkeeping: every evaluation in the order asked for, batches run on the
// threads (or dispatched to other processes), the journal's evaluations given back on a resume,
// the best point and whether the search may stop there. Internal to calibrate/strategy.cpp.
#pragma once

#include <omp.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <map>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "calibrate/strategy.hpp"
#include "core/machine.hpp"
#include "core/progress.hpp"

namespace rocklab::calibrate {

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
  int threads() const { return threads_; }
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

}  // namespace rocklab::calibrate
