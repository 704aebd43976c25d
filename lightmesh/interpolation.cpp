// Algorithm Psi (section 3 of the method document): the interpolation set of a shaded point and
// the per-light means of formula 5 over it.

#include <algorithm>
#include <cmath>
#include <memory>
#include <new>
#include <type_traits>
#include <vector>

#include "lightmesh/light_mesh.h"

namespace lmm {
namespace {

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
  void grow() {
    heap_.resize(capacity_ * 2);
    std::copy(data_, data_ + size_, heap_.data());
    data_ = heap_.data();
    capacity_ = heap_.size();
  }

  alignas(T) unsigned char inline_[N * sizeof(T)];
  T* data_ = std::launder(reinterpret_cast<T*>(inline_));
  size_t size_ = 0;
  size_t capacity_ = N;
  std::vector<T> heap_;
};

constexpr size_t kInlineCandidates = 320;

}  // namespace

bool LightMesh::provably_visible(uint32_t point, const Vec3& x, const Vec3& origin) const {
  const uint16_t id = d_.sole[point];
  if (id == kNoSoleSurface) return false;
  // Every primitive within near_distance of x belongs to surface `id`. Any point of the segment
  // origin -> x is within |origin - x| of x, so if that is below near_distance only this
  // surface could block the segment ...
  if (length_squared(origin - x) >= d_.near_distance * d_.near_distance) return false;
  const SoleSurface& s = d_.surfaces[id];
  if (s.kind == SoleSurface::Kind::Plane) {
    // ... and a plane cannot when the origin is strictly off its slab (of half-width the
    // triangles' rounding) and x is on the same side, at most touching it (a segment's end
    // point does not count as a crossing).
    const double so = dot(s.normal, origin) - s.offset;
    const double sx = dot(s.normal, x) - s.offset;
    if (std::abs(so) <= s.tolerance) return false;
    return (so > 0.0 ? sx : -sx) >= s.tolerance;
  }
  // ... and a sphere cannot when f(t) = |origin + t (x - origin) - c|^2 - R^2 keeps one sign
  // on [0, 1]: the segment stays outside the ball, or inside it (the ball is convex). A margin
  // of 1e-9 R^2 leaves near-tangent segments to the tracer, whose rounding decides them.
  const double margin = 1e-9 * s.radius * s.radius;
  const Vec3 d = x - origin;
  const Vec3 oc = origin - s.centre;
  const double f0 = length_squared(oc) - s.radius * s.radius;
  const double f1 = length_squared(x - s.centre) - s.radius * s.radius;
  if (f0 < -margin && f1 < -margin) return true;  // inside: the ball is convex
  if (!(f0 > margin && f1 > margin)) return false;
  // Both ends outside: the segment's closest point to the centre decides.
  const double dd = length_squared(d);
  if (!(dd > 0.0)) return true;
  const double t = std::clamp(-dot(oc, d) / dd, 0.0, 1.0);
  return length_squared(oc + d * t) - s.radius * s.radius > margin;
}

InterpolationResult LightMesh::interpolate(const SurfacePoint& sp, const Vec3& side_normal,
                                           const RayTracer& tracer, std::span<double> mean_values,
                                           const InterpolationOptions& options) const {
  return interpolate(sp.position, side_normal, sp.spawn_point(side_normal), tracer, mean_values,
                     options);
}

InterpolationResult LightMesh::interpolate(const Vec3& position, const Vec3& side_normal,
                                           const Vec3& spawn_origin, const RayTracer& tracer,
                                           std::span<double> mean_values,
                                           const InterpolationOptions& options) const {
  if (mean_values.size() != d_.columns())
    throw UsageError("interpolate: mean_values must have one entry per light and channel");
  InterpolationResult result;
  std::fill(mean_values.begin(), mean_values.end(), 0.0);
  if (options.survivors) options.survivors->clear();

  const Lattice& lattice = d_.lattice;
  const double r = lattice.radius();
  const double r2 = r * r;
  int64_t lo[3], hi[3];
  for (int axis = 0; axis < 3; ++axis) {
    lo[axis] = lattice.index_at_or_above(axis, position[axis] - r);
    hi[axis] = lattice.index_at_or_below(axis, position[axis] + r);
  }
  // Far outside the packable range nothing is stored (and the coordinates would not fit).
  if (!packable(lo[0], lo[1], lo[2]) || !packable(hi[0], hi[1], hi[2])) return result;

  InlineBuffer<uint32_t, kInlineCandidates> visible;  // survivors known without a test
  InlineBuffer<uint32_t, kInlineCandidates> tested;   // points whose segment is traced
  InlineBuffer<Segment, kInlineCandidates> segments;

  // The bricks the cube [lo, hi] touches, looked up once: at most 2 per axis for kl <= 1.5,
  // 3 for kl <= 4 (plus one for an unaligned cube); a null entry is a brick with no points.
  int64_t brick_lo[3], brick_count[3];
  for (int axis = 0; axis < 3; ++axis) {
    brick_lo[axis] = lo[axis] >> kBrickShift;
    brick_count[axis] = (hi[axis] >> kBrickShift) - brick_lo[axis] + 1;
  }
  InlineBuffer<const Brick*, 64> bricks;
  for (int64_t i = 0; i < brick_count[0]; ++i)
    for (int64_t j = 0; j < brick_count[1]; ++j)
      for (int64_t k = 0; k < brick_count[2]; ++k) {
        const LatticeCoord corner{int32_t((brick_lo[0] + i) << kBrickShift),
                                  int32_t((brick_lo[1] + j) << kBrickShift),
                                  int32_t((brick_lo[2] + k) << kBrickShift)};
        bricks.push_back(d_.points.find_brick(brick_key_of(corner)));
      }

  // Steps 1-2 of Psi: D(P) = stored points with |x - P| < r, then drop dot(n, x - P) < 0. Rows
  // are clipped to the sphere before the exact test, which leaves about half the cube's points
  // to look at.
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
      const int64_t c_lo = std::max(lo[2], int64_t(z_rel - dz) + int64_t(z_shift) - 1);
      const int64_t c_hi = std::min(hi[2], int64_t(z_rel + dz) + int64_t(z_shift) + 1);
      const size_t row = size_t((((a >> kBrickShift) - brick_lo[0]) * brick_count[1] +
                                 ((b >> kBrickShift) - brick_lo[1])) *
                                brick_count[2]);
      for (int64_t c = c_lo; c <= c_hi; ++c) {
        const LatticeCoord k{int32_t(a), int32_t(b), int32_t(c)};
        const Vec3 x = lattice.point(k);
        const Vec3 d = x - position;
        if (length_squared(d) >= r2) continue;
        const Brick* brick = bricks[row + size_t((c >> kBrickShift) - brick_lo[2])];
        const uint32_t index =
            brick ? SparseLattice::index_in(*brick, local_index_of(k)) : SparseLattice::kAbsent;
        if (index == SparseLattice::kAbsent) {
          ++result.unstored;
          continue;
        }
        ++result.candidates;
        if (dot(side_normal, d) < 0.0) continue;
        ++result.front;
        // Step 3: drop the points P cannot see, unless nothing can block the segment.
        if (options.skip_provably_visible && provably_visible(index, x, spawn_origin)) {
          visible.push_back(index);
        } else {
          tested.push_back(index);
          segments.push_back({spawn_origin, x});
        }
      }
    }
  }
  result.skipped_tests = uint32_t(visible.size());
  result.segment_tests = uint32_t(segments.size());

  // One batch per shaded point: every surface blocks, opaque or semitransparent, because
  // transmission is already in the lattice values (interpretation in section 3, step 3).
  InlineBuffer<uint8_t, kInlineCandidates> blocked;
  for (size_t i = 0; i < segments.size(); ++i) blocked.push_back(0);
  if (segments.size() > 0) tracer.occluded(segments.span(), blocked.span());
  for (size_t i = 0; i < tested.size(); ++i)
    if (!blocked[i]) visible.push_back(tested[i]);

  // Steps 4-5: the mean over the survivors, a row of values per survivor (contiguous, so the
  // light loop vectorises). Summation runs in survivor order, which is deterministic.
  const size_t lights = d_.columns();  // every channel of every light is averaged alike
  result.m = uint32_t(visible.size());
  if (result.m > 0) {
    std::fill(mean_values.begin(), mean_values.end(), 0.0);
    const uint16_t* values = d_.values.data();
    if (!d_.palette.empty()) {
      const float* palette = d_.palette.data();
      for (size_t j = 0; j < visible.size(); ++j) {
        const uint16_t* row = values + size_t(visible[j]) * lights;
        for (size_t i = 0; i < lights; ++i) mean_values[i] += double(palette[row[i]]);
      }
      const double inv_m = 1.0 / double(result.m);
      for (size_t i = 0; i < lights; ++i) mean_values[i] *= inv_m;
    } else {
      // Integer sums in double are exact (far below 2^53).
      for (size_t j = 0; j < visible.size(); ++j) {
        const uint16_t* row = values + size_t(visible[j]) * lights;
        for (size_t i = 0; i < lights; ++i) mean_values[i] += double(row[i]);
      }
      for (size_t i = 0; i < lights; ++i)
        mean_values[i] *= d_.scale[i] / (kQuantisationLevels * double(result.m));
    }
  }
  if (options.survivors) {
    for (size_t j = 0; j < visible.size(); ++j)
      options.survivors->push_back(d_.points.coord(visible[j]));
  }
  return result;
}

}  // namespace lmm
