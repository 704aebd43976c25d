// The bench's files and timing guards: RFC 4180 cells, bench.csv read by its header (the
// committed results, written before the timing-spread columns, still read), and the meter of
// other processes' load that decides which timings are run again.

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <thread>

#include "apps/bench/bench_info.h"
#include "apps/bench/bench_report.h"
#include "apps/bench/bench_runner.h"
#include "apps/bench/csv.h"
#include "apps/bench/machine_load.h"
#include "core/error.h"

namespace lmm {
namespace {

namespace fs = std::filesystem;

TEST(BenchCsv, FieldsWithCommasAndQuotesRoundTrip) {
  const std::vector<std::string> cells = {"plain", "rtcOccluded1M incoherent, M=256, kt filter",
                                          "say \"hi\"", "", "a,\"b\",c"};
  std::string line;
  for (size_t i = 0; i < cells.size(); ++i) line += (i ? "," : "") + csv_field(cells[i]);
  EXPECT_EQ(csv_field("plain"), "plain");
  EXPECT_EQ(csv_field("x, y"), "\"x, y\"");
  EXPECT_EQ(csv_field("say \"hi\""), "\"say \"\"hi\"\"\"");
  EXPECT_EQ(split_csv_line(line, "t:1"), cells);
  EXPECT_EQ(split_csv_line("a,,b,", "t:1"), (std::vector<std::string>{"a", "", "b", ""}));
}

TEST(BenchCsv, MalformedQuotesAreLocatedErrors) {
  try {
    split_csv_line("a,\"open", "f.csv:7");
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "f.csv:7: unterminated quoted field");
  }
  EXPECT_THROW(split_csv_line("\"x\"y,z", "f.csv:2"), Error);
}

fs::path scratch(const char* name) {
  const fs::path dir = fs::path(LMM_BINARY_DIR) / "bench_files_test";
  fs::create_directories(dir);
  return dir / name;
}

TEST(BenchCsv, RowsRoundTripWithTheirSpreadAndLoad) {
  BenchRow row;
  row.sweep = "model";
  row.scene = "wuson, in glass";  // a comma: quoted, not a new column
  row.method = "lmm";
  row.total_s = 1.5;
  row.total_min_s = 1.25;
  row.total_max_s = 2.0;
  row.others_cpu = 0.031;
  row.reruns = 2;
  const std::string csv = scratch("rows.csv").string();
  write_bench_csv(csv, {row});
  const std::vector<BenchRow> back = read_bench_csv(csv);
  ASSERT_EQ(back.size(), 1u);
  EXPECT_EQ(back[0].scene, row.scene);
  EXPECT_EQ(back[0].total_min_s, 1.25);
  EXPECT_EQ(back[0].total_max_s, 2.0);
  EXPECT_EQ(back[0].others_cpu, 0.031);
  EXPECT_EQ(back[0].reruns, 2);
}

// A bench.csv written before the spread, load and compare columns (the first rows of the one
// committed then): it reads, with them 0.
TEST(BenchCsv, FilesWithoutTheNewerColumnsStillRead) {
  const std::vector<BenchRow> rows = read_bench_csv(
      std::string(LMM_SOURCE_DIR) + "/tests/apps/data/bench_before_spread_columns.csv");
  ASSERT_EQ(rows.size(), 4u);
  for (const BenchRow& r : rows) {
    EXPECT_GT(r.total_s, 0.0) << r.scene;
    EXPECT_EQ(r.total_max_s, 0.0);
    EXPECT_EQ(r.reruns, 0);
  }
}

TEST(BenchCsv, BadHeadersAndCellsNameTheirPlace) {
  const std::string csv = scratch("bad.csv").string();
  std::ofstream(csv) << "sweep,scene,colour\n";
  try {
    read_bench_csv(csv);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(":1: not a bench CSV (unknown column 'colour')"),
              std::string::npos)
        << e.what();
  }
  BenchRow row;
  write_bench_csv(csv, {row});
  std::ifstream in(csv);
  std::string header, line;
  std::getline(in, header);
  std::getline(in, line);
  in.close();
  std::string bad_line = line;
  bad_line.replace(bad_line.find(",0,"), 3, ",x,");
  std::ofstream(csv) << header << "\n" << line << "\n" << bad_line << "\n";
  try {
    read_bench_csv(csv);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(":3: bad value 'x' in column"), std::string::npos)
        << e.what();
  }
}

// The page states the machine and build the bench recorded, not the one the report runs on.
TEST(BenchInfo, TheReportStatesTheRecordedMachineAndBuild) {
  BenchInfo info = current_bench_info("quick", 2);
  EXPECT_FALSE(info.commit.empty());
  EXPECT_FALSE(info.compiler.empty());
  EXPECT_NE(info.flags.find("-ffp-contract=off"), std::string::npos) << info.flags;
  info.cpu = "Imaginary CPU 9000";
  info.commit = "0123456789ab";
  const std::string path = scratch("bench_info.json").string();
  write_bench_info(path, info);
  const std::optional<BenchInfo> back = read_bench_info(path);
  ASSERT_TRUE(back);
  EXPECT_EQ(back->cpu, info.cpu);
  EXPECT_EQ(back->date, info.date);
  EXPECT_EQ(back->threads, 2);
  EXPECT_FALSE(read_bench_info(scratch("absent.json").string()));

  BenchRow rrta;
  rrta.sweep = "lights";
  rrta.scene = "s";
  rrta.method = "rrta";
  rrta.lights = 4;
  rrta.total_s = rrta.total_min_s = rrta.total_max_s = 1.0;
  ReportOptions o;
  o.out_dir = scratch("report").string();
  o.gnuplot = "false";
  o.info = back;
  std::ifstream page(write_report({rrta}, o).markdown);
  const std::string text((std::istreambuf_iterator<char>(page)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("on Imaginary CPU 9000, "), std::string::npos);
  EXPECT_NE(text.find("commit 0123456789ab"), std::string::npos);
}

// A child process spinning for most of the interval is another process's load: the meter sees
// at least most of one CPU's share (other processes on the machine can only add to it).
TEST(MachineLoad, SeesOtherProcessesButNotItself) {
  using namespace std::chrono;
  const auto spin = [](milliseconds d) {
    const auto end = steady_clock::now() + d;
    volatile double x = 0;
    while (steady_clock::now() < end) x = x + 1.0;
  };
  const double cpus = double(std::max(1u, std::thread::hardware_concurrency()));
  const MachineLoadMeter with_child;
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    spin(milliseconds(400));
    _exit(0);
  }
  std::this_thread::sleep_for(milliseconds(420));
  int status = 0;
  waitpid(child, &status, 0);
  const double seen = with_child.others_fraction();
  EXPECT_GT(seen, 0.7 * (400.0 / 420.0) / cpus) << "others' share of the machine: " << seen;
  EXPECT_LE(seen, 1.0);
}

}  // namespace
}  // namespace lmm
