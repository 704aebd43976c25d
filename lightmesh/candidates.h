#pragma once
// The sphere query of algorithm Psi, shared by the interpolation and by the recorder of the
// lattice points a view uses: both must see exactly the same candidate points, or a view's
// restricted mesh would miss a survivor.

#include <algorithm>
#include <cmath>
#include <memory>
#include <new>
#include <type_traits>
#include <vector>

#include "lightmesh/lattice.h"
#include "lightmesh/sparse_lattice.h"

namespace lmm {

// A vector that lives on the stack up to N elements and moves to the heap beyond. Psi runs once
// per shaded point from every thread: a heap allocation per query would cost more than the
// lookups themselves. With r = kl*h the sphere holds about 4.19*kl^3 points, 268 for kl = 4.
template <class T, size_t N>
class InlineBuffer {
  static_assert(std::is_trivially_copyable_v<T> && std::is_trivially_destructible_v<T>);

 public:
  InlineBuffer() = default;
  InlineBuffer(const InlineBuffer&) = delete;
  InlineBuffer& operator=(const InlineBuffer&) = delete;

  void push_back(const T& v) {
    if (size_ == capacity_) grow();
    std::construct_at(data_ + size_, v);
    ++size_;
  }
  size_t size() const { return size_; }
  T* data() { return data_; }
  T& operator[](size_t i) { return data_[i]; }
  std::span<T> span() { return {data_, size_}; }

 private:
  // Into a new block before the old one goes: from the second growth on, data_ is heap_'s own
  // storage, which resizing heap_ in place would free before the copy reads it.
  void grow() {
    std::vector<T> bigger(capacity_ * 2);
    std::copy(data_, data_ + size_, bigger.data());
    heap_ = std::move(bigger);
    data_ = heap_.data();
    capacity_ = heap_.size();
  }

  alignas(T) unsigned char inline_[N * sizeof(T)];
  T* data_ = std::launder(reinterpret_cast<T*>(inline_));
  size_t size_ = 0;
  size_t capacity_ = N;
  std::vector<T> heap_;
};

// Calls visit(index, k, x, d) for every lattice point k with |x - P| < r (x its position,
// d = x - P), index being its index in `points` or SparseLattice::kAbsent (always, without
// points), in a fixed order. Returns false (visiting nothing) far outside the packable range,
// where nothing is stored.
template <class Visit>
bool for_each_candidate(const SparseLattice* points, const Lattice& lattice, const Vec3& position,
                        Visit&& visit, const Vec3* front = nullptr);

// The candidates k with dot(normal, x - P) >= 0 too (step 2 of Psi), visited as visit(k, d): rows
// are clipped to the half-space as well as to the sphere, which halves the points looked at.
template <class Visit>
void for_each_front_candidate(const Lattice& lattice, const Vec3& position, const Vec3& normal,
                              Visit&& visit) {
  // No point passes dot(normal, d) >= 0 for a normal that is not finite, and the rows' clipping
  // would convert its NaN bound to an integer.
  if (!is_finite(normal)) return;
  for_each_candidate(
      nullptr, lattice, position,
      [&](uint32_t, const LatticeCoord& k, const Vec3&, const Vec3& d) {
        if (dot(normal, d) >= 0.0) visit(k, d);
      },
      &normal);
}

template <class Visit>
bool for_each_candidate(const SparseLattice* points, const Lattice& lattice, const Vec3& position,
                        Visit&& visit, const Vec3* front) {
  // r^2 is finite (the Lattice constructor checks it), so each row's half-length below is at
  // most kl steps and every double -> int64 conversion is in range.
  const double r = lattice.radius();
  const double r2 = r * r;
  int64_t lo[3], hi[3];  // absolute indices
  for (int axis = 0; axis < 3; ++axis) {
    lo[axis] = lattice.index_at_or_above(axis, position[axis] - r);
    hi[axis] = lattice.index_at_or_below(axis, position[axis] + r);
  }
  if (!lattice.in_key_range(lo[0], lo[1], lo[2]) || !lattice.in_key_range(hi[0], hi[1], hi[2]))
    return false;
  int64_t key_lo[3], key_hi[3];
  for (int axis = 0; axis < 3; ++axis) {
    key_lo[axis] = lattice.key_index(axis, lo[axis]);
    key_hi[axis] = lattice.key_index(axis, hi[axis]);
  }

  // The bricks the cube [lo, hi] touches, looked up once: at most 2 per axis for kl <= 1.5,
  // 3 for kl <= 4 (plus one for an unaligned cube); a null entry is a brick with no points.
  const BrickRange brick_range(key_lo, key_hi);
  InlineBuffer<const Brick*, 64> bricks;
  if (points)
    points->for_each_brick_in(brick_range, [&](const Brick* brick) { bricks.push_back(brick); });

  // Rows are clipped to the sphere before the exact test, which leaves about half the cube's
  // points to look at.
  const double h = lattice.step();
  const Vec3& o = lattice.origin();
  const double inv_h = 1.0 / h;
  // z of P in steps, shifted to be positive so that truncation rounds down: the range of c is
  // [lo[2], hi[2]], well inside int64.
  const double z_shift = double(lo[2]) - 2.0;
  const double z_rel = (position.z - o.z) * inv_h - z_shift;
  for (int64_t a = lo[0]; a <= hi[0]; ++a) {
    const double dx = o.x + h * double(a) - position.x;
    const double rest_a = r2 - dx * dx;
    if (rest_a <= 0.0) continue;
    for (int64_t b = lo[1]; b <= hi[1]; ++b) {
      const double dy = o.y + h * double(b) - position.y;
      const double rest_b = rest_a - dy * dy;
      if (rest_b <= 0.0) continue;
      // The row's extent by a multiplication and truncation (a division and a libm call per row
      // cost more than the rest of the query); one step of slack each way, the exact test
      // below decides.
      const double dz = std::sqrt(rest_b) * inv_h;
      int64_t c_lo = std::max(lo[2], int64_t(z_rel - dz) + int64_t(z_shift) - 1);
      int64_t c_hi = std::min(hi[2], int64_t(z_rel + dz) + int64_t(z_shift) + 1);
      if (front && front->z != 0.0) {
        // dot(n, d) >= 0 where z_rel + c_rel >= or <= this bound (in shifted steps), clamped
        // to the positive range where truncation rounds down; one step of slack again.
        const double bound =
            std::clamp(z_rel - (front->x * dx + front->y * dy) / (front->z * h), 0.0,
                       double(hi[2] - lo[2]) + 4.0);
        if (front->z > 0.0)
          c_lo = std::max(c_lo, int64_t(bound) + int64_t(z_shift) - 1);
        else
          c_hi = std::min(c_hi, int64_t(bound) + int64_t(z_shift) + 1);
      }
      const int64_t key_a = lattice.key_index(0, a), key_b = lattice.key_index(1, b);
      const size_t row = brick_range.row(key_a, key_b);
      for (int64_t c = c_lo; c <= c_hi; ++c) {
        const int64_t key_c = lattice.key_index(2, c);
        const LatticeCoord k{int32_t(key_a), int32_t(key_b), int32_t(key_c)};
        const Vec3 x = lattice.point(k);
        const Vec3 d = x - position;
        if (length_squared(d) >= r2) continue;
        const Brick* brick =
            points ? bricks[row + size_t((key_c >> kBrickShift) - brick_range.first[2])] : nullptr;
        const uint32_t index =
            brick ? SparseLattice::index_in(*brick, local_index_of(k)) : SparseLattice::kAbsent;
        visit(index, k, x, d);
      }
    }
  }
  return true;
}

}  // namespace lmm
