#include "core/progress.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace lmm {

namespace {

constexpr int kBarWidth = 30;

}  // namespace

ProgressReporter::ProgressReporter(std::string title, std::uint64_t total_work, ProgressSink out)
    : title_(std::move(title)), total_work_(total_work), out_(std::move(out)) {}

ProgressReporter::~ProgressReporter() {
  std::lock_guard lock(draw_mutex_);
  if (out_ && !finished_ && last_line_size_ > 0) out_("\n");
}

void ProgressReporter::update(std::uint64_t n) {
  work_done_.fetch_add(n, std::memory_order_relaxed);
  if (!out_) return;

  const std::int64_t now_ns = timer_.nanoseconds();
  std::int64_t next = next_draw_ns_.load(std::memory_order_relaxed);
  if (now_ns < next) return;
  // Only the thread whose CAS succeeds draws this interval; the others carry on rendering.
  if (!next_draw_ns_.compare_exchange_strong(next, now_ns + kRedrawInterval.count(),
                                             std::memory_order_relaxed)) {
    return;
  }
  // A slow terminal could make one draw outlast the interval; never queue up behind it.
  std::unique_lock lock(draw_mutex_, std::try_to_lock);
  if (!lock.owns_lock() || finished_) return;
  draw(false);
}

void ProgressReporter::done() {
  std::lock_guard lock(draw_mutex_);
  if (finished_) return;
  finished_ = true;
  if (!out_) return;
  draw(true);
  out_("\n");
}

double ProgressReporter::elapsed_seconds() const { return timer_.seconds(); }

void ProgressReporter::draw(bool final) {
  // '\r' returns to column 0 but does not erase, so pad over any longer previous line.
  std::string text =
      "\r" + format_progress_line(title_, work_done(), total_work_, elapsed_seconds(), final);
  const std::size_t size = text.size() - 1;
  if (size < last_line_size_) text.append(last_line_size_ - size, ' ');
  last_line_size_ = size;
  out_(text);
}

std::string format_duration(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0) return "?";
  if (seconds < 60) return fmt::format("{:.1f}s", seconds);
  const auto whole = static_cast<long long>(std::llround(seconds));
  if (whole < 3600) return fmt::format("{}m{:02}s", whole / 60, whole % 60);
  return fmt::format("{}h{:02}m", whole / 3600, (whole % 3600) / 60);
}

std::string format_progress_line(const std::string& title, std::uint64_t done, std::uint64_t total,
                                 double elapsed_seconds, bool final) {
  // No work at all counts as complete rather than dividing by zero.
  const std::uint64_t clamped = std::min(done, total);
  const double fraction =
      total == 0 ? 1.0 : static_cast<double>(clamped) / static_cast<double>(total);
  // Integer arithmetic where it cannot overflow, so 3/10 fills exactly 9 of 30 cells and
  // 100% only shows once the work really is complete.
  const bool exact = total != 0 && total < (std::uint64_t{1} << 56);
  const int filled = exact ? static_cast<int>(clamped * kBarWidth / total)
                           : static_cast<int>(fraction * kBarWidth);
  const int percent =
      exact ? static_cast<int>(clamped * 100 / total) : static_cast<int>(fraction * 100.0);
  std::string bar(static_cast<std::size_t>(filled), '=');
  if (filled < kBarWidth) {
    bar += '>';
    bar.append(static_cast<std::size_t>(kBarWidth - filled - 1), ' ');
  }
  std::string line = fmt::format("{} [{}] {:3}% {} elapsed", title, bar, percent,
                                 format_duration(elapsed_seconds));
  if (!final) {
    // Linear extrapolation; meaningless before the first unit of work has finished.
    const std::string left = done == 0 || fraction <= 0
                                 ? std::string("?")
                                 : format_duration(elapsed_seconds * (1.0 - fraction) / fraction);
    line += fmt::format(", {} left", left);
  }
  return line;
}

}  // namespace lmm
