// Progress of long work, reported by libraries and shown by the app.
//
// Libraries never print: they take a Progress& and call Start, Advance (from any thread) and
// Finish. NullProgress ignores everything. StreamProgress renders to a stream the app gives it:
// on a terminal a redrawn bar with the rate and the time left ("dic  [#######.....]  58%
// 290/500  41.2/s  ETA 5 s"), elsewhere (a log file, CI) one plain line at most every
// `line_interval` seconds and one at the end, and nothing at all in the quiet style.
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <mutex>
#include <ostream>
#include <string>

namespace rocklab::core {

class Progress {
 public:
  virtual ~Progress() = default;
  // A new task of `total` units (0 when the total is not known).
  virtual void Start(std::string label, std::uint64_t total) = 0;
  // `units` more are done; safe to call from several threads.
  virtual void Advance(std::uint64_t units = 1) = 0;
  virtual void Finish() = 0;
  // Whether the caller asked the work to end early (a Python callback's answer); long loops
  // ask between their steps and end with what they have, saying so.
  virtual bool Stopped() const { return false; }
};

class NullProgress final : public Progress {
 public:
  void Start(std::string, std::uint64_t) override {}
  void Advance(std::uint64_t) override {}
  void Finish() override {}
};

enum class ProgressStyle { kBar, kLines, kQuiet };

// kBar when `fd` is a terminal, else kLines; kQuiet when `quiet`.
ProgressStyle ChooseProgressStyle(int fd, bool quiet);

class StreamProgress final : public Progress {
 public:
  using Clock = std::function<double()>;  // seconds since an arbitrary origin

  // `clock` defaults to the steady clock; tests pass their own.
  StreamProgress(std::ostream& out, ProgressStyle style, Clock clock = {});
  void set_line_interval(double seconds) { line_interval_ = seconds; }
  void set_bar_interval(double seconds) { bar_interval_ = seconds; }

  void Start(std::string label, std::uint64_t total) override;
  void Advance(std::uint64_t units = 1) override;
  void Finish() override;

 private:
  void Render(double now, bool final);
  std::string Line(double now, bool final) const;

  std::ostream& out_;
  ProgressStyle style_;
  Clock clock_;
  double line_interval_ = 10.0;  // s between plain lines
  double bar_interval_ = 0.1;    // s between bar redraws
  std::string label_;
  std::uint64_t total_ = 0;
  std::atomic<std::uint64_t> done_{0};
  double start_ = 0.0;
  double last_render_ = 0.0;
  bool active_ = false;
  std::mutex render_mutex_;
};

// "3 s", "4 min 05 s", "2 h 10 min".
std::string FormatDuration(double seconds);

}  // namespace rocklab::core
