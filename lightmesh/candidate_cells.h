#pragma once
// Psi's sphere query from a thread's memory of recently queried lattice cells. A cell is the
// cube between lattice points [o + h c, o + h (c + 1)]; the stored points within r of it are a
// superset of the candidates of any P inside it. Shaded points come in runs within one cell (a
// pixel's footprint is far smaller than h), so most queries test a short list of positions
// instead of walking the cube around P, hashing its bricks and counting occupancy bits.
//
// The list keeps for_each_candidate's order (a, then b, then c ascending) and the query tests
// each entry with the same expression, |x - P|^2 < r^2 with x = Lattice::point(k): the visits
// are the same points in the same order, so the means are bit for bit those of the walk.

#include <cstddef>
#include <cstdint>
#include <vector>

#include "lightmesh/lattice.h"
#include "lightmesh/sparse_lattice.h"

namespace lmm {

class CandidateCells {
 public:
  // The points near one cell, as structure of arrays for the distance loop, in one block: x, y
  // and z of each point, then its index (stored points) or its key and a mark word (every
  // lattice point).
  struct List {
    double* block = nullptr;
    size_t count = 0;
    size_t stride = 0;  // count rounded up to whole vectors; the padding lies at infinity
    size_t size() const { return count; }
    const double* x() const { return block; }
    const double* y() const { return block + stride; }
    const double* z() const { return block + 2 * stride; }
    uint32_t* index() const { return reinterpret_cast<uint32_t*>(block + 3 * stride); }
    const uint64_t* keys() const { return reinterpret_cast<const uint64_t*>(block + 3 * stride); }
    // Free for the list's user: 0 when the list is made, lost when it is replaced.
    uint64_t* marks() const { return reinterpret_cast<uint64_t*>(block + 3 * stride + count); }
  };

  // A fresh number for each set of points queried through this cache (a LightMesh's): entries
  // of one owner are never served to another.
  static uint64_t new_owner();

  // The most points a list holds (a point's place in it fits a byte).
  static constexpr size_t kMaxListSize = 248;
  // Lists are padded to a multiple of this many points, the vector loop's width.
  static constexpr size_t kPadding = 8;

  // The list of P's cell, from this thread's cache or computed, or nullptr where the walk must
  // decide instead (kl beyond the cache's reach, P far outside the key range, or a list longer
  // than kMaxListSize): the stored points of `points`, or every lattice point without.
  static List* near(uint64_t owner, const SparseLattice* points, const Lattice& lattice,
                    const Vec3& position);
};

namespace detail {
// The places in `list` of its points with |x - P|^2 < r^2 and dot(normal, x - P) not below 0, in
// list order (`count` of them), in the thread's scratch; `inside`: how many lie within r.
const uint8_t* front_of(const CandidateCells::List& list, const Lattice& lattice,
                        const Vec3& position, const Vec3& normal, size_t& count, size_t& inside);
}  // namespace detail

// Calls visit(index, x, d) for every stored point with |x - P| < r and dot(normal, d) >= 0
// (not below 0: d = x - P), in for_each_candidate's order, and returns how many points lie within
// r, front or not; returns -1, visiting nothing, where the cache cannot serve P.
template <class Visit>
int64_t for_each_cached_front_candidate(uint64_t owner, const SparseLattice& points,
                                        const Lattice& lattice, const Vec3& position,
                                        const Vec3& normal, Visit&& visit) {
  const CandidateCells::List* list = CandidateCells::near(owner, &points, lattice, position);
  if (!list) return -1;
  size_t count = 0, inside = 0;
  const uint8_t* chosen = detail::front_of(*list, lattice, position, normal, count, inside);
  const double* xs = list->x();
  const double* ys = list->y();
  const double* zs = list->z();
  const uint32_t* index = list->index();
  for (size_t j = 0; j < count; ++j) {
    const size_t i = chosen[j];
    const Vec3 x{xs[i], ys[i], zs[i]};
    visit(index[i], x, x - position);
  }
  return int64_t(inside);
}

// The recorder's form (LatticeUse): calls visit(key, mark) for every lattice point with
// |x - P| < r and dot(normal, x - P) >= 0, in for_each_front_candidate's order; `mark` is the
// thread's word for that point in P's cell list. Returns false, visiting nothing, where the cache
// cannot serve P (or P or the normal is not finite: the walk's tests then decide).
template <class Visit>
bool for_each_cached_front_point(uint64_t owner, const Lattice& lattice, const Vec3& position,
                                 const Vec3& normal, Visit&& visit) {
  if (!is_finite(position) || !is_finite(normal)) return false;
  CandidateCells::List* list = CandidateCells::near(owner, nullptr, lattice, position);
  if (!list) return false;
  size_t count = 0, inside = 0;
  const uint8_t* chosen = detail::front_of(*list, lattice, position, normal, count, inside);
  const uint64_t* keys = list->keys();
  uint64_t* marks = list->marks();
  for (size_t j = 0; j < count; ++j) visit(keys[chosen[j]], marks[chosen[j]]);
  return true;
}

}  // namespace lmm
