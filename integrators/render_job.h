#pragma once
// One complete render of a loaded scene: BVH build, the method's preprocessing, the tiles, and
// the statistics of all of it. The CLI's render and figures commands and the benchmarks share it.

#include <optional>
#include <string>

#include "accel/ray_tracer.h"
#include "core/image_io.h"
#include "core/stats.h"
#include "integrators/integrator.h"
#include "integrators/tile_renderer.h"

namespace lmm {

struct RenderJobOptions {
  std::string method = "rrta";
  IntegratorSettings integrator;  // its light_mesh is replaced, see below
  // The light mesh's step and radius factor; the scene's light_mesh settings when absent.
  std::optional<LightMeshSettings> light_mesh;
  TileRenderOptions tiles;
  AccelOptions accel;
};

struct RenderJobResult {
  Image image;
  RenderCounters counters;
  double build_seconds = 0.0;
  double prepare_seconds = 0.0;
  double render_seconds = 0.0;
  Stats stats;             // settings, phases, rays, shading, light mesh
  ImageMetadata metadata;  // the settings and timings for the EXR header
};

RenderJobResult run_render_job(const Scene& scene, const RenderJobOptions& options);

}  // namespace lmm
