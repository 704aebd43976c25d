#pragma once
// The light-mesh lattice x = origin + h*(a,b,c) with integer a,b,c (section 3 of the method
// document), and the packed 64-bit key the sparse storage sorts and looks points up by.

#include <algorithm>
#include <cmath>
#include <compare>
#include <cstdint>

#include "core/math.h"
#include "core/scene.h"

namespace lmm {

struct LatticeCoord {
  int32_t a = 0, b = 0, c = 0;

  constexpr int32_t operator[](int axis) const { return axis == 0 ? a : (axis == 1 ? b : c); }
  constexpr auto operator<=>(const LatticeCoord&) const = default;
};

// Key coordinates (LatticeCoord) must lie in [-kMaxLatticeIndex, kMaxLatticeIndex): the packed
// key gives each axis 21 bits. Keys count from the lattice's anchor near the scene's centre, not
// from world 0, so only the scene's extent in steps must fit: 2^21 points per axis, far beyond
// any mesh that fits in memory, wherever the scene lies.
inline constexpr int64_t kMaxLatticeIndex = int64_t(1) << 20;

// The default lattice origin in units of h: h * (sqrt(2) - 1, sqrt(3) - 1, (sqrt(5) - 1) / 2).
//
// Why not the origin (0, 0, 0): scenes put floors, walls and boxes at round coordinates (0, 1,
// 2.5, ...) and steps are round too (0.05, 0.1, 0.15), so with lattice points at integer
// multiples of h whole layers of points lie exactly on surfaces. A point on a surface has no
// well-defined value: the segment to the light ends on the surface, so it reads as lit, and the
// side test keeps it for both sides of the surface. Light then leaks through every such
// surface: the outside of a closed box lit from inside gets a mean visibility of 0.64 with the
// origin at 0 (h = 0.1, kl = 1.5), 0 with this origin (test LatticeOrigin.NoLeakThroughWalls).
// These fractions (from three different quadratic fields) keep every lattice point at least
// 0.006 h off any plane at a multiple of h/8 on an axis, and satisfy no small integer relation,
// so diagonal planes at round coordinates miss the lattice too. The origin is still a fixed
// function of h alone, not of the scene: the mesh and its cache stay reproducible.
inline constexpr Vec3 kDefaultOriginInSteps{0.41421356237309505, 0.73205080756887729,
                                            0.61803398874989485};

// The absolute lattice index (of the points x = origin + h*index) that key coordinate 0 stands
// for, per axis.
struct LatticeAnchor {
  int64_t a = 0, b = 0, c = 0;
  constexpr int64_t operator[](int axis) const { return axis == 0 ? a : (axis == 1 ? b : c); }
  constexpr bool operator==(const LatticeAnchor&) const = default;
};

class Lattice {
 public:
  // The origin is fixed, not derived from the scene bounds, so a mesh with the same step is the
  // same set of points whatever the scene's extent (reproducible meshes and caches); only the
  // anchor of the keys moves with the scene. Throws UsageError unless step > 0 (finite), the
  // radius kl * h squares to a finite number and kMinRadiusFactor <= kl <= kMaxRadiusFactor.
  Lattice(double step, double radius_factor)
      : Lattice(step, radius_factor, kDefaultOriginInSteps * step) {}
  Lattice(double step, double radius_factor, const Vec3& origin, const LatticeAnchor& anchor = {});
  // The lattice of a scene: keys anchored at the scene's centre (so any scene whose extent fits
  // the key bits works, however far from world 0), and the step checked against the scene's
  // extent (throws UsageError for a step larger than the scene, whose one or two lattice points
  // cannot describe its shadows, or one so small that the extent overflows the keys).
  // An auto step (LightMeshSettings::auto_step) is resolved here (resolved_step).
  static Lattice for_scene(const LightMeshSettings& settings, const Bounds3& scene_bounds);

  double step() const { return step_; }
  double radius_factor() const { return radius_factor_; }
  double radius() const { return radius_; }  // r = kl * h
  const Vec3& origin() const { return origin_; }
  const LatticeAnchor& anchor() const { return anchor_; }

  // Every module computes a point's position with this one expression, so the distance test
  // that decides whether a point is stored and the interpolation query agree bit for bit. The
  // absolute index is formed in integers, so the anchor does not move any point.
  Vec3 point(const LatticeCoord& k) const {
    return {coordinate(0, anchor_.a + k.a), coordinate(1, anchor_.b + k.b),
            coordinate(2, anchor_.c + k.c)};
  }
  // The coordinate on `axis` of the lattice points with absolute index i.
  double coordinate(int axis, int64_t i) const { return origin_[axis] + step_ * double(i); }

  // Smallest / largest absolute lattice index whose coordinate on `axis` is >= lo / <= hi. The
  // results may be one step off from rounding; callers filter with an exact distance test.
  // Clamped to +-2^62 before the conversion, which is undefined for out-of-range doubles, so that
  // subtracting an anchor (at most 2^61) cannot overflow either.
  int64_t index_at_or_above(int axis, double lo) const {
    return int64_t(std::clamp(std::ceil((lo - origin_[axis]) / step_), -kIndexClamp, kIndexClamp));
  }
  int64_t index_at_or_below(int axis, double hi) const {
    return int64_t(std::clamp(std::floor((hi - origin_[axis]) / step_), -kIndexClamp, kIndexClamp));
  }

  // Absolute indices <-> key coordinates. in_key_range first: coord_at truncates to 32 bits.
  bool in_key_range(int64_t a, int64_t b, int64_t c) const;
  int64_t key_index(int axis, int64_t absolute) const { return absolute - anchor_[axis]; }
  int64_t absolute_index(int axis, int64_t key_index) const { return key_index + anchor_[axis]; }
  LatticeCoord coord_at(int64_t a, int64_t b, int64_t c) const {
    return {int32_t(a - anchor_.a), int32_t(b - anchor_.b), int32_t(c - anchor_.c)};
  }

  // Number of lattice points in the closed box (the "dense grid" a full 3D array would store).
  uint64_t dense_point_count(const Bounds3& box) const;

 private:
  static constexpr double kIndexClamp = 4611686018427387904.0;  // 2^62

  double step_;
  double radius_factor_;
  double radius_;
  Vec3 origin_;
  LatticeAnchor anchor_;
};

// ---- Packed keys -------------------------------------------------------------------------------
// Storage groups points into 4x4x4 bricks. A key is [brick x | brick y | brick z | local index]
// with 19 biased bits per brick coordinate and 6 bits for the point within the brick, so sorting
// keys sorts bricks and keeps each brick's points together.

using PointKey = uint64_t;
using BrickKey = uint64_t;

inline constexpr int kBrickShift = 2;  // 4 points per brick edge
inline constexpr int kBrickEdge = 1 << kBrickShift;
inline constexpr int kBrickBits = 19;
inline constexpr int64_t kBrickBias = int64_t(1) << (kBrickBits - 1);

// True if every key coordinate lies in the packable range.
inline bool packable(int64_t a, int64_t b, int64_t c) {
  auto ok = [](int64_t v) { return v >= -kMaxLatticeIndex && v < kMaxLatticeIndex; };
  return ok(a) && ok(b) && ok(c);
}

inline bool Lattice::in_key_range(int64_t a, int64_t b, int64_t c) const {
  return packable(a - anchor_.a, b - anchor_.b, c - anchor_.c);
}

inline BrickKey brick_key_of(const LatticeCoord& k) {
  // Arithmetic shift: floor division by the brick edge, also for negative coordinates.
  const uint64_t bx = uint64_t((k.a >> kBrickShift) + kBrickBias);
  const uint64_t by = uint64_t((k.b >> kBrickShift) + kBrickBias);
  const uint64_t bz = uint64_t((k.c >> kBrickShift) + kBrickBias);
  return (bx << (2 * kBrickBits)) | (by << kBrickBits) | bz;
}

inline unsigned local_index_of(const LatticeCoord& k) {
  const unsigned m = kBrickEdge - 1;
  return (unsigned(k.a) & m) | ((unsigned(k.b) & m) << kBrickShift) |
         ((unsigned(k.c) & m) << (2 * kBrickShift));
}

inline PointKey point_key_of(const LatticeCoord& k) {
  return (brick_key_of(k) << (3 * kBrickShift)) | local_index_of(k);
}

inline LatticeCoord coord_of(BrickKey brick, unsigned local) {
  const uint64_t field = (uint64_t(1) << kBrickBits) - 1;
  const int32_t bx = int32_t(int64_t((brick >> (2 * kBrickBits)) & field) - kBrickBias);
  const int32_t by = int32_t(int64_t((brick >> kBrickBits) & field) - kBrickBias);
  const int32_t bz = int32_t(int64_t(brick & field) - kBrickBias);
  const unsigned m = kBrickEdge - 1;
  return {bx * kBrickEdge + int32_t(local & m),
          by * kBrickEdge + int32_t((local >> kBrickShift) & m),
          bz * kBrickEdge + int32_t((local >> (2 * kBrickShift)) & m)};
}

inline LatticeCoord coord_of(PointKey key) {
  return coord_of(key >> (3 * kBrickShift), unsigned(key & 63u));
}

// The lattice step LMM uses for a scene: settings.step, or with auto_step the bounds' diagonal
// divided by kAutoStepDivisor (the fixed step for empty or non-finite bounds).
double resolved_step(const LightMeshSettings& settings, const Bounds3& scene_bounds);

}  // namespace lmm
