#pragma once
// Side-by-side PNG sheets of labelled renders (the paper's figures, benchmark comparisons).

#include <filesystem>
#include <span>
#include <string>

#include "core/image.h"

namespace lmm {

struct LabelledImage {
  const Image* image = nullptr;
  std::string label;  // drawn under the image; several lines separated by '\n'
};

// Lays the images out in rows of `columns` (each cell as large as the largest image), with the
// title on top and each label under its image, as an 8-bit sRGB PNG. Labels need a TrueType
// font (DejaVu Sans from Debian's fonts-dejavu-core); without one the sheet has no text and
// `warning` (if given) says so. Throws IoError when the file cannot be written.
void write_contact_sheet(const std::filesystem::path& path, std::span<const LabelledImage> images,
                         int columns, const std::string& title, std::string* warning = nullptr);

}  // namespace lmm
