#include "core/progress.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace lmm {

namespace {

constexpr int kBarWidth = 30;
// Plain style: a phase shorter than this prints only its final line, so that a quick render's
// log is not ten lines per phase.
constexpr double kPlainQuietSeconds = 1.0;

// The done/total fraction, with no work at all counting as complete rather than dividing by
// zero; exact integer percent where it cannot overflow, so 100% only shows once the work really
// is complete.
struct Fraction {
  double value;
  int percent;
};

Fraction fraction_of(std::uint64_t done, std::uint64_t total) {
  const std::uint64_t clamped = std::min(done, total);
  const double value = total == 0 ? 1.0 : static_cast<double>(clamped) / static_cast<double>(total);
  const bool exact = total != 0 && total < (std::uint64_t{1} << 56);
  const int percent =
      exact ? static_cast<int>(clamped * 100 / total) : static_cast<int>(value * 100.0);
  return {value, percent};
}

std::string time_left_text(std::uint64_t done, std::uint64_t total, double elapsed_seconds) {
  const double left = estimated_seconds_left(done, total, elapsed_seconds);
  return left < 0 ? std::string("?") : format_duration(left);
}

}  // namespace

ProgressReporter::ProgressReporter(std::string title, std::uint64_t total_work, ProgressSink out)
    : title_(std::move(title)),
      total_work_(total_work),
      out_(std::move(out)),
      clock_start_(out_.clock ? out_.clock() : 0.0) {}

ProgressReporter::~ProgressReporter() {
  std::lock_guard lock(draw_mutex_);
  if (out_ && !finished_ && last_line_size_ > 0 && out_.style == ProgressStyle::Redraw) out_("\n");
}

int ProgressReporter::tenths(std::uint64_t done) const {
  if (total_work_ == 0) return 10;
  return static_cast<int>(std::min(fraction_of(done, total_work_).value * 10.0, 10.0));
}

void ProgressReporter::update(std::uint64_t n) {
  const std::uint64_t done = work_done_.fetch_add(n, std::memory_order_relaxed) + n;
  if (!out_) return;

  if (out_.style == ProgressStyle::Plain) {
    // 100% is done()'s line; the tenths before it print once each, by the thread that crossed
    // them first.
    const int reached = std::min(tenths(done), 9);
    int printed = printed_tenths_.load(std::memory_order_relaxed);
    if (reached <= printed || elapsed_seconds() < kPlainQuietSeconds) return;
    if (!printed_tenths_.compare_exchange_strong(printed, reached, std::memory_order_relaxed))
      return;
    std::lock_guard lock(draw_mutex_);
    if (!finished_) draw_plain(false);
    return;
  }

  const auto now_ns = static_cast<std::int64_t>(elapsed_seconds() * 1e9);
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
  if (out_.style == ProgressStyle::Plain) {
    draw_plain(true);
    return;
  }
  draw(true);
  out_("\n");
}

double ProgressReporter::elapsed_seconds() const {
  return out_.clock ? out_.clock() - clock_start_ : timer_.seconds();
}

void ProgressReporter::draw(bool final) {
  // '\r' returns to column 0 but does not erase, so pad over any longer previous line.
  std::string text =
      "\r" + format_progress_line(title_, work_done(), total_work_, elapsed_seconds(), final);
  const std::size_t size = text.size() - 1;
  if (size < last_line_size_) text.append(last_line_size_ - size, ' ');
  last_line_size_ = size;
  out_(text);
}

void ProgressReporter::draw_plain(bool final) {
  // The count as of now, which may be past the tenth that elected this thread: a thread elected
  // earlier but drawing later would repeat or reverse the percentage, so it draws nothing.
  const std::uint64_t done = final ? std::max(work_done(), total_work_) : work_done();
  const int percent = fraction_of(done, total_work_).percent;
  if (!final && percent <= last_plain_percent_) return;
  last_plain_percent_ = percent;
  out_(format_plain_progress_line(title_, done, total_work_, elapsed_seconds(), final) + "\n");
  last_line_size_ = 0;
}

std::string format_duration(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0) return "?";
  if (seconds < 60) return fmt::format("{:.1f}s", seconds);
  const auto whole = static_cast<long long>(std::llround(seconds));
  if (whole < 3600) return fmt::format("{}m{:02}s", whole / 60, whole % 60);
  return fmt::format("{}h{:02}m", whole / 3600, (whole % 3600) / 60);
}

double estimated_seconds_left(std::uint64_t done, std::uint64_t total, double elapsed_seconds) {
  const Fraction f = fraction_of(done, total);
  // Linear extrapolation; meaningless before the first unit of work has finished.
  if (done == 0 || !(f.value > 0) || !(elapsed_seconds >= 0)) return -1.0;
  return elapsed_seconds * (1.0 - f.value) / f.value;
}

std::string format_progress_line(const std::string& title, std::uint64_t done, std::uint64_t total,
                                 double elapsed_seconds, bool final) {
  const Fraction f = fraction_of(done, total);
  // Integer arithmetic where it cannot overflow, so 3/10 fills exactly 9 of 30 cells.
  const std::uint64_t clamped = std::min(done, total);
  const bool exact = total != 0 && total < (std::uint64_t{1} << 56);
  const int filled =
      exact ? static_cast<int>(clamped * kBarWidth / total) : static_cast<int>(f.value * kBarWidth);
  std::string bar(static_cast<std::size_t>(filled), '=');
  if (filled < kBarWidth) {
    bar += '>';
    bar.append(static_cast<std::size_t>(kBarWidth - filled - 1), ' ');
  }
  std::string line = fmt::format("{} [{}] {:3}% {} elapsed", title, bar, f.percent,
                                 format_duration(elapsed_seconds));
  if (!final) line += fmt::format(", {} left", time_left_text(done, total, elapsed_seconds));
  return line;
}

std::string format_plain_progress_line(const std::string& title, std::uint64_t done,
                                       std::uint64_t total, double elapsed_seconds, bool final) {
  const Fraction f = fraction_of(done, total);
  std::string line = fmt::format("{} {:3}% ({}/{}) {}", title, f.percent, std::min(done, total),
                                 total, format_duration(elapsed_seconds));
  if (!final)
    line += fmt::format(" elapsed, {} left", time_left_text(done, total, elapsed_seconds));
  return line;
}

}  // namespace lmm
