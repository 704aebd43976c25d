#include "core/image_compare.h"

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>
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

namespace {

// A copy rather than a wrapper around the plane's memory: wrapping needs a non-const pointer,
// and one copy is cheap next to the render that produced the image.
OIIO::ImageBuf to_image_buf(const ImagePlane& plane) {
  OIIO::ImageSpec spec(plane.width(), plane.height(), plane.channels(), OIIO::TypeDesc::FLOAT);
  OIIO::ImageBuf buf(spec);
  if (!buf.set_pixels(buf.roi(), OIIO::TypeDesc::FLOAT, plane.data().data())) {
    throw Error("cannot compare images: " + buf.geterror());
  }
  return buf;
}

}  // namespace

ImageComparison compare_images(const Image& a, const Image& b) {
  if (a.width() != b.width() || a.height() != b.height()) {
    throw ImageSizeMismatch(a.width(), a.height(), b.width(), b.height());
  }
  ImageComparison result;
  result.width = a.width();
  result.height = a.height();
  if (a.empty()) return result;

  // ImageBufAlgo has no relative MSE; the same pass counts the non-finite samples, which also
  // decide below whether OIIO's error flag means a real failure.
  std::span<const float> pa = a.beauty().data();
  std::span<const float> pb = b.beauty().data();
  double rel_sum = 0;
  for (std::size_t i = 0; i < pa.size(); ++i) {
    const double va = pa[i];
    const double vb = pb[i];
    if (!std::isfinite(va) || !std::isfinite(vb)) {
      ++result.non_finite_samples;
      continue;
    }
    const double d = va - vb;
    rel_sum += d * d / (vb * vb + kRelMseEpsilon);
  }
  // A sample that is not a number has no error to average: like OIIO's rmse, the mean is then
  // infinite, never the mean of the finite rest (which would read as a match).
  result.rel_mse = result.non_finite_samples > 0 ? std::numeric_limits<double>::infinity()
                                                 : rel_sum / static_cast<double>(pa.size());

  const OIIO::ImageBuf buf_a = to_image_buf(a.beauty());
  const OIIO::ImageBuf buf_b = to_image_buf(b.beauty());
  // compare() flags `error` whenever a difference exceeds failthresh; we want statistics, not
  // a verdict, so no finite difference may count as a failure.
  constexpr float kNeverFail = std::numeric_limits<float>::max();
  const OIIO::ImageBufAlgo::CompareResults oiio =
      OIIO::ImageBufAlgo::compare(buf_a, buf_b, kNeverFail, kNeverFail);
  // A NaN or infinity also sets `error`; then OIIO still fills in the statistics (RMSE and max
  // difference become infinite, located at a non-finite sample), which is worth reporting.
  if (oiio.error && result.non_finite_samples == 0) {
    throw Error("cannot compare images: " + OIIO::geterror());
  }
  result.rmse = oiio.rms_error;
  result.mse = oiio.rms_error * oiio.rms_error;
  result.mean_abs_diff = oiio.meanerror;
  result.max_abs_diff = oiio.maxerror;
  result.max_diff_x = oiio.maxx;
  result.max_diff_y = oiio.maxy;
  result.max_diff_channel = oiio.maxc;
  result.psnr = oiio.rms_error == 0 ? std::numeric_limits<double>::infinity() : oiio.PSNR;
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
