#include "lightmesh/lattice.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "core/error.h"

namespace lmm {

Lattice::Lattice(double step, double radius_factor, const Vec3& origin)
    : step_(step), radius_factor_(radius_factor), radius_(step * radius_factor), origin_(origin) {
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
  if (!is_finite(origin)) throw UsageError("light mesh lattice origin must be finite");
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
