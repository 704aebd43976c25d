#pragma once
// Finds the closed convex parts of a scene's meshes (a tessellated ball, a box) for the sole
// surfaces of the needed-point search: a lattice point near only such a part can have Psi's
// visibility segments decided without tracing (interpolation.cpp), as for planes and spheres.

#include <vector>

#include "core/scene.h"
#include "lightmesh/sole_surfaces.h"

namespace lmm {

struct ConvexParts {
  std::vector<SurfaceGroups::Convex> parts;
  LargeVector<uint32_t> part_of;  // per SceneTriangles index: its index in `parts`, or kNoGroup
};

// Each connected part of a scene mesh or instance that is closed (every edge shared by exactly
// two triangles of opposite winding), convex at every edge within `tolerance` and has its
// centroid behind every face, in scene order. Parallel; the result does not depend on the
// thread count. Parts of at most `local_part_limit` triangles are checked one by one in
// parallel (a field of balls); a mesh with a larger part is checked vertex by vertex over
// the whole mesh. Both give the same parts.
inline constexpr size_t kLocalPartLimit = 1 << 16;
ConvexParts find_convex_parts(const Scene& scene, double tolerance,
                              size_t local_part_limit = kLocalPartLimit);

}  // namespace lmm
