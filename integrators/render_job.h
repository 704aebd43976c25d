#pragma once
// One complete render of a loaded scene: BVH build, the method's preprocessing, the tiles, and
// the statistics of all of it. The CLI's render and figures commands and the benchmarks share it.

#include <span>
#include <string>

#include "accel/ray_tracer.h"
#include "core/image_io.h"
#include "core/stats.h"
#include "integrators/integrator.h"
#include "integrators/tile_renderer.h"

namespace lmm {

class RenderDistribution;

// How the job runs, beside what it renders (the scene and its integrator settings).
struct RenderJobOptions {
  TileRenderOptions tiles;
  AccelOptions accel;
  WarningSink warn;    // the method's warnings (a stale cache, a faceted refractor)
  bool force = false;  // skip the refusal of preprocessing above the limits (resource_limits.h)
  // Every phase's progress (BVH, preprocessing, tiles) unless accel's or tiles' own is set;
  // empty: none.
  ProgressSink progress;
  // Processes rendering this job together, each running it with the same options; null: this
  // one alone.
  RenderDistribution* distribution = nullptr;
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

// A render shared by cooperating processes that each hold the scene (apps/distributed/ does it
// over MPI; the libraries know nothing of how). Every process calls each function in the same
// order.
class RenderDistribution {
 public:
  virtual ~RenderDistribution() = default;
  // Shares the light mesh's preprocessing; null: every process computes all of it.
  virtual LightMeshShare* light_mesh_share() = 0;
  // Whether this process renders tile `tile` of image_tiles(window): exactly one process does.
  virtual bool renders_tile(size_t tile) const = 0;
  // Brings every process's tiles and counters to the process that writes the outputs: its result
  // then holds the whole window and the counters of all of them, as one process would have
  // rendered it. The others' results keep their own part.
  virtual void gather(TileRenderResult& result, std::span<const PixelRect> tiles) = 0;
  // Adds to `stats` what each process did (times, messages), on the process that writes.
  virtual void record(const RenderJobResult& job, Stats& stats) = 0;
};

// Renders `scene` by `settings` (normally scene.integrator, the file's block with the flags
// applied; the bench and the figures vary it).
RenderJobResult run_render_job(const Scene& scene, const IntegratorSettings& settings,
                               const RenderJobOptions& options = {});

}  // namespace lmm
