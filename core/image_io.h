#pragma once
// Image files: lossless 32-bit float OpenEXR for results (or float HDR/TIFF of the beauty), an
// 8-bit sRGB PNG or JPEG preview for a quick look.
//
// EXR channel layout follows OpenEXR's layer convention: the beauty is the unprefixed R, G, B
// channels and each AOV plane P with channel suffixes S is stored as "P.S" (depth.Z, normal.X,
// normal.Y, normal.Z, shadow_rays.Y), except the kAlphaPlane, stored as the unprefixed alpha
// channel A. Metadata keys K are stored as header attributes "lmm:K".
// All failures throw lmm::IoError with the path in the message.

#include <array>
#include <concepts>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <variant>
#include <vector>

#include "core/enum_names.h"
#include "core/image.h"

namespace lmm {

// Ordered key -> string / number attributes describing a render (scene, settings, timings).
class ImageMetadata {
 public:
  using Value = std::variant<std::string, double, std::int64_t>;
  using Entry = std::pair<std::string, Value>;

  // Setting an existing key replaces its value and keeps its position.
  // Keys must be non-empty; the "lmm:" file prefix is added on write, so do not include it.
  ImageMetadata& set(std::string key, std::string value);
  ImageMetadata& set(std::string key, const char* value) {
    return set(std::move(key), std::string(value));
  }
  ImageMetadata& set(std::string key, double value);
  ImageMetadata& set(std::string key, std::int64_t value);
  // Any other integer type (int, uint64_t, size_t, ...), which would otherwise be ambiguous.
  // Unsigned values beyond int64 are kept as double.
  template <std::integral T>
  requires(!std::same_as<T, bool> &&
           !std::same_as<T, std::int64_t>) ImageMetadata& set(std::string key, T value) {
    if constexpr (std::is_unsigned_v<T> && sizeof(T) >= sizeof(std::int64_t)) {
      if (value > static_cast<T>(INT64_MAX)) return set(std::move(key), static_cast<double>(value));
    }
    return set(std::move(key), static_cast<std::int64_t>(value));
  }

  // A standard OpenEXR 4x4 matrix attribute (worldToCamera, worldToNDC), written under its own
  // name, unprefixed: row-major, for row vectors (p' = p M), as Imath's M44f.
  using Matrix = std::array<float, 16>;
  ImageMetadata& set_matrix(std::string name, const Matrix& m);
  const std::vector<std::pair<std::string, Matrix>>& matrices() const { return matrices_; }

  // Removes the key's entry, if any.
  ImageMetadata& erase(std::string_view key);

  const std::vector<Entry>& entries() const { return entries_; }
  bool empty() const { return entries_.empty() && matrices_.empty(); }
  std::size_t size() const { return entries_.size(); }
  const Value* find(std::string_view key) const;
  // nullopt when the key is absent or holds the other kind of value.
  std::optional<std::string> get_string(std::string_view key) const;
  // Integers are returned as double too.
  std::optional<double> get_number(std::string_view key) const;

  bool operator==(const ImageMetadata&) const = default;

 private:
  std::vector<std::pair<std::string, Matrix>> matrices_;
  std::vector<Entry> entries_;
};

// The header attribute prefix that marks lmm's own metadata.
inline constexpr std::string_view kMetadataPrefix = "lmm:";

// The plane (one channel, "A") an EXR stores as its unprefixed alpha channel: the coverage of
// each pixel by geometry (the share of its samples whose camera ray hit something).
inline constexpr std::string_view kAlphaPlane = "alpha";

// Where an image's pixels lie in the image they were cut from: OpenEXR's data window (`data`)
// inside its display window (0, 0) .. (full_width, full_height). A crop of a render.
struct ImageWindow {
  PixelRect data;
  int full_width = 0, full_height = 0;
  bool operator==(const ImageWindow&) const = default;
};

// Writes every plane as 32-bit float channels, ZIP-compressed (lossless). The file appears
// atomically: it is written under a temporary name and renamed, so a crash never leaves a
// truncated EXR behind. Integer metadata outside the 32-bit range is stored as a double
// (EXR has no 64-bit integer attribute). With a window, the image is that window's data of a
// larger display window (IoError unless its size is the window's and it lies inside).
void write_exr(const std::filesystem::path& path, const Image& image,
               const ImageMetadata& metadata = {},
               const std::optional<ImageWindow>& window = std::nullopt);

// The data and display windows of an EXR (a whole image: data 0..width x 0..height).
ImageWindow read_exr_window(const std::filesystem::path& path);

// How a preview maps linear radiance to the display: scaled by 2^exposure_ev, then clamped to
// [0, 1] (clamp) or through a filmic curve (Narkowicz's fit of ACES's, which rolls off towards
// white, so that a caustic at 100 times the lit floor keeps its shape instead of clipping).
enum class Tonemap { Clamp, Filmic };
inline constexpr EnumNames<Tonemap, 2> kTonemapNames{
    "tone map", {{{Tonemap::Clamp, "clamp"}, {Tonemap::Filmic, "filmic"}}}};
struct PreviewOptions {
  double exposure_ev = 0.0;
  Tonemap tonemap = Tonemap::Clamp;
};

// The display value in [0, 1] (still linear; NaN -> 0) of a linear radiance.
float tonemapped(float linear, const PreviewOptions& options);

// 8-bit RGB preview of the beauty plane, tone-mapped and encoded with the sRGB transfer
// function: PNG, or JPEG (quality 95) for a .jpg/.jpeg path. AOVs are not written.
void write_preview(const std::filesystem::path& path, const Image& image,
                   const PreviewOptions& options = {});
// A PNG with the default options (clamp, exposure 0), whatever the path's extension.
void write_png_preview(const std::filesystem::path& path, const Image& image);

// The file formats a render can be written as, picked by the output's extension.
enum class ImageFormat {
  Exr,   // 32-bit float, every AOV, the metadata (write_exr)
  Png,   // 8-bit preview (write_preview)
  Jpeg,  // 8-bit preview
  Hdr,   // Radiance RGBE float beauty
  Tiff   // 32-bit float beauty
};
// By extension, case-insensitive: .exr, .png, .jpg/.jpeg, .hdr, .tif/.tiff. Anything else is a
// UsageError listing these.
ImageFormat image_format_for(const std::filesystem::path& path);
// The beauty plane as float RGB in an HDR or TIFF file. Their writers keep no custom attributes:
// the render's metadata lives only in EXR outputs.
void write_float_image(const std::filesystem::path& path, const Image& image, ImageFormat format);

// The 8-bit sRGB code for a linear value, as write_png_preview stores it.
std::uint8_t linear_to_srgb8(float linear);

// Reads an EXR written by write_exr (or any scanline/tiled flat EXR with R, G, B channels): its
// data window's pixels. Planes come back in the file's channel order (OpenEXR sorts channel
// names), with each plane's channels in R,G,B,A / X,Y,Z,W order; an unprefixed A as the
// kAlphaPlane. Other unprefixed channels than R, G, B, A are ignored.
// When metadata is not null it receives the "lmm:" attributes, as read_exr_metadata returns them.
Image read_exr(const std::filesystem::path& path, ImageMetadata* metadata = nullptr);

// The "lmm:" attributes of an EXR, prefix removed, in alphabetical key order (EXR headers do not
// keep insertion order).
ImageMetadata read_exr_metadata(const std::filesystem::path& path);

// "out.exr" -> "out.png", "renders/a.b.exr" -> "renders/a.b.png", "out" -> "out.png".
std::string preview_path_for(const std::filesystem::path& exr_path);

}  // namespace lmm
