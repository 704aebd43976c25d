#include "core/image.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <utility>

#include "core/error.h"

namespace lmm {

namespace {

// Beyond this a size is a typo or an overflow, not a render; failing early beats a huge allocation.
constexpr int kMaxDimension = 1 << 16;

bool any_non_finite(std::span<const float> values) {
  return std::any_of(values.begin(), values.end(), [](float v) { return !std::isfinite(v); });
}

}  // namespace

ImagePlane::ImagePlane(std::string name, int width, int height,
                       std::vector<std::string> channel_names)
    : name_(std::move(name)),
      width_(width),
      height_(height),
      channel_names_(std::move(channel_names)),
      data_(static_cast<std::size_t>(width) * height * channel_names_.size(), 0.0f) {}

void ImagePlane::fill(float value) { std::fill(data_.begin(), data_.end(), value); }

bool ImagePlane::has_nan_or_inf() const { return any_non_finite(data_); }

Image::Image(int width, int height) {
  if (width <= 0 || height <= 0 || width > kMaxDimension || height > kMaxDimension) {
    throw Error(fmt::format("invalid image size {}x{}: each side must be in 1..{}", width, height,
                            kMaxDimension));
  }
  beauty_ = ImagePlane("", width, height, {"R", "G", "B"});
}

std::vector<std::string> default_channel_names(std::string_view plane_name, int channels) {
  switch (channels) {
    case 1:
      return {plane_name == "depth" ? "Z" : "Y"};
    case 2:
      return {"X", "Y"};
    case 3:
      return {"X", "Y", "Z"};
    case 4:
      return {"X", "Y", "Z", "W"};
    default:
      throw Error(fmt::format("image plane '{}': {} channels requested, expected 1..4", plane_name,
                              channels));
  }
}

ImagePlane& Image::add_plane(std::string name, int channels,
                             std::vector<std::string> channel_names) {
  if (empty()) throw Error(fmt::format("cannot add plane '{}' to an empty image", name));
  if (name.empty()) throw Error("image plane names must not be empty");
  if (has_plane(name)) throw Error(fmt::format("image already has a plane named '{}'", name));
  if (channels < 1 || channels > 4) {
    throw Error(
        fmt::format("image plane '{}': {} channels requested, expected 1..4", name, channels));
  }
  if (channel_names.empty()) channel_names = default_channel_names(name, channels);
  if (static_cast<int>(channel_names.size()) != channels) {
    throw Error(fmt::format("image plane '{}': {} channel names given for {} channels", name,
                            channel_names.size(), channels));
  }
  for (std::size_t i = 0; i < channel_names.size(); ++i) {
    const std::string& c = channel_names[i];
    // The file channel is "<plane>.<channel>", so a dot here would move the layer boundary.
    if (c.empty() || c.find('.') != std::string::npos) {
      throw Error(fmt::format("image plane '{}': invalid channel name '{}'", name, c));
    }
    if (std::find(channel_names.begin(), channel_names.begin() + i, c) !=
        channel_names.begin() + i) {
      throw Error(fmt::format("image plane '{}': duplicate channel name '{}'", name, c));
    }
  }
  return planes_.emplace_back(std::move(name), width(), height(), std::move(channel_names));
}

const ImagePlane* Image::find_plane(std::string_view name) const {
  for (const ImagePlane& p : planes_) {
    if (p.name() == name) return &p;
  }
  return nullptr;
}

ImagePlane* Image::find_plane(std::string_view name) {
  return const_cast<ImagePlane*>(std::as_const(*this).find_plane(name));
}

const ImagePlane& Image::plane(std::string_view name) const {
  if (const ImagePlane* p = find_plane(name)) return *p;
  throw Error(fmt::format("image has no plane named '{}'", name));
}

ImagePlane& Image::plane(std::string_view name) {
  return const_cast<ImagePlane&>(std::as_const(*this).plane(name));
}

bool Image::has_nan_or_inf() const {
  if (beauty_.has_nan_or_inf()) return true;
  return std::any_of(planes_.begin(), planes_.end(),
                     [](const ImagePlane& p) { return p.has_nan_or_inf(); });
}

}  // namespace lmm
