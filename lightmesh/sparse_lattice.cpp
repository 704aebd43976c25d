#include "lightmesh/sparse_lattice.h"

#include <algorithm>

#include "core/error.h"

namespace lmm {
namespace {

void check_point_count(size_t n) {
  // Point indices are 32-bit (and kAbsent is reserved): beyond that the mesh would need tens of
  // gigabytes of values anyway.
  if (n >= SparseLattice::kAbsent)
    throw UsageError("light mesh has too many points (>= 2^32): increase the step h");
}

}  // namespace

SparseLattice::SparseLattice(std::span<const PointKey> sorted_keys) {
  check_point_count(sorted_keys.size());
  const int local_bits = 3 * kBrickShift;
  for (size_t i = 0; i < sorted_keys.size(); ++i) {
    const BrickKey key = sorted_keys[i] >> local_bits;
    if (bricks_.empty() || bricks_.back().key != key) bricks_.push_back({key, 0, uint32_t(i)});
    bricks_.back().occupancy |= uint64_t(1) << (sorted_keys[i] & 63u);
  }
  bricks_.shrink_to_fit();
  point_count_ = sorted_keys.size();
  build_table();
}

SparseLattice::SparseLattice(std::vector<Brick> bricks) : bricks_(std::move(bricks)) {
  size_t n = 0;
  for (size_t i = 0; i < bricks_.size(); ++i) {
    if (bricks_[i].occupancy == 0) throw Error("light mesh brick with no points");
    if (bricks_[i].key >> (3 * kBrickBits)) throw Error("light mesh brick key out of range");
    if (i > 0 && bricks_[i - 1].key >= bricks_[i].key)
      throw Error("light mesh bricks not sorted by key");
    bricks_[i].first = uint32_t(n);
    n += size_t(std::popcount(bricks_[i].occupancy));
    check_point_count(n);
  }
  point_count_ = n;
  build_table();
}

void SparseLattice::build_table() {
  size_t capacity = 16;
  while (capacity < 2 * bricks_.size()) capacity *= 2;
  slots_.assign(capacity, kAbsent);
  slot_mask_ = capacity - 1;
  for (uint32_t b = 0; b < bricks_.size(); ++b) {
    size_t s = hash(bricks_[b].key) & slot_mask_;
    while (slots_[s] != kAbsent) s = (s + 1) & slot_mask_;
    slots_[s] = b;
  }
}

LatticeCoord SparseLattice::coord(uint32_t index) const {
  if (index >= point_count_) throw UsageError("light mesh point index out of range");
  // The last brick whose first point is <= index holds it.
  auto it = std::upper_bound(bricks_.begin(), bricks_.end(), index,
                             [](uint32_t i, const Brick& b) { return i < b.first; });
  const Brick& b = *(it - 1);
  uint64_t m = b.occupancy;
  for (uint32_t skip = index - b.first; skip > 0; --skip) m &= m - 1;
  return coord_of(b.key, unsigned(std::countr_zero(m)));
}

}  // namespace lmm
