#pragma once
// Internal to the needed-point search (needed_points.cpp plans the work items and reduces their
// results): the walks over the lattice points near one primitive, which report each point with
// its distance class and its primitive's surface group into the item's map.

#include <cstdint>

#include "core/scene.h"
#include "lightmesh/lattice.h"
#include "lightmesh/needed_points.h"
#include "lightmesh/needed_points_maps.h"
#include "lightmesh/sole_surfaces.h"
#include "lightmesh/sparse_lattice.h"

namespace lmm::needed_points_detail {

// One primitive's share of the search: the lattice columns [slab_lo, slab_hi] along its slab
// axis. Small primitives are searched whole, large ones in several slabs so that two huge floor
// triangles do not serialise the search.
struct WorkItem {
  uint32_t first, last;  // primitive range [first, last)
  int64_t slab_lo, slab_hi;
  bool over_given_points = false;  // one primitive, searched_over_given_points()
};

class Searcher {
 public:
  // Throws UsageError if the scene has 2^32 primitives or more.
  // `groups`: the scene's, if already known (else computed here).
  Searcher(const Scene& scene, const Lattice& lattice, const SparseLattice* only,
           const LazySurfaceGroups* groups = nullptr);

  uint32_t primitive_count() const { return triangle_count_ + uint32_t(scene_.spheres.size()); }
  const SurfaceGroups& groups() const { return *groups_; }

  // Lattice index ranges of the primitive's bounds grown by the near distance; slab_axis is the
  // first column axis (the one work is split along).
  // Throws UsageError for non-finite coordinates or indices beyond the packed key.
  void ranges(uint32_t prim, int64_t lo[3], int64_t hi[3], int& slab_axis) const;

  // With given points, a primitive whose lattice box has more columns than the given set has
  // bricks is searched over those bricks instead of its own columns: a sky dome of radius 1e4
  // around a scene at h = 0.15 walks 1.8e10 columns, while a frame reads a few thousand points
  // of it. Either walk considers every given point within the near distance, so the result is
  // the same; this one costs the view's size, not the primitive's area.
  // `columns`: the primitive's ranges() over its slab axis and the next.
  bool searched_over_given_points(double columns) const {
    return only_ && columns > double(only_->brick_count());
  }

  // Reports into `out` every lattice point within the near distance of the item's primitives.
  void search(const WorkItem& item, ItemPoints& out) const;

 private:
  static double sq(double x) { return x * x; }

  // Instances' triangles are transformed here, one at a time, never copied for the scene.
  void triangle(uint32_t global, Vec3 v[3]) const { triangles_.corners(global, v); }

  // Reports lattice point k for a primitive of `group`; squared_distance() is called only if
  // the report can change the point.
  template <class Distance>
  void consider(const LatticeCoord& k, uint32_t group, ItemPoints& out, Distance&& squared_distance,
                const BrickWindow* window = nullptr) const;

  // The lattice coordinate with index iu on axis U, iv on axis U + 1 and iw on axis U + 2 (mod
  // 3); U is a template parameter so that no array is indexed at run time in the inner loop.
  template <int U>
  LatticeCoord coord(int64_t iu, int64_t iv, int64_t iw) const;

  // The restricting set's bricks over the absolute index box [lo, hi].
  bool open_window(BrickWindow& window, const int64_t lo[3], const int64_t hi[3]) const;

  // Consecutive triangles of one group (a patch of a tessellated ball: mesh order keeps
  // neighbours together) spanning at most 2h, searched as one: each lattice point near the patch
  // is looked at once instead of once per triangle, and once one triangle makes it needed no
  // other can change it. Merging per patch gives what merging per triangle gives (merges are
  // idempotent and commutative).
  struct Cluster {
    static constexpr size_t kMax = 64;
    size_t size = 0;
    uint32_t group = kNoGroup;
    Vec3 v[kMax][3];
    Vec3 centre[kMax];
    double bound2[kMax];  // (circumradius about the centroid + near)^2
    Bounds3 box;
  };

  // Fills `c` with triangles from `first` on (before `last`); returns how many.
  size_t gather_cluster(uint32_t first, uint32_t last, Cluster& c) const;
  void search_cluster(const Cluster& c, ItemPoints& out) const;

  // Walks the columns along the dominant normal axis w; in each column only the few lattice
  // points of the slab |distance to the plane| < near can qualify, so a large tilted triangle
  // costs its area / h^2, not its bounding volume / h^3.
  void search_triangle(uint32_t prim, int64_t slab_lo, int64_t slab_hi, ItemPoints& out) const;
  template <int u>
  void search_triangle(uint32_t prim, const Vec3 v[3], const int64_t lo[3], const int64_t hi[3],
                       int64_t slab_lo, int64_t slab_hi, ItemPoints& out) const;

  void search_given_points(uint32_t prim, ItemPoints& out) const;

  // Walks the (x, y) columns; in each, the points within `near` of the sphere's surface form
  // at most two z intervals (through the shell above and below the centre).
  void search_sphere(size_t index, int64_t slab_lo, int64_t slab_hi, ItemPoints& out) const;

  const Scene& scene_;
  const Lattice& lattice_;
  const SparseLattice* only_;
  double need2_, near_, near2_;
  SceneTriangles triangles_;
  uint32_t triangle_count_ = 0;
  SurfaceGroups own_groups_;  // without shared ones
  const SurfaceGroups* groups_ = nullptr;
};

}  // namespace lmm::needed_points_detail
