#pragma once
// Where and how a bench ran, recorded beside its rows (bench_info.json) when it runs, so that the
// report states the machine, build and date of the measurements, not those of whatever machine
// later turns them into a page.

#include <optional>
#include <string>

namespace lmm {

struct BenchInfo {
  std::string date;        // UTC, ISO 8601, when the bench started
  std::string preset;      // test, quick, full
  std::string version, commit, build_type, compiler, flags;  // apps/build_info.h
  std::string cpu;         // /proc/cpuinfo's model name
  int hardware_threads = 0;
  int threads = 0;         // the worker threads the renders used
  double memory_gib = 0.0;
};

// This machine and binary, now.
BenchInfo current_bench_info(const std::string& preset, int threads);

void write_bench_info(const std::string& path, const BenchInfo& info);
// nullopt when the file is absent (benches from before it existed); Error when malformed.
std::optional<BenchInfo> read_bench_info(const std::string& path);

// One paragraph for the report: "Measured on 2026-12-22 ... by lmm 0.1.0 (commit ...) ...".
std::string describe_bench_info(const BenchInfo& info);

}  // namespace lmm
