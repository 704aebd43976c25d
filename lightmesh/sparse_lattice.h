#pragma once
// Sparse storage of the needed lattice points, shaped for the hot query of algorithm Psi: "every
// stored point inside the sphere of radius r around P". With r <= 4h that sphere touches at most
// a few 4x4x4 bricks, so each query does a handful of hash lookups (one per brick) and then
// reads bits of the brick's occupancy mask, instead of one binary search per candidate point.
//
// Layout: bricks sorted by key, each with a 64-bit occupancy mask and the index of its first
// point. Points are numbered brick by brick in key order, so point i's values live at row i of
// any per-point array and the numbering does not depend on hashing or threads. An open-addressing
// table (load <= 1/2, linear probing) maps a brick key to its position in the sorted array.
// Memory: 24 bytes per brick plus 8-16 bytes of table per brick; a floor and two spheres at
// h = 0.15, kl = 1.5 fill 26 of a brick's 64 points on average: 1.5 bytes per point, less than
// one light's values (2 bytes per point).

#include <bit>
#include <cstdint>
#include <span>
#include <vector>

#include "core/hash.h"
#include "lightmesh/lattice.h"

namespace lmm {

// Bits set in a word. std::popcount is one instruction with -mpopcnt (LMM_NATIVE) but a libgcc
// call without it; the inline bit trick costs about as much as the call alone.
inline unsigned popcount64(uint64_t x) {
#if defined(__POPCNT__)
  return unsigned(std::popcount(x));
#else
  x = x - ((x >> 1) & 0x5555555555555555ull);
  x = (x & 0x3333333333333333ull) + ((x >> 2) & 0x3333333333333333ull);
  x = (x + (x >> 4)) & 0x0F0F0F0F0F0F0F0Full;
  return unsigned((x * 0x0101010101010101ull) >> 56);
#endif
}

struct Brick {
  BrickKey key = 0;
  uint64_t occupancy = 0;  // bit local_index_of(coord) set for each stored point
  uint32_t first = 0;      // index of the brick's first stored point
};

// The bricks a box of lattice indices [lo, hi] touches, numbered along z first, then y, then x:
// brick (i, j, k) of the box is number (i * count[1] + j) * count[2] + k.
struct BrickRange {
  int64_t first[3] = {}, count[3] = {};  // per axis: the first brick coordinate, how many

  BrickRange() = default;
  BrickRange(const int64_t lo[3], const int64_t hi[3]) {
    for (int axis = 0; axis < 3; ++axis) {
      first[axis] = lo[axis] >> kBrickShift;
      count[axis] = (hi[axis] >> kBrickShift) - first[axis] + 1;
    }
  }
  // The number of the first brick of the row holding lattice indices (a, b, any c) of the box.
  size_t row(int64_t a, int64_t b) const {
    return size_t((((a >> kBrickShift) - first[0]) * count[1] + ((b >> kBrickShift) - first[1])) *
                  count[2]);
  }
  // The number of the brick holding lattice point k of the box.
  size_t number(const LatticeCoord& k) const {
    return row(k.a, k.b) + size_t((k.c >> kBrickShift) - first[2]);
  }
};

class SparseLattice {
 public:
  static constexpr uint32_t kAbsent = UINT32_MAX;

  SparseLattice() = default;
  // From point keys sorted ascending and unique (the output of find_needed_points).
  explicit SparseLattice(std::span<const PointKey> sorted_keys);
  // From bricks sorted by key with non-zero masks (as stored in a cache file); `first` is
  // recomputed. Throws Error if the bricks are not sorted, unique and non-empty.
  explicit SparseLattice(std::vector<Brick> bricks);

  size_t point_count() const { return point_count_; }
  size_t brick_count() const { return bricks_.size(); }
  std::span<const Brick> bricks() const { return bricks_; }

  // The brick with this key, or nullptr.
  const Brick* find_brick(BrickKey key) const {
    if (slots_.empty()) return nullptr;
    for (size_t s = hash(key) & slot_mask_;; s = (s + 1) & slot_mask_) {
      const uint32_t b = slots_[s];
      if (b == kAbsent) return nullptr;
      if (bricks_[b].key == key) return &bricks_[b];
    }
  }

  // Calls f(find_brick(key)) for each brick of `range`, in its numbering.
  template <class F>
  void for_each_brick_in(const BrickRange& range, F&& f) const {
    for (int64_t i = 0; i < range.count[0]; ++i)
      for (int64_t j = 0; j < range.count[1]; ++j)
        for (int64_t k = 0; k < range.count[2]; ++k) {
          const LatticeCoord corner{int32_t((range.first[0] + i) << kBrickShift),
                                    int32_t((range.first[1] + j) << kBrickShift),
                                    int32_t((range.first[2] + k) << kBrickShift)};
          f(find_brick(brick_key_of(corner)));
        }
  }

  // Index of the stored point within a brick, or kAbsent.
  static uint32_t index_in(const Brick& brick, unsigned local) {
    const uint64_t bit = uint64_t(1) << local;
    if (!(brick.occupancy & bit)) return kAbsent;
    return brick.first + popcount64(brick.occupancy & (bit - 1));
  }

  // Index of the stored point at k, or kAbsent.
  uint32_t find(const LatticeCoord& k) const {
    const Brick* b = find_brick(brick_key_of(k));
    return b ? index_in(*b, local_index_of(k)) : kAbsent;
  }

  // Coordinates of point `index` (binary search over bricks; not for hot loops).
  LatticeCoord coord(uint32_t index) const;

  // Calls f(index, coord) for every stored point in index order.
  template <class F>
  void for_each_point(F&& f) const {
    for (const Brick& b : bricks_) for_each_point_in(b, f);
  }
  template <class F>
  static void for_each_point_in(const Brick& b, F&& f) {
    uint32_t index = b.first;
    for (uint64_t m = b.occupancy; m; m &= m - 1)
      f(index++, coord_of(b.key, unsigned(std::countr_zero(m))));
  }

  size_t bytes() const { return bricks_.size() * sizeof(Brick) + slots_.size() * sizeof(uint32_t); }

 private:
  // Brick keys of a surface are highly regular, so the low bits need full mixing before masking.
  static uint64_t hash(BrickKey key) { return mix64(key); }
  void build_table();

  std::vector<Brick> bricks_;
  std::vector<uint32_t> slots_;
  size_t slot_mask_ = 0;
  size_t point_count_ = 0;
};

}  // namespace lmm
