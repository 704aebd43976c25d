#pragma once
// One complete render of a loaded scene: BVH build, the method's preprocessing, the tiles, and
// the statistics of all of it. The CLI's render and figures commands and the benchmarks share it.

#include <string>

#include "accel/ray_tracer.h"
#include "core/image_io.h"
#include "core/stats.h"
#include "integrators/integrator.h"
#include "integrators/tile_renderer.h"

namespace lmm {

// How the job runs, beside what it renders (the scene and its integrator settings).
struct RenderJobOptions {
  TileRenderOptions tiles;
  AccelOptions accel;
  WarningSink warn;  // the method's warnings (a stale cache, a faceted refractor)
  bool force = false;  // skip the refusal of preprocessing above the limits (resource_limits.h)
  // Every phase's progress (BVH, preprocessing, tiles) unless accel's or tiles' own is set;
  // empty: none.
  ProgressSink progress;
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

// Renders `scene` by `settings` (normally scene.integrator, the file's block with the flags
// applied; the bench and the figures vary it).
RenderJobResult run_render_job(const Scene& scene, const IntegratorSettings& settings,
                               const RenderJobOptions& options = {});

}  // namespace lmm
