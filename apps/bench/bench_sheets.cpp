#include "apps/bench/bench_sheets.h"

#include <fmt/format.h>

#include <algorithm>
#include <sstream>

#include "apps/bench/contact_sheet.h"
#include "core/error.h"
#include "core/image_compare.h"
#include "core/image_io.h"

namespace lmm {

namespace fs = std::filesystem;

namespace {

std::string stem_of(const BenchRow& rrta) {
  return fs::path(bench_sheet_name(rrta)).stem().string();
}

double speedup(const BenchRow& rrta, const BenchRow& lmm) {
  return lmm.total_s > 0 ? rrta.total_s / lmm.total_s : 0.0;
}

std::string what(const BenchRow& r) {
  return fmt::format("{}: {}, {} triangles, {} lights, {}x{}, {} shadows", r.sweep, r.scene,
                     r.triangles, r.lights, r.width, r.height, r.shadows);
}

}  // namespace

Image box_downsample(const Image& in, int factor) {
  if (factor <= 1) return in;
  const int w = (in.width() + factor - 1) / factor, h = (in.height() + factor - 1) / factor;
  Image out(w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      Rgb sum;
      int n = 0;
      for (int yy = y * factor; yy < std::min(in.height(), (y + 1) * factor); ++yy)
        for (int xx = x * factor; xx < std::min(in.width(), (x + 1) * factor); ++xx, ++n)
          sum += in.rgb(xx, yy);
      out.set_rgb(x, y, sum / double(n));
    }
  return out;
}

std::string bench_sheet_name(const BenchRow& rrta) {
  return fmt::format("{}_{}_{}x{}.png", rrta.sweep, rrta.scene, rrta.width, rrta.height);
}

void write_bench_images(const fs::path& directory, const BenchRow& rrta,
                        const std::vector<std::pair<std::string, const Image*>>& images) {
  fs::create_directories(directory / "images");
  for (const auto& [name, image] : images)
    write_exr(directory / "images" / (stem_of(rrta) + "_" + name + ".exr"), *image);
}

fs::path write_bench_sheet(const fs::path& directory, const BenchRow& rrta, const BenchRow& lmm,
                           const Image& rrta_image, const Image& lmm_image, std::string* warning) {
  write_bench_images(directory, rrta, {{"rrta", &rrta_image}, {"lmm", &lmm_image}});

  const int factor = (rrta_image.width() + kSheetMaxCellWidth - 1) / kSheetMaxCellWidth;
  const Image a = box_downsample(rrta_image, factor), b = box_downsample(lmm_image, factor);
  const Image heat = difference_heat_map(a, b, kSheetHeatMapFullScale);
  const LabelledImage cells[] = {
      {&a, fmt::format("RRTA (the reference)\n{:.3f} s", rrta.total_s)},
      {&b, fmt::format("LMM, h {:.3g}, kl {:.3g}\n{:.3f} s ({:.2f}x), RMSE {:.4f}", lmm.step,
                       lmm.kl, lmm.total_s, speedup(rrta, lmm), lmm.rmse)},
      {&heat, fmt::format("|RRTA - LMM| (luminance)\nblack 0, pale yellow >= {:.3g}",
                          kSheetHeatMapFullScale)},
  };
  const std::string title =
      what(rrta) + (factor > 1 ? fmt::format(" (shown at 1/{})", factor) : std::string());
  const fs::path sheet = directory / "sheets" / bench_sheet_name(rrta);
  write_contact_sheet(sheet, cells, 3, title, warning);
  return sheet;
}

std::string sheets_section(const std::vector<BenchRow>& rows, const fs::path& sheets_dir,
                           const fs::path& out_dir, std::vector<std::string>& copied) {
  std::ostringstream md;
  for (size_t i = 0; i + 1 < rows.size(); ++i) {
    const BenchRow& r = rows[i];
    const BenchRow& l = rows[i + 1];
    if (r.method != "rrta" || l.method != "lmm" || l.sweep != r.sweep || l.scene != r.scene ||
        l.width != r.width || l.height != r.height)
      continue;
    const fs::path source = sheets_dir / bench_sheet_name(r);
    std::error_code ec;
    if (sheets_dir.empty() || !fs::is_regular_file(source, ec)) continue;
    fs::create_directories(out_dir / "sheets");
    const fs::path copy = out_dir / "sheets" / source.filename();
    if (!(fs::exists(copy) && fs::equivalent(copy, source)))
      fs::copy_file(source, copy, fs::copy_options::overwrite_existing);
    copied.push_back(copy.string());
    md << "### " << what(r) << "\n\n";
    md << fmt::format("![{}](sheets/{})\n\n", stem_of(r), source.filename().string());
    md << fmt::format("RRTA {:.3f} s, LMM (h {:.3g}, kl {:.3g}) {:.3f} s: speed-up {:.2f}, LMM "
                      "RMSE {:.4f}, max error {:.3f}.\n\n",
                      r.total_s, l.step, l.kl, l.total_s, speedup(r, l), l.rmse, l.max_err);
  }
  if (md.str().empty()) return {};
  return fmt::format("## Images\n\nRRTA, LMM and a heat map of the Rec. 709 luminance of "
                     "`|RRTA - LMM|` per pixel (black 0, then purple, red, orange, to pale yellow "
                     "at {:.3g} and above), for the largest light count of each shadow mode, "
                     "the far view, the close-up and the real model. Renders wider than {} "
                     "pixels are box-filtered down for the sheet; the full-resolution EXRs are in "
                     "the bench's `images/` folder.\n\n",
                     kSheetHeatMapFullScale, kSheetMaxCellWidth) +
         md.str();
}

}  // namespace lmm
