// `lmm bench` and `lmm report`: the sweeps of apps/bench/bench_runner.h into CSV and JSON, and
// those into the Markdown page with plots of apps/bench/bench_report.h.

#include <fmt/format.h>
#include <tbb/task_arena.h>

#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "apps/bench/bench_report.h"
#include "apps/bench/bench_runner.h"
#include "apps/commands.h"
#include "core/stats.h"

namespace lmm {

namespace {

struct BenchArgs {
  bool quick = false, full = false;
  std::string preset;
  std::vector<std::string> sweeps;
  int repeats = 0;
  std::string out_dir = "out/bench";
  std::string scenes_dir = "scenes/paper";
  std::string model_scene = "scenes/models/wuson.json";
  bool quiet = false;
};

void run_bench_command(const BenchArgs& args) {
  BenchOptions o;
  if (args.quick && args.full) throw UsageError("--quick and --full exclude each other");
  o.preset = args.full ? BenchPreset::Full : BenchPreset::Quick;
  if (!args.preset.empty()) o.preset = parse_bench_preset(args.preset);
  o.sweeps = args.sweeps;
  o.repeats = args.repeats;
  o.scenes_dir = args.scenes_dir;
  o.model_scene = args.model_scene;
  o.work_dir = args.out_dir;
  if (!args.quiet)
    o.progress = [](const std::string& line) { std::fprintf(stderr, "%s\n", line.c_str()); };
  std::filesystem::create_directories(args.out_dir);
  const char* preset_name = o.preset == BenchPreset::Full    ? "full"
                            : o.preset == BenchPreset::Quick ? "quick"
                                                             : "test";
  write_bench_info(args.out_dir + "/bench_info.json",
                   current_bench_info(preset_name, tbb::this_task_arena::max_concurrency()));
  const Timer timer;
  const BenchResult result = run_bench(o);
  const std::vector<BenchRow>& rows = result.rows;
  const std::string csv = args.out_dir + "/bench.csv", json = args.out_dir + "/bench.json";
  write_bench_csv(csv, rows);
  write_bench_json(json, rows);
  if (!result.limits.empty()) write_limits_csv(args.out_dir + "/limits.csv", result.limits);
  // Even when quiet: a skipped sweep is missing from the page, and this says why.
  for (const std::string& note : result.notes)
    std::fprintf(stderr, "lmm: note: %s\n", note.c_str());
  if (!args.quiet)
    std::printf("%zu rows in %.1f s -> %s, %s; %zu contact sheets in %s/sheets\n", rows.size(),
                timer.seconds(), csv.c_str(), json.c_str(), result.sheets.size(),
                args.out_dir.c_str());
}

struct ReportArgs {
  std::string input = "out/bench/bench.csv";
  // Never the committed docs/results/ unless asked (`-o docs/results` after `lmm bench --full`).
  std::string out_dir = "out/report";
  std::string gnuplot = "gnuplot";
  bool quiet = false;
};

void run_report_command(ReportArgs args) {
  // The bench's output folder stands for the bench.csv in it (`lmm report -i out/bench`).
  if (std::filesystem::is_directory(args.input))
    args.input = (std::filesystem::path(args.input) / "bench.csv").string();
  const std::vector<BenchRow> rows = read_bench_csv(args.input);
  ReportOptions o;
  const std::filesystem::path limits =
      std::filesystem::path(args.input).parent_path() / "limits.csv";
  if (std::filesystem::exists(limits)) o.limits = read_limits_csv(limits.string());
  const std::filesystem::path info =
      std::filesystem::path(args.input).parent_path() / "bench_info.json";
  o.info = read_bench_info(info.string());
  o.out_dir = args.out_dir;
  o.sheets_dir = (std::filesystem::path(args.input).parent_path() / "sheets").string();
  o.images_dir = (std::filesystem::path(args.input).parent_path() / "images").string();
  o.source = "`" + args.input + "` (" + std::to_string(rows.size()) + " rows)";
  o.gnuplot = args.gnuplot;
  const ReportResult r = write_report(rows, o);
  // The page names its rows "beside it": so they are, wherever it is written.
  for (const std::filesystem::path& source : {std::filesystem::path(args.input), limits, info}) {
    const std::filesystem::path copy = std::filesystem::path(args.out_dir) / source.filename();
    if (std::filesystem::exists(source) &&
        !(std::filesystem::exists(copy) && std::filesystem::equivalent(source, copy)))
      std::filesystem::copy_file(source, copy, std::filesystem::copy_options::overwrite_existing);
  }
  for (const std::string& w : r.warnings) std::fprintf(stderr, "lmm: warning: %s\n", w.c_str());
  if (!args.quiet)
    std::printf("%s and %s (%zu plot files, %zu contact sheets)\n", r.markdown.c_str(),
                r.html.c_str(), r.plots.size(), r.sheets.size());
}

}  // namespace

CLI::App* add_bench_command(CLI::App& root) {
  auto args = std::make_shared<BenchArgs>();
  CLI::App* cmd = root.add_subcommand(
      "bench",
      "Time RRTA against LMM over sweeps of lights, triangles, resolution and (h, kl), "
      "a real model and the targets; write bench.csv, bench.json and contact sheets");
  cmd->add_flag("--quick", args->quick, "The quick preset (under 5 minutes on 2 cores; default)");
  cmd->add_flag("--full", args->full, "The full preset (the committed results)");
  cmd->add_option("--preset", args->preset, "test, quick or full");
  cmd->add_option(
         "--sweep", args->sweeps,
         "Only these sweeps: lights, refracted, resolution, frontier, triangles, model, "
         "target, target_closeup, target_large (the targets: --full only), compare, crossover, "
         "frames")
      ->delimiter(',');
  cmd->add_option("--repeats", args->repeats, "Runs per timing (the median is reported)")
      ->check(CLI::Range(1, 1000));
  cmd->add_option("-o,--output-dir", args->out_dir,
                  "Where bench.csv, bench.json, generated scenes, sheets/ and images/ go")
      ->capture_default_str();
  cmd->add_option("--scenes", args->scenes_dir, "Folder of the paper's scenes")
      ->capture_default_str()
      ->check(CLI::ExistingDirectory);
  cmd->add_option("--model-scene", args->model_scene,
                  "The real model of the model sweep (skipped with a note if its files are "
                  "missing)")
      ->capture_default_str();
  cmd->add_flag("-q,--quiet", args->quiet, "No progress lines");
  cmd->callback([args] { run_bench_command(*args); });
  return cmd;
}

CLI::App* add_report_command(CLI::App& root) {
  auto args = std::make_shared<ReportArgs>();
  CLI::App* cmd = root.add_subcommand(
      "report",
      "Turn bench.csv into a page (README.md, in out/report by default) with tables, "
      "plots (gnuplot) and the bench's contact sheets");
  cmd->add_option("-i,--input", args->input,
                  "The bench rows, or the bench's output folder holding them")
      ->capture_default_str();
  cmd->add_option("-o,--output-dir", args->out_dir,
                  "Where README.md, plots/ and sheets/ (copied from the input's folder) go")
      ->capture_default_str();
  cmd->add_option("--gnuplot", args->gnuplot, "The gnuplot program")->capture_default_str();
  cmd->add_flag("-q,--quiet", args->quiet, "Print nothing but errors");
  cmd->callback([args] { run_report_command(*args); });
  return cmd;
}

}  // namespace lmm
