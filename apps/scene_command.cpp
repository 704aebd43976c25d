// lmm scene: the scene JSON that `lmm render MODEL` synthesises for a model, written out so that
// it can be edited (materials, lights, camera) and rendered as a scene file.

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>

#include "apps/commands.h"
#include "core/error.h"
#include "core/model_stage.h"

namespace lmm {

namespace {

struct SceneArgs {
  std::string model;
  std::string output;
  bool floor = true;
  bool quiet = false;
};

void run_scene(const SceneArgs& args) {
  const auto warn = [&](const SourceLocation& where, const std::string& message) {
    if (!args.quiet)
      std::fprintf(stderr, "%s: warning: %s\n", where.to_string().c_str(), message.c_str());
  };
  // The model by its absolute path: the JSON may be saved anywhere.
  const std::string absolute = std::filesystem::absolute(args.model).lexically_normal().string();
  const std::string text = model_scene_json(args.model, args.floor, warn, absolute).dump(2) + "\n";
  if (args.output.empty()) {
    std::fwrite(text.data(), 1, text.size(), stdout);
    return;
  }
  std::ofstream out(args.output, std::ios::binary);
  if (!(out << text)) throw IoError("cannot write '" + args.output + "'");
}

}  // namespace

CLI::App* add_scene_command(CLI::App& root) {
  auto args = std::make_shared<SceneArgs>();
  CLI::App* cmd = root.add_subcommand(
      "scene",
      "Write the scene JSON that `lmm render MODEL` renders for a model (.obj, .ply, .stl, .gltf, "
      ".glb): its stage of floor, key light and camera, to edit and render as a scene file");
  cmd->add_option("model", args->model, "Model file (.obj, .ply, .stl, .gltf, .glb)")->required();
  cmd->add_option("-o,--output", args->output, "Write the JSON to this file (default: stdout)");
  cmd->add_flag("--floor,!--no-floor", args->floor,
                "Stage the model on a floor (--floor, the default) or on nothing (--no-floor)");
  cmd->add_flag("-q,--quiet", args->quiet, "Print no warnings");
  cmd->callback([args] { run_scene(*args); });
  return cmd;
}

}  // namespace lmm
