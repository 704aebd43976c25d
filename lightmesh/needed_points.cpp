#include "lightmesh/needed_points.h"

#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_sort.h>

#include <algorithm>
#include <cmath>
#include <sstream>

#include "core/error.h"
#include "core/stats.h"
#include "lightmesh/distance.h"
#include "lightmesh/needed_points_maps.h"
#include "lightmesh/sole_surfaces.h"
#include "lightmesh/sparse_lattice.h"

namespace lmm {
namespace {

using needed_points_detail::BrickWindow;
using needed_points_detail::Emit;
using needed_points_detail::ItemPoints;

// Reduces a key-sorted run of emits to one entry per key: needed if any primitive needs it; a
// group only if every near primitive belongs to that same group.
void reduce_sorted(std::vector<Emit>& items) {
  size_t out = 0;
  for (size_t i = 0; i < items.size();) {
    Emit merged = items[i];
    size_t j = i + 1;
    for (; j < items.size() && items[j].key == merged.key; ++j) {
      merged.needed |= items[j].needed;
      merged.groups.add(items[j].groups);
    }
    items[out++] = merged;
    i = j;
  }
  items.resize(out);
}

// One primitive's share of the search: the lattice columns [slab_lo, slab_hi] along its slab
// axis. Small primitives are searched whole, large ones in several slabs so that two huge floor
// triangles do not serialise the search.
struct WorkItem {
  uint32_t first, last;  // primitive range [first, last)
  int64_t slab_lo, slab_hi;
};

class Searcher {
 public:
  Searcher(const Scene& scene, const Lattice& lattice, const SparseLattice* only)
      : scene_(scene),
        lattice_(lattice),
        only_(only),
        need2_(sq(needed_distance(lattice))),
        near_(near_distance(scene, lattice)),
        near2_(sq(near_)),
        triangles_(scene) {
    if (triangles_.size() + scene.spheres.size() >= UINT32_MAX)
      throw UsageError("light mesh: the scene renders 2^32 primitives or more");
    triangle_count_ = uint32_t(triangles_.size());
    groups_ = group_surfaces(scene);
  }

  uint32_t primitive_count() const { return triangle_count_ + uint32_t(scene_.spheres.size()); }
  const SurfaceGroups& groups() const { return groups_; }

  // Lattice index ranges of the primitive's bounds grown by the near distance; slab_axis is the
  // first column axis (the one work is split along).
  void ranges(uint32_t prim, int64_t lo[3], int64_t hi[3], int& slab_axis) const {
    Bounds3 box;
    slab_axis = 0;
    if (prim < triangle_count_) {
      Vec3 v[3];
      triangle(prim, v);
      for (const Vec3& x : v) box.extend(x);
      const Vec3 n = cross(v[1] - v[0], v[2] - v[0]);
      int w = 0;
      for (int i = 1; i < 3; ++i)
        if (std::abs(n[i]) > std::abs(n[w])) w = i;
      slab_axis = (w + 1) % 3;
    } else {
      const Sphere& s = scene_.spheres[prim - triangle_count_];
      const Vec3 rr{s.radius, s.radius, s.radius};
      box.extend(s.centre - rr);
      box.extend(s.centre + rr);
    }
    if (!is_finite(box.lo) || !is_finite(box.hi))
      throw UsageError("light mesh: a primitive has non-finite coordinates");
    for (int axis = 0; axis < 3; ++axis) {
      lo[axis] = lattice_.index_at_or_above(axis, box.lo[axis] - near_);
      hi[axis] = lattice_.index_at_or_below(axis, box.hi[axis] + near_);
      if (!packable(lattice_.key_index(axis, lo[axis]), lattice_.key_index(axis, hi[axis]), 0)) {
        std::ostringstream os;
        os << "light mesh step h = " << lattice_.step()
           << " is too small for the scene's extent: lattice coordinates exceed +-2^20 steps "
              "from the scene's centre";
        throw UsageError(os.str());
      }
    }
  }

  // With given points, a primitive whose lattice box has more columns than the given set has
  // bricks is searched over those bricks instead of its own columns: a sky dome of radius 1e4
  // around a scene at h = 0.15 walks 1.8e10 columns, while a frame reads a few thousand points
  // of it. Either walk considers every given point within the near distance, so the result is
  // the same; this one costs the view's size, not the primitive's area.
  bool searched_over_given_points(uint32_t prim) const {
    if (!only_) return false;
    int64_t lo[3], hi[3];
    int s;
    ranges(prim, lo, hi, s);
    const int t = (s + 1) % 3;
    const double columns = double(hi[s] - lo[s] + 1) * double(hi[t] - lo[t] + 1);
    return columns > double(only_->brick_count());
  }

  void search(const WorkItem& item, ItemPoints& out) const {
    const bool whole = item.slab_lo == INT64_MIN && item.slab_hi == INT64_MAX;
    Cluster cluster;
    for (uint32_t prim = item.first; prim < item.last;) {
      if (whole && searched_over_given_points(prim)) {
        search_given_points(prim, out);
        ++prim;
        continue;
      }
      if (prim >= triangle_count_) {
        search_sphere(prim - triangle_count_, item.slab_lo, item.slab_hi, out);
        ++prim;
        continue;
      }
      if (whole && gather_cluster(prim, item.last, cluster) > 1) {
        search_cluster(cluster, out);
        prim += uint32_t(cluster.size);
        continue;
      }
      search_triangle(prim, item.slab_lo, item.slab_hi, out);
      ++prim;
    }
  }

 private:
  static double sq(double x) { return x * x; }

  // Instances' triangles are transformed here, one at a time, never copied for the scene.
  void triangle(uint32_t global, Vec3 v[3]) const { triangles_.corners(global, v); }

  // Reports lattice point k for a primitive of `group`; squared_distance() is called only if
  // the report can change the point.
  template <class Distance>
  void consider(const LatticeCoord& k, uint32_t group, ItemPoints& out,
                Distance&& squared_distance, const BrickWindow* window = nullptr) const {
    if (only_ && !(window ? window->contains(k) : only_->find(k) != SparseLattice::kAbsent))
      return;
    const PointKey key = point_key_of(k);
    if (out.settled(key, group)) return;
    const double d2 = squared_distance();
    if (d2 < near2_) out.merge(key, group, d2 < need2_);
  }

  // The lattice coordinate with index iu on axis U, iv on axis U + 1 and iw on axis U + 2 (mod
  // 3); U is a template parameter so that no array is indexed at run time in the inner loop.
  template <int U>
  LatticeCoord coord(int64_t iu, int64_t iv, int64_t iw) const {
    if constexpr (U == 0) return lattice_.coord_at(iu, iv, iw);
    if constexpr (U == 1) return lattice_.coord_at(iw, iu, iv);
    if constexpr (U == 2) return lattice_.coord_at(iv, iw, iu);
  }

  // The restricting set's bricks over the absolute index box [lo, hi].
  bool open_window(BrickWindow& window, const int64_t lo[3], const int64_t hi[3]) const {
    int64_t key_lo[3], key_hi[3];
    for (int axis = 0; axis < 3; ++axis) {
      key_lo[axis] = lattice_.key_index(axis, lo[axis]);
      key_hi[axis] = lattice_.key_index(axis, hi[axis]);
    }
    return window.open(*only_, key_lo, key_hi);
  }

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
  size_t gather_cluster(uint32_t first, uint32_t last, Cluster& c) const {
    c.size = 0;
    c.group = groups_.triangle[first];
    c.box = Bounds3{};
    if (c.group == kNoGroup) return 0;
    const double limit = 2.0 * lattice_.step();
    for (uint32_t t = first; t < last && t < triangle_count_ && c.size < Cluster::kMax; ++t) {
      if (groups_.triangle[t] != c.group) break;
      Vec3* v = c.v[c.size];
      triangle(t, v);
      Bounds3 grown = c.box;
      for (int i = 0; i < 3; ++i) grown.extend(v[i]);
      const Vec3 extent = grown.hi - grown.lo;
      if (c.size > 0 && std::max({extent.x, extent.y, extent.z}) > limit) break;
      c.box = grown;
      const Vec3 centre = (v[0] + v[1] + v[2]) / 3.0;
      const double radius =
          std::sqrt(std::max({length_squared(v[0] - centre), length_squared(v[1] - centre),
                              length_squared(v[2] - centre)})) +
          near_;
      c.centre[c.size] = centre;
      c.bound2[c.size] = radius * radius;
      ++c.size;
    }
    return c.size;
  }

  void search_cluster(const Cluster& c, ItemPoints& out) const {
    int64_t lo[3], hi[3];
    for (int axis = 0; axis < 3; ++axis) {
      lo[axis] = lattice_.index_at_or_above(axis, c.box.lo[axis] - near_);
      hi[axis] = lattice_.index_at_or_below(axis, c.box.hi[axis] + near_);
    }
    BrickWindow window;
    const bool windowed = only_ && open_window(window, lo, hi);
    if (windowed && !window.any()) return;
    const Vec3 middle = (c.box.lo + c.box.hi) * 0.5;
    const double reach = length(c.box.hi - middle) + near_;
    const double reach2 = reach * reach;
    for (int64_t a = lo[0]; a <= hi[0]; ++a)
      for (int64_t b = lo[1]; b <= hi[1]; ++b)
        for (int64_t k3 = lo[2]; k3 <= hi[2]; ++k3) {
          const LatticeCoord k = lattice_.coord_at(a, b, k3);
          const Vec3 x = lattice_.point(k);
          if (length_squared(x - middle) >= reach2) continue;
          if (only_ && !(windowed ? window.contains(k) : only_->find(k) != SparseLattice::kAbsent))
            continue;
          const PointKey key = point_key_of(k);
          if (out.settled(key, c.group)) continue;
          double best = INFINITY;
          for (size_t t = 0; t < c.size && !(best < need2_); ++t) {
            if (length_squared(x - c.centre[t]) >= c.bound2[t]) continue;
            best = std::min(best, squared_distance_to_triangle(x, c.v[t][0], c.v[t][1], c.v[t][2]));
          }
          if (best < near2_) out.merge(key, c.group, best < need2_);
        }
  }

  // Walks the columns along the dominant normal axis w; in each column only the few lattice
  // points of the slab |distance to the plane| < near can qualify, so a large tilted triangle
  // costs its area / h^2, not its bounding volume / h^3.
  void search_triangle(uint32_t prim, int64_t slab_lo, int64_t slab_hi, ItemPoints& out) const {
    Vec3 v[3];
    triangle(prim, v);
    int64_t lo[3], hi[3];
    int u;
    ranges(prim, lo, hi, u);
    if (u == 0)
      search_triangle<0>(prim, v, lo, hi, slab_lo, slab_hi, out);
    else if (u == 1)
      search_triangle<1>(prim, v, lo, hi, slab_lo, slab_hi, out);
    else
      search_triangle<2>(prim, v, lo, hi, slab_lo, slab_hi, out);
  }

  template <int u>
  void search_triangle(uint32_t prim, const Vec3 v[3], const int64_t lo[3], const int64_t hi[3],
                       int64_t slab_lo, int64_t slab_hi, ItemPoints& out) const {
    const uint32_t group = groups_.triangle[prim];
    const Vec3 n = cross(v[1] - v[0], v[2] - v[0]);
    constexpr int w = (u + 2) % 3, vv = (u + 1) % 3;
    const int64_t u_lo = std::max(lo[u], slab_lo), u_hi = std::min(hi[u], slab_hi);
    BrickWindow window;
    const bool windowed = only_ && open_window(window, lo, hi);
    if (windowed && !window.any()) return;  // no point of the set anywhere near
    const double nlen = length(n);
    const bool flat = nlen > 0.0 && std::isfinite(nlen);
    const Vec3 nn = flat ? n / nlen : Vec3{};
    const double d = dot(nn, v[0]);
    const double half = flat ? near_ / std::abs(nn[w]) : 0.0;
    const double h = lattice_.step();
    const Vec3& o = lattice_.origin();
    // A bounding sphere rejects most of the candidates of triangles smaller than h (a fine
    // mesh) before the exact distance.
    const Vec3 centre = (v[0] + v[1] + v[2]) / 3.0;
    const double bound =
        std::sqrt(std::max({length_squared(v[0] - centre), length_squared(v[1] - centre),
                            length_squared(v[2] - centre)})) +
        near_;
    const double bound2 = bound * bound;
    for (int64_t iu = u_lo; iu <= u_hi; ++iu) {
      const double xu = o[u] + h * double(iu);
      for (int64_t iv = lo[vv]; iv <= hi[vv]; ++iv) {
        const double xv = o[vv] + h * double(iv);
        int64_t w_lo = lo[w], w_hi = hi[w];
        if (flat) {  // degenerate triangles scan their (thin) box
          const double xw = (d - nn[u] * xu - nn[vv] * xv) / nn[w];
          w_lo = std::max(w_lo, lattice_.index_at_or_above(w, xw - half) - 1);
          w_hi = std::min(w_hi, lattice_.index_at_or_below(w, xw + half) + 1);
        }
        for (int64_t iw = w_lo; iw <= w_hi; ++iw) {
          const LatticeCoord k = coord<u>(iu, iv, iw);
          const Vec3 x = lattice_.point(k);
          if (length_squared(x - centre) >= bound2) continue;
          consider(
              k, group, out, [&] { return squared_distance_to_triangle(x, v[0], v[1], v[2]); },
              windowed ? &window : nullptr);
        }
      }
    }
  }

  void search_given_points(uint32_t prim, ItemPoints& out) const {
    int64_t lo[3], hi[3];
    int axis;
    ranges(prim, lo, hi, axis);
    const bool sphere = prim >= triangle_count_;
    const size_t sphere_index = sphere ? prim - triangle_count_ : 0;
    const uint32_t group =
        sphere ? groups_.sphere_group(sphere_index) : groups_.triangle[prim];
    Vec3 v[3];
    if (!sphere) triangle(prim, v);
    auto squared_distance = [&](const Vec3& x) {
      if (!sphere) return squared_distance_to_triangle(x, v[0], v[1], v[2]);
      const Sphere& s = scene_.spheres[sphere_index];
      return sq(distance_to_sphere_surface(x, s.centre, s.radius));
    };
    // The bricks' coordinates count from the key anchor, the primitive's ranges in absolute
    // indices.
    for (int a = 0; a < 3; ++a) {
      lo[a] = lattice_.key_index(a, lo[a]);
      hi[a] = lattice_.key_index(a, hi[a]);
    }
    for (const Brick& brick : only_->bricks()) {
      const LatticeCoord corner = coord_of(brick.key, 0);
      bool overlaps = true;
      for (int a = 0; a < 3; ++a)
        overlaps &= int64_t(corner[a]) + kBrickEdge - 1 >= lo[a] && int64_t(corner[a]) <= hi[a];
      if (!overlaps) continue;
      SparseLattice::for_each_point_in(brick, [&](uint32_t, const LatticeCoord& k) {
        for (int a = 0; a < 3; ++a)
          if (k[a] < lo[a] || k[a] > hi[a]) return;
        const PointKey key = point_key_of(k);
        if (out.settled(key, group)) return;
        const double d2 = squared_distance(lattice_.point(k));
        if (d2 < near2_) out.merge(key, group, d2 < need2_);
      });
    }
  }

  // Walks the (x, y) columns; in each, the points within `near` of the sphere's surface form
  // at most two z intervals (through the shell above and below the centre).
  void search_sphere(size_t index, int64_t slab_lo, int64_t slab_hi, ItemPoints& out) const {
    const Sphere& s = scene_.spheres[index];
    const uint32_t group = groups_.sphere_group(index);
    int64_t lo[3], hi[3];
    int axis;
    ranges(triangle_count_ + uint32_t(index), lo, hi, axis);
    const double outer2 = sq(s.radius + near_);
    const double h = lattice_.step();
    const Vec3& o = lattice_.origin();
    auto scan = [&](int64_t a, int64_t b, int64_t c_lo, int64_t c_hi) {
      for (int64_t c = std::max(c_lo, lo[2]); c <= std::min(c_hi, hi[2]); ++c) {
        const LatticeCoord k = lattice_.coord_at(a, b, c);
        consider(k, group, out, [&] {
          return sq(distance_to_sphere_surface(lattice_.point(k), s.centre, s.radius));
        });
      }
    };
    for (int64_t a = std::max(lo[0], slab_lo); a <= std::min(hi[0], slab_hi); ++a) {
      const double dx = o.x + h * double(a) - s.centre.x;
      for (int64_t b = lo[1]; b <= hi[1]; ++b) {
        const double dy = o.y + h * double(b) - s.centre.y;
        const double q = dx * dx + dy * dy;
        if (q >= outer2) continue;
        const double outer = std::sqrt(outer2 - q);
        const double inner2 = s.radius > near_ ? sq(s.radius - near_) - q : 0.0;
        const double inner = inner2 > 0.0 ? std::sqrt(inner2) : 0.0;
        const int64_t top_lo = lattice_.index_at_or_above(2, s.centre.z + inner) - 1;
        const int64_t top_hi = lattice_.index_at_or_below(2, s.centre.z + outer) + 1;
        const int64_t bottom_lo = lattice_.index_at_or_above(2, s.centre.z - outer) - 1;
        const int64_t bottom_hi = lattice_.index_at_or_below(2, s.centre.z - inner) + 1;
        if (bottom_hi >= top_lo) {
          scan(a, b, bottom_lo, top_hi);
        } else {
          scan(a, b, bottom_lo, bottom_hi);
          scan(a, b, top_lo, top_hi);
        }
      }
    }
  }

  const Scene& scene_;
  const Lattice& lattice_;
  const SparseLattice* only_;
  double need2_, near_, near2_;
  SceneTriangles triangles_;
  uint32_t triangle_count_ = 0;
  SurfaceGroups groups_;
};

// Splits the primitives into work items of roughly kColumnsPerItem lattice columns each.
std::vector<WorkItem> plan_work(const Searcher& searcher) {
  constexpr int64_t kColumnsPerItem = 1 << 14;
  std::vector<WorkItem> items;
  int64_t pending = 0;  // columns of the open item of small primitives
  for (uint32_t prim = 0; prim < searcher.primitive_count(); ++prim) {
    int64_t lo[3], hi[3];
    int s;
    searcher.ranges(prim, lo, hi, s);
    const int t = (s + 1) % 3;  // the second column axis
    const int64_t width = std::max<int64_t>(hi[s] - lo[s] + 1, 1);
    const int64_t columns = width * std::max<int64_t>(hi[t] - lo[t] + 1, 1);
    if (searcher.searched_over_given_points(prim)) {
      items.push_back({prim, prim + 1, INT64_MIN, INT64_MAX});
      pending = 0;
      continue;
    }
    if (columns > kColumnsPerItem) {
      const int64_t per_slab = std::max<int64_t>(1, kColumnsPerItem / (columns / width));
      for (int64_t a = lo[s]; a <= hi[s]; a += per_slab)
        items.push_back({prim, prim + 1, a, std::min(hi[s], a + per_slab - 1)});
      pending = 0;
      continue;
    }
    if (pending > 0 && pending + columns <= kColumnsPerItem && items.back().last == prim) {
      items.back().last = prim + 1;
      pending += columns;
    } else {
      items.push_back({prim, prim + 1, INT64_MIN, INT64_MAX});
      pending = columns;
    }
  }
  return items;
}

}  // namespace

double near_distance(const Scene& scene, const Lattice& lattice) {
  const double spawn_offset = kRelativeSpawnOffset * coordinate_scale(scene);
  return lattice.radius() * (1.0 + 1.0 / 1024.0) + 2.0 * spawn_offset;
}

double estimated_needed_points(const Scene& scene, const Lattice& lattice) {
  double area = 0.0;
  const SceneTriangles triangles(scene);
  for (size_t t = 0; t < triangles.size(); ++t) {
    Vec3 v[3];
    triangles.corners(t, v);
    area += 0.5 * length(cross(v[1] - v[0], v[2] - v[0]));
  }
  for (const Sphere& s : scene.spheres) area += 4.0 * kPi * s.radius * s.radius;
  const double h = lattice.step();
  return area * 2.0 * lattice.radius() / (h * h * h);
}

NeededPoints find_needed_points(const Scene& scene, const Lattice& lattice,
                                const SparseLattice* only) {
  const Timer timer;
  Searcher searcher(scene, lattice, only);
  const std::vector<WorkItem> items = plan_work(searcher);

  // One output per work item, reduced within the item, so the result is the same whatever
  // thread ran which item.
  std::vector<std::vector<Emit>> partial(items.size());
  tbb::enumerable_thread_specific<ItemPoints> maps;  // reused across items: no reallocation
  tbb::parallel_for(size_t(0), items.size(), [&](size_t i) {
    ItemPoints& map = maps.local();
    searcher.search(items[i], map);
    map.take(partial[i]);
  });

  size_t total = 0;
  for (const auto& p : partial) total += p.size();
  std::vector<Emit> all;
  all.reserve(total);
  for (auto& p : partial) {
    all.insert(all.end(), p.begin(), p.end());
    std::vector<Emit>().swap(p);
  }
  // The merge is commutative (OR of needed, intersection of planes), so the unstable parallel
  // sort still yields one deterministic result.
  tbb::parallel_sort(all.begin(), all.end(),
                     [](const Emit& x, const Emit& y) { return x.key < y.key; });
  reduce_sorted(all);

  NeededPoints result;
  size_t needed = 0;
  for (const Emit& e : all) needed += e.needed;
  result.keys.reserve(needed);
  result.sole.reserve(needed);
  std::vector<uint32_t> used;  // the groups stored points have, alone or in a pair
  std::vector<std::pair<uint32_t, uint32_t>> pairs;
  for (const Emit& e : all) {
    if (!e.needed) continue;
    result.keys.push_back(e.key);
    if (e.groups.mixed()) continue;
    used.push_back(e.groups.first);
    if (e.groups.second == needed_points_detail::kNoSecondGroup) continue;
    used.push_back(e.groups.second);
    pairs.emplace_back(e.groups.first, e.groups.second);
  }
  std::sort(used.begin(), used.end());
  used.erase(std::unique(used.begin(), used.end()), used.end());
  std::sort(pairs.begin(), pairs.end());
  pairs.erase(std::unique(pairs.begin(), pairs.end()), pairs.end());
  SoleSurfaceTable table = number_sole_surfaces(scene, searcher.groups(), used, pairs);
  for (const Emit& e : all) {
    if (!e.needed) continue;
    uint16_t id = kNoSoleSurface;
    if (!e.groups.mixed()) {
      if (e.groups.second == needed_points_detail::kNoSecondGroup) {
        id = table.id[size_t(std::lower_bound(used.begin(), used.end(), e.groups.first) -
                             used.begin())];
      } else {
        const std::pair<uint32_t, uint32_t> key{e.groups.first, e.groups.second};
        id = table.pair_id[size_t(std::lower_bound(pairs.begin(), pairs.end(), key) -
                                  pairs.begin())];
      }
    }
    result.sole.push_back(id);
  }
  result.surfaces = std::move(table.surfaces);
  result.seconds = timer.seconds();
  return result;
}

}  // namespace lmm
