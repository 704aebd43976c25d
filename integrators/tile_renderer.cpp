#include "integrators/tile_renderer.h"

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <span>
#include <string>

#include "core/camera.h"
#include "core/error.h"
#include "core/progress.h"
#include "integrators/whitted_walker.h"

namespace lmm {

namespace {

constexpr int kTileSize = 16;
constexpr int kBlock = 4;  // camera rays are traced 4 x 4 at a time
constexpr int kBlockPixels = kBlock * kBlock;

// Tiles along an image side of `pixels`, the last one partial.
size_t tiles_across(int pixels) { return size_t((pixels + kTileSize - 1) / kTileSize); }

// Shadow rays, light-mesh segment tests and light-path traces: the shadow_rays AOV.
uint64_t traced_rays(const RenderCounters& c) {
  return c.shadow_rays + c.segment_tests + c.paths.traces;
}

// Up to kBlock x kBlock pixels from (x, y), numbered row by row, and what their samples gave.
struct PixelBlock {
  PixelBlock(int x0, int y0, int w, int h) : x(x0), y(y0), width(w), height(h) {}

  const int x, y, width, height;
  Rgb sum[kBlockPixels];               // of each pixel's samples, added in sample order
  PrimaryHitInfo first[kBlockPixels];  // of each pixel's first sample
  uint64_t traced[kBlockPixels] = {};  // traced_rays() of each pixel's samples
  int covered[kBlockPixels] = {};      // samples of each pixel whose camera ray hit geometry

  int size() const { return width * height; }
  int pixel_x(int i) const { return x + i % width; }
  int pixel_y(int i) const { return y + i / width; }
};

// The planes a render writes; null where not asked for (all of them for a pass kept for what its
// direct lighting records).
struct Film {
  Image* image = nullptr;
  ImagePlane* depth = nullptr;
  ImagePlane* normal = nullptr;
  ImagePlane* traced = nullptr;
  ImagePlane* alpha = nullptr;
};

Film film_for(Image& image, const TileRenderOptions& options) {
  if (!options.keep_image) return {};
  Film film;
  film.image = &image;
  if (options.aov_depth) film.depth = &image.add_plane("depth", 1);
  if (options.aov_normal) film.normal = &image.add_plane("normal", 3);
  if (options.aov_shadow_rays) film.traced = &image.add_plane("shadow_rays", 1);
  if (options.alpha) film.alpha = &image.add_plane(std::string(kAlphaPlane), 1, {"A"});
  return film;
}

// Renders one tile at a time, from any thread: tiles write disjoint pixels of the film.
// Tiles and blocks lie on the whole image's grid, clipped to the window, so a crop traces each of
// its pixels as the whole render does.
class TileRenderer {
 public:
  TileRenderer(const Scene& scene, const RayTracer& tracer, const DirectLighting& lighting,
               Film film, PixelRect window, const TileRenderOptions& options)
      : camera_(scene.camera),
        samples_(scene.render.samples_per_pixel),
        tracer_(tracer),
        walker_(scene, tracer, lighting, options.observer),
        film_(film),
        window_(window),
        differentials_(lighting.reads_footprint()),
        record_hits_(options.record_hits),
        replay_hits_(options.replay_hits) {}

  int first_tile_x() const { return window_.x0 / kTileSize; }
  int first_tile_y() const { return window_.y0 / kTileSize; }
  int end_tile_x() const { return (window_.x1 + kTileSize - 1) / kTileSize; }
  int end_tile_y() const { return (window_.y1 + kTileSize - 1) / kTileSize; }

  // Camera rays in 4 x 4 pixel blocks, one sample at a time: neighbouring rays make coherent
  // packets. Each pixel still sums its samples in sample order.
  void render_tile(int tx, int ty, RenderCounters& counters) const {
    const int y_end = std::min(window_.y1, (ty + 1) * kTileSize);
    const int x_end = std::min(window_.x1, (tx + 1) * kTileSize);
    // The tile's hits from a pass that traced them, or noted for a pass to come.
    const size_t tape_index = size_t(ty) * tiles_across(camera_.width()) + size_t(tx);
    const PixelRect rect{std::max(window_.x0, tx * kTileSize), x_end,
                         std::max(window_.y0, ty * kTileSize), y_end};
    HitTape::Track track;
    HitTape::Track* tape = nullptr;
    if (replay_hits_ && replay_hits_->replay(tape_index, rect, track))
      tape = &track;
    else if (record_hits_) {
      track = record_hits_->start_recording();
      tape = &track;
    }
    for (int by = ty * kTileSize; by < y_end; by += kBlock)
      for (int bx = tx * kTileSize; bx < x_end; bx += kBlock) {
        const int x0 = std::max(bx, window_.x0), y0 = std::max(by, window_.y0);
        const int x1 = std::min(bx + kBlock, x_end), y1 = std::min(by + kBlock, y_end);
        if (x1 <= x0 || y1 <= y0) continue;
        PixelBlock block(x0, y0, x1 - x0, y1 - y0);
        render_block(block, counters, tape);
        write_block(block);
      }
    if (record_hits_ && tape && !tape->replaying()) record_hits_->keep(tape_index, rect, track);
  }

 private:
  void render_block(PixelBlock& block, RenderCounters& counters, HitTape::Track* tape) const {
    for (int k = 0; k < samples_; ++k) shade_sample(k, block, counters, tape);
  }

  // Sample k of every pixel of the block: the camera rays intersected as one packet, then each
  // followed through the Whitted tree.
  void shade_sample(int k, PixelBlock& block, RenderCounters& counters,
                    HitTape::Track* tape) const {
    double dx, dy;
    stratified_sample_offset(k, samples_, dx, dy);
    const int n = block.size();
    Ray rays[kBlockPixels];
    SurfaceHit hits[kBlockPixels];
    RayDifferentials differentials[kBlockPixels];
    // One sample's share of the pixel: a cell of the stratified grid (stratified_sample_offset).
    const int columns = int(std::ceil(std::sqrt(double(samples_)) - 1e-9));
    const double cell_x = 1.0 / columns, cell_y = 1.0 / ((samples_ + columns - 1) / columns);
    for (int i = 0; i < n; ++i) {
      const double px = block.pixel_x(i) + dx, py = block.pixel_y(i) + dy;
      rays[i] = camera_.ray(px, py);
      if (differentials_)
        differentials[i] = {camera_.ray(px + cell_x, py).direction - rays[i].direction,
                            camera_.ray(px, py + cell_y).direction - rays[i].direction};
    }
    if (tape && tape->replaying()) {
      for (int i = 0; i < n; ++i) hits[i] = tape->next();
    } else {
      tracer_.intersect_coherent(std::span<const Ray>(rays, size_t(n)),
                                 std::span<SurfaceHit>(hits, size_t(n)));
      if (tape)
        for (int i = 0; i < n; ++i) tape->record(hits[i]);
    }
    for (int i = 0; i < n; ++i) {
      const uint64_t before = traced_rays(counters);
      const uint64_t pixel =
          uint64_t(block.pixel_y(i)) * uint64_t(camera_.width()) + uint64_t(block.pixel_x(i));
      block.sum[i] += walker_.trace_camera_ray(
          rays[i], hits[i], counters, k == 0 ? &block.first[i] : nullptr,
          differentials_ ? &differentials[i] : nullptr, camera_sample_key(pixel, k), tape);
      block.traced[i] += traced_rays(counters) - before;
      block.covered[i] += hits[i].hit ? 1 : 0;
    }
  }

  void write_block(const PixelBlock& block) const {
    for (int i = 0; i < block.size(); ++i) {
      const int x = block.pixel_x(i) - window_.x0, y = block.pixel_y(i) - window_.y0;
      if (film_.image) film_.image->set_rgb(x, y, block.sum[i] / double(samples_));
      write_aovs(x, y, block.first[i], block.traced[i]);
      if (film_.alpha) film_.alpha->set(x, y, float(block.covered[i]) / float(samples_));
    }
  }

  void write_aovs(int x, int y, const PrimaryHitInfo& first, uint64_t traced) const {
    if (film_.depth) film_.depth->set(x, y, float(first.distance));
    if (film_.normal)
      for (int c = 0; c < 3; ++c) film_.normal->at(x, y, c) = float(first.normal[c]);
    if (film_.traced) film_.traced->set(x, y, float(traced));
  }

  const PinholeCamera camera_;
  const int samples_;
  const RayTracer& tracer_;
  const WhittedWalker walker_;
  const Film film_;
  const PixelRect window_;    // within the camera's image
  const bool differentials_;  // the lighting reads the primary hits' footprints
  HitTape* const record_hits_;
  const HitTape* const replay_hits_;
};

// A stride near count / golden ratio that is coprime to count: i -> i * stride mod count visits
// every row once, consecutive i far apart.
uint64_t spreading_stride(uint64_t count) {
  uint64_t stride = std::max<uint64_t>(1, uint64_t(double(count) * 0.6180339887498949));
  while (std::gcd(stride, count) != 1) ++stride;
  return stride;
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
  alike_sets += o.alike_sets;
  paths.add(o.paths);
  path_search_ns += o.path_search_ns;
}

size_t hit_tape_tiles(int image_width, int image_height) {
  return tiles_across(image_width) * tiles_across(image_height);
}

std::vector<PixelRect> image_tiles(const PixelRect& window, int image_width, int image_height) {
  const PixelRect w = window.empty() ? PixelRect{0, image_width, 0, image_height} : window;
  std::vector<PixelRect> tiles;
  for (int ty = w.y0 / kTileSize; ty * kTileSize < w.y1; ++ty)
    for (int tx = w.x0 / kTileSize; tx * kTileSize < w.x1; ++tx)
      tiles.push_back({std::max(w.x0, tx * kTileSize), std::min(w.x1, (tx + 1) * kTileSize),
                       std::max(w.y0, ty * kTileSize), std::min(w.y1, (ty + 1) * kTileSize)});
  return tiles;
}

TileRenderResult render_tiles(const Scene& scene, const RayTracer& tracer,
                              const DirectLighting& lighting, const TileRenderOptions& options) {
  const PinholeCamera camera(scene.camera);
  const PixelRect whole{0, camera.width(), 0, camera.height()};
  const PixelRect window = options.window.empty() ? whole : options.window;
  if (window.x0 < 0 || window.y0 < 0 || window.x1 > whole.x1 || window.y1 > whole.y1)
    throw UsageError("the crop window [" + std::to_string(window.x0) + ", " +
                     std::to_string(window.x1) + ") x [" + std::to_string(window.y0) + ", " +
                     std::to_string(window.y1) + ") lies outside the " + std::to_string(whole.x1) +
                     "x" + std::to_string(whole.y1) + " image");
  TileRenderResult result{
      options.keep_image ? Image(window.width(), window.height()) : Image(), {}, 0.0};
  const TileRenderer renderer(scene, tracer, lighting, film_for(result.image, options), window,
                              options);

  const int tx0 = renderer.first_tile_x(), tx1 = renderer.end_tile_x();
  const int ty0 = renderer.first_tile_y(), ty1 = renderer.end_tile_y();
  // Rows of tiles in a golden-ratio stride order, not top to bottom: the tiles done so far then
  // sample the whole image, so they cost what the average tile costs and the progress line's
  // extrapolated time left holds where the sky is cheap and the floor is not (docs/results/
  // notes.md). Within a row tiles stay neighbours: scattering single tiles cost LMM's render a
  // third of its time in cache misses on the light mesh.
  const uint64_t columns = uint64_t(tx1 - tx0), rows = uint64_t(ty1 - ty0);
  const uint64_t stride = spreading_stride(rows);
  std::vector<uint64_t> order;  // raster indices of the tiles to render, in rendering order
  order.reserve(columns * rows);
  for (uint64_t i = 0; i < columns * rows; ++i) {
    const uint64_t tile = i / columns * stride % rows * columns + i % columns;
    if (!options.renders_tile || options.renders_tile(size_t(tile))) order.push_back(tile);
  }
  ProgressReporter progress(options.progress_title, order.size(), options.progress);
  tbb::enumerable_thread_specific<RenderCounters> thread_counters;
  const Timer timer;
  tbb::parallel_for(
      tbb::blocked_range<size_t>(0, order.size(), 1), [&](const tbb::blocked_range<size_t>& range) {
        RenderCounters& counters = thread_counters.local();
        for (size_t i = range.begin(); i != range.end(); ++i) {
          const uint64_t tile = order[i];
          renderer.render_tile(tx0 + int(tile % columns), ty0 + int(tile / columns), counters);
          progress.update(1);
        }
      });
  progress.done();
  result.seconds = timer.seconds();
  for (const RenderCounters& c : thread_counters) result.counters.add(c);
  return result;
}

}  // namespace lmm
