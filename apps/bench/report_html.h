#pragma once
// `lmm report`'s HTML page (index.html beside README.md): one static folder that works from
// file:// with no server. The Markdown page's text, tables and SVG plots, and an image viewer
// that flips between each configuration's renders (RRTA, LMM, and whichever others the bench
// kept) and their error map, with an exposure control and a pixel readout of the HDR values.
//
// The renders travel as data: URIs in viewer/images.js (a script, which file:// pages may load,
// where fetch() and canvas reads of file:// images are refused): each an 8-bit RGB PNG twice
// the image's width, mantissas left and shared exponents right (RGBE, Ward's Radiance format;
// no alpha channel, which browsers would premultiply). The page decodes them back to floats.

#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "core/image.h"

namespace lmm {

// The subset of Markdown the report writes: headings, paragraphs, nested "-" lists, pipe
// tables, images, links, `code` and **bold**; everything else is escaped text.
std::string markdown_to_html(const std::string& markdown);

// Ward's RGBE: three mantissas and a shared exponent (exponent byte 0 for black). Negative and
// non-finite components read as 0. Relative precision about 1/256 of the largest component.
std::array<uint8_t, 4> to_rgbe(float r, float g, float b);
std::array<float, 3> from_rgbe(const std::array<uint8_t, 4>& rgbe);

// One render of a configuration in the viewer.
struct ViewerLayer {
  std::string name;  // "RRTA", "LMM", ...
  Image image;
};
struct ViewerConfig {
  std::string name, title;
  std::vector<ViewerLayer> layers;  // the first is the reference of the error maps
};

// The viewer's configurations from a bench's images/ folder: every <stem>_rrta.exr with its
// <stem>_lmm.exr (and <stem>_sampled.exr where present), titled from `titles` by stem when
// known; renders wider than max_width are box-filtered down.
std::vector<ViewerConfig> viewer_configs(const std::filesystem::path& images_dir,
                                         int max_width = 640);

// Writes out_dir/index.html (from the page's Markdown), out_dir/viewer/viewer.js and
// out_dir/viewer/images.js. Returns index.html's path. Throws IoError.
std::string write_html_report(const std::string& markdown, const std::vector<ViewerConfig>& configs,
                              const std::filesystem::path& out_dir);

// The viewer's script and style (report_viewer_assets.cpp).
extern const char* const kViewerScript;
extern const char* const kViewerStyle;

}  // namespace lmm
