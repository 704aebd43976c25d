#pragma once
// The surfaces a lattice point can have as its sole surface (see needed_points.h): planes, each
// a group of coplanar triangles, and spheres. Internal to the needed-point search.

#include <cstdint>
#include <vector>

#include "core/scene.h"
#include "lightmesh/needed_points.h"

namespace lmm {

// Magnitude of the scene's coordinates: the largest |coordinate| plus the extent. Spawn offsets
// and vertex rounding are relative to it.
double coordinate_scale(const Scene& scene);

struct SurfaceNumbering {
  std::vector<uint16_t> triangle;  // per triangle, meshes in scene order: surface id or none
  std::vector<uint16_t> sphere;    // per sphere
  std::vector<SoleSurface> surfaces;
};

// Groups coplanar triangles into planes and numbers planes and spheres by decreasing area, so
// that if a scene has more than 65535 of them the 16-bit ids go where they save most (floors,
// walls, big spheres); the rest, and degenerate triangles, get kNoSoleSurface. Parallel; the
// result does not depend on the thread count.
SurfaceNumbering number_surfaces(const Scene& scene);

}  // namespace lmm
