#include "lightmesh/needed_points_search.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "core/error.h"
#include "lightmesh/distance.h"

namespace lmm::needed_points_detail {

Searcher::Searcher(const Scene& scene, const Lattice& lattice, const SparseLattice* only,
                   const LazySurfaceGroups* groups)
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
  if (groups) {
    groups_ = &groups->get();
  } else {
    own_groups_ = group_surfaces(scene);
    groups_ = &own_groups_;
  }
}

void Searcher::ranges(uint32_t prim, int64_t lo[3], int64_t hi[3], int& slab_axis) const {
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

void Searcher::search(const WorkItem& item, ItemPoints& out) const {
  if (item.over_given_points) {
    search_given_points(item.first, out);
    return;
  }
  const bool whole = item.slab_lo == INT64_MIN && item.slab_hi == INT64_MAX;
  Cluster cluster;
  for (uint32_t prim = item.first; prim < item.last;) {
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

template <class Distance>
void Searcher::consider(const LatticeCoord& k, uint32_t group, ItemPoints& out,
                        Distance&& squared_distance, const BrickWindow* window) const {
  if (only_ && !(window ? window->contains(k) : only_->find(k) != SparseLattice::kAbsent)) return;
  const PointKey key = point_key_of(k);
  if (out.settled(key, group)) return;
  const double d2 = squared_distance();
  if (d2 < near2_) out.merge(key, group, d2 < need2_);
}

template <int U>
LatticeCoord Searcher::coord(int64_t iu, int64_t iv, int64_t iw) const {
  if constexpr (U == 0) return lattice_.coord_at(iu, iv, iw);
  if constexpr (U == 1) return lattice_.coord_at(iw, iu, iv);
  if constexpr (U == 2) return lattice_.coord_at(iv, iw, iu);
}

bool Searcher::open_window(BrickWindow& window, const int64_t lo[3], const int64_t hi[3]) const {
  int64_t key_lo[3], key_hi[3];
  for (int axis = 0; axis < 3; ++axis) {
    key_lo[axis] = lattice_.key_index(axis, lo[axis]);
    key_hi[axis] = lattice_.key_index(axis, hi[axis]);
  }
  return window.open(*only_, key_lo, key_hi);
}

size_t Searcher::gather_cluster(uint32_t first, uint32_t last, Cluster& c) const {
  c.size = 0;
  c.group = groups_->triangle[first];
  c.box = Bounds3{};
  if (c.group == kNoGroup) return 0;
  const double limit = 2.0 * lattice_.step();
  for (uint32_t t = first; t < last && t < triangle_count_ && c.size < Cluster::kMax; ++t) {
    if (groups_->triangle[t] != c.group) break;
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

void Searcher::search_cluster(const Cluster& c, ItemPoints& out) const {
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
  const auto visit = [&](const LatticeCoord& k) {
    const Vec3 x = lattice_.point(k);
    if (length_squared(x - middle) >= reach2) return;
    const PointKey key = point_key_of(k);
    if (out.settled(key, c.group)) return;
    double best = INFINITY;
    for (size_t t = 0; t < c.size && !(best < need2_); ++t) {
      if (length_squared(x - c.centre[t]) >= c.bound2[t]) continue;
      best = std::min(best, squared_distance_to_triangle(x, c.v[t][0], c.v[t][1], c.v[t][2]));
    }
    if (best < near2_) out.merge(key, c.group, best < need2_);
  };
  if (windowed) {
    // Only the set's points of the window's bricks: a frame's points are a fraction of the
    // box's (a sixth on the 10M-triangle field). The visits come in another order, which merges
    // do not see (they commute).
    int64_t key_lo[3], key_hi[3];
    for (int axis = 0; axis < 3; ++axis) {
      key_lo[axis] = lattice_.key_index(axis, lo[axis]);
      key_hi[axis] = lattice_.key_index(axis, hi[axis]);
    }
    window.for_each_brick([&](const Brick& brick) {
      SparseLattice::for_each_point_in(brick, [&](uint32_t, const LatticeCoord& k) {
        if (int64_t(k.a) < key_lo[0] || int64_t(k.a) > key_hi[0] || int64_t(k.b) < key_lo[1] ||
            int64_t(k.b) > key_hi[1] || int64_t(k.c) < key_lo[2] || int64_t(k.c) > key_hi[2])
          return;
        visit(k);
      });
    });
    return;
  }
  for (int64_t a = lo[0]; a <= hi[0]; ++a)
    for (int64_t b = lo[1]; b <= hi[1]; ++b)
      for (int64_t k3 = lo[2]; k3 <= hi[2]; ++k3) {
        const LatticeCoord k = lattice_.coord_at(a, b, k3);
        if (only_ && only_->find(k) == SparseLattice::kAbsent) continue;
        visit(k);
      }
}

void Searcher::search_triangle(uint32_t prim, int64_t slab_lo, int64_t slab_hi,
                               ItemPoints& out) const {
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
void Searcher::search_triangle(uint32_t prim, const Vec3 v[3], const int64_t lo[3],
                               const int64_t hi[3], int64_t slab_lo, int64_t slab_hi,
                               ItemPoints& out) const {
  const uint32_t group = groups_->triangle[prim];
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

void Searcher::search_given_points(uint32_t prim, ItemPoints& out) const {
  int64_t lo[3], hi[3];
  int axis;
  ranges(prim, lo, hi, axis);
  const bool sphere = prim >= triangle_count_;
  const size_t sphere_index = sphere ? prim - triangle_count_ : 0;
  const uint32_t group = sphere ? groups_->sphere_group(sphere_index) : groups_->triangle[prim];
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

void Searcher::search_sphere(size_t index, int64_t slab_lo, int64_t slab_hi,
                             ItemPoints& out) const {
  const Sphere& s = scene_.spheres[index];
  const uint32_t group = groups_->sphere_group(index);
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

}  // namespace lmm::needed_points_detail
