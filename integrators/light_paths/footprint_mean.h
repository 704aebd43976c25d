#pragma once
// The mean of a refracted path's physical weight over a receiver's footprint (a pixel's, or a
// sample cell's, patch of surface) instead of its value at the footprint's centre.
//
// Near a caustic's fold the focusing factor of each of the two paths that merge there grows like
// c / sqrt(D), D the distance to the fold on the bright side; beyond it neither path exists. A
// point sample of that density is unbiased but has (logarithmically) infinite variance: a pixel
// centre that lands on the fold reads hundreds of times the lit level beside neighbours at a few
// percent, and one such pixel moves a caustic's flux by percents. The mean is taken under that
// fold model, fitted per path from its weight w and the weight's gradient g (by differences over
// a small fraction of the footprint): D = w / (2 |g|) and c = w sqrt(D), in footprint units.
// A footprint spans, along any direction, a spread of variance 1/12 of its edge (the unit square
// projected on a unit vector), so it is averaged as the unit interval around D. The part of that
// interval beyond the fold, where the path does not exist, is what the footprints on the dark
// side would miss; it is folded back onto the bright side (reflected about the fold), so that the
// weights' integral over the surface, the caustic's flux, is unchanged:
//   K(D) = 2 c [sqrt(D + 1/2) - sqrt(max(0, D - 1/2)) + sqrt(max(0, 1/2 - D))],
// which tends to w where the footprint is far from any fold (D >> 1) and stays bounded on it.
// Elsewhere (straight paths, the paper weight, capped singular paths) weights are left alone.

#include <span>
#include <vector>

#include "core/math.h"
#include "core/render_settings.h"
#include "integrators/light_paths/light_paths.h"

namespace lmm {

// The surface patch one sample stands for: the offsets across it along the image's two axes
// (on the surface's tangent plane). Zero where none is known (secondary rays).
struct ReceiverFootprint {
  Vec3 u, v;
  bool empty() const { return length_squared(u) == 0.0 || length_squared(v) == 0.0; }
};

// K(D) / w for a fold at distance D footprints away (the formula above; 1 for D >= kFarFromFold).
double fold_footprint_factor(double distance_to_fold);
inline constexpr double kFarFromFold = 1e3;

// factors[k] = the footprint mean of paths[k]'s physical weight at x (for `light`) over its
// point value, for every refracted, non-singular path; 1 for the others. The footprint is the
// parallelepiped x + sum_i t_i axes[i], t_i in [-1/2, 1/2] (two axes: a pixel's patch of surface;
// three: a lattice cell). Costs a path search at x moved by a small fraction of each axis (and
// back, where the path is gone forwards) when there is a path to average.
void footprint_mean_factors(const LightPathFinder& finder, const Vec3& x, size_t light,
                            std::span<const Vec3> axes, std::span<const LightPath> paths,
                            std::span<double> factors, LightPathCounters& counters);

}  // namespace lmm
