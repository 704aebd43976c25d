#pragma once
// Exact straight-shadow values without tracing, for a cluster of lattice points and a light at
// once. The shaft from the cluster's box to the light holds every segment between them; a
// hierarchy over the bounds of the scene's surface groups (sole_surfaces.h: planes, spheres,
// closed convex meshes) finds the few groups in it, and each point's segment is then decided
// against each of those groups by a rule with a margin far above float rounding:
//   - missed: both ends on one side of a plane group's slab, or the segment clear of a sphere's
//     or convex mesh's bounding ball;
//   - blocked (only when every surface of the scene is opaque): the segment passes through the
//     ball inside a sphere or convex mesh, from outside its bounding ball.
// Every group missed: transmittance 1. One group blocking: 0. Otherwise the segment is traced,
// as are the segments of a shaft that meets too many groups. The tracer would have returned the
// same values: the rules leave to it every segment that float rounding could decide.

#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "accel/box_hierarchy.h"
#include "accel/ray_tracer.h"
#include "core/scene.h"
#include "lightmesh/sole_surfaces.h"

namespace lmm {

class ShaftProofs {
 public:
  enum class Verdict : uint8_t { Trace, Lit, Blocked };

  // Points within `cluster_extent` of each other (a brick, 4 lattice steps) share a shaft.
  // `groups`: the scene's (group_surfaces()).
  ShaftProofs(const Scene& scene, const SurfaceGroups& groups, double cluster_extent);
  ShaftProofs(const Scene& scene, double cluster_extent);  // groups them itself
  ~ShaftProofs();

  // The verdict on the segment from scene light `light` (from shadow_segment_end()) to each of
  // `points` (lattice points; consecutive points of a brick are neighbours) into `out`.
  void decide(std::span<const Vec3> points, size_t light, std::span<Verdict> out) const;

  size_t occluder_count() const { return occluders_.size(); }
  double build_seconds() const { return build_seconds_; }

  struct Occluder {
    enum class Kind : uint8_t { Plane, Ball, Unknown } kind = Kind::Unknown;
    Vec3 normal;              // Plane: unit normal of the reference plane
    double offset = 0.0;      // Plane: dot(normal, y) of the plane
    double half_width = 0.0;  // Plane: the slab's half-width (tolerance + margin)
    Vec3 centre;              // Ball
    double outer = 0.0;       // Ball: no part of the surface lies beyond this, plus the margin
    double inner = 0.0;       // Ball: the ball of this radius lies inside the closed surface
                              //   (minus the margin; <= 0: none)
  };

 private:
  // Which rule decides segment s -> x against occluder o.
  Verdict test(const Occluder& o, const Vec3& s, const Vec3& x) const;
  // Whether every segment from a point of `box` towards `light` provably misses o.
  bool missed_by_all(const Occluder& o, const Bounds3& box, const Vec3& light) const;
  // Whether o provably blocks every segment from a point of `box` towards `light`.
  bool blocked_by_all(const Occluder& o, const Bounds3& box, const Vec3& light) const;

  std::vector<Occluder> occluders_;
  std::unique_ptr<BoxHierarchy> hierarchy_;
  std::vector<Vec3> lights_;
  double cluster_extent_ = 0.0;
  double margin_ = 0.0;
  bool opaque_ = true;
  double build_seconds_ = 0.0;
};

}  // namespace lmm
