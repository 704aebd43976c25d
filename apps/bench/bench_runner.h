#pragma once
// `lmm bench`: sweeps that time RRTA against LMM as the problem grows (lights, triangles,
// resolution), LMM's error-against-time frontier over (h, kl), in both shadow modes, a real model
// and the target configurations. Every LMM
// row carries its error against the RRTA render of the same scene, lights, resolution and shadow
// mode. Timings are medians of several runs in one process, the two methods interleaved (and
// their order alternated) so that drift of the machine hits both.

#include <functional>
#include <string>
#include <vector>

#include "core/scene.h"
#include "integrators/integrator.h"

namespace lmm {

// One row of the bench output (CSV and JSON columns in this order).
struct BenchRow {
  std::string sweep;   // one of bench_sweep_names()
  std::string scene;
  std::string method;  // rrta, lmm (the paper's mean), lmm-smooth, rrta-sampled
  std::string shadows; // straight, refracted
  uint64_t triangles = 0;
  uint64_t lights = 0;
  int width = 0, height = 0;
  double step = 0.0, kl = 0.0;  // LMM only (0 for RRTA)
  double load_s = 0.0;          // scene parse + mesh load (generated scenes: from the files)
  double build_s = 0.0;         // BVH build
  double preprocess_s = 0.0;    // light mesh (LMM), path wavefronts (refracted)
  double render_s = 0.0;
  double total_s = 0.0;         // build + preprocess + render
  uint64_t rays = 0;            // every ray and segment traced while rendering
  uint64_t segments = 0;        // LMM's light-mesh segments (part of rays)
  double rmse = 0.0, rel_mse = 0.0, psnr_db = 0.0, max_err = 0.0;  // against RRTA (RRTA: 0)
  uint64_t peak_rss_bytes = 0;  // peak resident memory during this method's runs (see below)
  int repeats = 0;              // runs the median is over
  uint64_t intersect_rays = 0;  // closest-hit rays of the render: primary, reflected, refracted
  uint64_t shadow_rays = 0;     // point-light shadow rays of the render (RRTA, LMM's fallback)
  uint64_t lattice_points = 0;  // LMM: the light mesh's stored points (0 for RRTA)
  // The spread of the repetitions behind each median above (build, preprocess, render, total).
  double build_min_s = 0.0, build_max_s = 0.0, preprocess_min_s = 0.0, preprocess_max_s = 0.0;
  double render_min_s = 0.0, render_max_s = 0.0, total_min_s = 0.0, total_max_s = 0.0;
  // The largest fraction of the machine other processes used during a kept repetition
  // (apps/bench/machine_load.h), and how many disturbed repetitions were run again.
  double others_cpu = 0.0;
  int reruns = 0;
  int light_samples = 0;  // rrta-sampled: K shadow rays per shading point (0: every light)
  int frames = 0;         // sweep frames: the orbit's frames (times summed over them)
};

// The raw Embree rate of one ray kind on one bench scene (accel/raw_throughput.h).
struct BenchLimit {
  std::string scene;
  std::string kind;    // primary, shadow, shadow+kt, segment
  std::string method;  // the Embree call
  double mrays_per_s = 0.0;
};

enum class BenchPreset {
  Test,   // seconds: two light counts at 48x27, the CI test of bench and report
  Quick,  // under 5 minutes on 2 cores
  Full,   // the committed results (docs/results/README.md gives its duration)
};
BenchPreset parse_bench_preset(const std::string& name);  // throws UsageError

struct BenchOptions {
  BenchPreset preset = BenchPreset::Quick;
  std::vector<std::string> sweeps;  // empty: every sweep of the preset
  int repeats = 0;                  // 0: the preset's
  std::string scenes_dir = "scenes/paper";
  // The real model of the `model` sweep (Wuson from Debian's assimp-testmodels); the sweep is
  // skipped with a note when the scene or a mesh file it names is missing.
  std::string model_scene = "scenes/models/wuson.json";
  // Generated meshes go here, and the contact sheets of the representative configurations
  // (sheets/*.png, apps/bench/bench_sheets.h) with their renders (images/*.exr).
  std::string work_dir = "out/bench";
  std::function<void(const std::string&)> progress;  // one line per configuration
  // Also measure the raw Embree limit on the largest scene of the lights and triangles sweeps
  // (the presets other than test do).
  bool limits = true;
};

struct BenchResult {
  std::vector<BenchRow> rows;
  std::vector<BenchLimit> limits;
  std::vector<std::string> sheets;  // paths of the contact sheets written
  std::vector<std::string> notes;   // one line per skipped sweep or unlabelled sheet
};

std::vector<std::string> bench_sweep_names();

// Runs the sweeps; rows come in sweep order, RRTA before LMM within a configuration.
BenchResult run_bench(const BenchOptions& options);

void write_bench_csv(const std::string& path, const std::vector<BenchRow>& rows);
void write_bench_json(const std::string& path, const std::vector<BenchRow>& rows);
// Reads what write_bench_csv wrote. Throws IoError, or Error naming the line of a bad row.
std::vector<BenchRow> read_bench_csv(const std::string& path);
void write_limits_csv(const std::string& path, const std::vector<BenchLimit>& limits);
std::vector<BenchLimit> read_limits_csv(const std::string& path);

// The process's peak resident set size in bytes since the last reset_peak_rss() (Linux:
// VmHWM, reset through /proc/self/clear_refs; elsewhere the peak since start, 0 if unknown).
uint64_t peak_rss_bytes();
void reset_peak_rss();

}  // namespace lmm
