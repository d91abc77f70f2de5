#pragma once
// What long-running commands (sweep, run) share: a progress bar with ETA on a terminal, and a
// SIGINT flag that lets them stop at a safe point with everything finished kept.
#include <fmt/format.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <iostream>
#include <string>

namespace pendular::cli {

using Clock = std::chrono::steady_clock;

inline std::string clock_text(double seconds) {
  const auto s = std::llround(std::max(0.0, seconds));
  return s >= 3600 ? fmt::format("{}:{:02}:{:02}", s / 3600, s / 60 % 60, s % 60)
                   : fmt::format("{}:{:02}", s / 60, s % 60);
}

/// A one-line progress bar with ETA on stderr, redrawn at most 10 times a second.
class ProgressBar {
 public:
  ProgressBar(std::string label, Clock::time_point start)
      : label_(std::move(label)), start_(start) {}
  /// `first` is where this run started counting (a resumed run), for the ETA.
  void operator()(std::size_t done, std::size_t total, std::size_t first = 0) {
    const auto now = Clock::now();
    if (done != total && done != first && now - last_ < std::chrono::milliseconds(100)) return;
    last_ = now;
    constexpr std::size_t width = 30;
    const double fraction =
        total == 0 ? 1.0 : static_cast<double>(done) / static_cast<double>(total);
    const auto filled = static_cast<std::size_t>(fraction * static_cast<double>(width));
    const double elapsed = std::chrono::duration<double>(now - start_).count();
    const std::string eta = done <= first ? std::string{"--:--"}
                                          : clock_text(elapsed * static_cast<double>(total - done) /
                                                       static_cast<double>(done - first));
    std::cerr << fmt::format("\r{} [{}{}] {}/{} {:3.0f}%  elapsed {}  ETA {}   ", label_,
                             std::string(filled, '#'), std::string(width - filled, '.'), done,
                             total, 100.0 * fraction, clock_text(elapsed), eta)
              << std::flush;
    if (done == total) std::cerr << '\n';
  }

 private:
  std::string label_;
  Clock::time_point start_;
  Clock::time_point last_{};
};

/// Set by SIGINT while a guarded command runs.
inline std::atomic<bool> interrupt_requested{false};

extern "C" inline void on_interrupt(int /*signal*/) {
  interrupt_requested.store(true);
}

/// Installs the SIGINT handler for its lifetime; a second Ctrl-C kills as usual.
class InterruptGuard {
 public:
  InterruptGuard() {
    struct sigaction action {};
    action.sa_handler = on_interrupt;
    action.sa_flags = static_cast<int>(SA_RESETHAND);
    sigemptyset(&action.sa_mask);
    ::sigaction(SIGINT, &action, &previous_);
  }
  ~InterruptGuard() { ::sigaction(SIGINT, &previous_, nullptr); }
  InterruptGuard(const InterruptGuard&) = delete;
  InterruptGuard& operator=(const InterruptGuard&) = delete;

 private:
  struct sigaction previous_ {};
};

}  // namespace pendular::cli
