#include "core/progress.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>

namespace rocklab::core {

ProgressStyle ChooseProgressStyle(int fd, bool quiet) {
  if (quiet) return ProgressStyle::kQuiet;
  return ::isatty(fd) != 0 ? ProgressStyle::kBar : ProgressStyle::kLines;
}

std::string FormatDuration(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0) return "?";
  const auto s = static_cast<long long>(std::llround(seconds));
  if (s < 60) return fmt::format("{} s", s);
  if (s < 3600) return fmt::format("{} min {:02} s", s / 60, s % 60);
  return fmt::format("{} h {:02} min", s / 3600, (s % 3600) / 60);
}

StreamProgress::StreamProgress(std::ostream& out, ProgressStyle style, Clock clock)
    : out_(out), style_(style), clock_(std::move(clock)) {
  if (!clock_) {
    clock_ = [] {
      return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch())
          .count();
    };
  }
}

void StreamProgress::Start(std::string label, std::uint64_t total) {
  std::lock_guard lock(render_mutex_);
  label_ = std::move(label);
  total_ = total;
  done_ = 0;
  start_ = clock_();
  last_render_ = start_;
  active_ = true;
  if (style_ == ProgressStyle::kLines) {
    out_ << label_ << ": started" << (total_ > 0 ? fmt::format(" ({} steps)", total_) : "") << '\n'
         << std::flush;
  } else if (style_ == ProgressStyle::kBar) {
    Render(start_, false);
  }
}

void StreamProgress::Advance(std::uint64_t units) {
  done_.fetch_add(units, std::memory_order_relaxed);
  if (style_ == ProgressStyle::kQuiet) return;
  std::unique_lock lock(render_mutex_, std::try_to_lock);
  if (!lock.owns_lock() || !active_) return;
  const double now = clock_();
  const double interval = style_ == ProgressStyle::kBar ? bar_interval_ : line_interval_;
  if (now - last_render_ >= interval) Render(now, false);
}

void StreamProgress::Finish() {
  std::lock_guard lock(render_mutex_);
  if (!active_) return;
  if (style_ != ProgressStyle::kQuiet) Render(clock_(), true);
  active_ = false;
}

std::string StreamProgress::Line(double now, bool final) const {
  const std::uint64_t done = done_.load(std::memory_order_relaxed);
  const double elapsed = std::max(now - start_, 0.0);
  const double rate = elapsed > 0 ? static_cast<double>(done) / elapsed : 0.0;
  std::string text = label_;
  if (style_ == ProgressStyle::kBar && total_ > 0) {
    constexpr int kWidth = 30;
    const double fraction = std::min(1.0, static_cast<double>(done) / static_cast<double>(total_));
    const int filled = static_cast<int>(fraction * kWidth);
    text += "  [" + std::string(static_cast<std::size_t>(filled), '#') +
            std::string(static_cast<std::size_t>(kWidth - filled), '.') + "]";
  } else {
    text += ":";
  }
  if (total_ > 0) {
    const double pct = 100.0 * static_cast<double>(done) / static_cast<double>(total_);
    text += fmt::format(" {:3.0f}% {}/{}", std::min(pct, 100.0), done, total_);
  } else {
    text += fmt::format(" {}", done);
  }
  if (elapsed > 0) text += fmt::format("  {:.3g}/s", rate);
  if (final) {
    text += "  done in " + FormatDuration(elapsed);
  } else if (total_ > 0 && rate > 0 && done < total_) {
    text += "  ETA " + FormatDuration(static_cast<double>(total_ - done) / rate);
  }
  return text;
}

void StreamProgress::Render(double now, bool final) {
  last_render_ = now;
  const std::string line = Line(now, final);
  if (style_ == ProgressStyle::kBar) {
    // \r and clear to end of line: the bar redraws in place.
    out_ << '\r' << line << "\x1b[K";
    if (final) out_ << '\n';
    out_ << std::flush;
  } else {
    out_ << line << '\n' << std::flush;
  }
}

}  // namespace rocklab::core
