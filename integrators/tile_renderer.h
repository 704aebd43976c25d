#pragma once
// Renders an image in 16x16 tiles over TBB. Each pixel depends only on its own samples, so the
// image is bit-identical for any thread count and any tile schedule.


#include "core/image.h"
#include "core/progress.h"
#include "integrators/integrator.h"

namespace lmm {

struct TileRenderOptions {
  ProgressSink progress;  // where the app wants the progress line; empty: none
  // False for a pass run only for what its direct lighting records: no image is allocated (the
  // result's is empty) and no AOV either.
  bool keep_image = true;
  bool aov_depth = false;        // distance to the primary hit (0 on a miss), first sample
  bool aov_normal = false;       // shading normal at the primary hit, first sample
  bool aov_shadow_rays = false;  // shadow rays + light-mesh segment tests traced for the pixel
};

struct TileRenderResult {
  Image image;
  RenderCounters counters;
  double seconds = 0.0;
};

TileRenderResult render_tiles(const Scene& scene, const RayTracer& tracer,
                              const DirectLighting& lighting, const TileRenderOptions& options);

}  // namespace lmm
