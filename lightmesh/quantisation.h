#pragma once
// 16-bit storage of lattice values: 2 bytes per (point, light), in one of two codings.
//
// Palette (lossless): when the whole mesh has at most 65536 distinct values, each is stored as
// an index into a table of them. Straight-segment transmittance takes only a handful of values
// (0, 1 and products of the scene's kt), so the straight mode is always lossless, and LMM equals
// RRTA exactly where the interpolation set sees one visibility (property P1 holds to float
// rounding, not to the 7.6e-6 of the fixed point below: 0.36 would be off by 2e-5 relative).
//
// Fixed point, otherwise (refracted mode: continuous values):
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
#include <cstddef>
#include <cstdint>

namespace lmm {

inline constexpr double kQuantisationLevels = 65535.0;
inline constexpr size_t kMaxPaletteSize = 65536;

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
