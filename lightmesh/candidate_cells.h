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
  // The stored points near one cell, as structure of arrays for the distance loop, in one block:
  // x, y and z of each point, then its index.
  struct List {
    const double* block = nullptr;
    size_t count = 0;
    size_t size() const { return count; }
    const double* x() const { return block; }
    const double* y() const { return block + count; }
    const double* z() const { return block + 2 * count; }
    const uint32_t* index() const { return reinterpret_cast<const uint32_t*>(block + 3 * count); }
  };

  // A fresh number for each set of points queried through this cache (a LightMesh's): entries
  // of one owner are never served to another.
  static uint64_t new_owner();

  // The most points a list holds (a point's place in it fits a byte).
  static constexpr size_t kMaxListSize = 255;
  // A thread's buffer of at least n bytes.
  static uint8_t* scratch(size_t n);

  // The list of P's cell, from this thread's cache or computed, or nullptr where the walk must
  // decide instead (kl beyond the cache's reach, P far outside the key range, or a list longer
  // than kMaxListSize).
  static const List* near(uint64_t owner, const SparseLattice& points, const Lattice& lattice,
                          const Vec3& position);
};

namespace detail {
// For each point i of the list: sphere[i] = |x_i - P|^2 < r2, front[i] = that and
// dot(normal, x_i - P) >= 0 (as 0 or 1); the vectorised half of the query.
void classify(const CandidateCells::List& list, const Vec3& position, const Vec3& normal, double r2,
              uint8_t* sphere, uint8_t* front);
}  // namespace detail

// Calls visit(index, x, d) for every stored point with |x - P| < r and dot(normal, d) >= 0
// (not below 0: d = x - P), in for_each_candidate's order, and returns how many points lie within
// r, front or not; returns -1, visiting nothing, where the cache cannot serve P.
template <class Visit>
int64_t for_each_cached_front_candidate(uint64_t owner, const SparseLattice& points,
                                        const Lattice& lattice, const Vec3& position,
                                        const Vec3& normal, Visit&& visit) {
  const CandidateCells::List* list = CandidateCells::near(owner, points, lattice, position);
  if (!list) return -1;
  const double r = lattice.radius();
  const size_t n = list->size();
  uint8_t* sphere = CandidateCells::scratch(3 * n);
  uint8_t* front = sphere + n;
  detail::classify(*list, position, normal, r * r, sphere, front);
  // The front points' positions in the list, without a branch per point: which points pass is
  // as good as random to a branch predictor.
  uint8_t* chosen = front + n;
  size_t count = 0, inside = 0;
  for (size_t i = 0; i < n; ++i) {
    chosen[count] = uint8_t(i);
    count += front[i];
    inside += sphere[i];
  }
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

}  // namespace lmm
