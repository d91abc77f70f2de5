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

/// Set by SIGINT or SIGTERM while a guarded command runs.
inline std::atomic<bool> interrupt_requested{false};
/// The signal that set it, for the exit status 128 + signal the shell expects.
inline std::atomic<int> interrupt_signal{SIGINT};

extern "C" inline void on_interrupt(int signal) {
  interrupt_signal.store(signal);
  interrupt_requested.store(true);
}

/// The exit status of a command stopped by the guarded signal: 130 for SIGINT, 143 for SIGTERM.
inline int interrupted_exit_status() noexcept {
  return 128 + interrupt_signal.load();
}

/// `text` quoted for a POSIX shell where it needs it, so that a printed command runs as shown.
inline std::string shell_quoted(const std::string& text) {
  if (!text.empty() && text.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ"
                                              "0123456789_-+=.,/:@%") == std::string::npos) {
    return text;
  }
  std::string out = "'";
  for (char c : text) out += c == '\'' ? std::string{"'\\''"} : std::string(1, c);
  return out + "'";
}

/// Installs the handler of SIGINT (Ctrl-C) and SIGTERM (what Slurm, systemd and `kill` send
/// first) for its lifetime: both stop at the next safe point with everything finished kept. A
/// second signal of the same kind kills as usual.
class InterruptGuard {
 public:
  InterruptGuard() {
    struct sigaction action {};
    action.sa_handler = on_interrupt;
    action.sa_flags = static_cast<int>(SA_RESETHAND);
    sigemptyset(&action.sa_mask);
    ::sigaction(SIGINT, &action, &previous_interrupt_);
    ::sigaction(SIGTERM, &action, &previous_terminate_);
  }
  ~InterruptGuard() {
    ::sigaction(SIGINT, &previous_interrupt_, nullptr);
    ::sigaction(SIGTERM, &previous_terminate_, nullptr);
  }
  InterruptGuard(const InterruptGuard&) = delete;
  InterruptGuard& operator=(const InterruptGuard&) = delete;

 private:
  struct sigaction previous_interrupt_ {};
  struct sigaction previous_terminate_ {};
};

}  // namespace pendular::cli
