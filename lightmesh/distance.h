#pragma once
// Exact (double precision) point-to-primitive distances. They decide which lattice points are
// stored, so they must be exact rather than conservative: a point kept by mistake only costs
// memory, but a point dropped by mistake would be missing from an interpolation set.

#include "core/math.h"

namespace lmm {

// Squared distance from p to the closed segment [a, b] (a point when a == b).
double squared_distance_to_segment(const Vec3& p, const Vec3& a, const Vec3& b);

// Squared distance from p to the closed triangle (a, b, c). Degenerate (zero-area, or slivers
// whose normal is rounding noise) triangles are treated as the union of their edges.
double squared_distance_to_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c);

// Distance from p to the surface of the sphere (centre, radius): | |p - centre| - radius |.
inline double distance_to_sphere_surface(const Vec3& p, const Vec3& centre, double radius) {
  return std::abs(length(p - centre) - radius);
}

}  // namespace lmm
