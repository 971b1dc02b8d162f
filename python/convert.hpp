// What the bindings share: JSON as Python values, vectors as numpy arrays, configs read by the
// CLI's schemas, progress reported to a Python callable.
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <atomic>
#include <chrono>
#include <cstdint>
#include <exception>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/config.hpp"
#include "core/progress.hpp"

namespace rocklab::python {

// A JSON value as the Python value json.loads would give.
pybind11::object ToPython(const nlohmann::json& j);

// A numpy array that owns the vector's memory (moved, not copied).
pybind11::array_t<double> Array(std::vector<double>&& v);

// A config from a path, or from TOML text standing for `name` (relative paths from base_dir).
template <class Config>
Config ReadConfig(const std::optional<std::string>& path, const std::string& text,
                  const std::string& name, const std::string& base_dir) {
  if (path) return core::LoadConfig<Config>(*path);
  return core::ParseConfig<Config>(core::ConfigDocument::Parse(text, name, base_dir));
}

// Progress handed to a Python callable(label, done, total), at most every `interval` seconds
// and at the end; the first exception it raises is raised again once the run is over.
class CallbackProgress final : public core::Progress {
 public:
  CallbackProgress(pybind11::object callback, double interval)
      : callback_(std::move(callback)), interval_(interval) {}
  void Start(std::string label, std::uint64_t total) override {
    const std::lock_guard lock(mutex_);
    label_ = std::move(label), total_ = total, done_ = 0;
  }
  void Advance(std::uint64_t units) override {
    const std::lock_guard lock(mutex_);
    done_ += units;
    const auto now = std::chrono::steady_clock::now();
    if (std::chrono::duration<double>(now - last_).count() < interval_) return;
    last_ = now;
    Call();
  }
  void Finish() override {
    const std::lock_guard lock(mutex_);
    Call();
  }
  bool Stopped() const override { return stop_; }
  void RaiseIfFailed() {
    if (error_) std::rethrow_exception(error_);
  }

 private:
  void Call() {
    if (callback_.is_none() || error_) return;
    pybind11::gil_scoped_acquire gil;
    try {
      const pybind11::object answer = callback_(label_, done_, total_);
      if (answer.is(pybind11::bool_(false))) stop_ = true;
    } catch (pybind11::error_already_set&) {
      error_ = std::current_exception();
    }
  }
  pybind11::object callback_;
  double interval_;
  std::mutex mutex_;
  std::string label_;
  std::uint64_t total_ = 0, done_ = 0;
  std::chrono::steady_clock::time_point last_{};
  std::exception_ptr error_;
  std::atomic<bool> stop_{false};
};

}  // namespace rocklab::python
