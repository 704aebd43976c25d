// `lmm compare A.exr B.exr [--json]`: error metrics of a render against a reference.

#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <cmath>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "apps/commands.h"
#include "core/error.h"
#include "core/image_compare.h"
#include "core/image_io.h"
#include "core/json.h"

namespace lmm {

namespace {

struct CompareOptions {
  std::string a;
  std::string b;
  bool json = false;
  std::string mask;  // empty: every pixel; "depth": B's depth AOV; else a mask image
  std::optional<double> fail_above;
};

// The mask's pixels: where the reference's depth AOV records a hit, or where a mask image is
// above 0 (its beauty, any channel).
std::vector<uint8_t> read_mask(const CompareOptions& options, const Image& reference) {
  if (options.mask.empty()) return {};
  if (options.mask == "depth") {
    const ImagePlane* depth = reference.find_plane("depth");
    if (!depth)
      throw Error(options.b + " has no depth AOV for --mask depth (render it with --aov depth)");
    return mask_of_plane(*depth);
  }
  const Image mask = read_exr(options.mask);
  if (mask.width() != reference.width() || mask.height() != reference.height())
    throw Error(fmt::format("mask {} is {}x{}, the images are {}x{}", options.mask, mask.width(),
                            mask.height(), reference.width(), reference.height()));
  return mask_of_plane(mask.beauty());
}

constexpr const char* kChannelNames[] = {"R", "G", "B"};

const char* channel_name(int c) { return c >= 0 && c < 3 ? kChannelNames[c] : "?"; }

std::string number(double v) { return fmt::format("{:.6g}", v); }

void print_text(const CompareOptions& options, const ImageComparison& r) {
  fmt::print("A (test)       {}\n", options.a);
  fmt::print("B (reference)  {}\n", options.b);
  fmt::print("size           {}x{}\n", r.width, r.height);
  fmt::print("RMSE           {}\n", number(r.rmse));
  if (!options.mask.empty())
    fmt::print("mask           {} ({} of {} pixels)\n", options.mask, r.compared_pixels,
               (long long)r.width * r.height);
  fmt::print("relative MSE   {}\n", number(r.rel_mse));
  fmt::print("relative RMSE  {}\n", number(r.rel_rmse));
  fmt::print("PSNR           {}{}\n", format_psnr(r.psnr), std::isfinite(r.psnr) ? " dB" : "");
  fmt::print("mean abs diff  {}\n", number(r.mean_abs_diff));
  if (r.max_abs_diff > 0) {
    fmt::print("max abs diff   {} at pixel ({}, {}) channel {}\n", number(r.max_abs_diff),
               r.max_diff_x, r.max_diff_y, channel_name(r.max_diff_channel));
  } else {
    fmt::print("max abs diff   0\n");
  }
  if (r.identical()) fmt::print("the images are identical\n");
  if (r.non_finite_samples > 0) {
    fmt::print("warning: {} samples are NaN or infinite; the metrics above are not reliable\n",
               r.non_finite_samples);
  }
}

void print_json(const CompareOptions& options, const ImageComparison& r) {
  JsonValue pixel = JsonValue::make_array();
  pixel.append(make_json(r.max_diff_x));
  pixel.append(make_json(r.max_diff_y));
  // JSON has no infinity: identical images give a null psnr and "identical": true.
  const JsonValue out =
      make_json_object({{"a", make_json(options.a)},
                        {"b", make_json(options.b)},
                        {"width", make_json(r.width)},
                        {"height", make_json(r.height)},
                        {"rmse", make_json(r.rmse)},
                        {"mse", make_json(r.mse)},
                        {"rel_mse", make_json(r.rel_mse)},
                        {"rel_rmse", make_json(r.rel_rmse)},
                        {"compared_pixels", make_json(r.compared_pixels)},
                        {"psnr", make_json(r.psnr)},
                        {"identical", make_json(r.identical())},
                        {"mean_abs_diff", make_json(r.mean_abs_diff)},
                        {"max_abs_diff", make_json(r.max_abs_diff)},
                        {"max_diff_pixel", std::move(pixel)},
                        {"max_diff_channel", make_json(channel_name(r.max_diff_channel))},
                        {"non_finite_samples", make_json(r.non_finite_samples)}});
  fmt::print("{}\n", out.dump(2));
}

}  // namespace

CLI::App* add_compare_command(CLI::App& root) {
  auto options = std::make_shared<CompareOptions>();
  CLI::App* cmd = root.add_subcommand(
      "compare", "Compare the beauty (RGB) of two EXR images: RMSE, relative MSE, PSNR, max diff");
  cmd->footer(
      "Metrics are over all pixels and the R, G, B channels (AOVs are ignored):\n"
      "  RMSE          sqrt(mean((A - B)^2))\n"
      "  relative MSE  mean((A - B)^2 / (B^2 + 0.01)), B being the reference\n"
      "  relative RMSE sqrt(relative MSE)\n"
      "  PSNR          10 log10(1 / MSE) dB with peak 1.0 (not the images' maximum, which would\n"
      "                flatter an HDR image); 'inf' (JSON: null) when identical\n"
      "  max abs diff  the largest |A - B| and the pixel (x, y from the top-left) and channel\n"
      "With --mask only the pixels the mask keeps count.\n"
      "Exit status: 0; 1 when a file cannot be read, the sizes differ or a sample is NaN or\n"
      "infinite; 2 for a usage error; 3 when --fail-above is given and the RMSE is above it.");
  // No CLI::ExistingFile check: read_exr's IoError says more ("not an OpenEXR file") and exits 1
  // like every other failure of this command.
  cmd->add_option("A", options->a, "the image under test")->required()->type_name("EXR");
  cmd->add_option("B", options->b, "the reference image")->required()->type_name("EXR");
  cmd->add_flag("--json", options->json, "print the metrics as a JSON object instead of text");
  cmd->add_option("--mask", options->mask,
                  "compare only some pixels: 'depth' (where B's depth AOV records a hit, e.g. "
                  "not the background) or an EXR whose pixels above 0 count")
      ->type_name("depth|EXR");
  cmd->add_option("--fail-above", options->fail_above,
                  "exit with status 3 when the RMSE is above this (for scripts and CI)")
      ->type_name("RMSE")
      ->check(CLI::NonNegativeNumber);
  cmd->callback([options] {
    // ImageSizeMismatch and IoError are lmm::Errors: main() prints them and exits 1.
    const Image a = read_exr(options->a);
    const Image b = read_exr(options->b);
    const std::vector<uint8_t> mask = read_mask(*options, b);
    const ImageComparison result = compare_images(a, b, mask);
    if (options->json) {
      print_json(*options, result);
    } else {
      print_text(*options, result);
    }
    // Metrics of an image holding NaN or infinity are no measure of it: a script must not
    // take them for a pass.
    if (result.non_finite_samples > 0)
      throw Error(std::to_string(result.non_finite_samples) +
                  " samples are NaN or infinite: the images cannot be compared");
    if (options->fail_above && !(result.rmse <= *options->fail_above))
      throw NegativeVerdict(fmt::format("RMSE {} is above --fail-above {}", number(result.rmse),
                                        number(*options->fail_above)));
  });
  return cmd;
}

}  // namespace lmm
