#pragma once
// A float image: an RGB beauty plane plus optional named AOV planes (depth, normals, counters).
// Pixels are stored interleaved per plane, row-major, and row 0 is the TOP row so that buffers
// map directly onto file scanline order.

#include <cassert>
#include <cstddef>
#include <deque>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "core/colour.h"

namespace lmm {

// The pixels [x0, x1) x [y0, y1) of a larger image: a crop window.
struct PixelRect {
  int x0 = 0, x1 = 0, y0 = 0, y1 = 0;

  int width() const { return x1 - x0; }
  int height() const { return y1 - y0; }
  bool empty() const { return x1 <= x0 || y1 <= y0; }
  bool contains(int x, int y) const { return x >= x0 && x < x1 && y >= y0 && y < y1; }
  bool operator==(const PixelRect&) const = default;
};

// One named block of channels covering every pixel of an Image.
class ImagePlane {
 public:
  ImagePlane(std::string name, int width, int height, std::vector<std::string> channel_names);

  const std::string& name() const { return name_; }
  int width() const { return width_; }
  int height() const { return height_; }
  int channels() const { return static_cast<int>(channel_names_.size()); }
  // Per-channel suffixes used in files, e.g. {"X","Y","Z"} for "normal" -> normal.X, normal.Y, ...
  const std::vector<std::string>& channel_names() const { return channel_names_; }

  // Preconditions (asserted): 0 <= x < width, 0 <= y < height, 0 <= c < channels.
  float at(int x, int y, int c = 0) const { return data_[index(x, y, c)]; }
  float& at(int x, int y, int c = 0) { return data_[index(x, y, c)]; }
  void set(int x, int y, float value) { at(x, y, 0) = value; }
  std::span<float> pixel(int x, int y) { return {&data_[index(x, y, 0)], channel_names_.size()}; }
  std::span<const float> pixel(int x, int y) const {
    return {&data_[index(x, y, 0)], channel_names_.size()};
  }

  // All samples, interleaved: ((y * width + x) * channels + c).
  std::span<float> data() { return data_; }
  std::span<const float> data() const { return data_; }

  void fill(float value);
  bool has_nan_or_inf() const;

 private:
  std::size_t index(int x, int y, int c) const {
    assert(x >= 0 && x < width_ && y >= 0 && y < height_ && c >= 0 && c < channels());
    return (static_cast<std::size_t>(y) * width_ + x) * channel_names_.size() + c;
  }

  std::string name_;
  int width_;
  int height_;
  std::vector<std::string> channel_names_;
  std::vector<float> data_;
};

class Image {
 public:
  Image() = default;  // 0x0, no planes; only useful as a placeholder to assign to.
  // Throws lmm::Error unless width and height are positive. Pixels start black.
  Image(int width, int height);

  int width() const { return beauty_.width(); }
  int height() const { return beauty_.height(); }
  bool empty() const { return width() == 0 || height() == 0; }

  void set_rgb(int x, int y, const Rgb& c) {
    auto p = beauty_.pixel(x, y);
    p[0] = static_cast<float>(c.r);
    p[1] = static_cast<float>(c.g);
    p[2] = static_cast<float>(c.b);
  }
  Rgb rgb(int x, int y) const {
    auto p = beauty_.pixel(x, y);
    return {p[0], p[1], p[2]};
  }

  // The beauty plane: channels R, G, B; its name is empty because files store it unprefixed.
  ImagePlane& beauty() { return beauty_; }
  const ImagePlane& beauty() const { return beauty_; }

  // Adds a zero-filled AOV plane. channel_names defaults to default_channel_names(name, channels).
  // Throws lmm::Error on an empty or duplicate name, a channel count outside 1..4, or channel
  // names that are empty, contain '.', or do not match the count. The returned reference stays
  // valid until the Image is destroyed or assigned.
  ImagePlane& add_plane(std::string name, int channels,
                        std::vector<std::string> channel_names = {});

  bool has_plane(std::string_view name) const { return find_plane(name) != nullptr; }
  // nullptr when absent.
  const ImagePlane* find_plane(std::string_view name) const;
  ImagePlane* find_plane(std::string_view name);
  // Throws lmm::Error when absent.
  const ImagePlane& plane(std::string_view name) const;
  ImagePlane& plane(std::string_view name);
  // AOV planes (not the beauty) in the order they were added.
  const std::deque<ImagePlane>& planes() const { return planes_; }

  bool has_nan_or_inf() const;

 private:
  ImagePlane beauty_{"", 0, 0, {"R", "G", "B"}};
  // A deque so that references returned by add_plane survive later additions.
  std::deque<ImagePlane> planes_;
};

// OpenEXR's channel conventions: a depth plane is "Z"; other 1-channel planes are "Y";
// 2..4 channels are vectors "X","Y"(,"Z"(,"W")).
std::vector<std::string> default_channel_names(std::string_view plane_name, int channels);

}  // namespace lmm
