#include "apps/bench/contact_sheet.h"

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>

#include <algorithm>
#include <sstream>
#include <vector>

#include "core/error.h"
#include "core/image_io.h"

namespace lmm {

namespace {

constexpr int kMargin = 8;
constexpr int kFontSize = 16;
constexpr int kLineHeight = 20;
constexpr const char* kFontCandidates[] = {
    "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf",
    "/usr/share/fonts/truetype/dejavu/DejaVuSansMono.ttf",
};

std::string find_font() {
  for (const char* f : kFontCandidates)
    if (std::filesystem::exists(f)) return f;
  return {};
}

int line_count(const std::string& text) {
  return text.empty() ? 0 : int(std::count(text.begin(), text.end(), '\n')) + 1;
}

}  // namespace

void write_contact_sheet(const std::filesystem::path& path, std::span<const LabelledImage> images,
                         int columns, const std::string& title, std::string* warning) {
  if (images.empty()) throw Error("a contact sheet needs at least one image");
  columns = std::max(1, std::min(columns, int(images.size())));
  const int rows = (int(images.size()) + columns - 1) / columns;
  int cell_w = 0, cell_h = 0, label_lines = 0;
  for (const LabelledImage& li : images) {
    cell_w = std::max(cell_w, li.image->width());
    cell_h = std::max(cell_h, li.image->height());
    label_lines = std::max(label_lines, line_count(li.label));
  }
  const int label_h = label_lines * kLineHeight + kMargin;
  const int title_h = title.empty() ? 0 : kLineHeight + 2 * kMargin;
  const int width = columns * cell_w + (columns + 1) * kMargin;
  const int height = title_h + rows * (cell_h + label_h + kMargin) + kMargin;

  OIIO::ImageBuf sheet(OIIO::ImageSpec(width, height, 3, OIIO::TypeDesc::UINT8));
  const float background[3] = {1.0f, 1.0f, 1.0f};
  OIIO::ImageBufAlgo::fill(sheet, background);
  for (size_t i = 0; i < images.size(); ++i) {
    const Image& img = *images[i].image;
    const int x0 = kMargin + int(i % columns) * (cell_w + kMargin);
    const int y0 = title_h + kMargin + int(i / columns) * (cell_h + label_h + kMargin);
    for (int y = 0; y < img.height(); ++y)
      for (int x = 0; x < img.width(); ++x) {
        const Rgb c = img.rgb(x, y);
        const float px[3] = {linear_to_srgb8(float(c.r)) / 255.0f,
                             linear_to_srgb8(float(c.g)) / 255.0f,
                             linear_to_srgb8(float(c.b)) / 255.0f};
        sheet.setpixel(x0 + x, y0 + y, px, 3);
      }
  }

  const std::string font = find_font();
  bool text_ok = !font.empty();
  const float ink[3] = {0.0f, 0.0f, 0.0f};
  auto draw = [&](int x, int y, const std::string& text) {
    if (text_ok && !OIIO::ImageBufAlgo::render_text(sheet, x, y, text, kFontSize, font, ink))
      text_ok = false;
  };
  if (!title.empty()) draw(kMargin, kMargin + kFontSize, title);
  for (size_t i = 0; i < images.size(); ++i) {
    const int x0 = kMargin + int(i % columns) * (cell_w + kMargin);
    const int y0 = title_h + kMargin + int(i / columns) * (cell_h + label_h + kMargin) + cell_h;
    std::istringstream lines(images[i].label);
    std::string line;
    for (int k = 0; std::getline(lines, line); ++k) draw(x0, y0 + kFontSize + 2 + k * kLineHeight, line);
  }
  if (!text_ok && warning) *warning = "no usable TrueType font found: the sheet has no labels";

  std::error_code ec;
  if (path.has_parent_path()) std::filesystem::create_directories(path.parent_path(), ec);
  if (!sheet.write(path.string()))
    throw IoError("cannot write contact sheet " + path.string() + ": " + sheet.geterror());
}

}  // namespace lmm
