#pragma once
// Progress of one long phase (load, BVH, needed points, lattice values, render, write), safe to
// feed from many worker threads. On a terminal, a single self-overwriting line:
//   render [===============>              ]  52% 1.2s elapsed, 1.1s left
// elsewhere (a log, CI) one plain line per tenth of the work, at most eleven per phase:
//   render  50% (128/256) 1.2s elapsed, 1.2s left
// Libraries print nothing of their own: the app decides where the text goes, if anywhere.

#include <atomic>
#include <chrono>
#include <concepts>
#include <cstdint>
#include <functional>
#include <mutex>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>

#include "core/stats.h"

namespace lmm {

// Redraw: '\r' updates of one line, for a terminal. Plain: whole lines, one per 10 % of the
// work, for a file or a pipe ('\r' updates turn a log into noise).
enum class ProgressStyle { Redraw, Plain };

// Where progress text goes (the app writes it to stderr and flushes), in which style, and by
// which clock; empty: nowhere. The text is written by one thread at a time.
struct ProgressSink {
  using Write = std::function<void(std::string_view text)>;
  // Seconds on any monotonic clock; empty: the steady clock. Tests pass a fake one.
  using Clock = std::function<double()>;

  ProgressSink() = default;
  template <typename F>
  requires(std::invocable<F&, std::string_view> &&
           !std::same_as<std::remove_cvref_t<F>, ProgressSink>)
      ProgressSink(F&& write_text, ProgressStyle text_style = ProgressStyle::Redraw,
                   Clock time = {})
      : write(std::forward<F>(write_text)), style(text_style), clock(std::move(time)) {}

  explicit operator bool() const { return bool(write); }
  void operator()(std::string_view text) const { write(text); }

  Write write;
  ProgressStyle style = ProgressStyle::Redraw;
  Clock clock;
};

class ProgressReporter {
 public:
  // Sends the text to `out`; sends nothing at all when it is empty.
  ProgressReporter(std::string title, std::uint64_t total_work, ProgressSink out);
  // Ends an unfinished line with a newline so later messages start on a fresh line.
  ~ProgressReporter();

  ProgressReporter(const ProgressReporter&) = delete;
  ProgressReporter& operator=(const ProgressReporter&) = delete;

  // Adds n units of finished work. Lock-free except for the thread that wins a redraw (at most
  // ten per second on a terminal, one per tenth of the work in plain text), which prints;
  // callers on other threads never wait for it.
  void update(std::uint64_t n = 1);
  // Prints the final line and a newline. Later calls, and updates after it, print nothing.
  void done();

  std::uint64_t work_done() const { return work_done_.load(std::memory_order_relaxed); }
  std::uint64_t total_work() const { return total_work_; }
  double elapsed_seconds() const;

 private:
  void draw(bool final);        // Caller holds draw_mutex_.
  void draw_plain(bool final);  // Caller holds draw_mutex_.
  // Tenths of the work done, 0..10.
  int tenths(std::uint64_t done) const;

  static constexpr std::chrono::nanoseconds kRedrawInterval = std::chrono::milliseconds(100);

  const std::string title_;
  const std::uint64_t total_work_;
  const ProgressSink out_;  // empty: disabled
  const Timer timer_;
  const double clock_start_;  // out_.clock's reading at construction

  std::atomic<std::uint64_t> work_done_{0};
  // Nanoseconds on timer_ before which no thread redraws; a CAS on it elects the drawer.
  std::atomic<std::int64_t> next_draw_ns_{0};
  // Plain style: the tenths already printed; a CAS on it elects the printer.
  std::atomic<int> printed_tenths_{0};

  std::mutex draw_mutex_;
  bool finished_ = false;           // Guarded by draw_mutex_.
  std::size_t last_line_size_ = 0;  // Guarded by draw_mutex_; for blanking a longer old line.
  int last_plain_percent_ = -1;     // Guarded by draw_mutex_: plain lines' percentages rise.
};

// The text of one progress line (without '\r' or newline). final drops the time-left estimate.
std::string format_progress_line(const std::string& title, std::uint64_t done, std::uint64_t total,
                                 double elapsed_seconds, bool final);

// The plain style's line (without the newline): "render  50% (128/256) 1.2s elapsed, 1.2s left".
std::string format_plain_progress_line(const std::string& title, std::uint64_t done,
                                       std::uint64_t total, double elapsed_seconds, bool final);

// The time left by linear extrapolation of the rate so far; negative when unknown (no work yet).
double estimated_seconds_left(std::uint64_t done, std::uint64_t total, double elapsed_seconds);

// "0.4s", "12.0s", "3m07s", "2h05m".
std::string format_duration(double seconds);

}  // namespace lmm
