// lmm embree-limit: the raw Embree ray rates on this machine for the ray kinds lmm traces, the
// ceiling against which `lmm render` timings are judged.

#include <fmt/core.h>

#include <cstdio>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "accel/raw_throughput.h"
#include "apps/cli_options.h"
#include "apps/commands.h"
#include "core/error.h"
#include "core/json.h"
#include "core/scene_loader.h"

namespace lmm {

namespace {

struct EmbreeLimitArgs {
  std::string scene_path;
  int threads = 0;
  std::string json_path;
  double seconds = 1.0;
  std::string resolution;
  bool filter_all = false;
  std::vector<std::string> defines;
};

void print_report(const RawThroughputReport& r) {
  fmt::print("scene \"{}\": {} triangles, {} spheres, {} lights; {}x{} primary rays, {} threads\n",
             r.scene, r.triangles, r.spheres, r.lights, r.width, r.height, r.threads);
  fmt::print("BVH build (quality MEDIUM): {:.3f} s; kt filter on {} meshes\n", r.build_seconds,
             r.filtered_meshes);
  fmt::print("shadow rays and segments start at {} primary hits; segments are {:.4g} long\n",
             r.primary_hits, r.segment_length);
  if (r.shadow_ray_stride > 1)
    fmt::print("shadow rays: every {}th (pixel, light) pair, to bound their memory\n",
               r.shadow_ray_stride);
  fmt::print("\n");
  // "idle est." scales the per-CPU-second rate to all threads: the wall-clock rate this machine
  // would give without other load (the two agree on an idle machine).
  fmt::print("{:<10} {:<46} {:>9} {:>10} {:>12} {:>6}\n", "rays", "Embree call", "Mrays/s",
             "idle est.", "rays", "hit");
  for (const RawThroughputResult& x : r.results)
    fmt::print("{:<10} {:<46} {:>9.2f} {:>10.2f} {:>12} {:>6.3f}\n", x.kind, x.method,
               x.mrays_per_second(), x.mrays_per_cpu_second() * r.threads, x.rays, x.hit_fraction);
  fmt::print("\ntotal {:.1f} s\n", r.total_seconds);
}

void write_json(const RawThroughputReport& r, const std::string& path) {
  JsonValue results = JsonValue::make_array();
  for (const RawThroughputResult& x : r.results)
    results.append(make_json_object({{"kind", make_json(x.kind)},
                                     {"method", make_json(x.method)},
                                     {"rays", make_json(x.rays)},
                                     {"seconds", make_json(x.seconds)},
                                     {"mrays_per_second", make_json(x.mrays_per_second())},
                                     {"cpu_seconds", make_json(x.cpu_seconds)},
                                     {"mrays_per_cpu_second", make_json(x.mrays_per_cpu_second())},
                                     {"hit_fraction", make_json(x.hit_fraction)}}));
  const JsonValue j = make_json_object({{"scene", make_json(r.scene)},
                                        {"triangles", make_json(r.triangles)},
                                        {"spheres", make_json(r.spheres)},
                                        {"lights", make_json(r.lights)},
                                        {"width", make_json(r.width)},
                                        {"height", make_json(r.height)},
                                        {"threads", make_json(r.threads)},
                                        {"filtered_meshes", make_json(r.filtered_meshes)},
                                        {"build_seconds", make_json(r.build_seconds)},
                                        {"primary_hits", make_json(r.primary_hits)},
                                        {"segment_length", make_json(r.segment_length)},
                                        {"shadow_ray_stride", make_json(r.shadow_ray_stride)},
                                        {"total_seconds", make_json(r.total_seconds)},
                                        {"results", std::move(results)}});
  std::ofstream out(path);
  if (!out) throw IoError("cannot write '" + path + "'");
  out << j.dump(2) << '\n';
  if (!out) throw IoError("error writing '" + path + "'");
}

void run_embree_limit(const EmbreeLimitArgs& args) {
  SceneLoadOptions load;
  load.overrides = args.defines;
  if (!args.resolution.empty()) load.overrides.push_back(resolution_override(args.resolution));
  const Scene scene = load_scene(args.scene_path, load);

  RawThroughputOptions options;
  options.threads = args.threads;
  options.seconds_per_kind = args.seconds;
  options.filter_all_meshes = args.filter_all;
  std::fprintf(stderr, "embree-limit: measuring each ray kind for at least %.2g s...\n",
               args.seconds);
  const RawThroughputReport report = measure_raw_throughput(scene, options);
  print_report(report);
  if (!args.json_path.empty()) write_json(report, args.json_path);
}

}  // namespace

CLI::App* add_embree_limit_command(CLI::App& root) {
  auto args = std::make_shared<EmbreeLimitArgs>();
  CLI::App* cmd = root.add_subcommand(
      "embree-limit",
      "Measure raw Embree ray rates (primary rays, shadow rays with and without the kt filter, "
      "short segments) on a scene: the limit a renderer can reach on this machine");
  cmd->add_option("scene", args->scene_path, "Scene file (.json) or OBJ model (.obj)")->required();
  cmd->add_option("--threads", args->threads, "Worker threads (default: all cores)")
      ->check(non_negative_number());
  cmd->add_option("--json", args->json_path, "Also write the report as JSON to this file");
  cmd->add_option("--seconds", args->seconds, "Time spent on each ray kind (default 1)")
      ->check(positive_number());
  cmd->add_option("--res", args->resolution, "Resolution WIDTHxHEIGHT (overrides the scene)");
  cmd->add_flag("--filter-all", args->filter_all,
                "Put the kt filter on every mesh for the filtered shadow rays (worst case)");
  cmd->add_option("-D,--define", args->defines,
                  "Override a scene value before loading, e.g. -D camera.fov=30");
  cmd->callback([args] { run_embree_limit(*args); });
  return cmd;
}

}  // namespace lmm
