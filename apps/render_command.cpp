// lmm render: scene in, EXR + PNG preview out, with a summary of what it cost.

#include <tbb/global_control.h>
#include <tbb/info.h>

#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <type_traits>
#include <vector>

#include "accel/ray_tracer.h"
#include "apps/commands.h"
#include "core/error.h"
#include "core/image_io.h"
#include "core/progress.h"
#include "core/scene_loader.h"
#include "core/stats.h"
#include "integrators/integrator.h"
#include "integrators/tile_renderer.h"

namespace lmm {

namespace {

struct RenderArgs {
  std::string scene_path;
  std::string output;
  std::string method = "rrta";
  std::string shadows = "straight";
  std::string resolution;
  int spp = 0;
  int threads = 0;
  std::string stats_json;
  std::vector<std::string> defines;
  std::vector<std::string> aovs;
  double step = 0.0;
  double radius_factor = 0.0;
  std::string light_mesh_cache;
  bool no_progress = false;
  bool quiet = false;
};

// --res, --spp, --step and --radius-factor are shorthands for -D overrides, so that they are
// validated (and reported) exactly like the scene values they replace.
std::vector<std::string> overrides_from(const RenderArgs& args) {
  std::vector<std::string> overrides = args.defines;
  if (!args.resolution.empty()) {
    int w = 0, h = 0;
    char extra = 0;
    if (std::sscanf(args.resolution.c_str(), "%dx%d%c", &w, &h, &extra) != 2 || w <= 0 || h <= 0)
      throw UsageError("--res expects WIDTHxHEIGHT with positive integers, e.g. 1280x720; got '" +
                       args.resolution + "'");
    overrides.push_back("camera.resolution=[" + std::to_string(w) + "," + std::to_string(h) + "]");
  }
  if (args.spp > 0) overrides.push_back("render.spp=" + std::to_string(args.spp));
  if (args.step > 0.0) overrides.push_back("light_mesh.step=" + std::to_string(args.step));
  if (args.radius_factor > 0.0)
    overrides.push_back("light_mesh.radius_factor=" + std::to_string(args.radius_factor));
  return overrides;
}

std::string default_output(const Scene& scene, const std::string& method) {
  return (std::filesystem::path("out") / (scene.name + "_" + method + ".exr")).string();
}

void run_render(const RenderArgs& args) {
  const Timer total_timer;
  Stats stats;
  std::unique_ptr<tbb::global_control> thread_limit;
  if (args.threads > 0)
    thread_limit = std::make_unique<tbb::global_control>(
        tbb::global_control::max_allowed_parallelism, size_t(args.threads));
  const int threads = int(tbb::global_control::active_value(
      tbb::global_control::max_allowed_parallelism));
  const ShadowMode shadows = parse_shadow_mode(args.shadows);
  const bool progress = !args.no_progress && !args.quiet && stderr_is_terminal();

  Timer timer;
  SceneLoadOptions load_options;
  load_options.overrides = overrides_from(args);
  const Scene scene = load_scene(args.scene_path, load_options);
  const double parse_s = timer.seconds();

  timer = Timer();
  AccelOptions accel_options;
  accel_options.threads = args.threads;
  const std::unique_ptr<RayTracer> tracer = make_embree_tracer(scene, accel_options);
  const double build_s = timer.seconds();

  IntegratorSettings settings;
  settings.shadows = shadows;
  settings.light_mesh = scene.light_mesh;
  settings.light_mesh_cache = args.light_mesh_cache;
  settings.progress = progress;
  const std::unique_ptr<Integrator> integrator =
      make_integrator(args.method, scene, *tracer, settings);

  // The settings go both into the summary and into the EXR header.
  ImageMetadata metadata;
  auto record = [&](const char* key, auto value) {
    stats.set(key, value);
    if constexpr (std::is_same_v<decltype(value), std::string>) metadata.set(key, value);
    else metadata.set(key, double(value));
  };
  record("scene", scene.name);
  record("scene_file", scene.source_path);
  record("method", integrator->name());
  record("shadows", std::string(to_string(shadows)));
  record("width", int64_t(scene.camera.width));
  record("height", int64_t(scene.camera.height));
  record("spp", int64_t(scene.render.samples_per_pixel));
  record("max_depth", int64_t(scene.render.max_depth));
  record("min_weight", scene.render.min_weight);
  record("threads", int64_t(threads));
  record("triangles", uint64_t(scene.triangle_count()));
  record("spheres", uint64_t(scene.spheres.size()));
  record("lights", uint64_t(scene.lights.size()));

  timer = Timer();
  integrator->prepare(stats);
  const double prepare_s = timer.seconds();

  TileRenderOptions render_options;
  render_options.progress = progress;
  for (const std::string& aov : args.aovs) {
    if (aov == "depth") render_options.aov_depth = true;
    else if (aov == "normal") render_options.aov_normal = true;
    else if (aov == "shadow_rays") render_options.aov_shadow_rays = true;
    else throw UsageError("unknown AOV '" + aov + "' (known: depth, normal, shadow_rays)");
  }
  const TileRenderResult result =
      render_tiles(scene, *tracer, integrator->direct_lighting(), render_options);

  Stats& phases = stats.section("phases");
  phases.set("parse_s", parse_s);
  phases.set("bvh_build_s", build_s);
  phases.set("preprocess_s", prepare_s);
  phases.set("render_s", result.seconds);
  const RenderCounters& c = result.counters;
  Stats& rays = stats.section("rays");
  rays.set("primary", c.primary_rays);
  rays.set("reflection", c.reflection_rays);
  rays.set("refraction", c.refraction_rays);
  rays.set("shadow", c.shadow_rays);
  rays.set("light_mesh_segments", c.segment_tests);
  rays.set("total", c.rays_traced());
  rays.set("render_mrays_per_s", result.seconds > 0 ? c.rays_traced() / result.seconds * 1e-6 : 0.0);
  Stats& shading = stats.section("shading");
  shading.set("points", c.shading_points);
  if (c.interpolation_points + c.lattice_fallbacks > 0) {
    const uint64_t lattice_points = c.shading_points - c.lattice_fallbacks;
    shading.set("lattice_fallbacks", c.lattice_fallbacks);
    shading.set("fallback_fraction",
                c.shading_points ? double(c.lattice_fallbacks) / double(c.shading_points) : 0.0);
    shading.set("mean_interpolation_set",
                lattice_points ? double(c.interpolation_points) / double(lattice_points) : 0.0);
  }

  const std::string output = args.output.empty() ? default_output(scene, args.method) : args.output;
  const std::filesystem::path out_dir = std::filesystem::path(output).parent_path();
  if (!out_dir.empty()) std::filesystem::create_directories(out_dir);
  timer = Timer();
  metadata.set("parse_s", parse_s);
  metadata.set("bvh_build_s", build_s);
  metadata.set("preprocess_s", prepare_s);
  metadata.set("render_s", result.seconds);
  metadata.set("rays_total", double(c.rays_traced()));
  write_exr(output, result.image, metadata);
  const std::string preview = preview_path_for(output);
  write_png_preview(preview, result.image);
  phases.set("write_s", timer.seconds());
  phases.set("total_s", total_timer.seconds());
  stats.set("output", output);
  stats.set("preview", preview);

  if (!args.stats_json.empty()) stats.write_json(args.stats_json);
  if (!args.quiet) std::printf("%s", stats.summary().c_str());
}

}  // namespace

CLI::App* add_render_command(CLI::App& root) {
  auto args = std::make_shared<RenderArgs>();
  CLI::App* cmd = root.add_subcommand(
      "render", "Render a scene (.json scene file or an .obj model) to an EXR and a PNG preview");
  cmd->add_option("scene", args->scene_path, "Scene file (.json) or OBJ model (.obj)")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("-o,--output", args->output,
                  "Output EXR path; the PNG preview is written beside it "
                  "(default: out/<scene>_<method>.exr)");
  cmd->add_option("--method", args->method, "Rendering method: rrta (Whitted ray tracing)")
      ->capture_default_str();
  cmd->add_option("--shadows", args->shadows,
                  "Shadow paths: straight (product of kt along the segment) or refracted")
      ->capture_default_str();
  cmd->add_option("--res", args->resolution, "Resolution WIDTHxHEIGHT (overrides the scene)");
  cmd->add_option("--spp", args->spp, "Samples per pixel on a stratified grid")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--threads", args->threads, "Worker threads (default: all cores)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--stats-json", args->stats_json, "Write the run summary as JSON to this file");
  cmd->add_option("-D,--define", args->defines,
                  "Override a scene value by its dotted path, e.g. -D lights.0.intensity=[50,50,50]");
  cmd->add_option("--aov", args->aovs, "Extra EXR channels: depth, normal, shadow_rays")
      ->delimiter(',');
  cmd->add_option("--step", args->step, "Light-mesh lattice step h (LMM)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--radius-factor", args->radius_factor,
                  "Interpolation radius factor kl, r = kl*h (LMM; at least sqrt(3)/2)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--light-mesh-cache", args->light_mesh_cache,
                  "Read the preprocessed light mesh from this file when it matches, else write it");
  cmd->add_flag("--no-progress", args->no_progress, "No progress line on stderr");
  cmd->add_flag("-q,--quiet", args->quiet, "Print nothing but errors");
  cmd->callback([args] { run_render(*args); });
  return cmd;
}

}  // namespace lmm
