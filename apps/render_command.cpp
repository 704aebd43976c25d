// lmm render: scene in, EXR + PNG preview out, with a summary of what it cost.

#include <fmt/format.h>
#include <tbb/global_control.h>
#include <tbb/info.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <thread>
#include <type_traits>
#include <vector>

#include "accel/ray_tracer.h"
#include "apps/build_info.h"
#include "apps/cli_options.h"
#include "apps/distributed/distributed_render.h"
#include "apps/commands.h"
#include "apps/pixel_trace.h"
#include "apps/render_window.h"
#include "core/camera.h"
#include "core/error.h"
#include "core/image_compare.h"
#include "core/image_io.h"
#include "core/json.h"
#include "core/scene_loader.h"
#include "core/stats.h"
#include "core/view_checks.h"
#include "integrators/render_job.h"

namespace lmm {

namespace {

enum class Aov { Depth, Normal, ShadowRays };
constexpr EnumNames<Aov, 3> kAovNames{
    "AOV", {{{Aov::Depth, "depth"}, {Aov::Normal, "normal"}, {Aov::ShadowRays, "shadow_rays"}}}};

// The integrator flags are optional: given, each overrides its "integrator" value in the scene
// (they are shorthands for -D integrator.PATH=VALUE, so the scene loader validates a flag and a
// file value by the same code, with the same messages); absent, the scene's value holds.
struct RenderArgs {
  std::string scene_path;
  std::string output;
  std::optional<std::string> method;
  std::optional<std::string> shadows;
  std::optional<std::string> caustic_weight;
  std::optional<int> max_crossings;
  std::optional<int> path_grid;
  std::optional<int> max_path_seeds;
  std::optional<int> light_samples;
  bool wavefront_spheres = false;
  std::optional<std::string> lmm_directions;
  std::optional<std::string> lattice_points;
  std::optional<std::string> psi_weight;
  std::optional<double> step;
  std::optional<double> radius_factor;
  std::optional<std::string> light_mesh_cache;
  std::string resolution;
  int spp = 0;
  int threads = 0;
  std::string stats_json;
  bool no_preview = false;
  double exposure = 0.0;
  std::string tonemap = "clamp";
  std::vector<std::string> defines;
  std::vector<std::string> aovs;
  bool no_progress = false;
  bool quiet = false;
  bool force = false;
  std::string reference;
  std::optional<std::string> crop;
  std::optional<std::string> pixel;
  bool floor = true;
};

// Flags after -D, so that a flag wins over a -D of the same value as it wins over the file.
std::vector<std::string> overrides_from(const RenderArgs& args) {
  std::vector<std::string> overrides = args.defines;
  auto text = [&](const char* path, const std::optional<std::string>& value) {
    if (value) overrides.push_back(std::string(path) + "=" + json_quote(*value));
  };
  auto number = [&](const char* path, const auto& value) {
    if (value) overrides.push_back(fmt::format("{}={:.17g}", path, double(*value)));
  };
  if (!args.resolution.empty()) overrides.push_back(resolution_override(args.resolution));
  if (args.spp > 0) overrides.push_back("render.spp=" + std::to_string(args.spp));
  text("integrator.method", args.method);
  text("integrator.shadows", args.shadows);
  text("integrator.caustic_weight", args.caustic_weight);
  number("integrator.light_paths.max_crossings", args.max_crossings);
  number("integrator.light_paths.path_grid", args.path_grid);
  number("integrator.light_paths.max_seeds", args.max_path_seeds);
  number("integrator.light_samples", args.light_samples);
  if (args.wavefront_spheres) overrides.push_back("integrator.light_paths.exact_spheres=false");
  number("integrator.light_mesh.step", args.step);
  number("integrator.light_mesh.radius_factor", args.radius_factor);
  text("integrator.light_mesh.lattice_points", args.lattice_points);
  text("integrator.light_mesh.directions", args.lmm_directions);
  text("integrator.light_mesh.weight", args.psi_weight);
  // A path on the command line is relative to the working directory, one in the file to the
  // scene's: made absolute here, it resolves to itself.
  if (args.light_mesh_cache)
    text("integrator.light_mesh.cache",
         std::filesystem::absolute(*args.light_mesh_cache).lexically_normal().string());
  return overrides;
}

// Creates the file's folder and proves the file can be written, leaving no file behind that was
// not there. Throws IoError naming the file and the reason.
void check_writable(const std::string& file) {
  namespace fs = std::filesystem;
  const fs::path path(file);
  std::error_code ec;
  if (fs::is_directory(path, ec)) throw IoError("cannot write '" + file + "': it is a directory");
  if (!path.parent_path().empty()) {
    fs::create_directories(path.parent_path(), ec);
    if (ec) throw IoError("cannot create the folder of '" + file + "': " + ec.message());
  }
  const bool existed = fs::exists(path, ec);
  errno = 0;
  std::FILE* probe = std::fopen(file.c_str(), "ab");
  if (!probe) throw IoError("cannot write '" + file + "': " + std::strerror(errno));
  std::fclose(probe);
  if (!existed) fs::remove(path, ec);
}

// Finite inputs whose products overflow (intensities near the double range) end as inf or NaN
// pixels: an error naming the first (in the whole image's coordinates), never a silently wrong
// image.
void refuse_non_finite(const Image& image, const PixelRect& window) {
  long long count = 0;
  int first_x = -1, first_y = -1;
  for (int y = 0; y < image.height(); ++y)
    for (int x = 0; x < image.width(); ++x) {
      const Rgb c = image.rgb(x, y);
      if (std::isfinite(c.r) && std::isfinite(c.g) && std::isfinite(c.b)) continue;
      if (count++ == 0) first_x = window.x0 + x, first_y = window.y0 + y;
    }
  if (count > 0)
    throw Error(
        fmt::format("{} pixels are not finite (the first at ({}, {})): the scene's "
                    "numbers overflow (intensities, distances); nothing was written",
                    count, first_x, first_y));
}

// One warning for all the shapes seen edge-on: a flat model whose plane holds the eye renders
// as nothing.
void warn_about_edge_on_shapes(const Scene& scene, const WarningSink& warn) {
  const std::vector<std::string> names = edge_on_shapes(scene);
  if (names.empty()) return;
  std::string list;
  for (size_t i = 0; i < names.size() && i < 3; ++i) list += (i ? ", '" : "'") + names[i] + "'";
  if (names.size() > 3) list += fmt::format(" and {} more", names.size() - 3);
  warn(fmt::format("{} {} seen edge-on from the camera (projected area under {:g}% of the "
                   "face-on area): flat, {} will not show; move the camera (-D camera.eye=...)",
                   list, names.size() == 1 ? "is" : "are", 100.0 * kEdgeOnAreaFraction,
                   names.size() == 1 ? "it" : "they"));
}

std::string default_output(const Scene& scene) {
  return (std::filesystem::path("out") /
          (scene.name + "_" + std::string(to_string(scene.integrator.method)) + ".exr"))
      .string();
}

// The reference's pixels for a render of `window` of a width x height image: the reference
// itself when it is the window's size, else its window when it is the whole image's.
Image reference_for(const std::string& path, const Image& reference, const PixelRect& window,
                    int width, int height) {
  if (reference.width() == window.width() && reference.height() == window.height())
    return reference;
  if (reference.width() == width && reference.height() == height) {
    Image part(window.width(), window.height());
    for (int y = 0; y < window.height(); ++y)
      for (int x = 0; x < window.width(); ++x)
        part.set_rgb(x, y, reference.rgb(window.x0 + x, window.y0 + y));
    return part;
  }
  const bool cropped = window.width() != width || window.height() != height;
  throw UsageError(fmt::format(
      "--reference '{}' is {}x{}, the render {}x{}{}", path, reference.width(), reference.height(),
      width, height,
      cropped ? fmt::format(" (its crop {}x{})", window.width(), window.height()) : std::string()));
}

// `distributed`: the MPI job this process renders a share of, or null. Only the job's writer
// (process 0) prints, writes files and reports; the others render their share and return.
void run_render(const RenderArgs& args, DistributedRender* distributed) {
  const Timer total_timer;
  const bool writer = !distributed || distributed->writes_outputs();
  const auto warn = [&](const std::string& message) {
    if (!args.quiet && writer) std::fprintf(stderr, "lmm: warning: %s\n", message.c_str());
  };
  std::unique_ptr<tbb::global_control> thread_limit;
  if (args.threads > 0) {
    thread_limit = std::make_unique<tbb::global_control>(
        tbb::global_control::max_allowed_parallelism, size_t(args.threads));
    const unsigned cores = std::thread::hardware_concurrency();
    if (cores > 0 && unsigned(args.threads) > cores)
      warn(
          fmt::format("--threads {} is more than the {} cores of this machine: the extra "
                      "threads share them and only add overhead",
                      args.threads, cores));
  }
  // --pixel prints the pixel's tree on stdout, and nothing else of its own.
  const bool quiet = args.quiet || args.pixel.has_value() || !writer;
  const ProgressSink progress = args.no_progress || quiet ? ProgressSink{} : stderr_progress_sink();
  // A malformed window or an unreadable reference fails now, not after the scene's load.
  const std::optional<CropWindow> crop =
      args.crop ? std::optional(parse_crop_window(*args.crop)) : std::nullopt;
  if (!args.reference.empty()) read_exr_window(args.reference);

  RenderJobOptions job;
  job.force = args.force;
  job.progress = progress;
  job.warn = warn;
  job.accel.threads = args.threads;
  for (const std::string& name : args.aovs) switch (kAovNames.parse(name)) {
      case Aov::Depth:
        job.tiles.aov_depth = true;
        break;
      case Aov::Normal:
        job.tiles.aov_normal = true;
        break;
      case Aov::ShadowRays:
        job.tiles.aov_shadow_rays = true;
        break;
    }

  Timer timer;
  SceneLoadOptions load_options;
  load_options.overrides = overrides_from(args);
  load_options.on_warning = [&](const SourceLocation& where, const std::string& message) {
    if (!args.quiet && writer)
      std::fprintf(stderr, "%s: warning: %s\n", where.to_string().c_str(), message.c_str());
  };
  load_options.progress = progress;
  load_options.floor = args.floor;
  const Scene scene = load_scene(args.scene_path, load_options);
  if (distributed) distributed->fail_if_test_fault();
  const double parse_s = timer.seconds();
  warn_about_edge_on_shapes(scene, job.warn);
  const int width = scene.camera.width, height = scene.camera.height;
  const PixelRect whole{0, width, 0, height};
  PixelRect window = crop ? crop_pixels(*crop, width, height) : whole;
  if (args.pixel) window = parse_pixel(*args.pixel, width, height);
  job.tiles.window = window;
  if (args.pixel) {
    if (!writer) return;
    print_pixel_trace(scene, job, window.x0, window.y0);
    return;
  }

  // Everything that can fail after the render is checked before it: a long render must not end
  // in "cannot write".
  const std::string output = args.output.empty() ? default_output(scene) : args.output;
  // The format by extension (an unknown one is refused here, not after the render); a .png or
  // .jpg output is the preview itself, beside any other a PNG preview unless --no-preview.
  const ImageFormat format = image_format_for(output);
  const bool output_is_preview = format == ImageFormat::Png || format == ImageFormat::Jpeg;
  const std::string preview = output_is_preview ? output
                              : args.no_preview ? std::string()
                                                : preview_path_for(output);
  PreviewOptions preview_options;
  preview_options.exposure_ev = args.exposure;
  preview_options.tonemap = *kTonemapNames.find(args.tonemap);
  for (const std::string& file : {output, preview, args.stats_json})
    if (!file.empty() && writer) check_writable(file);
  std::optional<Image> reference;
  if (!args.reference.empty())
    reference = reference_for(args.reference, read_exr(args.reference), window, width, height);
  // The hash a merge of crops checks (issue 15): what decides the pixels, not which of them.
  std::vector<std::string> image_flags;
  for (const std::string& aov : args.aovs) image_flags.push_back("--aov=" + aov);
  const std::string hash = scene_hash(args.scene_path, load_options.overrides, image_flags);
  job.tiles.alpha = format == ImageFormat::Exr;

  job.distribution = distributed;
  RenderJobResult result = run_render_job(scene, scene.integrator, job);
  if (!writer) return;
  refuse_non_finite(result.image, window);
  if (is_black(result.image))
    job.warn("the image is black (every pixel is 0): no light reaches what the camera sees "
             "(check the lights' positions and intensities, and the camera)");
  Stats& stats = result.stats;
  Stats& phases = stats.section("phases");
  phases.set("parse_s", parse_s);

  if (!args.reference.empty()) {
    // The error of this render against a reference render (normally RRTA of the same scene).
    const ImageComparison error = compare_images(result.image, *reference);
    Stats& section = stats.section("error");
    section.set("reference", args.reference);
    section.set("rmse", error.rmse);
    section.set("rel_mse", error.rel_mse);
    section.set("psnr_db", error.psnr);
    section.set("max_abs_diff", error.max_abs_diff);
    result.metadata.set("rmse", error.rmse);
    result.metadata.set("psnr_db", error.psnr);
  }

  timer.reset();
  result.metadata.set("parse_s", parse_s);
  // How the image was made: the program, its command line and the overrides it applied (the
  // flags as the -D assignments they stand for), one per line.
  result.metadata.set("version", build_info().version);
  result.metadata.set("commit", build_info().commit);
  result.metadata.set("scene_hash", hash);
  const PinholeCamera camera(scene.camera);
  const auto as_float = [](const std::array<double, 16>& m) {
    ImageMetadata::Matrix f;
    for (size_t i = 0; i < 16; ++i) f[i] = float(m[i]);
    return f;
  };
  result.metadata.set_matrix("worldToCamera", as_float(camera.world_to_camera()));
  result.metadata.set_matrix("worldToNDC", as_float(camera.world_to_ndc()));
  result.metadata.set("command_line", command_line());
  std::string overrides;
  for (const std::string& o : load_options.overrides)
    overrides += (overrides.empty() ? "" : "\n") + o;
  result.metadata.set("overrides", overrides);
  const bool cropped = !(window == whole);
  if (cropped) {
    stats.set("crop",
              fmt::format("[{}, {}) x [{}, {})", window.x0, window.x1, window.y0, window.y1));
    result.metadata.set("crop",
                        fmt::format("{},{},{},{}", window.x0, window.x1, window.y0, window.y1));
  }
  ProgressReporter writing("write", preview.empty() || output_is_preview ? 1 : 2, progress);
  if (format == ImageFormat::Exr)
    write_exr(output, result.image, result.metadata,
              cropped ? std::optional(ImageWindow{window, width, height}) : std::nullopt);
  if (format == ImageFormat::Hdr || format == ImageFormat::Tiff)
    write_float_image(output, result.image, format);
  if (!output_is_preview) writing.update(1);
  if (!preview.empty()) write_preview(preview, result.image, preview_options);
  writing.done();
  phases.set("write_s", timer.seconds());
  phases.set("total_s", total_timer.seconds());
  stats.set("output", output);
  if (!preview.empty()) stats.set("preview", preview);

  if (!args.stats_json.empty()) stats.write_json(args.stats_json);
  if (!args.quiet) std::printf("%s", stats.summary().c_str());
}

}  // namespace

CLI::App* add_render_command(CLI::App& root) {
  auto args = std::make_shared<RenderArgs>();
  CLI::App* cmd = root.add_subcommand(
      "render",
      "Render a scene (.json scene file, or a model: .obj, .ply, .stl, .gltf, .glb) to an EXR (or "
      "HDR, TIFF, PNG, JPEG) and a PNG preview");
  cmd->add_option("scene", args->scene_path,
                  "Scene file (.json) or model (.obj, .ply, .stl, .gltf, .glb) on a stage of floor, "
                  "key light and camera")
      ->required();
  cmd->add_option("-o,--output", args->output,
                  "Output image; the format by extension: .exr (float, AOVs, metadata), .hdr or "
                  ".tif (float RGB), .png or .jpg (the tone-mapped preview alone). Beside an "
                  ".exr/.hdr/.tif a PNG preview is written (default: out/<scene>_<method>.exr)");
  cmd->add_flag("--no-preview", args->no_preview, "Write no PNG preview beside the output");
  cmd->add_option("--exposure", args->exposure,
                  "Preview exposure in stops: radiance times 2^EV before tone mapping (default 0)")
      ->type_name("EV")
      ->check(CLI::Range(-64.0, 64.0));
  cmd->add_option("--tonemap", args->tonemap,
                  "Preview tone mapping: clamp (to [0, 1], the default) or filmic (an ACES-like "
                  "curve that rolls highlights off towards white)")
      ->check(CLI::IsMember({"clamp", "filmic"}));
  // Defaults are the scene's "integrator" block's (docs/scene-format.md), so none is shown here.
  cmd->add_option("--method", args->method,
                  "Rendering method: rrta (Whitted ray tracing, the default) or lmm (light meshes "
                  "method)");
  cmd->add_option("--shadows", args->shadows,
                  "Shadow paths: straight (product of kt along the segment; default) or refracted");
  cmd->add_option("--caustic-weight", args->caustic_weight,
                  "Refracted path weight: paper (product of kt; default) or physical (times the "
                  "focusing factor: energy-conserving caustics)");
  cmd->add_option("--max-crossings", args->max_crossings,
                  "Refracted mode: refracting surfaces one light path may cross (1-64, default 4)");
  cmd->add_option("--path-grid", args->path_grid,
                  "Refracted mode: emission directions per side of each light's wavefront onto "
                  "a refracting mesh (2-4096, default 128)");
  cmd->add_option("--light-samples", args->light_samples,
                  "RRTA: K shadow rays per shading point, to lights drawn in proportion to their "
                  "unshadowed contribution (an unbiased many-light estimate); 0 or K >= lights: "
                  "every light")
      ->type_name("K");
  cmd->add_option("--max-path-seeds", args->max_path_seeds,
                  "Refracted mode: Newton seeds (ray tubes holding the point) one query through "
                  "one refracting mesh may try before it is cut short (0-1000000; default 0: 16 "
                  "per --path-grid side)");
  cmd->add_flag("--wavefront-spheres", args->wavefront_spheres,
                "Refracted mode: find paths through analytic spheres with the general wavefront "
                "solver instead of the exact one (for comparisons)");
  cmd->add_option("--lmm-directions", args->lmm_directions,
                  "Refracted LMM: see the refracted light along its mean arrival direction "
                  "(arrival) or along the straight direction to the light as formula (5) does "
                  "(straight)");
  cmd->add_option("--res", args->resolution, "Resolution WIDTHxHEIGHT (overrides the scene)");
  cmd->add_option("--spp", args->spp, "Samples per pixel on a stratified grid")
      ->check(positive_number());
  cmd->add_option("--threads", args->threads, "Worker threads (default: all cores)")
      ->check(non_negative_number());
  cmd->add_option("--stats-json", args->stats_json, "Write the run summary as JSON to this file");
  cmd->add_option(
      "-D,--define", args->defines,
      "Override a scene value by its dotted path, e.g. -D lights.0.intensity=[50,50,50]");
  cmd->add_option("--aov", args->aovs, "Extra EXR channels: depth, normal, shadow_rays")
      ->delimiter(',');
  cmd->add_option("--step", args->step,
                  "Light-mesh lattice step h (LMM; default 0.15, models rendered directly: the "
                  "scene's diagonal / 200)");
  cmd->add_option("--radius-factor", args->radius_factor,
                  "Interpolation radius factor kl, r = kl*h (LMM; in [sqrt(3)/2, 8], default 1.5)");
  cmd->add_option("--psi-weight", args->psi_weight,
                  "LMM: average the interpolation set's values weighted by a kernel that falls "
                  "smoothly to 0 at the radius (smooth, the default: penumbrae without steps) or "
                  "plainly as the paper's formula (5) does (mean)");
  cmd->add_option("--light-mesh-cache", args->light_mesh_cache,
                  "Read the preprocessed light mesh from this file when it matches, else write it");
  cmd->add_option("--lattice-points", args->lattice_points,
                  "LMM: preprocess only the lattice points and lights this frame reads (view: a "
                  "first pass finds them; the image is the same), every point near a surface "
                  "(all; always so with --light-mesh-cache), or view where it saves time (auto, "
                  "the default)");
  cmd->add_option(
         "--reference", args->reference,
         "Reference EXR (e.g. the RRTA render): report RMSE, PSNR and max error against it")
      ->check(CLI::ExistingFile);
  CLI::Option* crop =
      cmd->add_option("--crop", args->crop,
                      "Render only this window of the image, as fractions of its width and "
                      "height (pbrt's crop window; 0,0 the top-left): pixels ceil(x0*W) to "
                      "ceil(x1*W). An EXR keeps the whole image's display window")
          ->type_name("x0,x1,y0,y1");
  cmd->add_option("--pixel", args->pixel,
                  "Render one pixel and print its Whitted tree (hits, lights, Q, visibility, LMM's "
                  "interpolated values) to stdout; writes no image")
      ->type_name("x,y")
      ->excludes(crop);
  cmd->add_flag("--force", args->force,
                "Preprocess even when the light mesh or the path wavefronts are estimated above "
                "half the physical memory (or the light mesh above 1e11 segments)");
  cmd->add_flag("--floor,!--no-floor", args->floor,
                "A model rendered directly stands on a floor that shows its shadow (--floor, the "
                "default) or on nothing (--no-floor)");
  cmd->add_flag("--no-progress", args->no_progress, "No progress line on stderr");
  cmd->add_flag("-q,--quiet", args->quiet, "Print nothing but errors");
  cmd->callback([args] {
    // Under an MPI launcher, a process that fails ends the whole job (the others would wait for
    // it forever), naming itself.
    const std::unique_ptr<DistributedRender> distributed = join_distributed_render();
    if (!distributed) return run_render(*args, nullptr);
    try {
      run_render(*args, distributed.get());
    } catch (const std::bad_alloc&) {
      distributed->abort("out of memory");
    } catch (const std::exception& e) {
      distributed->abort(e.what());
    }
  });
  return cmd;
}

}  // namespace lmm
