#pragma once
// Renders an image in 16x16 tiles over TBB. Each pixel depends only on its own samples, so the
// image is bit-identical for any thread count, any tile schedule and any crop window.

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "core/image.h"
#include "core/progress.h"
#include "integrators/hit_tape.h"
#include "integrators/integrator.h"

namespace lmm {

struct TileRenderOptions {
  ProgressSink progress;  // where the app wants the progress line; empty: none
  std::string progress_title = "render";
  // Only these pixels of the camera's image (a crop window; within it); empty: every pixel. The
  // image (and AOVs) is then the window's size, its pixel (0, 0) the window's corner (x0, y0).
  PixelRect window;
  // False for a pass run only for what its direct lighting records: no image is allocated (the
  // result's is empty) and no AOV either.
  bool keep_image = true;
  bool aov_depth = false;        // distance to the primary hit (0 on a miss), first sample
  bool aov_normal = false;       // shading normal at the primary hit, first sample
  bool aov_shadow_rays = false;  // shadow rays + light-mesh segment tests traced for the pixel
  // The kAlphaPlane: the share of the pixel's samples whose camera ray hit geometry.
  bool alpha = false;
  // Told about every hit and miss of the window's Whitted trees (lmm render --pixel), from the
  // threads rendering them; null: nothing is.
  TraceObserver* observer = nullptr;
  // Renders only the tiles it accepts, by their index into image_tiles(window) (the others' pixels
  // stay 0, their counters uncounted): a process's share of a distributed render. Empty: all.
  std::function<bool(size_t tile)> renders_tile;
  // Where the camera rays' Whitted trees note their hits (a tape of hit_tape_tiles() tiles), or
  // read them back from instead of tracing them; null: neither. A replay must walk the trees the
  // recording walked: the same scene, camera, tracer and Whitted settings.
  HitTape* record_hits = nullptr;
  const HitTape* replay_hits = nullptr;
};

// The tiles of a HitTape for a camera's image: every tile of the whole image.
size_t hit_tape_tiles(int image_width, int image_height);

// The tiles of `window` (within the camera's image; the whole image when empty) in raster order,
// in the image's coordinates, each clipped to the window.
std::vector<PixelRect> image_tiles(const PixelRect& window, int image_width, int image_height);

struct TileRenderResult {
  Image image;
  RenderCounters counters;
  double seconds = 0.0;
};

TileRenderResult render_tiles(const Scene& scene, const RayTracer& tracer,
                              const DirectLighting& lighting, const TileRenderOptions& options);

}  // namespace lmm
