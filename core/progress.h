#pragma once
// A single self-overwriting progress line, safe to feed from many worker threads:
//   render [===============>              ]  52% 1.2s elapsed, 1.1s left
// Libraries print nothing of their own: the app decides where the line goes, if anywhere.

#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <mutex>
#include <string>
#include <string_view>

#include "core/stats.h"

namespace lmm {

// Where the line's text goes (the app writes it to stderr and flushes); empty: nowhere. Called
// by one thread at a time.
using ProgressSink = std::function<void(std::string_view text)>;

class ProgressReporter {
 public:
  // Sends the line's text to `out`; sends nothing at all when it is empty. Apps pass a stderr
  // sink only when stderr is a terminal: '\r' updates turn a log file into noise.
  ProgressReporter(std::string title, std::uint64_t total_work, ProgressSink out);
  // Ends an unfinished line with a newline so later messages start on a fresh line.
  ~ProgressReporter();

  ProgressReporter(const ProgressReporter&) = delete;
  ProgressReporter& operator=(const ProgressReporter&) = delete;

  // Adds n units of finished work. Lock-free except for the thread that wins the (at most
  // ten per second) redraw, which prints; callers on other threads never wait for it.
  void update(std::uint64_t n = 1);
  // Prints the final line and a newline. Later calls, and updates after it, print nothing.
  void done();

  std::uint64_t work_done() const { return work_done_.load(std::memory_order_relaxed); }
  std::uint64_t total_work() const { return total_work_; }
  double elapsed_seconds() const;

 private:
  void draw(bool final);  // Caller holds draw_mutex_.

  static constexpr std::chrono::nanoseconds kRedrawInterval = std::chrono::milliseconds(100);

  const std::string title_;
  const std::uint64_t total_work_;
  const ProgressSink out_;  // empty: disabled
  const Timer timer_;

  std::atomic<std::uint64_t> work_done_{0};
  // Nanoseconds on timer_ before which no thread redraws; a CAS on it elects the drawer.
  std::atomic<std::int64_t> next_draw_ns_{0};

  std::mutex draw_mutex_;
  bool finished_ = false;           // Guarded by draw_mutex_.
  std::size_t last_line_size_ = 0;  // Guarded by draw_mutex_; for blanking a longer old line.
};

// The text of one progress line (without '\r' or newline). final drops the time-left estimate.
std::string format_progress_line(const std::string& title, std::uint64_t done, std::uint64_t total,
                                 double elapsed_seconds, bool final);

// "0.4s", "12.0s", "3m07s", "2h05m".
std::string format_duration(double seconds);

}  // namespace lmm
