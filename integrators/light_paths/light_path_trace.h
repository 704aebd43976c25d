#pragma once
// Forward tracing of one light ray through the scene's refracting surfaces: the building block of
// every refracted-path search (exact-sphere validation, wavefronts from the lights, Newton on the
// emission direction). The ray is followed in double precision: the tracer only says which
// primitive is hit next, and the hit point, the interpolated normal and the refraction are
// recomputed in double so that the map from emission direction to final ray is smooth to
// rounding between triangle edges (finite differences of it drive the Newton solver).

#include <cstdint>
#include <vector>

#include "accel/ray_tracer.h"
#include "core/math.h"
#include "core/scene.h"

namespace lmm {

// A surface refracts when it lets light through (kt > 0) and bends it (|eta - 1| above the
// tolerance of the exact sphere solver, kStraightEtaTolerance). Semitransparent surfaces with
// eta ~ 1 only attenuate: the straight segment through them is their refracted path.
bool refracts(const Material& m);

// One refracting object: a mesh or an analytic sphere, the unit the path search works by.
struct RefractorId {
  ShapeKind kind = ShapeKind::Mesh;
  uint32_t shape = 0;
  bool operator==(const RefractorId&) const = default;
};

// A surface crossed without bending (kt > 0, eta ~ 1) at parameter t of its segment.
struct PassThrough {
  double t = 0.0;
  double kt = 1.0;
};

// The straight piece of a light ray between two refracting crossings (or from the light).
struct TracedSegment {
  Vec3 origin;     // the light, or the refracting crossing that starts the segment
  Vec3 direction;  // unit
  // Distance to the surface that ends the segment (a refracting crossing, an opaque surface, or a
  // surface beyond the crossing limit); +inf when the ray leaves the scene.
  double length = 0.0;
  double transmittance = 1.0;  // product of kt of every crossing before the segment's origin
  uint32_t passes_begin = 0, passes_end = 0;  // its PassThrough entries in LightRayTrace::passes
  // Hash of the refracting crossings so far (refractor, side, and the triangle on meshes without
  // vertex normals, which refract facet by facet): rays with equal keys cross the same sequence.
  uint64_t key = 0;
  RefractorId first_refractor;  // of the first crossing (segments after the light's)
  bool one_refractor = true;    // every crossing so far was on first_refractor
  double path_length = 0.0;     // geometric length from the light to this segment's origin
};

enum class TraceEnd : uint8_t {
  Escaped,                 // left the scene
  Blocked,                 // hit an opaque surface
  TotalInternalReflection, // no transmitted ray at a refracting crossing
  GrazingNormal,           // the interpolated normal bent the ray back across the surface
  CrossingLimit,           // a refracting crossing beyond the configured maximum
};

struct LightRayTrace {
  std::vector<TracedSegment> segments;  // segments[k]: after k refracting crossings
  std::vector<PassThrough> passes;
  TraceEnd end = TraceEnd::Escaped;
  void clear() {
    segments.clear();
    passes.clear();
    end = TraceEnd::Escaped;
  }
};

class RefractiveTracer {
 public:
  // Both must outlive the tracer. max_crossings: refracting crossings followed per ray.
  RefractiveTracer(const Scene& scene, const RayTracer& tracer, int max_crossings);

  // Follows the ray from `origin` (a light) in unit `direction`, refracting at every refracting
  // surface with Snell's law (the interpolated normal on meshes with vertex normals, eta relative
  // to the outside), attenuating by kt at every crossing.
  void trace(const Vec3& origin, const Vec3& direction, LightRayTrace& out) const;

  // Transmittance at parameter t of segment k: the segment's own, times the kt of its
  // pass-through surfaces before t (minus a tolerance: a receiver on such a surface is lit from
  // the light's side).
  double transmittance_at(const LightRayTrace& trace, size_t k, double t) const;

  // Scene size: every tolerance of the path search is relative to it.
  double scale() const { return scale_; }
  int max_crossings() const { return max_crossings_; }
  const Scene& scene() const { return scene_; }
  // Along-segment slack for a receiver lying on the surface that ends its segment.
  double end_tolerance() const { return 1e-7 * scale_; }

 private:
  struct Crossing;
  bool locate(const Ray& ray, const SurfaceHit& hit, Crossing& out) const;
  // Replaces `hit` by a closer refracting sphere found in double precision (except `skip`).
  void closer_sphere(const Ray& ray, int skip, SurfaceHit& hit) const;

  const Scene& scene_;
  const RayTracer& tracer_;
  int max_crossings_;
  double scale_;
  std::vector<uint32_t> grazed_spheres_;  // refracting spheres re-checked in double
};

}  // namespace lmm
