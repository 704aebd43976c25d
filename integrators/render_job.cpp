#include "integrators/render_job.h"

#include <tbb/global_control.h>

#include <memory>
#include <type_traits>

#include "integrators/light_path_setup.h"

namespace lmm {

RenderJobResult run_render_job(const Scene& scene, const RenderJobOptions& options) {
  RenderJobResult out;
  Stats& stats = out.stats;
  // The settings go both into the summary and into the EXR header.
  auto record = [&](const char* key, auto value) {
    stats.set(key, value);
    if constexpr (std::is_same_v<decltype(value), std::string>) out.metadata.set(key, value);
    else out.metadata.set(key, double(value));
  };
  IntegratorSettings settings = options.integrator;
  settings.light_mesh = options.light_mesh.value_or(scene.light_mesh);

  Timer timer;
  const std::unique_ptr<RayTracer> tracer = make_embree_tracer(scene, options.accel);
  out.build_seconds = timer.seconds();
  const std::unique_ptr<Integrator> integrator =
      make_integrator(options.method, scene, *tracer, settings);

  record("scene", scene.name);
  record("scene_file", scene.source_path);
  record("method", integrator->name());
  record("shadows", std::string(to_string(settings.shadows)));
  if (settings.shadows == ShadowMode::Refracted)
    record("caustic_weight", std::string(to_string(settings.caustic_weight)));
  record("width", int64_t(scene.camera.width));
  record("height", int64_t(scene.camera.height));
  record("spp", int64_t(scene.render.samples_per_pixel));
  record("max_depth", int64_t(scene.render.max_depth));
  record("min_weight", scene.render.min_weight);
  record("threads", int64_t(tbb::global_control::active_value(
                        tbb::global_control::max_allowed_parallelism)));
  // As rendered, and as stored: instancing stores a repeated mesh once.
  record("triangles", uint64_t(scene.triangle_count()));
  record("stored_triangles", uint64_t(scene.stored_triangle_count()));
  if (!scene.instances.empty()) record("instances", uint64_t(scene.instances.size()));
  record("spheres", uint64_t(scene.spheres.size()));
  record("lights", uint64_t(scene.lights.size()));
  if (options.method == "lmm") {
    record("step", settings.light_mesh.step);
    record("radius_factor", settings.light_mesh.radius_factor);
  }

  timer.reset();
  integrator->prepare(stats);
  out.prepare_seconds = timer.seconds();

  TileRenderResult result =
      render_tiles(scene, *tracer, integrator->direct_lighting(), options.tiles);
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
  if (options.method == "lmm") {
    const uint64_t interpolated = c.shading_points - c.lattice_fallbacks;
    shading.set("lattice_fallbacks", c.lattice_fallbacks);
    shading.set("fallback_fraction",
                c.shading_points ? double(c.lattice_fallbacks) / double(c.shading_points) : 0.0);
    shading.set("mean_interpolation_set",
                interpolated ? double(c.interpolation_points) / double(interpolated) : 0.0);
  }
  return out;
}

}  // namespace lmm
