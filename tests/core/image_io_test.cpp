// Image planes, EXR/PNG files and their error messages.

#include "core/image_io.h"

#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include "core/error.h"
#include "core/image.h"

namespace lmm {
namespace {

namespace fs = std::filesystem;

class TempDir : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           (std::string("lmm_image_io_") + info->test_suite_name() + "_" + info->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path path(const std::string& name) const { return dir_ / name; }

  fs::path dir_;
};

template <typename Fn>
std::string error_message(Fn&& fn) {
  try {
    fn();
  } catch (const IoError& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected lmm::IoError";
  return {};
}

bool same_bits(float a, float b) {
  return std::bit_cast<uint32_t>(a) == std::bit_cast<uint32_t>(b);
}

// Values that a half-float or lossy path would change, including signed zero and a denormal.
float tricky_value(int x, int y, int c) {
  static const float kValues[] = {1.0f / 3.0f,   -0.0f, 1e-40f, 65504.5f, 123456.789f,
                                  -2.718281828f, 1e-7f, 0.1f,   3.0e30f,  0.5f};
  return kValues[(x * 7 + y * 3 + c) % 10] * static_cast<float>(1 + x + 2 * y);
}

TEST(ImageTest, StartsBlackAndRejectsBadSizes) {
  Image image(4, 3);
  EXPECT_EQ(image.width(), 4);
  EXPECT_EQ(image.height(), 3);
  EXPECT_EQ(image.rgb(3, 2), Rgb(0.0));
  image.set_rgb(3, 2, Rgb(0.25, 0.5, 2.0));
  EXPECT_EQ(image.rgb(3, 2), Rgb(0.25, 0.5, 2.0));
  EXPECT_EQ(image.beauty().at(3, 2, 1), 0.5f);
  EXPECT_THROW(Image(0, 5), Error);
  EXPECT_THROW(Image(5, -1), Error);
  EXPECT_TRUE(Image().empty());
}

TEST(ImageTest, PlanesByNameWithOpenExrChannelNames) {
  Image image(2, 2);
  ImagePlane& depth = image.add_plane("depth", 1);
  ImagePlane& normal = image.add_plane("normal", 3);
  ImagePlane& rays = image.add_plane("shadow_rays", 1);
  // References must survive later add_plane calls.
  depth.set(1, 0, 7.5f);
  normal.at(0, 1, 2) = -1.0f;
  rays.set(1, 1, 3.0f);

  EXPECT_EQ(depth.channel_names(), std::vector<std::string>{"Z"});
  EXPECT_EQ(normal.channel_names(), (std::vector<std::string>{"X", "Y", "Z"}));
  EXPECT_EQ(rays.channel_names(), std::vector<std::string>{"Y"});
  EXPECT_EQ(image.plane("depth").at(1, 0), 7.5f);
  EXPECT_EQ(image.plane("normal").pixel(0, 1)[2], -1.0f);
  EXPECT_EQ(image.plane("shadow_rays").at(1, 1), 3.0f);
  ASSERT_EQ(image.planes().size(), 3u);
  EXPECT_EQ(image.planes()[1].name(), "normal");

  EXPECT_FALSE(image.has_plane("albedo"));
  EXPECT_EQ(image.find_plane("albedo"), nullptr);
  EXPECT_THROW(image.plane("albedo"), Error);
  EXPECT_THROW(image.add_plane("depth", 1), Error);
  EXPECT_THROW(image.add_plane("", 1), Error);
  EXPECT_THROW(image.add_plane("wide", 5), Error);
  EXPECT_THROW(image.add_plane("albedo", 3, {"R", "G"}), Error);
  EXPECT_THROW(image.add_plane("albedo", 2, {"R", "R"}), Error);
  EXPECT_THROW(image.add_plane("albedo", 1, {"a.b"}), Error);
}

TEST(ImageTest, HasNanOrInfLooksAtEveryPlane) {
  Image image(3, 3);
  ImagePlane& depth = image.add_plane("depth", 1);
  EXPECT_FALSE(image.has_nan_or_inf());
  depth.set(2, 2, std::numeric_limits<float>::infinity());
  EXPECT_TRUE(image.has_nan_or_inf());
  depth.set(2, 2, 1.0f);
  image.set_rgb(0, 1, Rgb(0, std::nan(""), 0));
  EXPECT_TRUE(image.has_nan_or_inf());
  image.set_rgb(0, 1, Rgb(0.0));
  EXPECT_FALSE(image.has_nan_or_inf());
}

using ImageIoTest = TempDir;

TEST_F(ImageIoTest, ExrRoundTripOfRgbAndAovsIsBitExact) {
  Image image(7, 5);
  image.add_plane("depth", 1);
  image.add_plane("normal", 3);
  image.add_plane("shadow_rays", 1);
  std::vector<ImagePlane*> planes{&image.beauty(), &image.plane("depth"), &image.plane("normal"),
                                  &image.plane("shadow_rays")};
  for (std::size_t p = 0; p < planes.size(); ++p) {
    for (int y = 0; y < image.height(); ++y) {
      for (int x = 0; x < image.width(); ++x) {
        for (int c = 0; c < planes[p]->channels(); ++c) {
          planes[p]->at(x, y, c) = tricky_value(x + static_cast<int>(p), y, c);
        }
      }
    }
  }
  const fs::path file = path("round_trip.exr");
  write_exr(file, image);
  const Image back = read_exr(file);

  ASSERT_EQ(back.width(), 7);
  ASSERT_EQ(back.height(), 5);
  ASSERT_EQ(back.planes().size(), 3u);
  for (const ImagePlane* original : planes) {
    const ImagePlane& read =
        original->name().empty() ? back.beauty() : back.plane(original->name());
    EXPECT_EQ(read.channel_names(), original->channel_names()) << original->name();
    ASSERT_EQ(read.data().size(), original->data().size());
    for (std::size_t i = 0; i < read.data().size(); ++i) {
      ASSERT_TRUE(same_bits(read.data()[i], original->data()[i]))
          << "plane '" << original->name() << "' sample " << i << ": " << read.data()[i]
          << " != " << original->data()[i];
    }
  }

  // The file itself: full 32-bit floats and OpenEXR layer channel names.
  auto in = OIIO::ImageInput::open(file.string());
  ASSERT_TRUE(in);
  const OIIO::ImageSpec& spec = in->spec();
  EXPECT_EQ(spec.format, OIIO::TypeDesc::FLOAT);
  for (const OIIO::TypeDesc& t : spec.channelformats) EXPECT_EQ(t, OIIO::TypeDesc::FLOAT);
  std::vector<std::string> names = spec.channelnames;
  std::sort(names.begin(), names.end());
  EXPECT_EQ(names, (std::vector<std::string>{"B", "G", "R", "depth.Z", "normal.X", "normal.Y",
                                             "normal.Z", "shadow_rays.Y"}));
}

TEST_F(ImageIoTest, AlphaPlaneIsTheUnprefixedAlphaChannel) {
  Image image(3, 2);
  ImagePlane& alpha = image.add_plane(std::string(kAlphaPlane), 1, {"A"});
  for (int x = 0; x < 3; ++x) alpha.set(x, 1, 1.0f);
  alpha.set(1, 0, 0.25f);
  const fs::path file = path("alpha.exr");
  write_exr(file, image);

  auto in = OIIO::ImageInput::open(file.string());
  ASSERT_TRUE(in);
  std::vector<std::string> names = in->spec().channelnames;
  std::sort(names.begin(), names.end());
  EXPECT_EQ(names, (std::vector<std::string>{"A", "B", "G", "R"}));
  ASSERT_GE(in->spec().alpha_channel, 0);
  EXPECT_EQ(in->spec().channelnames[size_t(in->spec().alpha_channel)], "A");
  in->close();

  const Image back = read_exr(file);
  const ImagePlane* read = back.find_plane(kAlphaPlane);
  ASSERT_NE(read, nullptr);
  for (int y = 0; y < 2; ++y)
    for (int x = 0; x < 3; ++x) EXPECT_EQ(read->at(x, y), alpha.at(x, y)) << x << "," << y;
}

TEST_F(ImageIoTest, ACropIsWrittenAsADataWindowInsideTheDisplayWindow) {
  Image crop(4, 3);
  for (int y = 0; y < 3; ++y)
    for (int x = 0; x < 4; ++x) crop.set_rgb(x, y, Rgb(tricky_value(x, y, 0)));
  const ImageWindow window{{5, 9, 2, 5}, 16, 12};
  const fs::path file = path("crop.exr");
  write_exr(file, crop, {}, window);

  EXPECT_EQ(read_exr_window(file), window);
  auto in = OIIO::ImageInput::open(file.string());
  ASSERT_TRUE(in);
  const OIIO::ImageSpec& spec = in->spec();
  EXPECT_EQ(spec.x, 5);
  EXPECT_EQ(spec.y, 2);
  EXPECT_EQ(spec.width, 4);
  EXPECT_EQ(spec.height, 3);
  EXPECT_EQ(spec.full_width, 16);
  EXPECT_EQ(spec.full_height, 12);
  in->close();
  const Image back = read_exr(file);
  ASSERT_EQ(back.width(), 4);
  ASSERT_EQ(back.height(), 3);
  for (int y = 0; y < 3; ++y)
    for (int x = 0; x < 4; ++x)
      EXPECT_TRUE(same_bits(back.rgb(x, y).r, crop.rgb(x, y).r)) << x << "," << y;

  // A whole image's window is the image.
  write_exr(path("whole.exr"), crop);
  EXPECT_EQ(read_exr_window(path("whole.exr")), (ImageWindow{{0, 4, 0, 3}, 4, 3}));

  const std::string message = error_message([&] {
    write_exr(path("bad.exr"), crop, {}, ImageWindow{{14, 18, 2, 5}, 16, 12});
  });
  EXPECT_NE(message.find("cannot be the data window [14, 18) x [2, 5) of a 16x12 image"),
            std::string::npos)
      << message;
  EXPECT_FALSE(fs::exists(path("bad.exr")));
}

TEST_F(ImageIoTest, MetadataRoundTripsThroughTheHeader) {
  Image image(2, 2);
  ImageMetadata metadata;
  metadata.set("scene", "cornell box")
      .set("method", std::string("rrta"))
      .set("render_s", 0.1)  // Not representable in float: catches a float attribute.
      .set("spp", 16)
      .set("rays", std::int64_t{123456789012345})  // Beyond int32: stored as double.
      .set("spp", 64)                              // Replaces, keeps position.
      .set("tiles", std::size_t{300});
  ASSERT_EQ(metadata.size(), 6u);
  EXPECT_EQ(metadata.entries()[3].first, "spp");

  const fs::path file = path("meta.exr");
  write_exr(file, image, metadata);

  const ImageMetadata read = read_exr_metadata(file);
  EXPECT_EQ(read.size(), 6u);
  EXPECT_EQ(read.get_number("tiles"), 300.0);
  EXPECT_EQ(read.get_string("scene"), "cornell box");
  EXPECT_EQ(read.get_string("method"), "rrta");
  EXPECT_EQ(read.get_number("render_s"), 0.1);
  EXPECT_EQ(read.get_number("spp"), 64.0);
  EXPECT_EQ(read.get_number("rays"), 123456789012345.0);
  EXPECT_EQ(read.get_number("scene"), std::nullopt);
  EXPECT_EQ(read.get_string("missing"), std::nullopt);
  // Alphabetical, since EXR headers are maps.
  std::vector<std::string> keys;
  for (const auto& [k, v] : read.entries()) keys.push_back(k);
  EXPECT_EQ(keys,
            (std::vector<std::string>{"method", "rays", "render_s", "scene", "spp", "tiles"}));

  ImageMetadata via_read_exr;
  read_exr(file, &via_read_exr);
  EXPECT_EQ(via_read_exr, read);

  // Other tools see the prefixed attribute names.
  auto in = OIIO::ImageInput::open(file.string());
  ASSERT_TRUE(in);
  EXPECT_EQ(in->spec().get_string_attribute("lmm:scene"), "cornell box");
}

TEST(SrgbTest, LinearToSrgb8UsesTheSrgbCurve) {
  EXPECT_EQ(linear_to_srgb8(0.0f), 0);
  EXPECT_EQ(linear_to_srgb8(1.0f), 255);
  EXPECT_EQ(linear_to_srgb8(0.5f), 188);
  EXPECT_EQ(linear_to_srgb8(0.2f), 124);       // A plain 2.2 gamma gives 123.
  EXPECT_EQ(linear_to_srgb8(0.001f), 3);       // Linear segment; a 2.2 gamma gives 11.
  EXPECT_EQ(linear_to_srgb8(0.0031308f), 10);  // The segment boundary: 10.31.
  EXPECT_EQ(linear_to_srgb8(7.5f), 255);
  EXPECT_EQ(linear_to_srgb8(-0.5f), 0);
  EXPECT_EQ(linear_to_srgb8(std::numeric_limits<float>::quiet_NaN()), 0);
  EXPECT_EQ(linear_to_srgb8(std::numeric_limits<float>::infinity()), 255);
}

TEST_F(ImageIoTest, PngPreviewHoldsSrgbEncodedClampedBeauty) {
  const std::vector<float> inputs = {0.0f, 1.0f, 0.5f, 0.0031308f, 2.0f, -1.0f, 0.2f};
  const std::vector<int> expected = {0, 255, 188, 10, 255, 0, 124};
  Image image(static_cast<int>(inputs.size()), 2);
  image.add_plane("depth", 1).fill(0.5f);  // AOVs must not leak into the preview.
  for (int x = 0; x < image.width(); ++x) {
    image.set_rgb(x, 0, Rgb(inputs[x], 0.0, 1.0));
    image.set_rgb(x, 1, Rgb(0.0, inputs[x], 0.0));  // Row 1 checks rows are not flipped.
  }
  const fs::path file = path("preview.png");
  write_png_preview(file, image);

  auto in = OIIO::ImageInput::open(file.string());
  ASSERT_TRUE(in) << OIIO::geterror();
  const OIIO::ImageSpec spec = in->spec();
  EXPECT_EQ(in->format_name(), std::string("png"));
  ASSERT_EQ(spec.width, image.width());
  ASSERT_EQ(spec.height, 2);
  ASSERT_EQ(spec.nchannels, 3);
  EXPECT_EQ(spec.format, OIIO::TypeDesc::UINT8);
  std::vector<std::uint8_t> pixels(static_cast<std::size_t>(spec.width) * spec.height * 3);
  ASSERT_TRUE(in->read_image(0, 0, 0, 3, OIIO::TypeDesc::UINT8, pixels.data()));
  for (int x = 0; x < spec.width; ++x) {
    const std::uint8_t* top = &pixels[x * 3];
    const std::uint8_t* bottom = &pixels[(spec.width + x) * 3];
    EXPECT_EQ(top[0], expected[x]) << "linear " << inputs[x];
    EXPECT_EQ(top[1], 0);
    EXPECT_EQ(top[2], 255);
    EXPECT_EQ(bottom[0], 0);
    EXPECT_EQ(bottom[1], expected[x]) << "linear " << inputs[x];
  }
}

// Exposure scales by 2^EV; clamp cuts at 1; the filmic curve is 0 at 0, rises monotonically to
// 1, and keeps highlights apart that clamp merges.
TEST(TonemapTest, ExposureClampAndFilmicCurve) {
  const PreviewOptions plain;
  PreviewOptions bright;
  bright.exposure_ev = 2.0;
  EXPECT_FLOAT_EQ(tonemapped(0.1f, plain), 0.1f);
  EXPECT_FLOAT_EQ(tonemapped(0.1f, bright), 0.4f);
  EXPECT_FLOAT_EQ(tonemapped(3.0f, plain), 1.0f);
  EXPECT_EQ(tonemapped(std::numeric_limits<float>::quiet_NaN(), plain), 0.0f);
  EXPECT_EQ(tonemapped(-1.0f, plain), 0.0f);
  PreviewOptions filmic;
  filmic.tonemap = Tonemap::Filmic;
  EXPECT_EQ(tonemapped(0.0f, filmic), 0.0f);
  float last = 0.0f;
  for (float x = 0.01f; x < 1000.0f; x *= 1.5f) {
    const float y = tonemapped(x, filmic);
    EXPECT_GE(y, last) << x;
    EXPECT_LE(y, 1.0f) << x;
    last = y;
  }
  // Mid-grey comes out a little lighter (Narkowicz's fit: 0.27), never darker.
  EXPECT_GT(tonemapped(0.18f, filmic), 0.18f);
  EXPECT_LT(tonemapped(0.18f, filmic), 0.3f);
  EXPECT_LT(tonemapped(2.0f, filmic), tonemapped(8.0f, filmic));  // clamp gives 1 for both
  EXPECT_GT(tonemapped(100.0f, filmic), 0.99f);
}

TEST(ImageFormatTest, ByExtensionCaseInsensitive) {
  EXPECT_EQ(image_format_for("a.exr"), ImageFormat::Exr);
  EXPECT_EQ(image_format_for("dir.x/a.PNG"), ImageFormat::Png);
  EXPECT_EQ(image_format_for("a.jpeg"), ImageFormat::Jpeg);
  EXPECT_EQ(image_format_for("a.jpg"), ImageFormat::Jpeg);
  EXPECT_EQ(image_format_for("a.hdr"), ImageFormat::Hdr);
  EXPECT_EQ(image_format_for("a.tiff"), ImageFormat::Tiff);
  try {
    image_format_for("render.bmp");
    FAIL();
  } catch (const UsageError& e) {
    EXPECT_STREQ(e.what(),
                 "cannot write 'render.bmp': unknown image format '.bmp' (expected .exr, .png, "
                 ".jpg, .hdr or .tif)");
  }
  EXPECT_THROW(image_format_for("render"), UsageError);
}

// HDR and TIFF hold the beauty as float RGB; a JPEG preview reads back close to the PNG's codes.
TEST_F(ImageIoTest, FloatFormatsAndJpegPreviewRoundTrip) {
  Image image(6, 4);
  for (int y = 0; y < 4; ++y)
    for (int x = 0; x < 6; ++x) image.set_rgb(x, y, Rgb(0.25 * x, 4.0 * y, 0.5));
  for (ImageFormat format : {ImageFormat::Hdr, ImageFormat::Tiff}) {
    const fs::path file = path(format == ImageFormat::Hdr ? "a.hdr" : "a.tif");
    write_float_image(file, image, format);
    auto in = OIIO::ImageInput::open(file.string());
    ASSERT_TRUE(in) << OIIO::geterror();
    ASSERT_EQ(in->spec().width, 6);
    ASSERT_EQ(in->spec().nchannels, 3);
    std::vector<float> pixels(6 * 4 * 3);
    ASSERT_TRUE(in->read_image(0, 0, 0, 3, OIIO::TypeDesc::FLOAT, pixels.data()));
    // RGBE keeps 8 bits of mantissa per pixel's exponent; TIFF float is exact.
    const double tolerance = format == ImageFormat::Hdr ? 0.02 : 0.0;
    for (int y = 0; y < 4; ++y)
      for (int x = 0; x < 6; ++x) {
        const Rgb c = image.rgb(x, y);
        const float* p = &pixels[size_t(y * 6 + x) * 3];
        EXPECT_NEAR(p[0], c.r, tolerance * (c.r + c.g + c.b)) << x << " " << y;
        EXPECT_NEAR(p[1], c.g, tolerance * (c.r + c.g + c.b)) << x << " " << y;
      }
  }
  const fs::path jpeg = path("a.jpg");
  write_preview(jpeg, image);
  auto in = OIIO::ImageInput::open(jpeg.string());
  ASSERT_TRUE(in) << OIIO::geterror();
  EXPECT_EQ(in->format_name(), std::string("jpeg"));
  EXPECT_THROW(write_preview(path("a.exr"), image), UsageError);
  EXPECT_THROW(write_float_image(path("a.png"), image, ImageFormat::Png), UsageError);
}

TEST(PreviewPathTest, ReplacesTheExtension) {
  EXPECT_EQ(preview_path_for("out.exr"), "out.png");
  EXPECT_EQ(preview_path_for("renders/a.b.exr"), "renders/a.b.png");
  EXPECT_EQ(preview_path_for("out"), "out.png");
  EXPECT_EQ(preview_path_for("/tmp/x/Spheres.EXR"), "/tmp/x/Spheres.png");
}

TEST_F(ImageIoTest, ReadsForeignChannelOrderIntoPlanes) {
  // As another tool might write it: layer channels in any order, and an alpha.
  const fs::path file = path("foreign.exr");
  const int w = 3, h = 2;
  OIIO::ImageSpec spec(w, h, 7, OIIO::TypeDesc::FLOAT);
  spec.channelnames = {"albedo.B", "A", "albedo.G", "B", "G", "albedo.R", "R"};
  std::vector<float> pixels(w * h * 7);
  for (int i = 0; i < w * h; ++i) {
    for (int c = 0; c < 7; ++c) pixels[i * 7 + c] = static_cast<float>(i * 10 + c);
  }
  auto out = OIIO::ImageOutput::create(file.string());
  ASSERT_TRUE(out);
  ASSERT_TRUE(out->open(file.string(), spec));
  ASSERT_TRUE(out->write_image(OIIO::TypeDesc::FLOAT, pixels.data()));
  ASSERT_TRUE(out->close());

  const Image image = read_exr(file);
  ASSERT_EQ(image.planes().size(), 2u);
  const ImagePlane& albedo = image.plane("albedo");
  const ImagePlane& alpha = image.plane(kAlphaPlane);
  EXPECT_EQ(albedo.channel_names(), (std::vector<std::string>{"R", "G", "B"}));
  for (int i = 0; i < w * h; ++i) {
    const int x = i % w, y = i / w;
    const float base = static_cast<float>(i * 10);
    EXPECT_EQ(image.rgb(x, y), Rgb(base + 6, base + 4, base + 3));
    EXPECT_EQ(albedo.at(x, y, 0), base + 5);
    EXPECT_EQ(albedo.at(x, y, 1), base + 2);
    EXPECT_EQ(albedo.at(x, y, 2), base + 0);
    EXPECT_EQ(alpha.at(x, y), base + 1);
  }
}

TEST_F(ImageIoTest, WriteErrorsNameThePathAndTheCause) {
  const Image image(2, 2);
  const fs::path missing_dir = path("no/such/dir/out.exr");
  std::string msg = error_message([&] { write_exr(missing_dir, image); });
  EXPECT_NE(msg.find(missing_dir.string()), std::string::npos) << msg;
  EXPECT_NE(msg.find("does not exist"), std::string::npos) << msg;

  // A parent that is a regular file: unwritable even for root.
  std::ofstream(path("plain_file")) << "x";
  msg = error_message([&] { write_png_preview(path("plain_file") / "out.png", image); });
  EXPECT_NE(msg.find("is not a directory"), std::string::npos) << msg;

  // The target is a directory: the rename fails, and nothing is left behind.
  fs::create_directories(path("taken.exr"));
  msg = error_message([&] { write_exr(path("taken.exr"), image); });
  EXPECT_NE(msg.find("cannot write"), std::string::npos) << msg;
  EXPECT_FALSE(fs::exists(path("taken.exr.partial")));

  EXPECT_THROW(write_exr(path("empty.exr"), Image()), IoError);
}

TEST_F(ImageIoTest, ReadErrorsNameThePathAndTheCause) {
  const fs::path missing = path("missing.exr");
  std::string msg = error_message([&] { read_exr(missing); });
  EXPECT_NE(msg.find(missing.string()), std::string::npos) << msg;
  EXPECT_NE(msg.find("no such file"), std::string::npos) << msg;
  EXPECT_THROW(read_exr_metadata(missing), IoError);

  // A real PNG with the wrong extension, and plain text.
  Image image(2, 2);
  write_png_preview(path("really_png.exr"), image);
  msg = error_message([&] { read_exr(path("really_png.exr")); });
  EXPECT_NE(msg.find("not an OpenEXR file"), std::string::npos) << msg;
  std::ofstream(path("text.exr")) << "definitely not an image\n";
  msg = error_message([&] { read_exr(path("text.exr")); });
  EXPECT_NE(msg.find("not an OpenEXR file"), std::string::npos) << msg;

  msg = error_message([&] { read_exr(dir_); });
  EXPECT_NE(msg.find("directory"), std::string::npos) << msg;
}

TEST_F(ImageIoTest, RewritingReplacesTheFileAtomically) {
  Image image(2, 1);
  const fs::path file = path("again.exr");
  write_exr(file, image);
  image.set_rgb(1, 0, Rgb(4.0, 5.0, 6.0));
  write_exr(file, image);
  EXPECT_EQ(read_exr(file).rgb(1, 0), Rgb(4.0, 5.0, 6.0));
  EXPECT_FALSE(fs::exists(path("again.exr.partial")));
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(dir_)) files.push_back(e.path().filename());
  EXPECT_EQ(files, std::vector<fs::path>{"again.exr"});
}

}  // namespace
}  // namespace lmm
