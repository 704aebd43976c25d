// Run statistics: JSON order and nesting, the human summary, and the timer.

#include "core/stats.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstddef>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <thread>

#include "core/error.h"

namespace lmm {
namespace {

namespace fs = std::filesystem;

Stats example_stats() {
  Stats stats;
  stats.set("scene", "cornell").set("triangles", 1234567);
  stats.section("phases").set("parse_s", 0.5).set("render_s", 1.25);
  stats.set("ok", true);
  stats.section("rays").set("camera", std::uint64_t{18446744073709551615ull});
  stats.section("rays").set("shadow", std::size_t{42});  // Same section, appended to.
  return stats;
}

TEST(StatsTest, JsonKeepsInsertionOrderAndNesting) {
  EXPECT_EQ(example_stats().to_json(), R"({
  "scene": "cornell",
  "triangles": 1234567,
  "phases": {
    "parse_s": 0.5,
    "render_s": 1.25
  },
  "ok": true,
  "rays": {
    "camera": 18446744073709551615,
    "shadow": 42
  }
})");
}

TEST(StatsTest, SettingAgainReplacesInPlace) {
  Stats stats;
  stats.set("b", 1).set("a", 2.5).set("b", std::string("two"));
  EXPECT_EQ(stats.to_json(), "{\n  \"b\": \"two\",\n  \"a\": 2.5\n}");
  EXPECT_EQ(stats.size(), 2u);
  EXPECT_DOUBLE_EQ(stats.number("a"), 2.5);
  EXPECT_THROW(stats.number("b"), Error);
  EXPECT_THROW(stats.number("zzz"), Error);
}

TEST(StatsTest, SectionsAndValuesDoNotMix) {
  Stats stats;
  Stats& phases = stats.section("phases");
  stats.set("x", 1);
  // The reference survives further entries.
  for (int i = 0; i < 100; ++i) {
    std::string key = "k";  // Not "k" + to_string(i): GCC 12 warns falsely (-Wrestrict) at -O3.
    key += std::to_string(i);
    stats.set(key, i);
  }
  phases.set("render_s", 2.0);
  ASSERT_NE(stats.find_section("phases"), nullptr);
  EXPECT_DOUBLE_EQ(stats.find_section("phases")->number("render_s"), 2.0);
  EXPECT_EQ(stats.find_section("x"), nullptr);
  EXPECT_THROW(stats.set("phases", 1.0), Error);
  EXPECT_THROW(stats.section("x"), Error);
  EXPECT_THROW(stats.set("", 1.0), Error);
  EXPECT_TRUE(stats.contains("k99"));
}

TEST(StatsTest, CopiesAreDeep) {
  Stats a;
  a.section("s").set("v", 1);
  Stats b = a;
  b.section("s").set("v", 2);
  EXPECT_DOUBLE_EQ(a.find_section("s")->number("v"), 1.0);
  EXPECT_DOUBLE_EQ(b.find_section("s")->number("v"), 2.0);
  a = b;
  EXPECT_DOUBLE_EQ(a.find_section("s")->number("v"), 2.0);
}

TEST(StatsTest, NonFiniteNumbersBecomeNull) {
  Stats stats;
  stats.set("nan", std::numeric_limits<double>::quiet_NaN())
      .set("inf", std::numeric_limits<double>::infinity());
  EXPECT_EQ(stats.to_json(), "{\n  \"nan\": null,\n  \"inf\": null\n}");
}

TEST(StatsTest, SummaryIsAligned) {
  EXPECT_EQ(example_stats().summary(),
            "scene       cornell\n"
            "triangles   1,234,567\n"
            "phases\n"
            "  parse_s   0.5\n"
            "  render_s  1.25\n"
            "ok          yes\n"
            "rays\n"
            "  camera    18,446,744,073,709,551,615\n"
            "  shadow    42\n");
  Stats negative;
  negative.set("delta", -1234).set("small", -12);
  EXPECT_EQ(negative.summary(), "delta  -1,234\nsmall  -12\n");
}

TEST(StatsTest, WritesJsonFiles) {
  const fs::path dir = fs::temp_directory_path() / "lmm_stats_test";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const Stats stats = example_stats();
  stats.write_json(dir / "stats.json");
  std::ifstream in(dir / "stats.json");
  std::stringstream text;
  text << in.rdbuf();
  EXPECT_EQ(text.str(), stats.to_json() + "\n");

  try {
    stats.write_json(dir / "missing" / "stats.json");
    FAIL() << "expected IoError";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find((dir / "missing" / "stats.json").string()),
              std::string::npos)
        << e.what();
  }
  fs::remove_all(dir);
}

TEST(TimerTest, MeasuresElapsedTime) {
  Timer timer;
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  const double t = timer.seconds();
  const std::int64_t ns = timer.nanoseconds();
  EXPECT_GE(t, 0.019);
  EXPECT_LT(t, 5.0);
  EXPECT_GE(ns, 19'000'000);
  EXPECT_LT(ns, 5'000'000'000);
  timer.reset();
  EXPECT_LT(timer.seconds(), t);
  EXPECT_LT(timer.nanoseconds(), ns);
}

}  // namespace
}  // namespace lmm
