#pragma once
// Exact straight-shadow values without tracing, for a cluster of lattice points and a light at
// once. The shaft from the cluster's box to the light holds every segment between them; a
// hierarchy over the bounds of the scene's surface groups (sole_surfaces.h: planes, spheres,
// closed convex meshes) finds the few groups in it, and each point's segment is then decided
// against each of those groups by a rule with a margin far above float rounding:
//   - missed: both ends on one side of a plane group's slab, or the segment clear of a sphere's
//     or convex mesh's bounding ball;
//   - blocked: the segment passes through the ball inside a sphere or convex mesh, from outside
//     its bounding ball, in a scene where every surface is opaque; or, in any scene, through an
//     opaque analytic sphere, or (every mesh opaque) across a small plane group inside one of
//     its triangles, or into a small closed convex mesh;
//   - transmitted: through one semitransparent analytic sphere (once or twice) and past
//     everything else: the tracer's product of its kt.
// Every group missed: transmittance 1. One group blocking: 0. Otherwise the segment is traced,
// as are the segments of a shaft that meets too many groups. The tracer would have returned the
// same values: the rules leave to it every segment that float rounding could decide.

#include <algorithm>
#include <array>
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "accel/box_hierarchy.h"
#include "accel/ray_tracer.h"
#include "core/scene.h"
#include "lightmesh/sole_surfaces.h"

namespace lmm {

namespace detail {
// (sx, sy, sz)[i] = shadow_segment_end(x_i, light) for the n points x_i = (xx, xy, xz)[i],
// operation for operation (the same doubles), vectorised; light_magnitude =
// max_abs_component(light).
void segment_starts_lanes(const double* xx, const double* xy, const double* xz, size_t n, double lx,
                          double ly, double lz, double light_magnitude, double* sx, double* sy,
                          double* sz);
}  // namespace detail

class ShaftProofs {
 public:
  // Transmitted: the segment crosses one semitransparent analytic sphere (once or twice) and
  // misses everything else; its value is the tracer's product of that sphere's kt.
  enum class Verdict : uint8_t { Trace, Lit, Blocked, Transmitted };

  // Points within `cluster_extent` of each other (a brick, 4 lattice steps) share a shaft.
  // `groups`: the scene's (group_surfaces()).
  ShaftProofs(const Scene& scene, const SurfaceGroups& groups, double cluster_extent);
  ShaftProofs(const Scene& scene, double cluster_extent);  // groups them itself
  ~ShaftProofs();

  // The verdict on the segment from scene light `light` (from shadow_segment_end()) to each of
  // `points` (lattice points; consecutive points of a brick are neighbours) into `out`, and the
  // value of each Transmitted one into `transmitted` (the others' entries are left alone).
  void decide(std::span<const Vec3> points, size_t light, std::span<Verdict> out,
              std::span<float> transmitted) const;

  size_t occluder_count() const { return occluders_.size(); }
  // Runs of two or more lights whose shafts share hull queries.
  size_t light_runs() const {
    return size_t(
        std::count_if(runs_.begin(), runs_.end(), [](const LightRun& r) { return r.size > 1; }));
  }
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
    double kt = 0.0;          // Ball of an analytic sphere: its material's kt (0: opaque or a mesh)
    bool analytic = false;    // Ball of an analytic sphere
    // Plane, and Ball of a convex mesh: its triangles in faces_ when the group has few (count
    // 0: too many to test), for the blocking rules.
    uint32_t first_triangle = 0, triangle_count = 0;
    double tolerance = 0.0;  // Ball of a convex mesh: its faces' rounding
  };

 private:
  // Which rule decides segment s -> x against occluder o; for Transmitted, how many times the
  // segment crosses the sphere.
  Verdict test(const Occluder& o, const Vec3& s, const Vec3& x, int& crossings) const;
  // Whether every segment from a point of `box` towards `light` provably misses o.
  bool missed_by_all(const Occluder& o, const Bounds3& box, const Vec3& light) const;
  // Whether o provably blocks every segment from a point of `box` towards `light`.
  bool blocked_by_all(const Occluder& o, const Bounds3& box, const Vec3& light) const;

  // Whether the crossing of segment s -> x with plane occluder o (ds, dx: the ends' signed
  // distances) lies inside one of its triangles by more than every rounding.
  bool crosses_inside(const Occluder& o, const Vec3& s, const Vec3& x, double ds, double dx) const;

  // Whether segment s -> x enters convex mesh o's interior, shrunk by its rounding and the
  // margin, from a start outside the mesh.
  bool enters_convex(const Occluder& o, const Vec3& s, const Vec3& x) const;
  // Convex mesh o (with faces_): some face's plane has `box` and `light` beyond it, or `box` lies
  // inside the mesh and `light` outside, each by more than the rounding and twice the margin.
  bool beyond_a_face(const Occluder& o, const Bounds3& box, const Vec3& light) const;
  bool inside_convex(const Occluder& o, const Bounds3& box, const Vec3& light) const;

  std::vector<Occluder> occluders_;
  // A triangle of a plane group or convex mesh, prepared for the blocking rules.
  struct Face {
    bool valid = false;          // false: degenerate
    Vec3 normal;                 // unit; outwards for a convex mesh
    double offset = 0.0;         // dot(normal, a vertex)
    Vec3 edge_normal[3];         // unit, in the plane, towards the inside of each edge
    double edge_offset[3] = {};  // dot(edge_normal, a vertex of the edge)
  };
  std::vector<Face> faces_;
  std::unique_ptr<BoxHierarchy> hierarchy_;
  std::vector<Vec3> lights_;
  // Runs of neighbouring lights (a patch of a many-light grid): the occluders in the hull of a
  // cluster and a run's box, found once, hold those of each of its lights' shafts.
  struct LightRun {
    Bounds3 box;
    uint32_t size = 1;
  };
  std::vector<LightRun> runs_;
  std::vector<uint32_t> run_of_light_;
  uint64_t cache_owner_ = 0;  // this object's id in the per-thread cache of hull queries
  // Consecutive lights form a run while its box stays narrow beside its distance from the
  // scene's box; lights inside that box run alone.
  void form_light_runs(const Bounds3& scene_box);
  // The occluders of the shaft from `box` to light `light_index` (at `light`), as
  // BoxHierarchy::boxes_in_shaft() returns them, from the light's run where it has one.
  size_t occluders_in_shaft(const Bounds3& box, size_t light_index, const Vec3& light,
                            std::span<uint32_t> found) const;
  double cluster_extent_ = 0.0;
  double margin_ = 0.0;
  bool opaque_ = true;
  bool opaque_triangles_ = true;  // every mesh and instance is of an opaque material
  double build_seconds_ = 0.0;
};

}  // namespace lmm
