#include "apps/bench/bench_info.h"

#include <fmt/format.h>

#include <ctime>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "apps/build_info.h"
#include "core/error.h"
#include "core/json.h"

namespace lmm {
namespace {

std::string cpu_model() {
  std::ifstream info("/proc/cpuinfo");
  for (std::string line; std::getline(info, line);)
    if (line.rfind("model name", 0) == 0) return line.substr(line.find(':') + 2);
  return "unknown CPU";
}

double memory_gib() {
  std::ifstream mem("/proc/meminfo");
  for (std::string line; std::getline(mem, line);)
    if (line.rfind("MemTotal:", 0) == 0) return std::stod(line.substr(9)) / (1024.0 * 1024.0);
  return 0.0;
}

}  // namespace

BenchInfo current_bench_info(const std::string& preset, int threads) {
  BenchInfo info;
  const std::time_t now = std::time(nullptr);
  char date[32];
  std::strftime(date, sizeof date, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&now));
  info.date = date;
  info.preset = preset;
  const BuildInfo& build = build_info();
  info.version = build.version;
  info.commit = build.commit;
  info.build_type = build.build_type;
  info.compiler = build.compiler;
  info.flags = build.flags;
  info.cpu = cpu_model();
  info.hardware_threads = int(std::thread::hardware_concurrency());
  info.threads = threads;
  info.memory_gib = memory_gib();
  return info;
}

void write_bench_info(const std::string& path, const BenchInfo& i) {
  const JsonValue json = make_json_object(
      {{"date", make_json(i.date)},           {"preset", make_json(i.preset)},
       {"version", make_json(i.version)},     {"commit", make_json(i.commit)},
       {"build_type", make_json(i.build_type)}, {"compiler", make_json(i.compiler)},
       {"flags", make_json(i.flags)},         {"cpu", make_json(i.cpu)},
       {"hardware_threads", make_json(i.hardware_threads)}, {"threads", make_json(i.threads)},
       {"memory_gib", make_json(i.memory_gib)}});
  std::ofstream out(path);
  if (!out) throw IoError("cannot write " + path);
  out << json.dump(1) << "\n";
  if (!out) throw IoError("cannot write " + path);
}

std::optional<BenchInfo> read_bench_info(const std::string& path) {
  if (!std::filesystem::exists(path)) return std::nullopt;
  std::ifstream in(path);
  if (!in) throw IoError("cannot read " + path);
  std::stringstream text;
  text << in.rdbuf();
  const JsonValue root = parse_json(text.str(), path);
  const JsonObjectReader reader(root, "bench info",
                                {"date", "preset", "version", "commit", "build_type", "compiler",
                                 "flags", "cpu", "hardware_threads", "threads", "memory_gib"});
  BenchInfo i;
  const auto text_of = [&](const char* key, std::string& field) {
    field = json_string(reader.require(key), key);
  };
  text_of("date", i.date);
  text_of("preset", i.preset);
  text_of("version", i.version);
  text_of("commit", i.commit);
  text_of("build_type", i.build_type);
  text_of("compiler", i.compiler);
  text_of("flags", i.flags);
  text_of("cpu", i.cpu);
  i.hardware_threads = json_int(reader.require("hardware_threads"), "hardware_threads");
  i.threads = json_int(reader.require("threads"), "threads");
  i.memory_gib = json_number(reader.require("memory_gib"), "memory_gib");
  return i;
}

std::string describe_bench_info(const BenchInfo& i) {
  return fmt::format(
      "Measured on {} ({} preset) by {} (commit {}, {} build, {}, flags `{}`) on {}, {} hardware "
      "threads, {:.0f} GiB, rendering with {} threads.",
      i.date, i.preset, i.version, i.commit, i.build_type, i.compiler, i.flags, i.cpu,
      i.hardware_threads, i.memory_gib, i.threads);
}

}  // namespace lmm
