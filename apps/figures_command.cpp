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
#include "apps/bench/contact_sheet.h"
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
  ShadowMode shadows = ShadowMode::Straight;
  CausticWeight weight = CausticWeight::Paper;

  std::string shadow_name() const {
    if (shadows == ShadowMode::Straight) return "straight";
    return weight == CausticWeight::Paper ? "refracted" : "refracted_physical";
  }
  std::string key() const { return file_stem(); }
  std::string file_stem() const {
    const std::string stem = std::filesystem::path(scene).stem().string();
    if (method == "rrta") return stem + "_rrta_" + shadow_name();
    return fmt::format("{}_lmm_{}_h{}_kl{}", stem, shadow_name(), step, kl);
  }
  // The error reference of an LMM render: RRTA of the same scene and shadow paths.
  Variant reference() const { return {scene, "rrta", 0.0, 1.5, shadows, weight}; }
};

struct Figure {
  int number;
  std::string title;
  std::vector<Variant> variants;
  std::string sheet;  // file name; default figure<number>.png
  int columns = 4;
};

std::vector<Figure> paper_figures() {
  const Variant rrta{"spheres.json", "rrta"};
  auto lmm = [](double h, double kl = 1.5, const char* scene = "spheres.json") {
    return Variant{scene, "lmm", h, kl};
  };
  auto refracted = [](Variant v, CausticWeight w = CausticWeight::Paper) {
    v.shadows = ShadowMode::Refracted;
    v.weight = w;
    return v;
  };
  const Variant three_rrta{"three_spheres.json", "rrta"};
  const Variant three_lmm = lmm(0.15, 1.5, "three_spheres.json");
  return {
      {1, "Figure 1: RRTA, shadow rays without refraction", {rrta}, "", 4},
      {2, "Figure 2: RRTA, shadow paths with refraction (paper weight; physical weight beside)",
       {refracted(rrta), refracted(rrta, CausticWeight::Physical)}, "", 4},
      {3, "Figure 3: LMM without refraction (h = 0.15, kl = 1.5)", {rrta, lmm(0.15)}, "", 4},
      {4, "Figure 4: LMM with refraction (h = 0.15, kl = 1.5; physical weight beside)",
       {refracted(rrta), refracted(lmm(0.15)), refracted(lmm(0.15), CausticWeight::Physical)}, "", 4},
      {0, "Figures 1-4: RRTA / LMM, without / with refraction",
       {rrta, refracted(rrta), lmm(0.15), refracted(lmm(0.15))}, "figures1-4.png", 2},
      {5, "Figure 5: kt 0.8 and 0.4; top straight, bottom refracted",
       {three_rrta, three_lmm, refracted(three_rrta), refracted(three_lmm)}, "", 2},
      {6, "Figure 6: RRTA and LMM with h = 0.05, 0.15, 0.3 (kl = 1.5)",
       {rrta, lmm(0.05), lmm(0.15), lmm(0.3)}, "", 4},
      {7, "Figure 7: dependence on the step h (kl = 1.5)",
       {lmm(0.075), lmm(0.15), lmm(0.3), lmm(0.6)}, "", 4},
      {8, "Figure 8: dependence on the interpolation radius factor kl (h = 0.15)",
       {lmm(0.15, 1.0), lmm(0.15, 1.5), lmm(0.15, 2.5), lmm(0.15, 4.0)}, "", 4},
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
    IntegratorSettings settings = scene.integrator;
    settings.method = kRenderMethodNames.parse(v.method);
    settings.shadows = v.shadows;
    settings.caustic_weight = v.weight;
    if (settings.method == RenderMethod::Lmm) {
      settings.light_mesh.step = v.step;
      settings.light_mesh.radius_factor = v.kl;
      // The paper's figures: its formula (5), the plain mean, not this renderer's default.
      settings.light_mesh.weight = PsiWeight::Mean;
    }
    slot = std::make_unique<Rendered>();
    slot->job = run_render_job(scene, settings);
    const RenderJobResult& r = slot->job;
    const double seconds = r.build_seconds + r.prepare_seconds + r.render_seconds;
    std::string shadows = v.shadows == ShadowMode::Straight ? "straight" : "refracted";
    if (v.weight == CausticWeight::Physical) shadows += " (physical)";
    if (v.method == "rrta") {
      slot->label = fmt::format("RRTA, {} shadows\n{:.2f} s", shadows, seconds);
    } else {
      const Rendered& reference = render(v.reference());
      const ImageComparison e = compare_images(r.image, reference.job.image);
      slot->label = fmt::format("LMM {}, h = {}, kl = {}\n{:.2f} s, RMSE {:.4f}, PSNR {} dB",
                                shadows, v.step, v.kl, seconds, e.rmse, format_psnr(e.psnr));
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
    std::printf("%s\n", figure.number ? fmt::format("figure {}", figure.number).c_str()
                                        : "figures 1-4");
    std::vector<LabelledImage> sheet;
    for (const Variant& v : figure.variants) {
      const Rendered& r = render(v);
      sheet.push_back({&r.job.image, r.label});
    }
    const std::filesystem::path sheet_path =
        out / (figure.sheet.empty() ? fmt::format("figure{}.png", figure.number) : figure.sheet);
    std::string warning;
    write_contact_sheet(sheet_path, sheet, figure.columns, figure.title, &warning);
    if (!warning.empty()) std::fprintf(stderr, "lmm: warning: %s\n", warning.c_str());
    std::printf("  -> %s\n", sheet_path.string().c_str());
  }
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
