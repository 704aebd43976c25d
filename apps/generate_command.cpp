// lmm generate: procedural benchmark scenes (a field of tessellated spheres on a floor seen from
// afar, a terrain, or a close-up of 16 finely tessellated spheres) with a chosen triangle count,
// written as a binary PLY and a scene file beside it.

#include <cstdio>
#include <memory>
#include <string>

#include "apps/cli_options.h"
#include "apps/commands.h"
#include "apps/generate/mesh_generator.h"
#include "core/stats.h"

namespace lmm {

namespace {

struct GenerateArgs {
  std::string kind = "spheres";
  size_t triangles = 1'000'000;
  int lights = 1;
  std::string directory = "out/generated";
  std::string name;
  bool instanced = false;
};

void run_generate(const GenerateArgs& args) {
  const Timer timer;
  const GeneratedScene made = write_generated_scene(args.directory, parse_generated_kind(args.kind),
                                                    args.triangles, args.lights, args.name,
                                                    args.instanced);
  std::printf("wrote %s and %s (%zu triangles%s) in %.2f s\n", made.mesh_path.c_str(),
              made.scene_path.c_str(), made.triangles, args.instanced ? " rendered" : "",
              timer.seconds());
}

}  // namespace

CLI::App* add_generate_command(CLI::App& root) {
  auto args = std::make_shared<GenerateArgs>();
  CLI::App* cmd = root.add_subcommand(
      "generate", "Write a procedural benchmark scene: a binary PLY mesh and a scene file");
  cmd->add_option("kind", args->kind,
                  "spheres (a field of ~1k-triangle spheres on a floor, seen from afar), terrain, "
                  "or closeup (4 x 4 finely tessellated spheres filling the frame)")
      ->capture_default_str();
  cmd->add_option("-t,--triangles", args->triangles, "Target triangle count (100 .. 1e8)")
      ->capture_default_str();
  cmd->add_option("-l,--lights", args->lights, "Number of point lights")
      ->check(positive_number())
      ->capture_default_str();
  cmd->add_option("-o,--output-dir", args->directory, "Directory for NAME.ply and NAME.json")
      ->capture_default_str();
  cmd->add_option("--name", args->name, "File stem (default: <kind>_<triangles>)");
  cmd->add_flag("--instanced", args->instanced,
                "spheres: write one sphere and place it by an \"instances\" shape (the same "
                "scene, its triangles stored once)");
  cmd->callback([args] { run_generate(*args); });
  return cmd;
}

}  // namespace lmm
