// The blocking rules of the shaft proofs that test a group's own faces (shaft_proofs.h): a
// plane group's few triangles, and the faces of a small closed convex mesh.

#include <algorithm>
#include <cmath>

#include "lightmesh/shaft_proofs.h"

namespace lmm {
namespace {

// The corner of `box` farthest along n: the largest of dot(n, corner) over the corners.
Vec3 corner_towards(const Bounds3& box, const Vec3& n) {
  return {n.x > 0.0 ? box.hi.x : box.lo.x, n.y > 0.0 ? box.hi.y : box.lo.y,
          n.z > 0.0 ? box.hi.z : box.lo.z};
}

}  // namespace

bool ShaftProofs::crosses_inside(const Occluder& o, const Vec3& s, const Vec3& x, double ds,
                                 double dx) const {
  if (o.triangle_count == 0) return false;
  // Where the segment meets the reference plane. A member triangle lies within the slab, so the
  // segment meets its own plane within half_width / sin(angle) of there, along the segment.
  const double t = ds / (ds - dx);
  const Vec3 p = s + (x - s) * t;
  const double slack = o.half_width * length(x - s) / std::abs(ds - dx) + margin_;
  for (uint32_t i = 0; i < o.triangle_count; ++i) {
    const Face& f = faces_[o.first_triangle + i];
    bool inside = f.valid;
    for (int e = 0; e < 3 && inside; ++e)
      inside = dot(f.edge_normal[e], p) - f.edge_offset[e] > slack;
    if (inside) return true;
  }
  return false;
}

bool ShaftProofs::enters_convex(const Occluder& o, const Vec3& s, const Vec3& x) const {
  if (o.triangle_count == 0) return false;
  // The segment's parameters inside every face's half-space shrunk by the rounding and the
  // margin (Cyrus-Beck); the start must lie outside some face's plane by as much, so that the
  // segment crosses the closed surface (watertight to Embree) between.
  const double shrink = o.tolerance + margin_;
  double t_lo = 0.0, t_hi = 1.0;
  bool start_outside = false;
  const Vec3 d = x - s;
  for (uint32_t i = 0; i < o.triangle_count; ++i) {
    const Face& f = faces_[o.first_triangle + i];
    if (!f.valid) return false;
    const Vec3& n = f.normal;
    // Inside the shrunk half-space: dot(n, y) - offset < -shrink.
    const double distance_s = dot(n, s) - f.offset;
    const double at_s = distance_s + shrink;
    const double slope = dot(n, d);
    start_outside = start_outside || distance_s > shrink;
    if (slope == 0.0) {
      if (!(at_s < 0.0)) return false;
      continue;
    }
    const double t = -at_s / slope;
    if (slope > 0.0)
      t_hi = std::min(t_hi, t);
    else
      t_lo = std::max(t_lo, t);
    if (!(t_lo < t_hi)) return false;
  }
  return start_outside && t_lo < t_hi;
}

bool ShaftProofs::beyond_a_face(const Occluder& o, const Bounds3& box, const Vec3& light) const {
  const double shrink = o.tolerance + 2.0 * margin_;
  for (uint32_t i = 0; i < o.triangle_count; ++i) {
    const Face& f = faces_[o.first_triangle + i];
    if (!f.valid) return false;
    const Vec3 nearest = corner_towards(box, -f.normal);
    if (dot(f.normal, nearest) - f.offset > shrink && dot(f.normal, light) - f.offset > shrink)
      return true;
  }
  return false;
}

bool ShaftProofs::inside_convex(const Occluder& o, const Bounds3& box, const Vec3& light) const {
  const double shrink = o.tolerance + 2.0 * margin_;
  bool light_outside = false;
  for (uint32_t i = 0; i < o.triangle_count; ++i) {
    const Face& f = faces_[o.first_triangle + i];
    if (!f.valid) return false;
    const Vec3 farthest = corner_towards(box, f.normal);
    if (!(dot(f.normal, farthest) - f.offset < -shrink)) return false;
    light_outside = light_outside || dot(f.normal, light) - f.offset > shrink;
  }
  return light_outside;
}

}  // namespace lmm
