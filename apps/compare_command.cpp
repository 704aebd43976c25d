// `lmm compare A.exr B.exr [--json]`: error metrics of a render against a reference.

#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <cmath>
#include <memory>
#include <string>

#include "apps/commands.h"
#include "core/error.h"
#include "core/image_compare.h"
#include "core/json.h"

namespace lmm {

namespace {

struct CompareOptions {
  std::string a;
  std::string b;
  bool json = false;
};

constexpr const char* kChannelNames[] = {"R", "G", "B"};

const char* channel_name(int c) { return c >= 0 && c < 3 ? kChannelNames[c] : "?"; }

std::string number(double v) { return fmt::format("{:.6g}", v); }

void print_text(const CompareOptions& options, const ImageComparison& r) {
  fmt::print("A (test)       {}\n", options.a);
  fmt::print("B (reference)  {}\n", options.b);
  fmt::print("size           {}x{}\n", r.width, r.height);
  fmt::print("RMSE           {}\n", number(r.rmse));
  fmt::print("relative MSE   {}\n", number(r.rel_mse));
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
      "  PSNR          10 log10(1 / MSE) dB with peak 1.0; 'inf' (JSON: null) when identical\n"
      "  max abs diff  the largest |A - B| and the pixel (x, y from the top-left) and channel\n"
      "Exits with status 1 when a file cannot be read, the image sizes differ or a sample is\n"
      "NaN or infinite.");
  // No CLI::ExistingFile check: read_exr's IoError says more ("not an OpenEXR file") and exits 1
  // like every other failure of this command.
  cmd->add_option("A", options->a, "the image under test")->required()->type_name("EXR");
  cmd->add_option("B", options->b, "the reference image")->required()->type_name("EXR");
  cmd->add_flag("--json", options->json, "print the metrics as a JSON object instead of text");
  cmd->callback([options] {
    // ImageSizeMismatch and IoError are lmm::Errors: main() prints them and exits 1.
    const ImageComparison result = compare_files(options->a, options->b);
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
  });
  return cmd;
}

}  // namespace lmm
