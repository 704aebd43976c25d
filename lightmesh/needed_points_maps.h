#pragma once
// Internal to the needed-point search (needed_points_search.h): the per-work-item map of the
// points found so far, and the window of restricting-set bricks over one primitive's box.

#include <algorithm>
#include <cstdint>
#include <vector>

#include "lightmesh/point_key_table.h"
#include "lightmesh/sole_surfaces.h"
#include "lightmesh/sparse_lattice.h"

namespace lmm::needed_points_detail {

// The groups of the primitives near a point: one, two (a pair a sole surface can still describe,
// as two balls or a ball and a floor that nearly touch), or more (`first` is kNoGroup: mixed).
// Merging is a set union, so the order of the reports does not matter.
inline constexpr uint32_t kNoSecondGroup = UINT32_MAX - 1;

struct GroupSet {
  uint32_t first = kNoGroup, second = kNoSecondGroup;

  bool mixed() const { return first == kNoGroup; }
  bool holds(uint32_t g) const { return g == first || g == second; }
  void add(uint32_t g) {
    if (mixed() || holds(g)) return;
    if (g == kNoGroup || second != kNoSecondGroup) {
      first = kNoGroup;
      second = kNoSecondGroup;
      return;
    }
    second = std::max(first, g);  // kept ascending: equal sets compare equal
    first = std::min(first, g);
  }
  void add(const GroupSet& o) {
    if (o.mixed()) {
      first = kNoGroup;
      second = kNoSecondGroup;
      return;
    }
    add(o.first);
    if (o.second != kNoSecondGroup) add(o.second);
  }
};

// A lattice point some primitive lies near, before the per-point reduction.
struct Emit {
  PointKey key;
  GroupSet groups;  // of every near primitive
  uint8_t needed;
};

// The points one work item finds, merged in place as primitives report them. Collecting every
// (point, primitive) pair and sorting would cost a fine mesh, whose points are each near a
// hundred triangles, a hundred entries per point. And once a point is needed and its sole
// group is settled as none (or as the reporting primitive's own), no primitive can change it:
// its distance is not even computed.
class ItemPoints {
 public:
  // True if merging any report from a primitive of `group` cannot change the point.
  bool settled(PointKey key, uint32_t group) const {
    const Point* p = points_.find(key);
    return p && p->needed && (p->groups.mixed() || p->groups.holds(group));
  }

  void merge(PointKey key, uint32_t group, bool needed) {
    // GroupSet{kNoGroup, ...} is the mixed set: a degenerate triangle's report.
    const auto [p, inserted] =
        points_.insert(key, Point{GroupSet{group, kNoSecondGroup}, uint8_t(needed)});
    if (inserted) return;
    p.needed |= uint8_t(needed);
    p.groups.add(group);
  }

  // Appends the points sorted by key and empties the map (keeping its memory for the next item).
  void take(std::vector<Emit>& out) {
    const size_t first = out.size();
    for (const auto& e : points_.entries()) out.push_back({e.key, e.value.groups, e.value.needed});
    points_.clear();
    std::sort(out.begin() + std::ptrdiff_t(first), out.end(),
              [](const Emit& x, const Emit& y) { return x.key < y.key; });
  }

 private:
  struct Point {
    GroupSet groups;
    uint8_t needed = 0;
  };
  PointKeyTable<Point> points_;
};

// The bricks of the restricting set over one primitive's index box, looked up once: a fine
// mesh's triangle has ~50 candidate points in at most 2 x 2 x 2 bricks, and a hash lookup per
// candidate cost more than the rest of its test.
class BrickWindow {
 public:
  static constexpr int kMaxPerAxis = 3;

  // False if the box spans more bricks than the window holds: then look points up one by one.
  bool open(const SparseLattice& only, const int64_t lo[3], const int64_t hi[3]) {
    range_ = BrickRange(lo, hi);
    for (int axis = 0; axis < 3; ++axis)
      if (range_.count[axis] > kMaxPerAxis) return false;
    any_ = false;
    size_t n = 0;
    only.for_each_brick_in(range_, [&](const Brick* brick) {
      bricks_[n++] = brick;
      any_ |= brick != nullptr;
    });
    return true;
  }
  bool any() const { return any_; }
  // The window's bricks of the set, each once (after an open() that returned true).
  template <class F>
  void for_each_brick(F&& f) const {
    const size_t n = size_t(range_.count[0] * range_.count[1] * range_.count[2]);
    for (size_t i = 0; i < n; ++i)
      if (bricks_[i]) f(*bricks_[i]);
  }
  bool contains(const LatticeCoord& k) const {
    const Brick* b = bricks_[range_.number(k)];
    return b && ((b->occupancy >> local_index_of(k)) & 1u);
  }

 private:
  BrickRange range_;
  const Brick* bricks_[kMaxPerAxis * kMaxPerAxis * kMaxPerAxis] = {};
  bool any_ = false;
};

}  // namespace lmm::needed_points_detail
