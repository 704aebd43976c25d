#pragma once
// 16-bit storage of lattice values: 2 bytes per (point, light), in one of three codings.
//
// Palette (lossless): when the whole mesh has at most 65536 distinct values, each is stored as
// an index into a table of them. Straight-segment transmittance takes only a handful of values
// (0, 1 and products of the scene's kt), so the straight mode is always lossless, and LMM equals
// RRTA exactly where the interpolation set sees one visibility (property P1 holds to float
// rounding, not to the 7.6e-6 of the fixed point below: 0.36 would be off by 2e-5 relative).
//
// Logarithmic palette, for continuous values without a bound (refracted mode) that overflow the
// palette: code 0 is 0, code q > 0 is 2^((q - code_of_one) / 2048), anchored so that 1 (a fully
// lit point) and the powers of 2 are exact and the top code covers the largest value (or is 1,
// when every value is below 1). Any value within 32 octaves (4e9) of the top code is off by at
// most 2^(1 / 4096) - 1 = 1.7e-4 of itself, however small it is beside the largest; values
// further below round to 0 or the smallest code. (Fixed point scaled by the maximum, the coding
// before, quantised the lit floor beside a caustic hundreds of times brighter in steps of up to
// 0.84 %.) It is stored as a palette (the table of the 65536 decoded values), so Psi and the
// cache read it as any non-affine palette: 2 bytes per value, plus the 4-byte float copy Psi
// averages from while the mesh is in memory.
//
// Fixed point, for a source with a bound (straight transmittance, <= 1) whose values overflow
// the palette: a value v of column i is stored as q = round(v / s_i * 65535), s_i = the bound.
// Then 0 and 1, the values of nearly every point (free or blocked segments), are exact, and any
// other value, e.g. kt^2, is off by at most 0.5/65535 = 7.63e-6, 500 times below the 1/255 step
// of an 8-bit image. The interpolated mean of formula 5 is exact on the stored integers, so its
// error has the same bound.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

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

inline constexpr double kLogCodesPerOctave = 2048.0;

// Relative error bound of logarithmic_code for values within its range: half a code, plus the
// rounding of the palette's entries to float.
inline double logarithmic_error_bound() {
  return std::exp2(0.5 / kLogCodesPerOctave) - 1.0 + std::exp2(-24.0);
}

// The exponent offset (code of the value 1) that lets the top code 65535 cover `largest`.
inline double logarithmic_code_of_one(double largest) {
  const double octaves_above_one = largest > 0.0 ? std::ceil(std::log2(largest) * kLogCodesPerOctave) : 0.0;
  return kQuantisationLevels - std::max(0.0, octaves_above_one);
}

// The table of decoded values: palette[0] = 0, palette[q] = 2^((q - code_of_one) / 2048).
inline std::vector<float> logarithmic_palette(double largest) {
  const double one = logarithmic_code_of_one(largest);
  std::vector<float> palette(kMaxPaletteSize);
  palette[0] = 0.0f;
  for (size_t q = 1; q < kMaxPaletteSize; ++q)
    palette[q] = float(std::exp2((double(q) - one) / kLogCodesPerOctave));
  return palette;
}

// The code of v >= 0 in the palette of `palette` (nearest in log scale; 0 below half the
// smallest entry).
inline uint16_t logarithmic_code(float v, const std::vector<float>& palette) {
  if (!(v > 0.5f * palette[1])) return 0;
  const auto it = std::lower_bound(palette.begin() + 1, palette.end(), v);
  if (it == palette.end()) return uint16_t(kMaxPaletteSize - 1);
  const size_t q = size_t(it - palette.begin());
  // Between entries q-1 and q: the nearer in ratio (entry 1 also absorbs values down to half).
  if (q > 1 && double(v) * double(v) < double(*(it - 1)) * double(*it)) return uint16_t(q - 1);
  return uint16_t(q);
}

}  // namespace lmm
