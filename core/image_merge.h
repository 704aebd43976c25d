#pragma once
// `lmm merge`: crops of one render (`lmm render --crop`, EXRs whose data windows lie in a common
// display window) put back together into the whole image, for render farms without MPI. The
// parts must tile the display window exactly (no pixel twice, none missing), come from the same
// scene and settings (lmm:scene_hash) and hold the same channels; else a clear Error names the
// parts at fault.

#include <filesystem>
#include <string>
#include <vector>

#include "core/image.h"
#include "core/image_io.h"

namespace lmm {

struct MergedImage {
  Image image;             // the display window, every plane of the parts
  ImageMetadata metadata;  // the first part's, less what described its crop
};

// Throws IoError for an unreadable part, Error for parts that do not tile one image.
MergedImage merge_crops(const std::vector<std::filesystem::path>& parts);

}  // namespace lmm
