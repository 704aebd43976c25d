#include "integrators/tile_renderer.h"

#include <tbb/blocked_range2d.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include "core/camera.h"
#include "core/progress.h"
#include "integrators/whitted_walker.h"

namespace lmm {

namespace {
constexpr int kTileSize = 16;
constexpr int kBlock = 4;  // camera rays are traced 4 x 4 at a time

// Shadow rays, light-mesh segment tests and light-path traces: the shadow_rays AOV.
uint64_t traced_rays(const RenderCounters& c) {
  return c.shadow_rays + c.segment_tests + c.paths.traces;
}
}  // namespace

void RenderCounters::add(const RenderCounters& o) {
  primary_rays += o.primary_rays;
  reflection_rays += o.reflection_rays;
  refraction_rays += o.refraction_rays;
  shadow_rays += o.shadow_rays;
  segment_tests += o.segment_tests;
  shading_points += o.shading_points;
  lattice_fallbacks += o.lattice_fallbacks;
  interpolation_points += o.interpolation_points;
  paths.add(o.paths);
  path_search_ns += o.path_search_ns;
}

TileRenderResult render_tiles(const Scene& scene, const RayTracer& tracer,
                              const DirectLighting& lighting, const TileRenderOptions& options) {
  const PinholeCamera camera(scene.camera);
  const int width = camera.width(), height = camera.height();
  const int spp = scene.render.samples_per_pixel;
  const WhittedWalker walker(scene, tracer, lighting);

  TileRenderResult result{options.keep_image ? Image(width, height) : Image(), {}, 0.0};
  Image& image = result.image;
  const bool keep = options.keep_image;
  ImagePlane* depth = keep && options.aov_depth ? &image.add_plane("depth", 1) : nullptr;
  ImagePlane* normal = keep && options.aov_normal ? &image.add_plane("normal", 3) : nullptr;
  ImagePlane* traced =
      keep && options.aov_shadow_rays ? &image.add_plane("shadow_rays", 1) : nullptr;

  const int tiles_x = (width + kTileSize - 1) / kTileSize;
  const int tiles_y = (height + kTileSize - 1) / kTileSize;
  ProgressReporter progress("render", uint64_t(tiles_x) * tiles_y, options.progress);
  tbb::enumerable_thread_specific<RenderCounters> thread_counters;
  const Timer timer;

  tbb::parallel_for(tbb::blocked_range2d<int>(0, tiles_y, 1, 0, tiles_x, 1),
                    [&](const tbb::blocked_range2d<int>& tiles) {
                      RenderCounters& counters = thread_counters.local();
                      for (int ty = tiles.rows().begin(); ty != tiles.rows().end(); ++ty) {
                        for (int tx = tiles.cols().begin(); tx != tiles.cols().end(); ++tx) {
                          const int y_end = std::min(height, (ty + 1) * kTileSize);
                          const int x_end = std::min(width, (tx + 1) * kTileSize);
                          // Camera rays in 4 x 4 pixel blocks, one sample at a time: neighbouring
                          // rays make coherent packets. Each pixel still sums its samples in sample
                          // order.
                          for (int by = ty * kTileSize; by < y_end; by += kBlock)
                            for (int bx = tx * kTileSize; bx < x_end; bx += kBlock) {
                              const int bw = std::min(kBlock, x_end - bx),
                                        bh = std::min(kBlock, y_end - by);
                              const int n = bw * bh;
                              Rgb sum[kBlock * kBlock];
                              PrimaryHitInfo first[kBlock * kBlock];
                              uint64_t traced_count[kBlock * kBlock] = {};
                              Ray rays[kBlock * kBlock];
                              SurfaceHit hits[kBlock * kBlock];
                              for (int k = 0; k < spp; ++k) {
                                double dx, dy;
                                stratified_sample_offset(k, spp, dx, dy);
                                for (int i = 0; i < n; ++i)
                                  rays[i] = camera.ray(bx + i % bw + dx, by + i / bw + dy);
                                tracer.intersect_coherent(std::span<const Ray>(rays, size_t(n)),
                                                          std::span<SurfaceHit>(hits, size_t(n)));
                                for (int i = 0; i < n; ++i) {
                                  const uint64_t before = traced_rays(counters);
                                  sum[i] += walker.trace_camera_ray(rays[i], hits[i], counters,
                                                                    k == 0 ? &first[i] : nullptr);
                                  traced_count[i] += traced_rays(counters) - before;
                                }
                              }
                              for (int i = 0; i < n; ++i) {
                                const int x = bx + i % bw, y = by + i / bw;
                                if (keep) image.set_rgb(x, y, sum[i] / double(spp));
                                if (depth) depth->set(x, y, float(first[i].distance));
                                if (normal) {
                                  for (int c = 0; c < 3; ++c)
                                    normal->at(x, y, c) = float(first[i].normal[c]);
                                }
                                if (traced) traced->set(x, y, float(traced_count[i]));
                              }
                            }
                          progress.update(1);
                        }
                      }
                    });
  progress.done();
  result.seconds = timer.seconds();
  for (const RenderCounters& c : thread_counters) result.counters.add(c);
  return result;
}

}  // namespace lmm
