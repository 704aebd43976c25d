#pragma once
// A map from packed lattice point key to a value, for the point sets that grow while the
// needed-point search and the view recorder run (the finished light mesh is a SparseLattice).
// Open addressing with linear probing at load <= 1/2: nearby shaded points or primitives report
// mostly the same points, so most calls find their key within a probe or two. Entries stay in
// insertion order, so what a caller reads back does not depend on the hash.

#include <algorithm>
#include <cstdint>
#include <span>
#include <utility>
#include <vector>

#include "core/hash.h"
#include "lightmesh/lattice.h"

namespace lmm {

template <class Value>
class PointKeyTable {
 public:
  struct Entry {
    PointKey key;
    Value value;
  };

  // The value stored for key, or nullptr.
  const Value* find(PointKey key) const {
    if (slots_.empty()) return nullptr;
    const uint32_t e = slots_[slot_of(key)];
    return e == kEmpty ? nullptr : &entries_[e].value;
  }

  // The value stored for key, stored as `initial` first if it was absent; second: whether it was.
  std::pair<Value&, bool> insert(PointKey key, const Value& initial) {
    if (2 * (entries_.size() + 1) > slots_.size()) grow();
    uint32_t& slot = slots_[slot_of(key)];
    if (slot != kEmpty) return {entries_[slot].value, false};
    slot = uint32_t(entries_.size());
    entries_.push_back({key, initial});
    return {entries_.back().value, true};
  }

  std::span<const Entry> entries() const { return entries_; }  // in insertion order
  size_t size() const { return entries_.size(); }
  bool empty() const { return entries_.empty(); }

  // Empties the table but keeps its memory for the next use, in time linear in the entries
  // rather than in the slots. Latest entry first: each entry's probe path crossed only the
  // slots of earlier ones, which are still taken when it is looked up here.
  void clear() {
    for (size_t i = entries_.size(); i-- > 0;) slots_[slot_of(entries_[i].key)] = kEmpty;
    entries_.clear();
  }

 private:
  static constexpr uint32_t kEmpty = UINT32_MAX;

  // The slot holding key, or the empty slot where it would go.
  size_t slot_of(PointKey key) const {
    const size_t mask = slots_.size() - 1;
    size_t s = size_t(mix64(key)) & mask;
    while (slots_[s] != kEmpty && entries_[slots_[s]].key != key) s = (s + 1) & mask;
    return s;
  }

  void grow() {
    std::vector<uint32_t>(std::max<size_t>(1024, 2 * slots_.size()), kEmpty).swap(slots_);
    for (uint32_t i = 0; i < entries_.size(); ++i) slots_[slot_of(entries_[i].key)] = i;
  }

  std::vector<uint32_t> slots_;  // index into entries_, or kEmpty
  std::vector<Entry> entries_;
};

}  // namespace lmm
