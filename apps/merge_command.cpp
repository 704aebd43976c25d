// lmm merge: the crops of one render (`lmm render --crop`, e.g. one per task of a Slurm job
// array) back into the whole image (core/image_merge.h).

#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "apps/commands.h"
#include "core/error.h"
#include "core/image_io.h"
#include "core/image_merge.h"

namespace lmm {

namespace {

struct MergeArgs {
  std::vector<std::string> parts;
  std::string output;
  bool no_preview = false;
  bool quiet = false;
};

void run_merge(const MergeArgs& args) {
  if (image_format_for(args.output) != ImageFormat::Exr)
    throw UsageError("lmm merge writes an EXR: -o '" + args.output + "' is not .exr");
  std::vector<std::filesystem::path> parts(args.parts.begin(), args.parts.end());
  const MergedImage merged = merge_crops(parts);
  write_exr(args.output, merged.image, merged.metadata);
  std::string preview;
  if (!args.no_preview) {
    preview = preview_path_for(args.output);
    write_png_preview(preview, merged.image);
  }
  if (!args.quiet)
    std::printf("%zu parts -> %s (%dx%d)%s%s\n", parts.size(), args.output.c_str(),
                merged.image.width(), merged.image.height(), preview.empty() ? "" : ", ",
                preview.c_str());
}

}  // namespace

CLI::App* add_merge_command(CLI::App& root) {
  auto args = std::make_shared<MergeArgs>();
  CLI::App* cmd = root.add_subcommand(
      "merge",
      "Put the crops of one render (lmm render --crop) back into the whole image; the parts must "
      "tile it exactly and share their scene hash");
  cmd->add_option("parts", args->parts, "The crop EXRs")->required()->check(CLI::ExistingFile);
  cmd->add_option("-o,--output", args->output, "The whole image (.exr)")->required();
  cmd->add_flag("--no-preview", args->no_preview, "Write no PNG preview beside the output");
  cmd->add_flag("-q,--quiet", args->quiet, "Print nothing but errors");
  cmd->callback([args] { run_merge(*args); });
  return cmd;
}

}  // namespace lmm
