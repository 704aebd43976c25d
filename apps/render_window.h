#pragma once
// What part of the image a render computes (--crop, --pixel) and what makes two renders parts
// of one image (the scene hash a later merge checks).

#include <cstdint>
#include <string>
#include <vector>

#include "core/image.h"

namespace lmm {

// pbrt's crop window: fractions of the image's width and height, 0 <= x0 < x1 <= 1 and
// 0 <= y0 < y1 <= 1, y down from the top row.
struct CropWindow {
  double x0 = 0.0, x1 = 1.0, y0 = 0.0, y1 = 1.0;
};

// "x0,x1,y0,y1" as --crop takes it. Throws UsageError naming the flag and the value.
CropWindow parse_crop_window(const std::string& text);

// The pixels of a crop window of a width x height image, rounded as pbrt rounds them:
// [ceil(x0 * W), ceil(x1 * W)) x [ceil(y0 * H), ceil(y1 * H)). Throws UsageError when they are
// none (a window narrower than a pixel between two pixel edges).
PixelRect crop_pixels(const CropWindow& crop, int width, int height);

// "x,y" as --pixel takes it: integer pixel coordinates, (0, 0) the top-left pixel. Throws
// UsageError for anything else, or a pixel outside the width x height image.
PixelRect parse_pixel(const std::string& text, int width, int height);

// The scene hash of an output (lmm:scene_hash): the scene file's bytes, the overrides applied
// to it (the -D assignments and the flags as the assignments they stand for) and the other
// flags that change the pixels (`image_flags`), as 16 hexadecimal digits. Crops of one render
// share it; threads, outputs and --crop do not enter it. Throws IoError if the file cannot be
// read.
std::string scene_hash(const std::string& scene_path, const std::vector<std::string>& overrides,
                       const std::vector<std::string>& image_flags);

}  // namespace lmm
