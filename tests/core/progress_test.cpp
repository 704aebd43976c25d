// The progress line: silence without a stream, exact totals under threads, and its text.

#include "core/progress.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <string>
#include <thread>
#include <vector>

namespace lmm {
namespace {

std::string read_all(std::FILE* f) {
  std::fflush(f);
  std::rewind(f);
  std::string text;
  char buffer[4096];
  std::size_t n;
  while ((n = std::fread(buffer, 1, sizeof buffer, f)) > 0) text.append(buffer, n);
  return text;
}

// The app's sink, as apps/cli_options.cpp writes stderr's: here into a file the test reads.
ProgressSink to(std::FILE* f) {
  return [f](std::string_view text) { std::fwrite(text.data(), 1, text.size(), f); };
}

TEST(ProgressTest, WithoutAStreamPrintsNothing) {
  ::testing::internal::CaptureStderr();
  ::testing::internal::CaptureStdout();
  {
    ProgressReporter silent("render", 100, ProgressSink{});
    for (int i = 0; i < 100; ++i) silent.update();
    silent.done();
    EXPECT_EQ(silent.work_done(), 100u);
  }
  EXPECT_EQ(::testing::internal::GetCapturedStdout(), "");
  EXPECT_EQ(::testing::internal::GetCapturedStderr(), "");
}

TEST(ProgressTest, EnabledDrawsOneLineAndFinishesIt) {
  std::FILE* f = std::tmpfile();
  ASSERT_NE(f, nullptr);
  {
    ProgressReporter progress("render", 10, to(f));
    progress.update(3);  // The first update always draws.
    for (int i = 0; i < 7; ++i) progress.update();
    progress.done();
    progress.done();    // Idempotent.
    progress.update();  // Ignored after done().
  }
  const std::string text = read_all(f);
  ASSERT_FALSE(text.empty());
  EXPECT_EQ(text.front(), '\r');
  EXPECT_EQ(text.find("render [=========>"), 1u) << text;  // 30% of a 30-wide bar.
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 1) << text;
  EXPECT_EQ(text.back(), '\n');
  const std::string last = text.substr(text.rfind('\r') + 1);
  EXPECT_EQ(last.find("render [==============================] 100% "), 0u) << last;
  EXPECT_EQ(last.find("left"), std::string::npos) << last;
  std::fclose(f);
}

TEST(ProgressTest, UnfinishedLineIsTerminatedOnDestruction) {
  std::FILE* f = std::tmpfile();
  ASSERT_NE(f, nullptr);
  { ProgressReporter("load", 4, to(f)).update(1); }
  const std::string text = read_all(f);
  EXPECT_NE(text.find(" 25% "), std::string::npos) << text;
  EXPECT_EQ(text.back(), '\n');
  std::fclose(f);
}

TEST(ProgressTest, ConcurrentUpdatesAreCountedExactlyAndRedrawsAreRateLimited) {
  std::FILE* f = std::tmpfile();
  ASSERT_NE(f, nullptr);
  constexpr int kThreads = 8;
  constexpr int kPerThread = 20000;
  {
    ProgressReporter progress("render", kThreads * kPerThread, to(f));
    std::vector<std::thread> threads;
    for (int t = 0; t < kThreads; ++t) {
      threads.emplace_back([&] {
        for (int i = 0; i < kPerThread; ++i) progress.update();
      });
    }
    for (auto& t : threads) t.join();
    EXPECT_EQ(progress.work_done(), static_cast<std::uint64_t>(kThreads * kPerThread));
    const double seconds = progress.elapsed_seconds();
    progress.done();
    const std::string text = read_all(f);
    const auto draws = std::count(text.begin(), text.end(), '\r');
    // One draw per 100 ms, plus the first and the final one.
    EXPECT_LE(draws, static_cast<long>(seconds * 10) + 2) << draws << " draws in " << seconds;
  }
  std::fclose(f);
}

TEST(ProgressTest, LineFormat) {
  EXPECT_EQ(format_progress_line("render", 52, 100, 1.2, false),
            "render [===============>              ]  52% 1.2s elapsed, 1.1s left");
  EXPECT_EQ(format_progress_line("render", 0, 100, 0.0, false),
            "render [>                             ]   0% 0.0s elapsed, ? left");
  EXPECT_EQ(format_progress_line("bvh", 7, 7, 61.0, true),
            "bvh [==============================] 100% 1m01s elapsed");
  // More work reported than announced, and no work at all, both read as complete.
  EXPECT_EQ(format_progress_line("x", 9, 7, 1.0, true).find("100%"), 35u);
  EXPECT_EQ(format_progress_line("x", 0, 0, 1.0, true).find("100%"), 35u);
  // 999/1000 must not round up to 100%.
  EXPECT_NE(format_progress_line("x", 999, 1000, 1.0, false).find(" 99%"), std::string::npos);
}

TEST(ProgressTest, DurationFormat) {
  EXPECT_EQ(format_duration(0.04), "0.0s");
  EXPECT_EQ(format_duration(12.34), "12.3s");
  EXPECT_EQ(format_duration(187.0), "3m07s");
  EXPECT_EQ(format_duration(7500.0), "2h05m");
  EXPECT_EQ(format_duration(-1.0), "?");
}

// The plain style (logs, CI): whole lines, one per tenth of the work, then the final one.
namespace plain {

// A clock the test moves by hand.
struct FakeClock {
  std::atomic<double> now{0.0};
  ProgressSink::Clock clock() {
    return [this] { return now.load(); };
  }
};

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::size_t start = 0;
  for (std::size_t end; (end = text.find('\n', start)) != std::string::npos; start = end + 1)
    lines.push_back(text.substr(start, end - start));
  EXPECT_EQ(start, text.size()) << "unterminated line: " << text;
  return lines;
}

TEST(PlainProgressTest, OneLinePerTenthAndNoCarriageReturns) {
  std::string text;
  FakeClock clock;
  {
    ProgressReporter progress(
        "render", 1000,
        ProgressSink([&](std::string_view t) { text += t; }, ProgressStyle::Plain, clock.clock()));
    for (int i = 0; i < 1000; ++i) {
      clock.now = (i + 1) * 0.01;  // 10 s in all, at a steady rate
      progress.update();
    }
    progress.done();
  }
  EXPECT_EQ(text.find('\r'), std::string::npos) << text;
  const std::vector<std::string> lines = lines_of(text);
  ASSERT_EQ(lines.size(), 10u) << text;  // 10 % .. 90 %, then 100 %
  for (int k = 1; k <= 9; ++k) {
    // At a steady rate the time left is the time still to go: k/10 done after k s.
    const std::string expected = "render " + std::string(k == 10 ? "" : " ") +
                                 std::to_string(10 * k) + "% (" + std::to_string(100 * k) +
                                 "/1000) " + std::to_string(k) + ".0s elapsed, " +
                                 std::to_string(10 - k) + ".0s left";
    EXPECT_EQ(lines[k - 1], expected) << text;
  }
  EXPECT_EQ(lines.back(), "render 100% (1000/1000) 10.0s");
}

TEST(PlainProgressTest, AQuickPhasePrintsOnlyItsFinalLine) {
  std::string text;
  FakeClock clock;
  ProgressReporter progress(
      "bvh", 10,
      ProgressSink([&](std::string_view t) { text += t; }, ProgressStyle::Plain, clock.clock()));
  for (int i = 0; i < 10; ++i) {
    clock.now = (i + 1) * 0.05;
    progress.update();
  }
  progress.done();
  EXPECT_EQ(text, "bvh 100% (10/10) 0.5s\n");
}

TEST(PlainProgressTest, ConcurrentUpdatesPrintEachTenthOnceInOrder) {
  std::string text;
  std::atomic<int> ticks{0};  // a second per reading: every tenth is past the quiet first second
  constexpr int kThreads = 8;
  constexpr int kPerThread = 20000;
  {
    ProgressReporter progress("needed points", kThreads * kPerThread,
                              ProgressSink([&](std::string_view t) { text += t; },
                                           ProgressStyle::Plain, [&] { return double(ticks++); }));
    std::vector<std::thread> threads;
    for (int t = 0; t < kThreads; ++t)
      threads.emplace_back([&] {
        for (int i = 0; i < kPerThread; ++i) progress.update();
      });
    for (auto& t : threads) t.join();
    progress.done();
  }
  const std::vector<std::string> lines = lines_of(text);
  EXPECT_LE(lines.size(), 10u) << text;
  ASSERT_GE(lines.size(), 1u);
  int previous = -1;
  for (const std::string& line : lines) {
    const int percent = std::stoi(line.substr(std::string("needed points").size()));
    EXPECT_GT(percent, previous) << text;
    previous = percent;
  }
  EXPECT_EQ(previous, 100);
}

TEST(PlainProgressTest, TimeLeftExtrapolatesTheRateSoFar) {
  EXPECT_DOUBLE_EQ(estimated_seconds_left(25, 100, 10.0), 30.0);
  EXPECT_DOUBLE_EQ(estimated_seconds_left(100, 100, 10.0), 0.0);
  EXPECT_LT(estimated_seconds_left(0, 100, 10.0), 0.0);  // unknown before any work
  EXPECT_EQ(format_plain_progress_line("load", 0, 4, 0.2, false),
            "load   0% (0/4) 0.2s elapsed, ? left");
}

}  // namespace plain

}  // namespace
}  // namespace lmm
