// The sweeps that compare methods rather than grow a problem: "compare" (each configuration's
// LMM over (h, kl) and RRTA with sampled lights over K, against exact RRTA: the frontiers and the
// equal-time and equal-error tables), "crossover" (RRTA against default LMM over a lights x
// triangles grid, both shadow modes) and "frames" (an orbit with one cached light mesh).

#include <fmt/format.h>

#include <cmath>
#include <filesystem>

#include "apps/bench/bench_plan.h"
#include "core/error.h"

namespace lmm::bench {
namespace {

std::vector<int> samples_below(const Plan& p, size_t lights) {
  std::vector<int> counts;
  for (int k : p.light_samples)
    if (size_t(k) < lights) counts.push_back(k);
  return counts;
}

// The renderer's default first (the smooth weight at the scene's step and kl 1.5), then the
// grid around it.
std::vector<LmmSetting> lmm_grid(const Plan& p, double step) {
  std::vector<LmmSetting> settings{{step, 1.5, PsiWeight::Smooth}};
  for (double f : p.compare_step_factors)
    for (double kl : p.compare_kls)
      if (!(f == 1.0 && kl == 1.5)) settings.push_back({step * f, kl, PsiWeight::Smooth});
  return settings;
}

// The paper scene with its glass ball as a UV-sphere mesh of about `triangles` triangles
// (scenes/paper/glass_mesh.json, shape 2), under an n x n light grid.
Config glass_mesh(const BenchOptions& o, size_t triangles, int side, std::pair<int, int> res,
                  const std::string& sweep) {
  // A [2t, t] UV sphere has 2 * 2t * (t - 1) triangles.
  const int stacks = std::max(3, int(std::lround(std::sqrt(double(triangles) / 4.0))) + 1);
  SceneLoadOptions load;
  load.overrides = {fmt::format("shapes.2.tessellation=[{},{}]", 2 * stacks, stacks)};
  const Timer timer;
  Config c;
  c.sweep = sweep;
  c.scene = at_resolution(
      with_light_grid(
          load_scene((std::filesystem::path(o.scenes_dir) / "glass_mesh.json").string(), load),
          side),
      res);
  c.load_s = timer.seconds();
  c.scene.name = fmt::format("glass_mesh_{}_{}_lights", c.scene.triangle_count(), side * side);
  c.label = c.scene.name;
  c.size = c.scene.triangle_count();
  c.shadows = ShadowMode::Refracted;
  c.lmm = {{0.15, 1.5, PsiWeight::Smooth}};
  return c;
}

int side_of(int lights) {
  const int side = int(std::lround(std::sqrt(double(lights))));
  if (side * side != lights) throw Error(fmt::format("{} lights is not an n x n grid", lights));
  return side;
}

}  // namespace

void add_comparison_configs(ConfigMaker& make, const Plan& p,
                            const std::function<bool(const std::string&)>& wanted,
                            std::vector<Config>& out, std::vector<std::string>& notes) {
  const BenchOptions& o = make.options();
  const auto res = p.compare_resolution;
  if (wanted("compare")) {
    for (int side : p.compare_sides) {
      out.push_back(make.paper("compare", side, res, ShadowMode::Straight, lmm_grid(p, 0.15)));
      out.back().light_samples = samples_below(p, out.back().scene.lights.size());
    }
    for (int side : p.compare_refracted_sides) {
      out.push_back(make.paper("compare", side, res, ShadowMode::Refracted, lmm_grid(p, 0.15)));
      out.back().light_samples = samples_below(p, out.back().scene.lights.size());
    }
    for (GeneratedKind kind : {GeneratedKind::SphereField, GeneratedKind::CloseUpSpheres})
      for (int lights : p.compare_field_lights) {
        out.push_back(make.generated("compare", p.compare_field_triangles, lights, res, kind, 0.3));
        out.back().lmm = lmm_grid(p, 0.3);
        out.back().light_samples = samples_below(p, size_t(lights));
      }
    if (p.model) {
      const std::string missing = missing_file(o.model_scene);
      if (!missing.empty()) {
        notes.push_back("compare: the real model skipped: " + missing + " not found");
      } else {
        Config c;
        c.sweep = "compare";
        const Timer load;
        c.scene = at_resolution(load_scene(o.model_scene), res);
        c.load_s = load.seconds();
        c.label = c.scene.name;
        c.size = c.scene.triangle_count();
        c.lmm = lmm_grid(p, c.scene.integrator.light_mesh.step);
        c.light_samples = samples_below(p, c.scene.lights.size());
        out.push_back(std::move(c));
      }
    }
  }
  if (wanted("crossover")) {
    for (size_t triangles : p.crossover_triangles)
      for (int lights : p.crossover_lights)
      {
        out.push_back(make.generated("crossover", triangles, lights, p.crossover_resolution,
                                     GeneratedKind::SphereField, 0.3));
        out.back().lmm = {{0.3, 1.5, PsiWeight::Smooth}};
      }
    for (size_t triangles : p.crossover_glass_triangles)
      for (int lights : p.crossover_refracted_lights)
        out.push_back(glass_mesh(o, triangles, side_of(lights), p.crossover_resolution, "crossover"));
  }
  if (wanted("frames") && p.frames > 0) {
    out.push_back(make.paper("frames", 8, res, ShadowMode::Straight, {{0.15, 1.5, PsiWeight::Smooth}}));
    out.back().frames = p.frames;
  }
  for (Config& c : out)
    if (c.sweep == "compare" || c.sweep == "crossover") c.repeats = p.compare_repeats;
}

}  // namespace lmm::bench
