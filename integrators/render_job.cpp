#include "integrators/render_job.h"

#include <tbb/global_control.h>

#include <memory>

#include "integrators/light_path_setup.h"

namespace lmm {

RenderJobResult run_render_job(const Scene& scene, const IntegratorSettings& settings,
                               const RenderJobOptions& options) {
  RenderJobResult out;
  Stats& stats = out.stats;
  SettingsRecord record(stats, out.metadata);

  AccelOptions accel = options.accel;
  if (!accel.progress) accel.progress = options.progress;
  TileRenderOptions tiles = options.tiles;
  if (!tiles.progress) tiles.progress = options.progress;

  Timer timer;
  const std::unique_ptr<RayTracer> tracer = make_embree_tracer(scene, accel);
  out.build_seconds = timer.seconds();
  IntegratorContext context;
  context.warn = options.warn;
  context.force = options.force;
  context.progress = options.progress;
  RenderDistribution* const distribution = options.distribution;
  if (distribution) {
    context.light_mesh_share = distribution->light_mesh_share();
    tiles.renders_tile = [distribution](size_t tile) { return distribution->renders_tile(tile); };
    context.renders_tile = tiles.renders_tile;
  }
  const std::unique_ptr<Integrator> integrator = make_integrator(scene, *tracer, settings, context);

  record.set("scene", scene.name);
  record.set("scene_file", scene.source_path);
  record.set("method", integrator->name());
  record.set("shadows", to_string(settings.shadows));
  if (settings.shadows == ShadowMode::Refracted)
    record.set("caustic_weight", to_string(settings.caustic_weight));
  record.set("width", int64_t(scene.camera.width));
  record.set("height", int64_t(scene.camera.height));
  record.set("spp", int64_t(scene.render.samples_per_pixel));
  record.set("max_depth", int64_t(scene.render.max_depth));
  record.set("min_weight", scene.render.min_weight);
  record.set(
      "threads",
      int64_t(tbb::global_control::active_value(tbb::global_control::max_allowed_parallelism)));
  // As rendered, and as stored: instancing stores a repeated mesh once.
  record.set("triangles", uint64_t(scene.triangle_count()));
  record.set("stored_triangles", uint64_t(scene.stored_triangle_count()));
  if (!scene.instances.empty()) record.set("instances", uint64_t(scene.instances.size()));
  record.set("spheres", uint64_t(scene.spheres.size()));
  record.set("lights", uint64_t(scene.lights.size()));
  integrator->record_settings(record);

  timer.reset();
  integrator->prepare(stats);
  out.prepare_seconds = timer.seconds();

  if (!tiles.replay_hits) tiles.replay_hits = integrator->traced_hits();
  TileRenderResult result = render_tiles(scene, *tracer, integrator->direct_lighting(), tiles);
  if (distribution)
    distribution->gather(result,
                         image_tiles(tiles.window, scene.camera.width, scene.camera.height));
  out.image = std::move(result.image);
  out.counters = result.counters;
  out.render_seconds = result.seconds;

  Stats& phases = stats.section("phases");
  phases.set("bvh_build_s", out.build_seconds);
  phases.set("preprocess_s", out.prepare_seconds);
  phases.set("render_s", out.render_seconds);
  out.metadata.set("bvh_build_s", out.build_seconds);
  out.metadata.set("preprocess_s", out.prepare_seconds);
  out.metadata.set("render_s", out.render_seconds);

  const RenderCounters& c = out.counters;
  Stats& rays = stats.section("rays");
  rays.set("primary", c.primary_rays);
  rays.set("reflection", c.reflection_rays);
  rays.set("refraction", c.refraction_rays);
  rays.set("shadow", c.shadow_rays);
  rays.set("light_mesh_segments", c.segment_tests);
  rays.set("total", c.rays_traced());
  rays.set("render_mrays_per_s",
           out.render_seconds > 0 ? double(c.rays_traced()) / out.render_seconds * 1e-6 : 0.0);
  out.metadata.set("rays_total", double(c.rays_traced()));

  if (c.paths.queries > 0) {
    Stats& shading_paths = stats.section("light_paths").section("shading");
    // Summed over threads: divide by the thread count for a share of the render's wall time.
    shading_paths.set("search_thread_s", double(c.path_search_ns) * 1e-9);
    record_light_path_counters(c.paths, shading_paths);
  }

  Stats& shading = stats.section("shading");
  shading.set("points", c.shading_points);
  integrator->record_shading(c, shading);
  if (distribution) distribution->record(out, stats);
  warn_truncated_path_queries(truncated_path_queries(stats),
                              seed_budget_of(light_path_options(settings.paths)), options.warn);
  return out;
}

}  // namespace lmm
