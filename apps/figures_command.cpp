// lmm figures: renders the paper's figures from scenes/paper/ into out/figures/, each variant as
// EXR + PNG, and one labelled contact sheet per figure with each LMM render's error against the
// RRTA render of the same scene and its run time.

#include <fmt/format.h>

#include <cstdio>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "apps/cli_options.h"
#include "apps/commands.h"
#include "core/contact_sheet.h"
#include "core/error.h"
#include "core/image_compare.h"
#include "core/image_io.h"
#include "core/scene_loader.h"
#include "integrators/render_job.h"

namespace lmm {

namespace {

struct Variant {
  std::string scene;  // file name under scenes/paper/
  std::string method;
  double step = 0.0;  // LMM only
  double kl = 1.5;

  std::string key() const { return fmt::format("{}_{}_{}_{}", scene, method, step, kl); }
  std::string file_stem() const {
    const std::string stem = std::filesystem::path(scene).stem().string();
    if (method == "rrta") return stem + "_rrta_straight";
    return fmt::format("{}_lmm_straight_h{}_kl{}", stem, step, kl);
  }
};

struct Figure {
  int number;
  std::string title;
  std::vector<Variant> variants;
};

std::vector<Figure> paper_figures() {
  const Variant rrta{"spheres.json", "rrta"};
  auto lmm = [](double h, double kl = 1.5, const char* scene = "spheres.json") {
    return Variant{scene, "lmm", h, kl};
  };
  return {
      {1, "Figure 1: RRTA, shadow rays without refraction", {rrta}},
      {3, "Figure 3: LMM without refraction (h = 0.15, kl = 1.5)", {rrta, lmm(0.15)}},
      {5, "Figure 5: one opaque and two semitransparent spheres (kt 0.8, 0.4), without refraction",
       {{"three_spheres.json", "rrta"}, lmm(0.15, 1.5, "three_spheres.json")}},
      {6, "Figure 6: RRTA and LMM with h = 0.05, 0.15, 0.3 (kl = 1.5)",
       {rrta, lmm(0.05), lmm(0.15), lmm(0.3)}},
      {7, "Figure 7: dependence on the step h (kl = 1.5)",
       {lmm(0.075), lmm(0.15), lmm(0.3), lmm(0.6)}},
      {8, "Figure 8: dependence on the interpolation radius factor kl (h = 0.15)",
       {lmm(0.15, 1.0), lmm(0.15, 1.5), lmm(0.15, 2.5), lmm(0.15, 4.0)}},
  };
}

struct FiguresArgs {
  std::string scenes_dir = "scenes/paper";
  std::string out_dir = "out/figures";
  std::string resolution;
  std::vector<int> only;
};

struct Rendered {
  RenderJobResult job;
  std::string label;
};

void run_figures(const FiguresArgs& args) {
  std::map<std::string, std::unique_ptr<Rendered>> done;
  std::set<int> wanted(args.only.begin(), args.only.end());
  const std::filesystem::path out(args.out_dir);
  std::filesystem::create_directories(out);

  auto load = [&](const std::string& scene_file) {
    SceneLoadOptions options;
    if (!args.resolution.empty()) options.overrides.push_back(resolution_override(args.resolution));
    return load_scene((std::filesystem::path(args.scenes_dir) / scene_file).string(), options);
  };
  std::function<Rendered&(const Variant&)> render = [&](const Variant& v) -> Rendered& {
    auto& slot = done[v.key()];
    if (slot) return *slot;
    const Scene scene = load(v.scene);
    RenderJobOptions job;
    job.method = v.method;
    if (v.method == "lmm") job.light_mesh = LightMeshSettings{v.step, v.kl};
    slot = std::make_unique<Rendered>();
    slot->job = run_render_job(scene, job);
    const RenderJobResult& r = slot->job;
    const double seconds = r.build_seconds + r.prepare_seconds + r.render_seconds;
    if (v.method == "rrta") {
      slot->label = fmt::format("RRTA, straight shadows\n{:.2f} s", seconds);
    } else {
      const Rendered& reference = render({v.scene, "rrta"});
      const ImageComparison e = compare_images(r.image, reference.job.image);
      slot->label = fmt::format("LMM h = {}, kl = {}\n{:.2f} s, RMSE {:.4f}, PSNR {} dB", v.step,
                                v.kl, seconds, e.rmse, format_psnr(e.psnr));
    }
    const std::filesystem::path exr = out / (v.file_stem() + ".exr");
    write_exr(exr, r.image, r.metadata);
    write_png_preview(preview_path_for(exr), r.image);
    std::printf("  %-48s %s\n", (v.file_stem() + ".exr").c_str(),
                slot->label.substr(slot->label.find('\n') + 1).c_str());
    return *slot;
  };

  for (const Figure& figure : paper_figures()) {
    if (!wanted.empty() && !wanted.count(figure.number)) continue;
    std::printf("figure %d\n", figure.number);
    std::vector<LabelledImage> sheet;
    for (const Variant& v : figure.variants) {
      const Rendered& r = render(v);
      sheet.push_back({&r.job.image, r.label});
    }
    const std::filesystem::path sheet_path = out / fmt::format("figure{}.png", figure.number);
    std::string warning;
    write_contact_sheet(sheet_path, sheet, 4, figure.title, &warning);
    if (!warning.empty()) std::fprintf(stderr, "lmm: warning: %s\n", warning.c_str());
    std::printf("  -> %s\n", sheet_path.string().c_str());
  }
  std::printf(
      "figures 2 and 4 (shadow paths with refraction) need --shadows refracted, which is not "
      "implemented yet\n");
}

}  // namespace

CLI::App* add_figures_command(CLI::App& root) {
  auto args = std::make_shared<FiguresArgs>();
  CLI::App* cmd = root.add_subcommand(
      "figures", "Render the paper's figures (scenes/paper/) with a labelled contact sheet each");
  cmd->add_option("--scenes", args->scenes_dir, "Folder of the paper's scenes")
      ->capture_default_str()
      ->check(CLI::ExistingDirectory);
  cmd->add_option("-o,--output-dir", args->out_dir, "Where EXR, PNG and sheets go")
      ->capture_default_str();
  cmd->add_option("--res", args->resolution, "Resolution WIDTHxHEIGHT (default: the scenes')");
  cmd->add_option("--only", args->only, "Only these figure numbers, e.g. --only 6,8")
      ->delimiter(',');
  cmd->callback([args] { run_figures(*args); });
  return cmd;
}

}  // namespace lmm
