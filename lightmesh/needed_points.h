#pragma once
// Which lattice points the light mesh stores: the "needed" points, those closer than r to some
// surface. Only they can fall inside the interpolation sphere of a shaded surface point, so the
// mesh grows with surface area / h^2 rather than with the volume of the scene / h^3.

#include <cstdint>
#include <vector>

#include "core/progress.h"
#include "core/scene.h"
#include "lightmesh/lattice.h"

namespace lmm {

// Id of the "sole surface" of a stored point: the one plane (a group of coplanar triangles),
// sphere or closed convex mesh that holds every primitive within near_distance() of the point,
// or the Pair of two of them that do. A segment ending at the point and shorter than that can
// only be blocked by that surface, which algorithm Psi then decides without tracing (a plane
// cannot block a segment with both ends on one side; a sphere cannot block one that stays outside
// it or inside it; a convex mesh cannot block one from a point of a face's outer side to a point
// in front of that face; a Pair leaves the member on the segment's side of its slab to decide).
inline constexpr uint16_t kNoSoleSurface = 0xFFFF;  // several surfaces, or a degenerate triangle

struct SoleSurface {
  // ConvexMesh: a closed convex triangle mesh (centre: its centroid; tolerance: how far a vertex
  // may lie in front of a neighbouring face's plane, their rounding; radius: its vertices'
  // largest distance from the centre).
  // Pair: two of the others (`members`, ids of surfaces that are not pairs) split by a slab:
  // members[0] lies in dot(normal, y) <= first_max and members[1] in dot(normal, y) >=
  // second_min, so a segment wholly below second_min meets only members[0] and one wholly above
  // first_max only members[1] (two balls, or a ball and a floor, that nearly touch).
  enum class Kind : uint8_t { Plane, Sphere, ConvexMesh, Pair };
  Kind kind = Kind::Plane;
  // Plane: dot(normal, x) == offset, normal unit; tolerance = the largest distance of a vertex
  // of the plane's triangles from it (their float rounding).
  Vec3 normal;
  double offset = 0.0;
  double tolerance = 0.0;
  // Sphere.
  Vec3 centre;
  double radius = 0.0;
  // Pair.
  uint16_t members[2] = {0, 0};
  double first_max = 0.0, second_min = 0.0;

  bool operator==(const SoleSurface&) const = default;
};

struct NeededPoints {
  std::vector<PointKey> keys;  // sorted, unique
  std::vector<uint16_t> sole;  // per key: index into surfaces, or kNoSoleSurface
  std::vector<SoleSurface> surfaces;
  double seconds = 0.0;  // wall time of the search
};

// A point is needed if its exact distance to a surface is below this: r plus a relative 1e-9,
// so the rounding of a shaded point's coordinates cannot make a point inside its sphere missing.
inline double needed_distance(const Lattice& lattice) { return lattice.radius() * (1.0 + 1e-9); }

// The distance within which a primitive counts as "near" a point for its sole surface.
// It exceeds r by twice the largest spawn offset a SurfacePoint of this scene can have (a
// segment tested by Psi starts at the spawn origin, not at the surface point) plus r/1024.
double near_distance(const Scene& scene, const Lattice& lattice);

// About how many points find_needed_points() would find, from the surface area alone (a slab of
// width 2r around each surface, h^3 per point), in time linear in the primitives and without
// any lattice work: for choosing whether a frame's mesh (lattice_use.h) pays.
double estimated_needed_points(const Scene& scene, const Lattice& lattice);

// Finds the needed points of every triangle and sphere of the scene, in parallel over
// primitives (large primitives are split into slabs); the result does not depend on the thread
// count. With `only`, just the needed points among those (a view's, lattice_use.h), each with the
// same sole surface as in the whole search: every primitive near it still reports, and points
// outside cost no distance. Throws UsageError if the lattice coordinates of the scene overflow
// the packed key. Reports its progress ("needed points") to `progress`. With a share
// (light_mesh.h), each process searches a run of the work items and the processes exchange
// what they found: every one gets the result of one process searching all of them.
// `groups`: the scene's surface groups if another user shares them (else computed here).
class SparseLattice;
class LightMeshShare;
class LazySurfaceGroups;
NeededPoints find_needed_points(const Scene& scene, const Lattice& lattice,
                                const SparseLattice* only = nullptr,
                                const ProgressSink& progress = {}, LightMeshShare* share = nullptr,
                                const LazySurfaceGroups* groups = nullptr);

}  // namespace lmm
