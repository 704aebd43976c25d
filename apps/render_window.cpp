#include "apps/render_window.h"

#include <fmt/format.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "core/error.h"
#include "lightmesh/hash.h"

namespace lmm {

namespace {

// Splits "a,b,c" at commas; exactly `count` parts or an empty vector.
std::vector<std::string> split_commas(const std::string& text, size_t count) {
  std::vector<std::string> parts;
  std::string part;
  std::istringstream in(text);
  while (std::getline(in, part, ',')) parts.push_back(part);
  if (!text.empty() && text.back() == ',') parts.push_back("");
  if (parts.size() != count) return {};
  return parts;
}

bool parse_double(const std::string& text, double& value) {
  try {
    size_t used = 0;
    value = std::stod(text, &used);
    return used == text.size() && std::isfinite(value);
  } catch (const std::exception&) {
    return false;
  }
}

bool parse_int(const std::string& text, int& value) {
  if (text.empty() || text.size() > 9 || text.find_first_not_of("0123456789") != std::string::npos)
    return false;
  value = std::stoi(text);
  return true;
}

}  // namespace

CropWindow parse_crop_window(const std::string& text) {
  const std::vector<std::string> parts = split_commas(text, 4);
  CropWindow c;
  if (parts.empty() || !parse_double(parts[0], c.x0) || !parse_double(parts[1], c.x1) ||
      !parse_double(parts[2], c.y0) || !parse_double(parts[3], c.y1))
    throw UsageError(
        "--crop expects x0,x1,y0,y1 (fractions of the image, e.g. 0,0.5,0,0.5); got '" + text +
        "'");
  for (double v : {c.x0, c.x1, c.y0, c.y1})
    if (v < 0.0 || v > 1.0)
      throw UsageError(fmt::format("--crop {}: every bound must be in [0, 1], found {}", text, v));
  if (!(c.x0 < c.x1) || !(c.y0 < c.y1))
    throw UsageError("--crop " + text + ": needs x0 < x1 and y0 < y1");
  return c;
}

PixelRect crop_pixels(const CropWindow& crop, int width, int height) {
  const auto edge = [](double fraction, int size) { return int(std::ceil(fraction * size)); };
  const PixelRect r{edge(crop.x0, width), edge(crop.x1, width), edge(crop.y0, height),
                    edge(crop.y1, height)};
  if (r.empty())
    throw UsageError(fmt::format(
        "--crop {},{},{},{} holds no pixel of the {}x{} image (pixels [{}, {}) x [{}, {}))",
        crop.x0, crop.x1, crop.y0, crop.y1, width, height, r.x0, r.x1, r.y0, r.y1));
  return r;
}

PixelRect parse_pixel(const std::string& text, int width, int height) {
  const std::vector<std::string> parts = split_commas(text, 2);
  int x = 0, y = 0;
  if (parts.empty() || !parse_int(parts[0], x) || !parse_int(parts[1], y))
    throw UsageError("--pixel expects x,y (integer pixel coordinates, 0,0 the top-left); got '" +
                     text + "'");
  if (x >= width || y >= height)
    throw UsageError(fmt::format("--pixel {}: outside the {}x{} image (x < {}, y < {})", text,
                                 width, height, width, height));
  return {x, x + 1, y, y + 1};
}

std::string scene_hash(const std::string& scene_path, const std::vector<std::string>& overrides,
                       const std::vector<std::string>& image_flags) {
  std::ifstream in(scene_path, std::ios::binary);
  if (!in) throw IoError("cannot read scene file '" + scene_path + "' to hash it");
  std::ostringstream bytes;
  bytes << in.rdbuf();
  if (in.bad()) throw IoError("cannot read scene file '" + scene_path + "' to hash it");
  Hasher64 hasher;
  hasher.string(bytes.str());
  hasher.value(uint64_t(overrides.size()));
  for (const std::string& o : overrides) hasher.string(o);
  hasher.value(uint64_t(image_flags.size()));
  for (const std::string& f : image_flags) hasher.string(f);
  return fmt::format("{:016x}", hasher.digest());
}

}  // namespace lmm
