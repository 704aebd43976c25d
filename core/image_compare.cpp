#include "core/image_compare.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <iterator>
#include <limits>

#include "core/image_io.h"

namespace lmm {

ImageSizeMismatch::ImageSizeMismatch(int a_width, int a_height, int b_width, int b_height)
    : Error(fmt::format("size mismatch: A is {}x{}, B is {}x{}", a_width, a_height, b_width,
                        b_height)) {}

std::vector<uint8_t> mask_of_plane(const ImagePlane& plane) {
  std::vector<uint8_t> mask(size_t(plane.width()) * size_t(plane.height()), 0);
  for (int y = 0; y < plane.height(); ++y)
    for (int x = 0; x < plane.width(); ++x) {
      bool counts = false;
      for (float v : plane.pixel(x, y)) counts = counts || v > 0.0f;
      mask[size_t(y) * size_t(plane.width()) + size_t(x)] = counts;
    }
  return mask;
}

ImageComparison compare_images(const Image& a, const Image& b, std::span<const uint8_t> mask) {
  if (a.width() != b.width() || a.height() != b.height()) {
    throw ImageSizeMismatch(a.width(), a.height(), b.width(), b.height());
  }
  const size_t pixels = size_t(a.width()) * size_t(a.height());
  if (!mask.empty() && mask.size() != pixels)
    throw Error(
        fmt::format("the mask has {} pixels where the images have {}", mask.size(), pixels));
  ImageComparison result;
  result.width = a.width();
  result.height = a.height();
  if (a.empty()) return result;

  std::span<const float> pa = a.beauty().data();
  std::span<const float> pb = b.beauty().data();
  double sum2 = 0.0, sum_abs = 0.0, rel_sum = 0.0;
  size_t samples = 0;
  for (size_t pixel = 0; pixel < pixels; ++pixel) {
    if (!mask.empty() && !mask[pixel]) continue;
    ++result.compared_pixels;
    for (size_t c = 0; c < 3; ++c) {
      const size_t i = pixel * 3 + c;
      const double va = pa[i], vb = pb[i];
      ++samples;
      if (!std::isfinite(va) || !std::isfinite(vb)) {
        // The first non-finite sample is where the error is: report it there.
        if (result.non_finite_samples++ == 0) {
          result.max_diff_x = int(pixel % size_t(a.width()));
          result.max_diff_y = int(pixel / size_t(a.width()));
          result.max_diff_channel = int(c);
        }
        continue;
      }
      const double d = va - vb;
      sum2 += d * d;
      sum_abs += std::abs(d);
      rel_sum += d * d / (vb * vb + kRelMseEpsilon);
      if (std::abs(d) > result.max_abs_diff && result.non_finite_samples == 0) {
        result.max_abs_diff = std::abs(d);
        result.max_diff_x = int(pixel % size_t(a.width()));
        result.max_diff_y = int(pixel / size_t(a.width()));
        result.max_diff_channel = int(c);
      }
    }
  }
  // A sample that is not a number has no error to average: the means are then infinite (PSNR
  // NaN), never the means of the finite rest (which would read as a match).
  constexpr double kInf = std::numeric_limits<double>::infinity();
  if (result.non_finite_samples > 0) {
    result.mse = result.rmse = result.rel_mse = result.rel_rmse = kInf;
    result.mean_abs_diff = result.max_abs_diff = kInf;
    result.psnr = std::numeric_limits<double>::quiet_NaN();
    return result;
  }
  if (samples == 0) {
    result.psnr = kInf;  // nothing compared: no difference either
    return result;
  }
  const double n = double(samples);
  result.mse = sum2 / n;
  result.rmse = std::sqrt(result.mse);
  result.rel_mse = rel_sum / n;
  result.rel_rmse = std::sqrt(result.rel_mse);
  result.mean_abs_diff = sum_abs / n;
  // Peak 1 (the lit level of a white diffuse surface), not the images' maximum: an HDR caustic
  // hundreds of times brighter must not make a large error look small.
  result.psnr = result.mse == 0.0 ? kInf : -10.0 * std::log10(result.mse);
  return result;
}

ImageComparison compare_files(const std::filesystem::path& a_path,
                              const std::filesystem::path& b_path) {
  const Image a = read_exr(a_path);
  const Image b = read_exr(b_path);
  return compare_images(a, b);
}

namespace {

// The inverse of the sRGB transfer function: the ramp is designed in display values.
double srgb_to_linear(double v) {
  return v <= 0.04045 ? v / 12.92 : std::pow((v + 0.055) / 1.055, 2.4);
}

}  // namespace

Rgb heat_map_colour(double t) {
  // Display (sRGB) stops close to matplotlib's "inferno", evenly spaced in t.
  static constexpr double kStops[][3] = {{0.0, 0.0, 0.0},
                                         {0.34, 0.06, 0.43},
                                         {0.73, 0.21, 0.33},
                                         {0.98, 0.55, 0.04},
                                         {0.99, 1.0, 0.64}};
  constexpr int kLast = int(std::size(kStops)) - 1;
  const double x = std::isfinite(t) ? std::clamp(t, 0.0, 1.0) * kLast : kLast;
  const int i = std::min(int(x), kLast - 1);
  const double f = x - i;
  double c[3];
  for (int k = 0; k < 3; ++k)
    c[k] = srgb_to_linear(kStops[i][k] + (kStops[i + 1][k] - kStops[i][k]) * f);
  return {c[0], c[1], c[2]};
}

Image difference_heat_map(const Image& a, const Image& b, double full_scale) {
  if (a.width() != b.width() || a.height() != b.height())
    throw ImageSizeMismatch(a.width(), a.height(), b.width(), b.height());
  if (!(full_scale > 0.0))
    throw Error(fmt::format("a heat map's full scale must be positive, found {}", full_scale));
  Image map(a.width(), a.height());
  for (int y = 0; y < a.height(); ++y)
    for (int x = 0; x < a.width(); ++x) {
      const Rgb d = a.rgb(x, y) - b.rgb(x, y);
      const double lum = 0.2126 * std::abs(d.r) + 0.7152 * std::abs(d.g) + 0.0722 * std::abs(d.b);
      map.set_rgb(x, y, heat_map_colour(std::isfinite(lum) ? lum / full_scale : 1.0));
    }
  return map;
}

std::string format_psnr(double psnr, int decimals) {
  if (std::isinf(psnr)) return psnr > 0 ? "inf" : "-inf";
  if (std::isnan(psnr)) return "nan";
  return fmt::format("{:.{}f}", psnr, decimals);
}

}  // namespace lmm
