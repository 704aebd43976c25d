// Image comparison metrics, checked against values worked out by hand.

#include "core/image_compare.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include "core/error.h"
#include "core/image_io.h"

namespace lmm {
namespace {

namespace fs = std::filesystem;

Image constant_image(int w, int h, Rgb c) {
  Image image(w, h);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) image.set_rgb(x, y, c);
  }
  return image;
}

// A non-symmetric pattern, so that a transposed or flipped comparison would not pass.
Image gradient_image(int w, int h) {
  Image image(w, h);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) image.set_rgb(x, y, Rgb(0.1 * x, 0.05 * y, 0.01 * (x + y)));
  }
  return image;
}

TEST(ImageCompareTest, IdenticalImagesHaveZeroErrorAndInfinitePsnr) {
  const Image a = gradient_image(9, 4);
  const ImageComparison r = compare_images(a, a);
  EXPECT_EQ(r.width, 9);
  EXPECT_EQ(r.height, 4);
  EXPECT_EQ(r.rmse, 0.0);
  EXPECT_EQ(r.mse, 0.0);
  EXPECT_EQ(r.rel_mse, 0.0);
  EXPECT_EQ(r.max_abs_diff, 0.0);
  EXPECT_EQ(r.mean_abs_diff, 0.0);
  EXPECT_TRUE(std::isinf(r.psnr) && r.psnr > 0) << r.psnr;
  EXPECT_TRUE(r.identical());
  EXPECT_EQ(format_psnr(r.psnr), "inf");
}

TEST(ImageCompareTest, ConstantOffsetGivesExactRmseAndPsnr) {
  // Offsets that are exact in float, so the expected values are exact too.
  const Image a = constant_image(8, 6, Rgb(0.75, 0.5, 0.25));
  const Image b = constant_image(8, 6, Rgb(0.5, 0.25, 0.0));
  const ImageComparison r = compare_images(a, b);
  EXPECT_DOUBLE_EQ(r.rmse, 0.25);
  EXPECT_DOUBLE_EQ(r.mse, 0.0625);
  EXPECT_DOUBLE_EQ(r.mean_abs_diff, 0.25);
  EXPECT_DOUBLE_EQ(r.max_abs_diff, 0.25);
  EXPECT_NEAR(r.psnr, -10.0 * std::log10(0.0625), 1e-9);  // 12.0412 dB.
  EXPECT_EQ(format_psnr(r.psnr), "12.04");
  EXPECT_FALSE(r.identical());

  // A different offset on one channel only: mse = 0.5^2 / 3.
  const Image c = constant_image(4, 4, Rgb(1.0, 0.0, 0.0));
  const Image d = constant_image(4, 4, Rgb(0.5, 0.0, 0.0));
  const ImageComparison s = compare_images(c, d);
  EXPECT_NEAR(s.rmse, std::sqrt(0.25 / 3.0), 1e-12);
  EXPECT_NEAR(s.psnr, -10.0 * std::log10(0.25 / 3.0), 1e-9);
}

TEST(ImageCompareTest, ReportsThePixelAndChannelOfTheMaximumDifference) {
  const Image b = gradient_image(7, 5);
  Image a = b;
  Rgb moved = a.rgb(5, 3);
  moved.g += 0.75;  // The biggest change, at x = 5, y = 3 (counted from the top), channel G.
  a.set_rgb(5, 3, moved);
  Rgb small = a.rgb(1, 1);
  small.r -= 0.5;
  a.set_rgb(1, 1, small);

  const ImageComparison r = compare_images(a, b);
  EXPECT_NEAR(r.max_abs_diff, 0.75, 1e-6);
  EXPECT_EQ(r.max_diff_x, 5);
  EXPECT_EQ(r.max_diff_y, 3);
  EXPECT_EQ(r.max_diff_channel, 1);
  const double n = 7 * 5 * 3;
  EXPECT_NEAR(r.mse, (0.75 * 0.75 + 0.5 * 0.5) / n, 1e-7);
}

TEST(ImageCompareTest, SizeMismatchIsAnErrorWithBothSizes) {
  const Image a(800, 600);
  const Image b(640, 480);
  try {
    compare_images(a, b);
    FAIL() << "expected ImageSizeMismatch";
  } catch (const ImageSizeMismatch& e) {
    EXPECT_STREQ(e.what(), "size mismatch: A is 800x600, B is 640x480");
  }
  // Same pixel count, transposed: still a mismatch.
  EXPECT_THROW(compare_images(Image(4, 6), Image(6, 4)), ImageSizeMismatch);
  // Callers that only know lmm::Error (the CLI's main) still catch it.
  EXPECT_THROW(compare_images(Image(1, 2), Image(2, 1)), Error);
}

TEST(ImageCompareTest, RelativeMseDividesByTheSquaredReferencePlusEpsilon) {
  Image a(2, 1);
  Image b(2, 1);
  a.set_rgb(0, 0, Rgb(1.0, 0.0, 2.0));
  b.set_rgb(0, 0, Rgb(0.5, 0.0, 1.0));
  a.set_rgb(1, 0, Rgb(0.1, 0.3, 0.0));
  b.set_rgb(1, 0, Rgb(0.0, 0.2, 0.5));
  auto term = [](double x, double ref) {
    return (x - ref) * (x - ref) / (ref * ref + kRelMseEpsilon);
  };
  // Computed with the same float-rounded inputs the image stores.
  auto f = [](double v) { return static_cast<double>(static_cast<float>(v)); };
  const double expected = (term(1.0, 0.5) + term(0.0, 0.0) + term(2.0, 1.0) + term(f(0.1), 0.0) +
                           term(f(0.3), f(0.2)) + term(0.0, 0.5)) /
                          6.0;
  const ImageComparison r = compare_images(a, b);
  EXPECT_NEAR(r.rel_mse, expected, 1e-12);
  EXPECT_DOUBLE_EQ(kRelMseEpsilon, 1e-2);
  // b is the reference: swapping the arguments changes relMSE but not RMSE.
  const ImageComparison swapped = compare_images(b, a);
  EXPECT_DOUBLE_EQ(swapped.rmse, r.rmse);
  EXPECT_GT(std::abs(swapped.rel_mse - r.rel_mse), 1e-3);
}

TEST(ImageCompareTest, CountsNonFiniteSamples) {
  Image a = constant_image(3, 3, Rgb(0.5));
  const Image b = constant_image(3, 3, Rgb(0.5));
  a.set_rgb(
      2, 1,
      Rgb(std::numeric_limits<double>::quiet_NaN(), 0.5, std::numeric_limits<double>::infinity()));
  const ImageComparison r = compare_images(a, b);
  EXPECT_EQ(r.non_finite_samples, 2);
  EXPECT_FALSE(r.identical());
  EXPECT_TRUE(std::isinf(r.rel_mse));  // not the mean of the finite rest, which reads as 0
  // Still reported, not thrown: the bad sample is where the maximum points.
  EXPECT_TRUE(std::isinf(r.rmse));
  EXPECT_TRUE(std::isinf(r.max_abs_diff));
  EXPECT_EQ(r.max_diff_x, 2);
  EXPECT_EQ(r.max_diff_y, 1);
}

TEST(ImageCompareTest, ComparesFilesAndReportsUnreadableOnes) {
  const fs::path dir = fs::temp_directory_path() / "lmm_image_compare_files";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const Image ref = constant_image(5, 4, Rgb(0.5, 0.25, 0.125));
  Image test = ref;
  test.set_rgb(4, 0, Rgb(1.0, 0.25, 0.125));
  write_exr(dir / "ref.exr", ref);
  write_exr(dir / "test.exr", test);
  write_exr(dir / "small.exr", Image(4, 4));

  const ImageComparison r = compare_files(dir / "test.exr", dir / "ref.exr");
  EXPECT_DOUBLE_EQ(r.max_abs_diff, 0.5);
  EXPECT_EQ(r.max_diff_x, 4);
  EXPECT_EQ(r.max_diff_y, 0);
  EXPECT_EQ(r.max_diff_channel, 0);
  EXPECT_NEAR(r.mse, 0.25 / 60.0, 1e-12);

  EXPECT_THROW(compare_files(dir / "test.exr", dir / "small.exr"), ImageSizeMismatch);
  EXPECT_THROW(compare_files(dir / "test.exr", dir / "absent.exr"), IoError);
  fs::remove_all(dir);
}

TEST(ImageCompareTest, FormatsPsnr) {
  EXPECT_EQ(format_psnr(std::numeric_limits<double>::infinity()), "inf");
  EXPECT_EQ(format_psnr(38.12345), "38.12");
  EXPECT_EQ(format_psnr(38.12346, 4), "38.1235");
}

// The sRGB code a PNG or contact sheet stores for a heat-map colour.
std::array<int, 3> display(const Rgb& c) {
  return {linear_to_srgb8(float(c.r)), linear_to_srgb8(float(c.g)), linear_to_srgb8(float(c.b))};
}

TEST(HeatMapTest, IdenticalImagesGiveTheZeroColourEverywhere) {
  const Image a = gradient_image(7, 5);
  const Image map = difference_heat_map(a, a, 0.1);
  ASSERT_EQ(map.width(), 7);
  ASSERT_EQ(map.height(), 5);
  EXPECT_EQ(heat_map_colour(0.0), Rgb(0.0));
  for (int y = 0; y < 5; ++y)
    for (int x = 0; x < 7; ++x) EXPECT_EQ(map.rgb(x, y), Rgb(0.0)) << x << "," << y;
}

TEST(HeatMapTest, AKnownDifferenceMapsToItsColour) {
  // Grey 0.05 against black: luminance difference 0.05, half of the full scale 0.1, which is
  // the ramp's middle stop (sRGB 0.73, 0.21, 0.33). Grey 0.3 is past full scale: the last stop.
  Image a = constant_image(4, 2, Rgb(0.0));
  const Image b = constant_image(4, 2, Rgb(0.0));
  a.set_rgb(1, 0, Rgb(0.05));
  a.set_rgb(2, 1, Rgb(0.3));
  const Image map = difference_heat_map(a, b, 0.1);
  EXPECT_EQ(display(map.rgb(1, 0)), (std::array<int, 3>{186, 54, 84}));
  EXPECT_EQ(display(map.rgb(2, 1)), (std::array<int, 3>{252, 255, 163}));
  EXPECT_EQ(map.rgb(0, 0), Rgb(0.0));
  // The sign of the difference does not matter, and a hue change counts: pure red against pure
  // green of the same luminance weight still differs.
  EXPECT_EQ(difference_heat_map(b, a, 0.1).rgb(1, 0), map.rgb(1, 0));
  const Image red = constant_image(1, 1, Rgb(0.1, 0.0, 0.0));
  const Image green = constant_image(1, 1, Rgb(0.0, 0.1 * 0.2126 / 0.7152, 0.0));
  EXPECT_NE(difference_heat_map(red, green, 0.1).rgb(0, 0), Rgb(0.0));
  // A non-finite sample is the worst error: full scale.
  a.set_rgb(3, 0, Rgb(std::numeric_limits<double>::quiet_NaN()));
  EXPECT_EQ(display(difference_heat_map(a, b, 0.1).rgb(3, 0)), display(heat_map_colour(1.0)));
}

TEST(HeatMapTest, TheRampBrightensMonotonically) {
  double previous = -1.0;
  for (int i = 0; i <= 100; ++i) {
    const Rgb c = heat_map_colour(i / 100.0);
    const double lum = 0.2126 * c.r + 0.7152 * c.g + 0.0722 * c.b;
    EXPECT_GT(lum, previous) << "t = " << i / 100.0;
    previous = lum;
  }
  EXPECT_EQ(heat_map_colour(-1.0), heat_map_colour(0.0));
  EXPECT_EQ(heat_map_colour(7.0), heat_map_colour(1.0));
}

TEST(HeatMapTest, RejectsMismatchedSizesAndABadScale) {
  const Image a = gradient_image(3, 3), b = gradient_image(4, 3);
  EXPECT_THROW(difference_heat_map(a, b, 0.1), ImageSizeMismatch);
  EXPECT_THROW(difference_heat_map(a, a, 0.0), Error);
  EXPECT_THROW(difference_heat_map(a, a, std::numeric_limits<double>::quiet_NaN()), Error);
}

// An HDR image (a caustic at 200 times the lit level): PSNR is 10 log10(1 / MSE), peak 1, so a
// large error reads as one; with the images' maximum as the peak it would read 46 dB better.
TEST(ImageCompareTest, PsnrHasPeakOneWhateverTheImagesMaximum) {
  Image reference = constant_image(4, 4, Rgb(0.5));
  reference.set_rgb(2, 1, Rgb(200.0));
  Image test = reference;
  test.set_rgb(0, 0, Rgb(1.0));  // an error of 0.5 in every channel of one pixel of 16
  const ImageComparison r = compare_images(test, reference);
  const double mse = 0.25 / 16.0;
  EXPECT_NEAR(r.mse, mse, 1e-12);
  EXPECT_NEAR(r.psnr, -10.0 * std::log10(mse), 1e-9);  // 18.06 dB
  EXPECT_NEAR(r.rel_rmse, std::sqrt(r.rel_mse), 1e-15);
  EXPECT_NEAR(r.rel_mse, 0.25 / (0.25 + kRelMseEpsilon) / 16.0, 1e-12);
}

// With a mask only the kept pixels count: the error outside it is not seen, and the means are
// over the kept pixels alone.
TEST(ImageCompareTest, AMaskKeepsOnlyItsPixels) {
  const Image b = gradient_image(4, 3);
  Image a = b;
  a.set_rgb(3, 2, a.rgb(3, 2) + Rgb(0.75));  // outside the mask
  a.set_rgb(1, 0, a.rgb(1, 0) + Rgb(0.25));  // inside
  std::vector<uint8_t> mask(12, 0);
  mask[0 * 4 + 1] = 1;
  mask[1 * 4 + 2] = 1;
  const ImageComparison r = compare_images(a, b, mask);
  EXPECT_EQ(r.compared_pixels, 2);
  EXPECT_NEAR(r.mse, 3 * 0.0625 / 6.0, 1e-7);
  EXPECT_NEAR(r.max_abs_diff, 0.25, 1e-6);
  EXPECT_EQ(r.max_diff_x, 1);
  EXPECT_EQ(r.max_diff_y, 0);
  EXPECT_EQ(compare_images(a, b).compared_pixels, 12);
  EXPECT_THROW(compare_images(a, b, std::vector<uint8_t>(11, 1)), Error);
  // A mask from an image plane: pixels where any channel is above 0.
  ImagePlane plane("depth", 4, 3, {"Z"});
  plane.at(2, 1) = 3.5f;
  plane.at(0, 2) = -1.0f;
  const std::vector<uint8_t> from_plane = mask_of_plane(plane);
  ASSERT_EQ(from_plane.size(), 12u);
  for (size_t i = 0; i < 12; ++i) EXPECT_EQ(from_plane[i], i == 1 * 4 + 2 ? 1 : 0) << i;
}

}  // namespace
}  // namespace lmm
