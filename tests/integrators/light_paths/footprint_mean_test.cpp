// The footprint mean of a path's weight near a caustic's fold (integrators/light_paths/
// footprint_mean.h), on its model: a weight 1 / sqrt(D) at D footprints from the fold.

#include "integrators/light_paths/footprint_mean.h"

#include <gtest/gtest.h>

#include <cmath>

namespace lmm {
namespace {

double footprint_mean_of_inverse_sqrt(double d) { return fold_footprint_factor(d) / std::sqrt(d); }

// Far from the fold the footprint's mean is the point value, up to the density's curvature over
// one footprint (relative (1/D)^2 / 32).
TEST(FootprintMean, FarFromTheFoldItIsThePointValue) {
  for (double d : {3.0, 10.0, 100.0})
    EXPECT_NEAR(fold_footprint_factor(d), 1.0, 0.1 / (d * d)) << d;
  EXPECT_EQ(fold_footprint_factor(2.0 * kFarFromFold), 1.0);
}

// On the fold the point value is unbounded; the footprint's mean is not: the whole mass of the
// footprint that reaches over the fold, 2 (sqrt(1/2) + sqrt(1/2)) = 2.83 at most.
TEST(FootprintMean, BoundedOnTheFold) {
  for (double d = 1e-9; d < 50.0; d *= 1.1)
    EXPECT_LE(footprint_mean_of_inverse_sqrt(d), 2.0 * std::sqrt(2.0) + 1e-9) << d;
  EXPECT_EQ(fold_footprint_factor(0.0), 0.0);
}

// The footprints beyond the fold see no path; their share is folded back onto the bright side,
// so the integral over the surface (the flux) is the density's: integral_0^L D^-1/2 = 2 sqrt(L),
// within the curvature term at L.
TEST(FootprintMean, ConservesTheFlux) {
  const double length = 64.0;
  const int steps = 1 << 20;
  double integral = 0.0;
  // Midpoint rule in s = sqrt(D), where the integrand K(D) dD = 2 s K(s^2) ds is smooth.
  const double ds = std::sqrt(length) / steps;
  for (int i = 0; i < steps; ++i) {
    const double s = (i + 0.5) * ds;
    integral += 2.0 * s * footprint_mean_of_inverse_sqrt(s * s) * ds;
  }
  EXPECT_NEAR(integral, 2.0 * std::sqrt(length), 1e-3);
}

}  // namespace
}  // namespace lmm
