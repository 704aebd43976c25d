#pragma once
// Numerical comparison of a rendered image against a reference, over the beauty RGB channels.

#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "core/error.h"
#include "core/image.h"

namespace lmm {

struct ImageComparison {
  int width = 0;
  int height = 0;
  double mse = 0;       // Mean over pixels and R,G,B of (a - b)^2.
  double rmse = 0;      // sqrt(mse).
  double rel_mse = 0;   // Mean over pixels and R,G,B of (a - b)^2 / (b^2 + 1e-2), b = reference.
  double rel_rmse = 0;  // sqrt(rel_mse): an error relative to the reference's level.
  // 10 log10(1 / mse) in dB: peak 1.0, whatever the images' maximum; +infinity when equal.
  double psnr = 0;
  long long compared_pixels = 0;  // all pixels, or those the mask keeps
  double mean_abs_diff = 0;
  double max_abs_diff = 0;
  // Where max_abs_diff occurs: pixel (x, y) with y = 0 the top row, channel 0..2 = R,G,B.
  // (0, 0, 0) when the images are identical.
  int max_diff_x = 0;
  int max_diff_y = 0;
  int max_diff_channel = 0;
  // Channel samples where either image holds a NaN or infinity. Then rmse, rel_mse and
  // max_abs_diff are infinite, psnr NaN, and the max location points at a non-finite sample:
  // report this count rather than trust the numbers.
  long long non_finite_samples = 0;

  bool identical() const { return max_abs_diff == 0 && non_finite_samples == 0; }
};

// The epsilon in rel_mse's denominator: keeps near-black reference pixels from dominating.
inline constexpr double kRelMseEpsilon = 1e-2;

// Thrown when two images cannot be compared because their sizes differ.
// what() reads "size mismatch: A is 800x600, B is 640x480".
class ImageSizeMismatch : public Error {
 public:
  ImageSizeMismatch(int a_width, int a_height, int b_width, int b_height);
};

// a is the image under test, b the reference (rel_mse divides by b). With a mask (one entry per
// pixel, row by row from the top), only the pixels whose entry is nonzero count. Throws
// ImageSizeMismatch, and Error for a mask of another size.
ImageComparison compare_images(const Image& a, const Image& b, std::span<const uint8_t> mask = {});

// A mask of the pixels where any channel of `plane` is above 0: a depth AOV's hits, or a
// black-and-white mask image.
std::vector<uint8_t> mask_of_plane(const ImagePlane& plane);

// Reads both EXRs and compares them. Throws IoError or ImageSizeMismatch.
ImageComparison compare_files(const std::filesystem::path& a_path,
                              const std::filesystem::path& b_path);

// A false-colour picture of where two images differ: per pixel the Rec. 709 luminance of the
// per-channel absolute difference |a - b| (so a change of hue counts, not only of brightness),
// divided by full_scale and clamped to [0, 1], through heat_map_colour(). Non-finite samples
// show as full scale: they are the worst error there is. Throws ImageSizeMismatch, and Error
// unless full_scale > 0.
Image difference_heat_map(const Image& a, const Image& b, double full_scale);

// The heat map's colour at t in [0, 1] (clamped): black at 0, then purple, red, orange, to pale
// yellow at 1, an inferno-like ramp whose brightness rises monotonically so that it also reads
// in grey. Returned as linear RGB, so that the sRGB encoding of PNGs and contact sheets shows the
// ramp's stops as designed.
Rgb heat_map_colour(double t);

// "inf" for +infinity, otherwise fixed-point with the given number of decimals (for PSNR).
std::string format_psnr(double psnr, int decimals = 2);

}  // namespace lmm
