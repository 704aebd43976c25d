#pragma once
// Finds the closed convex parts of a scene's meshes (a tessellated ball, a box) for the sole
// surfaces of the needed-point search: a lattice point near only such a part can have Psi's
// visibility segments decided without tracing (interpolation.cpp), as for planes and spheres.

#include <vector>

#include "core/scene.h"
#include "lightmesh/sole_surfaces.h"

namespace lmm {

// Appends to groups.convex each connected part of a scene mesh or instance that is closed (every
// edge shared by exactly two triangles of opposite winding), convex at every edge within
// `tolerance` and has its centroid behind every face; its triangles' entries in groups.triangle
// (SceneTriangles numbering) become that group.
void mark_convex_meshes(const Scene& scene, double tolerance, SurfaceGroups& groups);

}  // namespace lmm
