#pragma once
// The surfaces a lattice point can have as its sole surface (see needed_points.h): planes, each
// a group of coplanar triangles, spheres, closed convex meshes (convex_meshes.h), and pairs of
// two of those split by a slab (pair_surface()). Internal to the needed-point search.
//
// The search works with 32-bit group ids (one per plane group, then one per sphere, then one per
// convex mesh; a pair is two of them). Only the groups some stored point ends up with get a
// 16-bit sole-surface id and a SoleSurface record: a fine mesh has one plane per triangle, and
// nearly all its points are near several.

#include <cstdint>
#include <mutex>
#include <optional>
#include <span>
#include <utility>
#include <vector>

#include "core/scene.h"
#include "lightmesh/large_arrays.h"
#include "lightmesh/needed_points.h"

namespace lmm {

// Magnitude of the scene's coordinates: the largest |coordinate| plus the extent. Spawn offsets
// and vertex rounding are relative to it.
double coordinate_scale(const Scene& scene);

inline constexpr uint32_t kNoGroup = UINT32_MAX;

struct SurfaceGroups {
  struct Plane {
    uint32_t first = 0;      // the group's first triangle (global index): its plane is the group's
    double tolerance = 0.0;  // largest distance of a member's vertex from that plane
    double area = 0.0;       // < 0: a group of triangle `first` alone (see kSingle)
  };
  // The area of a group of one triangle, nearly every group of a fine mesh: its area and
  // tolerance are those of that triangle and its own plane, computed only if the group is used.
  static constexpr double kSingle = -1.0;
  LargeVector<uint32_t> triangle;  // group per SceneTriangles index, or kNoGroup
  std::vector<Plane> planes;       // group ids [0, planes.size())
  size_t sphere_count = 0;         // group id planes.size() + i is sphere i
  // Closed convex meshes (connected parts of a scene mesh), whose triangles take this group
  // instead of their planes': group id planes.size() + sphere_count + i is convex[i].
  struct Convex {
    uint32_t first = 0;  // its first triangle (global index)
    Vec3 centroid;
    double tolerance = 0.0;
    double area = 0.0;
    double radius = 0.0;  // the largest distance of a vertex from the centroid
  };
  std::vector<Convex> convex;

  uint32_t sphere_group(size_t sphere) const { return uint32_t(planes.size() + sphere); }
  uint32_t convex_group(size_t i) const { return uint32_t(planes.size() + sphere_count + i); }
};

// Groups the triangles of each closed convex part, then the other triangles by plane. Parallel;
// the result does not depend on the thread count. Throws UsageError beyond 2^32 - 1 groups.
SurfaceGroups group_surfaces(const Scene& scene);

// The scene's surface groups, computed on first use (thread-safe) and then shared: the
// needed-point search and the shaft proofs (shaft_proofs.h) group the same triangles.
class LazySurfaceGroups {
 public:
  explicit LazySurfaceGroups(const Scene& scene) : scene_(scene) {}  // scene outlives this
  const SurfaceGroups& get() const {
    std::call_once(once_, [&] { groups_ = group_surfaces(scene_); });
    return groups_;
  }

 private:
  const Scene& scene_;
  mutable std::once_flag once_;
  mutable SurfaceGroups groups_;
};

struct SoleSurfaceTable {
  std::vector<uint16_t> id;       // per entry of `used`: its sole-surface id, or kNoSoleSurface
  std::vector<uint16_t> pair_id;  // per entry of `pairs`: its Pair surface's id, or none
  std::vector<SoleSurface> surfaces;
};

// Sole-surface ids for the groups in `used` (ascending, unique), by decreasing area (ties: the
// earlier primitive first), so that if more than 65535 are used the ids go where they save most
// (floors, walls, big spheres); the rest get kNoSoleSurface.
// `pairs` (ascending, unique, each ascending, both groups in `used`) get Pair surfaces after
// the single ones, where their members have ids and a slab separates them (pair_surface()).
SoleSurfaceTable number_sole_surfaces(const Scene& scene, const SurfaceGroups& groups,
                                      std::span<const uint32_t> used,
                                      std::span<const std::pair<uint32_t, uint32_t>> pairs = {});

// The Pair surface of two single surfaces (ids a and b), or nothing: two balls (spheres, or
// convex meshes within their radius) with distinct centres, split along the line between them;
// a ball and a plane, split by the plane. Two planes make no pair.
std::optional<SoleSurface> pair_surface(const SoleSurface& a, uint16_t a_id, const SoleSurface& b,
                                        uint16_t b_id);

}  // namespace lmm
