#include "core/image_io.h"

#include <OpenImageIO/imageio.h>
#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <limits>
#include <system_error>

#include "core/error.h"

namespace lmm {

namespace fs = std::filesystem;

// ---------------------------------------------------------------------------------------------
// ImageMetadata

namespace {

ImageMetadata& set_entry(std::vector<ImageMetadata::Entry>& entries, ImageMetadata& self,
                         std::string key, ImageMetadata::Value value) {
  if (key.empty()) throw Error("image metadata keys must not be empty");
  for (auto& [k, v] : entries) {
    if (k == key) {
      v = std::move(value);
      return self;
    }
  }
  entries.emplace_back(std::move(key), std::move(value));
  return self;
}

}  // namespace

ImageMetadata& ImageMetadata::set(std::string key, std::string value) {
  return set_entry(entries_, *this, std::move(key), std::move(value));
}

ImageMetadata& ImageMetadata::set(std::string key, double value) {
  return set_entry(entries_, *this, std::move(key), value);
}

ImageMetadata& ImageMetadata::set(std::string key, std::int64_t value) {
  return set_entry(entries_, *this, std::move(key), value);
}

ImageMetadata& ImageMetadata::erase(std::string_view key) {
  std::erase_if(entries_, [&](const Entry& e) { return e.first == key; });
  return *this;
}

const ImageMetadata::Value* ImageMetadata::find(std::string_view key) const {
  for (const auto& [k, v] : entries_) {
    if (k == key) return &v;
  }
  return nullptr;
}

std::optional<std::string> ImageMetadata::get_string(std::string_view key) const {
  const Value* v = find(key);
  if (v == nullptr || !std::holds_alternative<std::string>(*v)) return std::nullopt;
  return std::get<std::string>(*v);
}

ImageMetadata& ImageMetadata::set_matrix(std::string name, const Matrix& m) {
  if (name.empty()) throw Error("image metadata: a matrix needs a name");
  for (auto& [existing, value] : matrices_)
    if (existing == name) {
      value = m;
      return *this;
    }
  matrices_.emplace_back(std::move(name), m);
  return *this;
}

std::optional<double> ImageMetadata::get_number(std::string_view key) const {
  const Value* v = find(key);
  if (v == nullptr) return std::nullopt;
  if (const double* d = std::get_if<double>(v)) return *d;
  if (const std::int64_t* i = std::get_if<std::int64_t>(v)) return static_cast<double>(*i);
  return std::nullopt;
}

// ---------------------------------------------------------------------------------------------
// Writing

namespace {

void check_writable_image(const fs::path& path, const Image& image) {
  if (image.empty())
    throw IoError(fmt::format("cannot write '{}': the image is empty", path.string()));
}

// OpenImageIO's own message for a missing directory names the temporary file, so say it first.
void check_parent_directory(const fs::path& path) {
  const fs::path parent = path.parent_path();
  if (parent.empty()) return;
  std::error_code ec;
  if (!fs::exists(parent, ec)) {
    throw IoError(fmt::format("cannot write '{}': directory '{}' does not exist", path.string(),
                              parent.string()));
  }
  if (!fs::is_directory(parent, ec)) {
    throw IoError(
        fmt::format("cannot write '{}': '{}' is not a directory", path.string(), parent.string()));
  }
}

// Writes under a temporary name and renames, so readers never see a half-written file and a
// failed write never clobbers the previous result.
void write_pixels_atomically(const fs::path& path, const char* format, const OIIO::ImageSpec& spec,
                             OIIO::TypeDesc pixel_type, const void* pixels) {
  check_parent_directory(path);
  fs::path partial = path;
  partial += ".partial";

  auto out = OIIO::ImageOutput::create(format);
  if (!out) {
    throw IoError(fmt::format("cannot write '{}': OpenImageIO has no {} writer: {}", path.string(),
                              format, OIIO::geterror()));
  }
  bool ok = out->open(partial.string(), spec) && out->write_image(pixel_type, pixels);
  std::string error = ok ? std::string() : out->geterror();
  // close() flushes, so a full disk may only show up here.
  if (!out->close() && ok) {
    ok = false;
    error = out->geterror();
  }
  std::error_code ec;
  if (!ok) {
    fs::remove(partial, ec);
    throw IoError(fmt::format("cannot write '{}': {}", path.string(),
                              error.empty() ? "unknown OpenImageIO error" : error));
  }
  fs::rename(partial, path, ec);
  if (ec) {
    std::error_code ignored;
    fs::remove(partial, ignored);
    throw IoError(fmt::format("cannot write '{}': {}", path.string(), ec.message()));
  }
}

void add_metadata_attributes(OIIO::ImageSpec& spec, const ImageMetadata& metadata) {
  for (const auto& [key, value] : metadata.entries()) {
    const std::string name = std::string(kMetadataPrefix) + key;
    if (const std::string* s = std::get_if<std::string>(&value)) {
      spec.attribute(name, *s);
    } else if (const double* d = std::get_if<double>(&value)) {
      // DOUBLE, not FLOAT: timings and settings must survive the round trip exactly.
      spec.attribute(name, OIIO::TypeDesc::DOUBLE, d);
    } else {
      const std::int64_t i = std::get<std::int64_t>(value);
      if (i >= std::numeric_limits<int>::min() && i <= std::numeric_limits<int>::max()) {
        spec.attribute(name, static_cast<int>(i));
      } else {
        const double as_double = static_cast<double>(i);
        spec.attribute(name, OIIO::TypeDesc::DOUBLE, &as_double);
      }
    }
  }
}

}  // namespace

void write_exr(const fs::path& path, const Image& image, const ImageMetadata& metadata,
               const std::optional<ImageWindow>& window) {
  check_writable_image(path, image);
  if (window) {
    const PixelRect& d = window->data;
    if (d.width() != image.width() || d.height() != image.height() || d.x0 < 0 || d.y0 < 0 ||
        d.x1 > window->full_width || d.y1 > window->full_height)
      throw IoError(fmt::format(
          "cannot write '{}': a {}x{} image cannot be the data window [{}, {}) x [{}, {}) of a "
          "{}x{} image",
          path.string(), image.width(), image.height(), d.x0, d.x1, d.y0, d.y1, window->full_width,
          window->full_height));
  }

  std::vector<const ImagePlane*> planes{&image.beauty()};
  for (const ImagePlane& p : image.planes()) planes.push_back(&p);

  std::vector<std::string> channel_names;
  int alpha_channel = -1;
  for (const ImagePlane* p : planes) {
    if (p->name() == kAlphaPlane && p->channels() == 1) {
      alpha_channel = static_cast<int>(channel_names.size());
      channel_names.push_back("A");
      continue;
    }
    for (const std::string& c : p->channel_names()) {
      channel_names.push_back(p->name().empty() ? c : p->name() + "." + c);
    }
  }
  const int channels = static_cast<int>(channel_names.size());
  const std::size_t pixel_count = static_cast<std::size_t>(image.width()) * image.height();

  // Interleave all planes into one scanline buffer, the layout ImageOutput expects.
  std::vector<float> pixels(pixel_count * channels);
  int first_channel = 0;
  for (const ImagePlane* p : planes) {
    const int n = p->channels();
    std::span<const float> src = p->data();
    for (std::size_t i = 0; i < pixel_count; ++i) {
      std::copy_n(src.data() + i * n, n, pixels.data() + i * channels + first_channel);
    }
    first_channel += n;
  }

  OIIO::ImageSpec spec(image.width(), image.height(), channels, OIIO::TypeDesc::FLOAT);
  spec.channelnames = std::move(channel_names);
  // The constructor guesses channel 3 is alpha; here it is where the alpha plane went.
  spec.alpha_channel = alpha_channel;
  spec.z_channel = -1;
  if (window) {
    spec.x = window->data.x0;
    spec.y = window->data.y0;
    spec.full_x = 0;
    spec.full_y = 0;
    spec.full_width = window->full_width;
    spec.full_height = window->full_height;
  }
  spec.attribute("compression", "zip");
  spec.attribute("Software", "lmm");
  add_metadata_attributes(spec, metadata);
  for (const auto& [name, m] : metadata.matrices())
    spec.attribute(name, OIIO::TypeDesc::TypeMatrix44, m.data());

  write_pixels_atomically(path, "openexr", spec, OIIO::TypeDesc::FLOAT, pixels.data());
}

std::uint8_t linear_to_srgb8(float linear) {
  // Written as "!(x > 0)" so that NaN lands on black rather than on an arbitrary code.
  if (!(linear > 0.0f)) return 0;
  if (linear >= 1.0f) return 255;
  const double v = linear;
  const double encoded = v <= 0.0031308 ? 12.92 * v : 1.055 * std::pow(v, 1.0 / 2.4) - 0.055;
  return static_cast<std::uint8_t>(std::lround(encoded * 255.0));
}

float tonemapped(float linear, const PreviewOptions& options) {
  if (!(linear > 0.0f)) return 0.0f;
  const double x = double(linear) * std::exp2(options.exposure_ev);
  if (options.tonemap == Tonemap::Clamp) return float(std::min(x, 1.0));
  // Narkowicz 2015, "ACES Filmic Tone Mapping Curve".
  const double y = (x * (2.51 * x + 0.03)) / (x * (2.43 * x + 0.59) + 0.14);
  return float(std::clamp(y, 0.0, 1.0));
}

namespace {

void write_8bit(const fs::path& path, const Image& image, const PreviewOptions& options,
                bool jpeg) {
  check_writable_image(path, image);
  std::span<const float> src = image.beauty().data();
  std::vector<std::uint8_t> pixels(src.size());
  std::transform(src.begin(), src.end(), pixels.begin(),
                 [&](float v) { return linear_to_srgb8(tonemapped(v, options)); });

  OIIO::ImageSpec spec(image.width(), image.height(), 3, OIIO::TypeDesc::UINT8);
  spec.attribute("oiio:ColorSpace", "sRGB");  // Makes the PNG writer tag the file as sRGB.
  spec.attribute("Software", "lmm");
  if (jpeg) spec.attribute("CompressionQuality", 95);
  write_pixels_atomically(path, jpeg ? "jpeg" : "png", spec, OIIO::TypeDesc::UINT8, pixels.data());
}

}  // namespace

void write_preview(const fs::path& path, const Image& image, const PreviewOptions& options) {
  const ImageFormat format = image_format_for(path);
  if (format != ImageFormat::Png && format != ImageFormat::Jpeg)
    throw UsageError(fmt::format("a preview is a .png or .jpg, not '{}'", path.string()));
  write_8bit(path, image, options, format == ImageFormat::Jpeg);
}

void write_png_preview(const fs::path& path, const Image& image) {
  write_8bit(path, image, {}, false);
}

ImageFormat image_format_for(const fs::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return char(std::tolower(c)); });
  if (ext == ".exr") return ImageFormat::Exr;
  if (ext == ".png") return ImageFormat::Png;
  if (ext == ".jpg" || ext == ".jpeg") return ImageFormat::Jpeg;
  if (ext == ".hdr") return ImageFormat::Hdr;
  if (ext == ".tif" || ext == ".tiff") return ImageFormat::Tiff;
  throw UsageError(fmt::format(
      "cannot write '{}': unknown image format '{}' (expected .exr, .png, .jpg, .hdr or .tif)",
      path.string(), ext.empty() ? std::string("no extension") : ext));
}

void write_float_image(const fs::path& path, const Image& image, ImageFormat format) {
  check_writable_image(path, image);
  if (format != ImageFormat::Hdr && format != ImageFormat::Tiff)
    throw UsageError(
        fmt::format("'{}': only .hdr and .tif are written as float RGB", path.string()));
  OIIO::ImageSpec spec(image.width(), image.height(), 3, OIIO::TypeDesc::FLOAT);
  spec.attribute("Software", "lmm");
  std::span<const float> src = image.beauty().data();
  write_pixels_atomically(path, format == ImageFormat::Hdr ? "hdr" : "tiff", spec,
                          OIIO::TypeDesc::FLOAT, src.data());
}

std::string preview_path_for(const fs::path& exr_path) {
  fs::path preview = exr_path;
  preview.replace_extension(".png");
  return preview.string();
}

// ---------------------------------------------------------------------------------------------
// Reading

namespace {

std::unique_ptr<OIIO::ImageInput> open_exr(const fs::path& path, OIIO::ImageSpec& spec) {
  const std::string name = path.string();
  std::error_code ec;
  if (!fs::exists(path, ec)) throw IoError(fmt::format("cannot read '{}': no such file", name));
  if (fs::is_directory(path, ec)) {
    throw IoError(fmt::format("cannot read '{}': it is a directory", name));
  }
  auto in = OIIO::ImageInput::create("openexr");
  if (!in) {
    throw IoError(fmt::format("cannot read '{}': OpenImageIO has no OpenEXR reader: {}", name,
                              OIIO::geterror()));
  }
  // Check the magic number ourselves: a PNG renamed to .exr should say so, not fail obscurely.
  if (!in->valid_file(name)) {
    throw IoError(fmt::format("cannot read '{}': not an OpenEXR file", name));
  }
  if (!in->open(name, spec)) {
    throw IoError(fmt::format("cannot read '{}': {}", name, in->geterror()));
  }
  if (spec.deep) {
    throw IoError(fmt::format("cannot read '{}': deep EXR images are not supported", name));
  }
  return in;
}

ImageMetadata metadata_from_spec(const OIIO::ImageSpec& spec) {
  std::vector<ImageMetadata::Entry> found;
  for (const OIIO::ParamValue& p : spec.extra_attribs) {
    const std::string name = p.name().string();
    if (name.size() <= kMetadataPrefix.size() || !name.starts_with(kMetadataPrefix)) continue;
    std::string key = name.substr(kMetadataPrefix.size());
    const OIIO::TypeDesc type = p.type();
    if (type == OIIO::TypeDesc::DOUBLE) {
      found.emplace_back(std::move(key), *static_cast<const double*>(p.data()));
    } else if (type == OIIO::TypeDesc::FLOAT) {
      found.emplace_back(std::move(key), static_cast<double>(p.get_float()));
    } else if (type == OIIO::TypeDesc::INT) {
      found.emplace_back(std::move(key), static_cast<std::int64_t>(p.get_int()));
    } else {
      // Strings, and anything another tool put there under our prefix, as text.
      found.emplace_back(std::move(key), p.get_string());
    }
  }
  std::sort(found.begin(), found.end(),
            [](const auto& a, const auto& b) { return a.first < b.first; });
  ImageMetadata metadata;
  for (auto& [key, value] : found) {
    std::visit([&, &k = key](auto&& v) { metadata.set(std::move(k), std::move(v)); }, value);
  }
  return metadata;
}

// Orders a layer's channels R,G,B,A then X,Y,Z,W, whatever order the file listed them in.
int channel_rank(std::string_view c) {
  static constexpr std::array<std::string_view, 8> kOrder = {"R", "G", "B", "A",
                                                             "X", "Y", "Z", "W"};
  const auto it = std::find(kOrder.begin(), kOrder.end(), c);
  return it == kOrder.end() ? static_cast<int>(kOrder.size())
                            : static_cast<int>(it - kOrder.begin());
}

struct FileLayer {
  std::string name;
  std::vector<std::pair<std::string, int>> channels;  // Suffix and index in the file.
};

std::vector<FileLayer> group_channels(const std::vector<std::string>& channel_names) {
  std::vector<FileLayer> layers;
  for (int i = 0; i < static_cast<int>(channel_names.size()); ++i) {
    const std::string& full = channel_names[i];
    const std::size_t dot = full.rfind('.');
    std::string layer = dot == std::string::npos ? std::string() : full.substr(0, dot);
    std::string suffix = dot == std::string::npos ? full : full.substr(dot + 1);
    auto it = std::find_if(layers.begin(), layers.end(),
                           [&](const FileLayer& l) { return l.name == layer; });
    if (it == layers.end()) it = layers.insert(layers.end(), FileLayer{std::move(layer), {}});
    it->channels.emplace_back(std::move(suffix), i);
  }
  for (FileLayer& l : layers) {
    std::stable_sort(l.channels.begin(), l.channels.end(), [](const auto& a, const auto& b) {
      return channel_rank(a.first) < channel_rank(b.first);
    });
  }
  return layers;
}

}  // namespace

Image read_exr(const fs::path& path, ImageMetadata* metadata) {
  const std::string name = path.string();
  OIIO::ImageSpec spec;
  auto in = open_exr(path, spec);

  const std::vector<FileLayer> layers = group_channels(spec.channelnames);
  std::array<int, 3> rgb_index = {-1, -1, -1};
  int alpha_index = -1;
  for (const FileLayer& l : layers) {
    if (!l.name.empty()) continue;
    for (const auto& [suffix, index] : l.channels) {
      const int rank = channel_rank(suffix);
      if (rank < 3) rgb_index[rank] = index;
      if (rank == 3) alpha_index = index;
    }
  }
  if (std::find(rgb_index.begin(), rgb_index.end(), -1) != rgb_index.end()) {
    throw IoError(fmt::format("cannot read '{}': it has no R, G, B channels", name));
  }

  const int channels = spec.nchannels;
  std::vector<float> pixels(static_cast<std::size_t>(spec.width) * spec.height * channels);
  if (!in->read_image(0, 0, 0, channels, OIIO::TypeDesc::FLOAT, pixels.data())) {
    throw IoError(fmt::format("cannot read '{}': {}", name, in->geterror()));
  }
  in->close();

  Image image(spec.width, spec.height);
  const std::size_t pixel_count = static_cast<std::size_t>(spec.width) * spec.height;
  auto copy_channels = [&](ImagePlane& plane, const std::vector<int>& indices) {
    std::span<float> dst = plane.data();
    const std::size_t n = indices.size();
    for (std::size_t i = 0; i < pixel_count; ++i) {
      for (std::size_t c = 0; c < n; ++c) dst[i * n + c] = pixels[i * channels + indices[c]];
    }
  };
  copy_channels(image.beauty(), {rgb_index.begin(), rgb_index.end()});
  if (alpha_index >= 0)
    copy_channels(image.add_plane(std::string(kAlphaPlane), 1, {"A"}), {alpha_index});

  for (const FileLayer& l : layers) {
    if (l.name.empty()) continue;
    const int n = static_cast<int>(l.channels.size());
    if (n > 4) {
      throw IoError(fmt::format("cannot read '{}': layer '{}' has {} channels, at most 4 supported",
                                name, l.name, n));
    }
    std::vector<std::string> suffixes;
    std::vector<int> indices;
    for (const auto& [suffix, index] : l.channels) {
      suffixes.push_back(suffix);
      indices.push_back(index);
    }
    try {
      copy_channels(image.add_plane(l.name, n, std::move(suffixes)), indices);
    } catch (const Error& e) {  // Duplicate or malformed layer names in a foreign file.
      throw IoError(fmt::format("cannot read '{}': {}", name, e.what()));
    }
  }

  if (metadata != nullptr) *metadata = metadata_from_spec(spec);
  return image;
}

ImageWindow read_exr_window(const fs::path& path) {
  OIIO::ImageSpec spec;
  auto in = open_exr(path, spec);
  in->close();
  // The display window's origin is (0, 0) in lmm's files; another one shifts both.
  ImageWindow window;
  window.data = {spec.x - spec.full_x, spec.x - spec.full_x + spec.width, spec.y - spec.full_y,
                 spec.y - spec.full_y + spec.height};
  window.full_width = spec.full_width;
  window.full_height = spec.full_height;
  return window;
}

ImageMetadata read_exr_metadata(const fs::path& path) {
  OIIO::ImageSpec spec;
  auto in = open_exr(path, spec);
  in->close();
  return metadata_from_spec(spec);
}

}  // namespace lmm
