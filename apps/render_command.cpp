// lmm render: scene in, EXR + PNG preview out, with a summary of what it cost.

#include <fmt/format.h>
#include <tbb/global_control.h>
#include <tbb/info.h>

#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <type_traits>
#include <vector>

#include "accel/ray_tracer.h"
#include "apps/cli_options.h"
#include "apps/commands.h"
#include "core/error.h"
#include "core/image_io.h"
#include "core/scene_loader.h"
#include "core/stats.h"
#include "core/image_compare.h"
#include "integrators/render_job.h"

namespace lmm {

namespace {

struct RenderArgs {
  std::string scene_path;
  std::string output;
  std::string method = "rrta";
  std::string shadows = "straight";
  std::string caustic_weight = "paper";
  int max_crossings = LightPathOptions{}.max_crossings;
  int path_grid = LightPathOptions{}.wavefront_resolution;
  bool wavefront_spheres = false;
  std::string lmm_directions = "arrival";
  std::string lattice_points = "auto";
  std::string resolution;
  int spp = 0;
  int threads = 0;
  std::string stats_json;
  std::vector<std::string> defines;
  std::vector<std::string> aovs;
  double step = 0.0;
  double radius_factor = 0.0;
  std::string light_mesh_cache;
  bool no_progress = false;
  bool quiet = false;
  std::string reference;
};

// --res, --spp, --step and --radius-factor are shorthands for -D overrides, so that they are
// validated (and reported) exactly like the scene values they replace.
std::vector<std::string> overrides_from(const RenderArgs& args) {
  std::vector<std::string> overrides = args.defines;
  if (!args.resolution.empty()) overrides.push_back(resolution_override(args.resolution));
  if (args.spp > 0) overrides.push_back("render.spp=" + std::to_string(args.spp));
  if (args.step > 0.0) overrides.push_back(fmt::format("light_mesh.step={:.17g}", args.step));
  if (args.radius_factor > 0.0)
    overrides.push_back(fmt::format("light_mesh.radius_factor={:.17g}", args.radius_factor));
  return overrides;
}

std::string default_output(const Scene& scene, const std::string& method) {
  return (std::filesystem::path("out") / (scene.name + "_" + method + ".exr")).string();
}

void run_render(const RenderArgs& args) {
  const Timer total_timer;
  std::unique_ptr<tbb::global_control> thread_limit;
  if (args.threads > 0)
    thread_limit = std::make_unique<tbb::global_control>(
        tbb::global_control::max_allowed_parallelism, size_t(args.threads));
  const bool progress = !args.no_progress && !args.quiet && stderr_is_terminal();

  RenderJobOptions job;
  job.method = args.method;
  job.integrator.shadows = parse_shadow_mode(args.shadows);
  job.integrator.caustic_weight = parse_caustic_weight(args.caustic_weight);
  job.integrator.light_paths.max_crossings = args.max_crossings;
  job.integrator.light_paths.wavefront_resolution = args.path_grid;
  job.integrator.light_paths.exact_spheres = !args.wavefront_spheres;
  if (args.lmm_directions != "arrival" && args.lmm_directions != "straight")
    throw UsageError("unknown --lmm-directions '" + args.lmm_directions +
                     "' (expected 'arrival' or 'straight')");
  job.integrator.lmm_arrival_directions = args.lmm_directions == "arrival";
  using LatticePoints = IntegratorSettings::LatticePoints;
  if (args.lattice_points == "auto") job.integrator.lattice_points = LatticePoints::Auto;
  else if (args.lattice_points == "view") job.integrator.lattice_points = LatticePoints::View;
  else if (args.lattice_points == "all") job.integrator.lattice_points = LatticePoints::All;
  else
    throw UsageError("unknown --lattice-points '" + args.lattice_points +
                     "' (expected auto, view or all)");
  job.integrator.light_mesh_cache = args.light_mesh_cache;
  job.integrator.progress = progress;
  job.tiles.progress = progress ? stderr : nullptr;
  job.accel.threads = args.threads;
  for (const std::string& aov : args.aovs) {
    if (aov == "depth") job.tiles.aov_depth = true;
    else if (aov == "normal") job.tiles.aov_normal = true;
    else if (aov == "shadow_rays") job.tiles.aov_shadow_rays = true;
    else throw UsageError("unknown AOV '" + aov + "' (known: depth, normal, shadow_rays)");
  }

  Timer timer;
  SceneLoadOptions load_options;
  load_options.overrides = overrides_from(args);
  load_options.on_warning = [&](const SourceLocation& where, const std::string& message) {
    if (!args.quiet) std::fprintf(stderr, "%s: warning: %s\n", where.to_string().c_str(),
                                  message.c_str());
  };
  const Scene scene = load_scene(args.scene_path, load_options);
  const double parse_s = timer.seconds();

  RenderJobResult result = run_render_job(scene, job);
  Stats& stats = result.stats;
  Stats& phases = stats.section("phases");
  phases.set("parse_s", parse_s);

  if (!args.reference.empty()) {
    // The error of this render against a reference render (normally RRTA of the same scene).
    const ImageComparison error = compare_images(result.image, read_exr(args.reference));
    Stats& section = stats.section("error");
    section.set("reference", args.reference);
    section.set("rmse", error.rmse);
    section.set("rel_mse", error.rel_mse);
    section.set("psnr_db", error.psnr);
    section.set("max_abs_diff", error.max_abs_diff);
    result.metadata.set("rmse", error.rmse);
    result.metadata.set("psnr_db", error.psnr);
  }

  const std::string output = args.output.empty() ? default_output(scene, args.method) : args.output;
  const std::filesystem::path out_dir = std::filesystem::path(output).parent_path();
  if (!out_dir.empty()) std::filesystem::create_directories(out_dir);
  timer.reset();
  result.metadata.set("parse_s", parse_s);
  write_exr(output, result.image, result.metadata);
  const std::string preview = preview_path_for(output);
  write_png_preview(preview, result.image);
  phases.set("write_s", timer.seconds());
  phases.set("total_s", total_timer.seconds());
  stats.set("output", output);
  stats.set("preview", preview);

  if (!args.stats_json.empty()) stats.write_json(args.stats_json);
  if (!args.quiet) std::printf("%s", stats.summary().c_str());
}

}  // namespace

CLI::App* add_render_command(CLI::App& root) {
  auto args = std::make_shared<RenderArgs>();
  CLI::App* cmd = root.add_subcommand(
      "render", "Render a scene (.json scene file or an .obj model) to an EXR and a PNG preview");
  cmd->add_option("scene", args->scene_path, "Scene file (.json) or OBJ model (.obj)")
      ->required();
  cmd->add_option("-o,--output", args->output,
                  "Output EXR path; the PNG preview is written beside it "
                  "(default: out/<scene>_<method>.exr)");
  cmd->add_option("--method", args->method, "Rendering method: rrta (Whitted ray tracing) or lmm (light meshes method)")
      ->capture_default_str();
  cmd->add_option("--shadows", args->shadows,
                  "Shadow paths: straight (product of kt along the segment) or refracted")
      ->capture_default_str();
  cmd->add_option("--caustic-weight", args->caustic_weight,
                  "Refracted path weight: paper (product of kt) or physical (times the focusing "
                  "factor: energy-conserving caustics)")
      ->capture_default_str();
  cmd->add_option("--max-crossings", args->max_crossings,
                  "Refracted mode: refracting surfaces one light path may cross")
      ->check(CLI::Range(1, 64))
      ->capture_default_str();
  cmd->add_option("--path-grid", args->path_grid,
                  "Refracted mode: emission directions per side of each light's wavefront onto "
                  "a refracting mesh")
      ->check(CLI::Range(2, 4096))
      ->capture_default_str();
  cmd->add_flag("--wavefront-spheres", args->wavefront_spheres,
                "Refracted mode: find paths through analytic spheres with the general wavefront "
                "solver instead of the exact one (for comparisons)");
  cmd->add_option("--lmm-directions", args->lmm_directions,
                  "Refracted LMM: see the refracted light along its mean arrival direction "
                  "(arrival) or along the straight direction to the light as formula (5) does "
                  "(straight)")
      ->capture_default_str();
  cmd->add_option("--res", args->resolution, "Resolution WIDTHxHEIGHT (overrides the scene)");
  cmd->add_option("--spp", args->spp, "Samples per pixel on a stratified grid")
      ->check(positive_number());
  cmd->add_option("--threads", args->threads, "Worker threads (default: all cores)")
      ->check(non_negative_number());
  cmd->add_option("--stats-json", args->stats_json, "Write the run summary as JSON to this file");
  cmd->add_option("-D,--define", args->defines,
                  "Override a scene value by its dotted path, e.g. -D lights.0.intensity=[50,50,50]");
  cmd->add_option("--aov", args->aovs, "Extra EXR channels: depth, normal, shadow_rays")
      ->delimiter(',');
  cmd->add_option("--step", args->step, "Light-mesh lattice step h (LMM)")
      ->check(positive_number());
  cmd->add_option("--radius-factor", args->radius_factor,
                  "Interpolation radius factor kl, r = kl*h (LMM; at least sqrt(3)/2)")
      ->check(positive_number());
  cmd->add_option("--light-mesh-cache", args->light_mesh_cache,
                  "Read the preprocessed light mesh from this file when it matches, else write it");
  cmd->add_option("--lattice-points", args->lattice_points,
                  "LMM: preprocess only the lattice points and lights this frame reads (view: a "
                  "first pass finds them; the image is the same), every point near a surface "
                  "(all; always so with --light-mesh-cache), or view where it saves time (auto)")
      ->capture_default_str();
  cmd->add_option("--reference", args->reference,
                  "Reference EXR (e.g. the RRTA render): report RMSE, PSNR and max error against it")
      ->check(CLI::ExistingFile);
  cmd->add_flag("--no-progress", args->no_progress, "No progress line on stderr");
  cmd->add_flag("-q,--quiet", args->quiet, "Print nothing but errors");
  cmd->callback([args] { run_render(*args); });
  return cmd;
}

}  // namespace lmm
