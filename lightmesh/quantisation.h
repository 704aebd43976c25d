#pragma once
// Fixed-point storage of lattice values: 2 bytes per (point, light).
//
// A value v of light i is stored as q = round(v / s_i * 65535), s_i the light's scale:
//   - s_i = 1 when every value of the light is <= 1 (straight-segment transmittance, a product of
//     kt factors). Then 0 and 1, the values of nearly every point (free or blocked segments), are
//     exact, and any other value, e.g. kt^2, is off by at most 0.5/65535 = 7.63e-6, 500 times
//     below the 1/255 step of an 8-bit image: 16 bits lose nothing visible. The interpolated
//     mean of formula 5 is exact on the stored integers, so its error has the same bound.
//   - s_i = max v for light i when values exceed 1 (formula 4 with refraction: u + a sum over
//     several refracted paths). The error bound is then 0.5 * s_i / 65535, still relative to the
//     largest value, and 0 stays exact.
// A per-light scale rather than float storage halves memory; memory grows as points * lights.

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace lmm {

inline constexpr double kQuantisationLevels = 65535.0;

inline uint16_t quantise(double value, double scale) {
  const double q = std::round(value / scale * kQuantisationLevels);
  return uint16_t(std::clamp(q, 0.0, kQuantisationLevels));
}

inline double dequantise(uint16_t q, double scale) {
  return double(q) * (scale / kQuantisationLevels);
}

// Largest |dequantise(quantise(v, s), s) - v| for 0 <= v <= s.
inline constexpr double quantisation_error_bound(double scale) {
  return 0.5 * scale / kQuantisationLevels;
}

}  // namespace lmm
