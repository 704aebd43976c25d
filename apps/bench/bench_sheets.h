#pragma once
// Contact sheets of the bench's representative configurations: RRTA | LMM | a heat map of
// |RRTA - LMM| (core/image_compare.h), written by `lmm bench` into <out>/sheets/ beside the full
// EXRs in <out>/images/, and shown by `lmm report` in its "Images" section.

#include <filesystem>
#include <string>
#include <vector>

#include "apps/bench/bench_runner.h"
#include "core/image.h"

namespace lmm {

// The heat map's full scale: a luminance difference of 0.1 (a tenth of a white diffuse surface
// under irradiance 1) takes the ramp's last colour. LMM's typical errors are a few hundredths,
// so they show as mid-ramp colours rather than saturating.
inline constexpr double kSheetHeatMapFullScale = 0.1;
// Cells wider than this are shown box-filtered down by an integer factor, which keeps a 1080p
// configuration's sheet (three cells) a page-sized PNG.
inline constexpr int kSheetMaxCellWidth = 640;

// Each output pixel the mean of a factor x factor block (the last row and column take what is
// left), so that thin shadow edges fade rather than alias away. factor <= 1 returns a copy.
Image box_downsample(const Image& in, int factor);

// The sheet's file name for a configuration, from its RRTA row: "<sweep>_<scene>_<W>x<H>.png".
std::string bench_sheet_name(const BenchRow& rrta);

// Writes DIRECTORY/images/<stem>_rrta.exr and _lmm.exr and DIRECTORY/sheets/<name>. Returns the
// sheet's path; `warning` as in write_contact_sheet. Throws IoError.
std::filesystem::path write_bench_sheet(const std::filesystem::path& directory,
                                        const BenchRow& rrta, const BenchRow& lmm,
                                        const Image& rrta_image, const Image& lmm_image,
                                        std::string* warning = nullptr);

// Writes DIRECTORY/images/<stem>_<name>.exr for each named render (the HTML report's viewer
// shows the rrta, lmm and sampled ones of a configuration). Throws IoError.
void write_bench_images(const std::filesystem::path& directory, const BenchRow& rrta,
                        const std::vector<std::pair<std::string, const Image*>>& images);

// The report's "Images" section: for every configuration of `rows` whose sheet is in
// sheets_dir, the sheet copied into OUT_DIR/sheets/ and embedded with its numbers. Empty when
// there is none. The copies' paths are appended to `copied`.
std::string sheets_section(const std::vector<BenchRow>& rows,
                           const std::filesystem::path& sheets_dir,
                           const std::filesystem::path& out_dir, std::vector<std::string>& copied);

}  // namespace lmm
