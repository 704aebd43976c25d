#include "lightmesh/lattice.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "core/error.h"

namespace lmm {

namespace {
constexpr int64_t kMaxAnchor = int64_t(1) << 61;
}

Lattice::Lattice(double step, double radius_factor, const Vec3& origin, const LatticeAnchor& anchor)
    : step_(step),
      radius_factor_(radius_factor),
      radius_(step * radius_factor),
      origin_(origin),
      anchor_(anchor) {
  if (!(std::isfinite(step) && step > 0.0)) {
    std::ostringstream os;
    os << "light mesh step h must be a finite number > 0, got " << step;
    throw UsageError(os.str());
  }
  if (!(std::isfinite(radius_factor) && radius_factor >= kMinRadiusFactor)) {
    std::ostringstream os;
    os.precision(17);
    os << "light mesh radius factor kl must be >= sqrt(3)/2 = " << kMinRadiusFactor
       << " (otherwise some shaded points have no lattice point within r = kl*h), got "
       << radius_factor;
    throw UsageError(os.str());
  }
  if (radius_factor > kMaxRadiusFactor) {
    std::ostringstream os;
    os << "light mesh radius factor kl must be <= " << kMaxRadiusFactor
       << " (Psi's work per shaded point grows as kl^3), got " << radius_factor;
    throw UsageError(os.str());
  }
  // Psi works with r^2; an infinite one would turn its row extents into undefined conversions.
  if (!std::isfinite(radius_ * radius_)) {
    std::ostringstream os;
    os << "light mesh step h = " << step << " is too large (the radius kl*h squared overflows)";
    throw UsageError(os.str());
  }
  if (!is_finite(origin)) throw UsageError("light mesh lattice origin must be finite");
  for (int axis = 0; axis < 3; ++axis)
    if (anchor[axis] < -kMaxAnchor || anchor[axis] > kMaxAnchor)
      throw UsageError("light mesh lattice anchor out of range");
}

double resolved_step(const LightMeshSettings& settings, const Bounds3& scene_bounds) {
  if (!settings.auto_step || scene_bounds.empty() || !is_finite(scene_bounds.lo) ||
      !is_finite(scene_bounds.hi))
    return settings.step;
  const double diagonal = length(scene_bounds.hi - scene_bounds.lo);
  return diagonal > 0.0 ? diagonal / kAutoStepDivisor : settings.step;
}

Lattice Lattice::for_scene(const LightMeshSettings& given, const Bounds3& scene_bounds) {
  LightMeshSettings settings = given;
  settings.step = resolved_step(given, scene_bounds);
  const Lattice unanchored(settings.step, settings.radius_factor);
  if (scene_bounds.empty() || !is_finite(scene_bounds.lo) || !is_finite(scene_bounds.hi))
    return unanchored;
  const double diagonal = length(scene_bounds.hi - scene_bounds.lo);
  if (settings.step > diagonal && diagonal > 0.0) {
    std::ostringstream os;
    os << "light mesh step h = " << settings.step << " is larger than the scene (its bounds' "
       << "diagonal is " << diagonal << "): a lattice that coarse cannot describe any shadow";
    throw UsageError(os.str());
  }
  // At a multiple of the brick edge, so that bricks hold the same points as with the anchor at
  // 0: only the keys change, not the storage's grouping.
  LatticeAnchor anchor;
  int64_t* axes[3] = {&anchor.a, &anchor.b, &anchor.c};
  const Vec3 centre = (scene_bounds.lo + scene_bounds.hi) * 0.5;
  for (int axis = 0; axis < 3; ++axis) {
    const double steps = (centre[axis] - unanchored.origin()[axis]) / settings.step;
    const double bricks = std::floor(steps / kBrickEdge);
    *axes[axis] = int64_t(std::clamp(bricks, -double(kMaxAnchor / kBrickEdge),
                                     double(kMaxAnchor / kBrickEdge))) *
                  kBrickEdge;
  }
  return Lattice(settings.step, settings.radius_factor, unanchored.origin(), anchor);
}

uint64_t Lattice::dense_point_count(const Bounds3& box) const {
  if (box.empty()) return 0;
  uint64_t n = 1;
  for (int axis = 0; axis < 3; ++axis) {
    const int64_t lo = index_at_or_above(axis, box.lo[axis]);
    const int64_t hi = index_at_or_below(axis, box.hi[axis]);
    if (hi < lo) return 0;
    n *= uint64_t(hi - lo + 1);
  }
  return n;
}

}  // namespace lmm
