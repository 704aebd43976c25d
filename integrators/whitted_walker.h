#pragma once
// Whitted's recursive ray tree, shared by every method: at each hit the method's direct lighting
// plus ambient, then the mirror-reflected (weight kr) and refracted (weight kt) branches.

#include "accel/ray_tracer.h"
#include "core/scene.h"
#include "integrators/hit_tape.h"
#include "integrators/integrator.h"

namespace lmm {

// What the primary hit of a camera ray looked like (for AOVs).
struct PrimaryHitInfo {
  bool hit = false;
  double distance = 0.0;
  Vec3 normal;
};

// How a camera ray's direction changes from one sample cell to the next along the image's x and
// y: what its hit's footprint is measured from.
struct RayDifferentials {
  Vec3 dx, dy;
};

// The key of a camera sample's path (ShadingPoint::sample_key): pixel and sample, then one more
// step per branch taken. Never 0.
uint64_t camera_sample_key(uint64_t pixel, uint32_t sample);

class WhittedWalker {
 public:
  // With an observer, every hit and miss is reported to it (and explained by the lighting).
  WhittedWalker(const Scene& scene, const RayTracer& tracer, const DirectLighting& lighting,
                TraceObserver* observer = nullptr);

  // Radiance along a camera ray (unit direction).
  Rgb trace_camera_ray(const Ray& ray, RenderCounters& counters, PrimaryHitInfo* info) const;
  // The same, given the ray's closest hit (traced with others, RayTracer::intersect_coherent),
  // and optionally the ray's differentials (the primary hit's footprint). With a track, the
  // tree's other hits are recorded into it, or read back from it instead of traced.
  Rgb trace_camera_ray(const Ray& ray, const SurfaceHit& hit, RenderCounters& counters,
                       PrimaryHitInfo* info, const RayDifferentials* differentials = nullptr,
                       uint64_t sample_key = 0, HitTape::Track* track = nullptr) const;

 private:
  Rgb trace(const Ray& ray, RayKind kind, int depth, double weight, RenderCounters& counters,
            PrimaryHitInfo* info, uint64_t sample_key = 0, HitTape::Track* track = nullptr) const;
  Rgb shade_hit(const Ray& ray, const SurfaceHit& hit, RayKind kind, int depth, double weight,
                RenderCounters& counters, PrimaryHitInfo* info,
                const RayDifferentials* differentials = nullptr, uint64_t sample_key = 0,
                HitTape::Track* track = nullptr) const;
  void report_hit(const Ray& ray, const ShadingPoint& sp, RayKind kind, int depth, double weight,
                  const Rgb& ambient, const Rgb& direct) const;

  const Scene& scene_;
  const RayTracer& tracer_;
  const DirectLighting& lighting_;
  TraceObserver* const observer_;
};

}  // namespace lmm
