#include "lightmesh/distance.h"

#include <algorithm>

namespace lmm {

double squared_distance_to_segment(const Vec3& p, const Vec3& a, const Vec3& b) {
  const Vec3 ab = b - a;
  const double len2 = dot(ab, ab);
  const double t = len2 > 0.0 ? std::clamp(dot(p - a, ab) / len2, 0.0, 1.0) : 0.0;
  return length_squared(p - (a + ab * t));
}

// The projection of p onto the plane decides: inside the triangle the distance is that to the
// plane, otherwise to the nearest edge. Unlike a Voronoi-region walk, a misjudged inside test
// (rounding, for a point near an edge or a sliver triangle) then only picks between two nearly
// equal distances, so the result stays within rounding of the exact one for any shape.
double squared_distance_to_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 ab = b - a, ac = c - a;
  const Vec3 n = cross(ab, ac);
  const double n2 = length_squared(n);
  // Below sin(angle) ~ 1e-12 the normal's direction is rounding noise: treat it as a segment.
  if (n2 > 1e-24 * length_squared(ab) * length_squared(ac)) {
    const Vec3 pa = a - p, pb = b - p, pc = c - p;
    if (dot(cross(pb, pc), n) >= 0.0 && dot(cross(pc, pa), n) >= 0.0 &&
        dot(cross(pa, pb), n) >= 0.0) {
      const double s = dot(pa, n);
      return s * s / n2;
    }
  }
  return std::min({squared_distance_to_segment(p, a, b), squared_distance_to_segment(p, b, c),
                   squared_distance_to_segment(p, c, a)});
}

}  // namespace lmm
