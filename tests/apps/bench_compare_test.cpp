// The report's comparison tables on rows with known answers: the best error within each time
// budget, the time to reach the default LMM's error, and which configurations the sampling
// baseline wins.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "apps/bench/bench_report.h"

namespace lmm {
namespace {

namespace fs = std::filesystem;

BenchRow row(const std::string& scene, const std::string& method, double seconds, double rmse,
             int k = 0, double step = 0.0) {
  BenchRow r;
  r.sweep = "compare";
  r.scene = scene;
  r.method = method;
  r.shadows = "straight";
  r.lights = 16;
  r.width = 64;
  r.height = 36;
  r.total_s = seconds;
  r.rmse = rmse;
  r.rel_mse = rmse * rmse;
  r.light_samples = k;
  r.step = step;
  r.kl = step > 0 ? 1.5 : 0.0;
  return r;
}

TEST(BenchCompare, EqualTimeAndEqualErrorTablesPickTheRightSettings) {
  const std::vector<BenchRow> rows = {
      // LMM wins: at 1 s its best is 0.005 against 0.008; at 0.25 s 0.01 against 0.05.
      row("a", "rrta", 1.0, 0.0),
      row("a", "lmm-smooth", 0.2, 0.01, 0, 0.15),
      row("a", "lmm-smooth", 0.5, 0.005, 0, 0.075),
      row("a", "rrta-sampled", 0.1, 0.05, 1),
      row("a", "rrta-sampled", 0.3, 0.02, 2),
      row("a", "rrta-sampled", 0.8, 0.008, 4),  // reaches LMM's 0.01, in 0.8 s against 0.2
      // Sampling wins at 2 s (0.003 against 0.006) and reaches LMM's 0.006 in 0.9 s (K 8).
      row("b", "rrta", 2.0, 0.0),
      row("b", "lmm-smooth", 1.2, 0.006, 0, 0.15),
      row("b", "rrta-sampled", 0.9, 0.005, 8),
      row("b", "rrta-sampled", 1.9, 0.003, 16),
      // Nothing but LMM reaches 0.001.
      row("c", "rrta", 3.0, 0.0),
      row("c", "lmm-smooth", 1.0, 0.001, 0, 0.15),
      row("c", "rrta-sampled", 0.5, 0.01, 4),
  };
  ReportOptions o;
  o.out_dir = (fs::path(LMM_BINARY_DIR) / "bench_compare_test").string();
  o.gnuplot = "false";
  std::ifstream in(write_report(rows, o).markdown);
  const std::string page((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  for (const char* line : {
           "| a (straight shadows) | exact RRTA's time | 1.000 | 0.0050 | 0.0080 | LMM |",
           "| a (straight shadows) | a quarter of it | 0.250 | 0.0100 | 0.0500 | LMM |",
           "| b (straight shadows) | exact RRTA's time | 2.000 | 0.0060 | 0.0030 | sampled |",
           "| b (straight shadows) | a quarter of it | 0.500 | - | - | - |",
           "| a (straight shadows) | 0.0100 | 1.000 | 0.200 | 0.800 (4) | LMM |",
           "| b (straight shadows) | 0.0060 | 2.000 | 1.200 | 0.900 (8) | sampled |",
           "| c (straight shadows) | 0.0010 | 3.000 | 1.000 | not reached | LMM |",
           "the sampling baseline has a lower error than LMM on 1 of 3 compared "
           "configurations: b (straight shadows)."})
    EXPECT_NE(page.find(line), std::string::npos) << line << "\n" << page;
}

}  // namespace
}  // namespace lmm
