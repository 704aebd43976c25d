#include "integrators/light_paths/footprint_mean.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"

namespace lmm {
namespace {

// The gradient's differences: small against the footprint, so that a fold more than this
// fraction of a footprint away is on neither side of the pair of points; large against the
// solvers' rounding (relative 1e-9 or so in F).
constexpr double kDifferenceStep = 1e-3;
// The same path at the moved point: the same refractions, emission direction within this angle
// (radians) of the original's. It moves by far less over kDifferenceStep of a footprint; the
// other path of a fold's pair stays further away until the fold is closer than that step.
constexpr double kSamePathAngle = 1e-2;

// The weight at the moved point of the path that continues `path`, or NaN if none does (the
// fold lies between the two points, or the path is blocked there).
double continued_weight(const LightPath& path, std::span<const LightPath> moved,
                        CausticWeight weight) {
  double best_cos = std::cos(kSamePathAngle);
  double found = NAN;
  for (const LightPath& p : moved) {
    if (p.refractions != path.refractions || p.singular) continue;
    const double c = dot(p.emission_direction, path.emission_direction);
    if (c > best_cos) {
      best_cos = c;
      found = p.weight(weight);
    }
  }
  return found;
}

}  // namespace

double fold_footprint_factor(double d) {
  if (!(d < kFarFromFold)) return 1.0;
  if (!(d > 0.0)) return 0.0;
  const double k =
      std::sqrt(d + 0.5) - std::sqrt(std::max(0.0, d - 0.5)) + std::sqrt(std::max(0.0, 0.5 - d));
  return 2.0 * std::sqrt(d) * k;
}

void footprint_mean_factors(const LightPathFinder& finder, const Vec3& x, size_t light,
                            std::span<const Vec3> axes, std::span<const LightPath> paths,
                            std::span<double> factors, LightPathCounters& counters) {
  constexpr size_t kMaxAxes = 3;
  if (axes.size() > kMaxAxes || factors.size() != paths.size())
    throw Error("footprint mean: at most 3 axes and one factor per path");
  std::fill(factors.begin(), factors.end(), 1.0);
  const CausticWeight physical = CausticWeight::Physical;
  const auto averaged = [](const LightPath& p) { return p.refractions > 0 && !p.singular; };
  if (axes.empty() || std::none_of(paths.begin(), paths.end(), averaged)) return;
  // Paths at x moved by +-kDifferenceStep of each axis, searched when first needed.
  thread_local std::vector<LightPath> moved[kMaxAxes][2];
  bool searched[kMaxAxes][2] = {};
  const auto paths_at = [&](size_t axis, int side) -> std::span<const LightPath> {
    if (!searched[axis][side]) {
      moved[axis][side].clear();
      const double step = side == 0 ? kDifferenceStep : -kDifferenceStep;
      finder.find(x + axes[axis] * step, light, moved[axis][side], counters);
      searched[axis][side] = true;
    }
    return moved[axis][side];
  };
  for (size_t k = 0; k < paths.size(); ++k) {
    const double w = paths[k].weight(physical);
    if (!averaged(paths[k]) || !(w > 0.0)) continue;
    double g2 = 0.0;
    bool resolved = true;
    for (size_t axis = 0; axis < axes.size() && resolved; ++axis) {
      // Forwards, or backwards where the path is gone forwards: the fold is then just ahead, or
      // the solver lost the pair of nearly equal roots there; behind, away from it, it has not.
      double g = 0.0;
      const double ahead = continued_weight(paths[k], paths_at(axis, 0), physical);
      if (std::isfinite(ahead)) {
        g = (ahead - w) / kDifferenceStep;
      } else {
        const double behind = continued_weight(paths[k], paths_at(axis, 1), physical);
        resolved = std::isfinite(behind);
        g = (w - behind) / kDifferenceStep;
      }
      g2 += g * g;
    }
    // Gone on both sides: nothing to fit; the point value stands.
    if (!resolved || !(g2 > 0.0)) continue;
    factors[k] = fold_footprint_factor(w / (2.0 * std::sqrt(g2)));
  }
}

}  // namespace lmm
