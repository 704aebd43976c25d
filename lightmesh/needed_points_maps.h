#pragma once
// Internal to the needed-point search (needed_points.cpp): the per-work-item map of the points
// found so far, and the window of restricting-set bricks over one primitive's box.

#include <algorithm>
#include <cstdint>
#include <vector>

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
    const Slot* s = find(key);
    return s && s->needed && (s->groups.mixed() || s->groups.holds(group));
  }

  void merge(PointKey key, uint32_t group, bool needed) {
    if (2 * (used_.size() + 1) > slots_.size()) grow();
    const size_t i = slot_of(key);
    Slot& s = slots_[i];
    if (!s.used) {
      s = {key, GroupSet{group, kNoSecondGroup}, uint8_t(needed), 1};
      if (group == kNoGroup) s.groups = GroupSet{};
      used_.push_back(uint32_t(i));
      return;
    }
    s.needed |= uint8_t(needed);
    s.groups.add(group);
  }

  // Appends the points sorted by key and empties the map (keeping its memory for the next item).
  void take(std::vector<Emit>& out) {
    const size_t first = out.size();
    for (uint32_t i : used_) {
      out.push_back({slots_[i].key, slots_[i].groups, slots_[i].needed});
      slots_[i].used = 0;
    }
    used_.clear();
    std::sort(out.begin() + std::ptrdiff_t(first), out.end(),
              [](const Emit& x, const Emit& y) { return x.key < y.key; });
  }

 private:
  struct Slot {
    PointKey key = 0;
    GroupSet groups;
    uint8_t needed = 0;
    uint8_t used = 0;
  };

  static size_t hash(PointKey x) {
    x ^= x >> 31;
    x *= 0x9E3779B97F4A7C15ull;
    return size_t(x ^ (x >> 29));
  }
  // The slot holding key, or the empty slot where it would go.
  size_t slot_of(PointKey key) const {
    size_t i = hash(key) & (slots_.size() - 1);
    while (slots_[i].used && slots_[i].key != key) i = (i + 1) & (slots_.size() - 1);
    return i;
  }
  const Slot* find(PointKey key) const {
    if (slots_.empty()) return nullptr;
    const Slot& s = slots_[slot_of(key)];
    return s.used ? &s : nullptr;
  }
  void grow() {
    std::vector<Slot> old(std::max<size_t>(1024, 2 * slots_.size()));
    old.swap(slots_);
    std::vector<uint32_t> used;
    used.swap(used_);
    for (uint32_t i : used) {
      const size_t j = slot_of(old[i].key);
      slots_[j] = old[i];
      used_.push_back(uint32_t(j));
    }
  }

  std::vector<Slot> slots_;
  std::vector<uint32_t> used_;  // slots in use, for take() without scanning the table
};

// The bricks of the restricting set over one primitive's index box, looked up once: a fine
// mesh's triangle has ~50 candidate points in at most 2 x 2 x 2 bricks, and a hash lookup per
// candidate cost more than the rest of its test.
class BrickWindow {
 public:
  static constexpr int kMaxPerAxis = 3;

  // False if the box spans more bricks than the window holds: then look points up one by one.
  bool open(const SparseLattice& only, const int64_t lo[3], const int64_t hi[3]) {
    for (int axis = 0; axis < 3; ++axis) {
      first_[axis] = lo[axis] >> kBrickShift;
      count_[axis] = (hi[axis] >> kBrickShift) - first_[axis] + 1;
      if (count_[axis] > kMaxPerAxis) return false;
    }
    any_ = false;
    size_t n = 0;
    for (int64_t i = 0; i < count_[0]; ++i)
      for (int64_t j = 0; j < count_[1]; ++j)
        for (int64_t k = 0; k < count_[2]; ++k) {
          const LatticeCoord corner{int32_t((first_[0] + i) << kBrickShift),
                                    int32_t((first_[1] + j) << kBrickShift),
                                    int32_t((first_[2] + k) << kBrickShift)};
          bricks_[n] = only.find_brick(brick_key_of(corner));
          any_ |= bricks_[n++] != nullptr;
        }
    return true;
  }
  bool any() const { return any_; }
  bool contains(const LatticeCoord& k) const {
    const Brick* b = bricks_[size_t(
        (((k.a >> kBrickShift) - first_[0]) * count_[1] + ((k.b >> kBrickShift) - first_[1])) *
            count_[2] +
        ((k.c >> kBrickShift) - first_[2]))];
    return b && ((b->occupancy >> local_index_of(k)) & 1u);
  }

 private:
  int64_t first_[3] = {}, count_[3] = {};
  const Brick* bricks_[kMaxPerAxis * kMaxPerAxis * kMaxPerAxis] = {};
  bool any_ = false;
};

}  // namespace lmm::needed_points_detail
