#pragma once
// The narrow ray-tracing interface every other module uses. No Embree type appears here: the
// Embree implementation lives in accel/embree_*.cpp, and a brute-force implementation beside it
// lets tests fire random rays at both and compare.

#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "core/math.h"
#include "core/progress.h"
#include "core/scene.h"

namespace lmm {

// The open segment from `from` to `to`. `from` is already moved off its surface (see
// SurfacePoint::spawn_point); `to` is a light or lattice point in free space. Surfaces exactly at
// `to` do not count.
struct Segment {
  Vec3 from;
  Vec3 to;
};

class RayTracer {
 public:
  virtual ~RayTracer() = default;

  // Closest hit of the ray with t in (tmin, tmax]. t is in units of |direction|. Embree traces in
  // float: triangle hits are exact to float rounding of the coordinates involved; sphere hits are
  // refined to double.
  virtual SurfaceHit intersect(const Ray& ray) const = 0;

  // intersect() of many rays at once; hits.size() must equal rays.size() (lmm::Error otherwise).
  // For coherent rays (neighbouring camera rays), which the Embree tracer traces as 16-wide
  // packets: each hit is the one intersect() finds, up to ties between surfaces at the same
  // float t. Thread-safe.
  virtual void intersect_coherent(std::span<const Ray> rays, std::span<SurfaceHit> hits) const;

  // Is any surface, opaque or semitransparent, on the segment?
  virtual bool occluded(const Segment& segment) const = 0;

  // Straight-segment transmittance: 0 if an opaque surface blocks the segment, else the product of
  // kt over every surface crossing (a sphere crossed through is two crossings). Refraction is
  // ignored: this is the standard Whitted shadow rule (figure 1 of the paper).
  virtual double transmittance(const Segment& segment) const = 0;

  // Batch forms for many independent segments (light-mesh preprocessing and interpolation sets).
  // out.size() must equal segments.size() (lmm::Error otherwise). Each call is independent and
  // thread-safe: callers parallelise over batches.
  virtual void occluded(std::span<const Segment> segments, std::span<uint8_t> out) const;
  virtual void transmittance(std::span<const Segment> segments, std::span<float> out) const;

  virtual std::string name() const = 0;

  // How the tracer mapped the scene; for tests and diagnostics.
  struct Stats {
    // Backend top-level geometries (Embree: one per non-empty mesh, one for all spheres, one per
    // instance).
    size_t geometries = 0;
    // Meshes carrying the kt occlusion filter. Only semitransparent meshes may: a filter slows the
    // packet kernels of the whole scene. Spheres handle kt in their own callbacks.
    std::vector<uint32_t> filtered_meshes;
    std::vector<uint32_t> filtered_instances;  // instances traced through a filtered prototype
    // Prototype BVHs built (Embree: one per instanced mesh, two if it has instances both opaque
    // and semitransparent).
    size_t prototype_scenes = 0;
  };
  virtual Stats stats() const { return {}; }
};

// How the batch queries reach Embree. Measured (tracer batch calls of 1024 segments from TBB tasks,
// 2 threads, scene of 0.99M triangles: 500k-triangle terrain + 400 tessellated spheres, 10 % of
// them semitransparent, + 16 analytic spheres; M segments/s per CPU-second x 2, best of 15 rounds
// on a loaded machine), transmittance / occluded:
//   short random segments (0.05 x scene extent): Stream 10.1 / 10.8, Packet16 9.5 / 9.7,
//                                                Single 8.2 / 8.4
//   long shadow segments (to the lights):        Stream 5.4 / 6.0, Packet16 4.8 / 5.3,
//                                                Single 4.1 / 4.4
enum class BatchMethod {
  Stream,    // rtcOccluded1M, incoherent, 256 rays per call: the fastest, the default
  Packet16,  // rtcOccluded16, incoherent (what a port to Embree 4, which has no streams, would use)
  Single,    // one rtcOccluded1 per segment
};

struct AccelOptions {
  BatchMethod batch = BatchMethod::Stream;
  // Embree's build threads; 0 = all. Embree (TBB tasking) applies N > 0 as a process-wide
  // tbb::global_control limit for as long as the tracer lives, so it caps the renderer too.
  int threads = 0;
  // The BVH build fails with lmm::Error instead of allocating more than this; 0 = no limit.
  size_t memory_limit_bytes = 0;
  // Extra rtcNewDevice configuration ("key=value,..."), appended after lmm's own settings.
  std::string embree_config;
  // The BVH build's progress ("bvh"); empty: none.
  ProgressSink progress;
};

// One BVH (build quality MEDIUM) over all meshes, instances and spheres of the scene; instances
// are a two-level BVH (each prototype's BVH built once, placed by its transforms). Spheres are
// exact analytic spheres in double precision, also for rays that start inside. Occlusion filters
// that multiply kt are installed on semitransparent geometry only. The scene must outlive the
// tracer (vertex and index buffers are shared, not copied).
std::unique_ptr<RayTracer> make_embree_tracer(const Scene& scene, const AccelOptions& options = {});

// Tests every primitive for every ray, in double precision. The oracle for tests.
std::unique_ptr<RayTracer> make_brute_force_tracer(const Scene& scene);

}  // namespace lmm
