#pragma once
// The bench's plan (what each preset measures) and its configurations: internal to
// apps/bench/ (bench_runner.cpp runs them, bench_comparisons.cpp builds the comparison sweeps).

#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "apps/bench/bench_runner.h"
#include "apps/generate/mesh_generator.h"
#include "core/scene.h"
#include "core/scene_loader.h"
#include "core/stats.h"

namespace lmm::bench {

struct LmmSetting {
  double step, kl;
  PsiWeight weight = PsiWeight::Mean;
  // The row's method: "lmm" for the paper's mean, "lmm-smooth" for the smooth Psi weight.
  std::string method() const { return weight == PsiWeight::Mean ? "lmm" : "lmm-smooth"; }
};

Scene at_resolution(Scene scene, std::pair<int, int> r);

// One scene at one resolution and shadow mode: RRTA once, LMM at each setting, RRTA with
// sampled lights at each count.
struct Config {
  std::string sweep;
  std::string label;
  Scene scene;             // empty until load() for scenes from files
  std::string scene_file;  // generated scenes: loaded just before their runs, freed after, so
  std::pair<int, int> resolution{0, 0};  // that one run's peak memory is its own scene's
  size_t size = 0;  // lights (paper scenes) or triangles (generated): picks the limit runs
  double load_s = 0.0;
  ShadowMode shadows = ShadowMode::Straight;
  std::vector<LmmSetting> lmm;     // comparisons: the first is the renderer's default setting
  std::vector<int> light_samples;  // RRTA with K sampled shadow rays per shading point, each K
  int frames = 0;      // > 0: an orbit of this many frames, LMM from one cached light mesh
  int repeats = 0;     // 0: the run's
  bool sheet = false;  // a representative configuration: keep its images in a contact sheet

  Config loaded() const {
    Config c = *this;
    if (!scene_file.empty()) {
      const Timer timer;
      c.scene = at_resolution(load_scene(scene_file), resolution);
      c.load_s = timer.seconds();
    }
    return c;
  }
};

struct Plan {
  std::vector<int> light_grid_sides;      // n x n lights
  std::vector<int> refracted_grid_sides;  // the same with refracted shadows
  std::vector<size_t> triangles;
  std::vector<std::pair<int, int>> resolutions;
  std::vector<double> frontier_steps, frontier_kls;
  std::pair<int, int> base_resolution;
  double step = 0.15;
  int repeats = 3;
  int triangle_lights = 16;    // lights of the generated scenes
  double triangle_step = 0.3;  // LMM's step there (the spheres have radius 1)
  // The target configuration (full preset): 1M triangles, 256 lights, 1080p, as a far
  // view of a sphere field and as a close-up of 16 finely tessellated spheres.
  bool target = false;
  // The lights of the targets' rows (256 is the target itself; few lights are where LMM has
  // the least to gain), and of the large target: the 10M-triangle field, at 1280x720.
  std::vector<int> target_lights = {1, 2, 4, 8, 256};
  std::vector<int> target_large_lights = {1, 16, 256};
  bool model = true;  // the real model (BenchOptions::model_scene) at the base resolution

  // The comparison at equal time and equal error (sweep "compare"): each configuration's LMM
  // over (h, kl) and RRTA with sampled lights over K, against exact RRTA.
  std::pair<int, int> compare_resolution{640, 360};
  int compare_repeats = 3;
  std::vector<int> compare_sides;            // paper scene, straight shadows: n x n lights
  std::vector<int> compare_refracted_sides;  // paper scene, refracted shadows
  size_t compare_field_triangles = 1000000;  // far view and close-up
  std::vector<int> compare_field_lights;
  std::vector<double> compare_step_factors;  // of each scene's default step
  std::vector<double> compare_kls;
  std::vector<int> light_samples;  // K, those below the scene's light count
  // The crossover map (sweep "crossover"): RRTA against default LMM over lights x triangles.
  std::pair<int, int> crossover_resolution{320, 180};
  std::vector<int> crossover_lights;  // generated sphere fields, straight shadows
  std::vector<size_t> crossover_triangles;
  std::vector<int> crossover_refracted_lights;  // the glass-mesh scene, refracted shadows
  std::vector<size_t> crossover_glass_triangles;
  // Frames (sweep "frames"): an orbit rendered with one cached light mesh against RRTA per frame.
  int frames = 0;
};

Plan plan_for(BenchPreset preset);

// The paper scene with its light replaced by an n x n grid over a 4 x 4 patch centred on
// (0, 10, 4), total intensity 120 (scenes/paper/make_many_light_scenes.py).
Scene with_light_grid(Scene scene, int n);

// Makes the configurations of one bench run: the paper scene read once, generated scenes written
// into the work folder.
class ConfigMaker {
 public:
  ConfigMaker(const BenchOptions& options) : options_(options) {}
  Config paper(const std::string& sweep, int side, std::pair<int, int> resolution,
               ShadowMode shadows, std::vector<LmmSetting> lmm);
  // A generated scene (written now, loaded just before its runs) with n triangles and `lights`.
  Config generated(const std::string& sweep, size_t n, int lights, std::pair<int, int> resolution,
                   GeneratedKind kind, double step);
  const BenchOptions& options() const { return options_; }

 private:
  const BenchOptions& options_;
  std::optional<Scene> paper_;
  double paper_load_s_ = 0.0;
};

// The sweeps "compare", "crossover" and "frames" (bench_comparisons.cpp).
void add_comparison_configs(ConfigMaker& make, const Plan& plan,
                            const std::function<bool(const std::string&)>& wanted,
                            std::vector<Config>& out, std::vector<std::string>& notes);

// The first mesh file a scene names that does not exist (or the scene file itself), else "".
std::string missing_file(const std::string& scene_path);

}  // namespace lmm::bench
