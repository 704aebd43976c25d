#include "apps/bench/bench_plan.h"

#include <fmt/format.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/json.h"

namespace lmm::bench {

Plan plan_for(BenchPreset preset) {
  Plan p;
  switch (preset) {
    case BenchPreset::Test:
      p.light_grid_sides = {1, 2};
      p.refracted_grid_sides = {1};
      p.triangles = {1000};
      p.resolutions = {{32, 18}, {64, 36}};
      p.frontier_steps = {0.3};
      p.frontier_kls = {1.5};
      p.base_resolution = {48, 27};
      p.step = 0.3;
      p.repeats = 1;
      p.triangle_lights = 2;
      p.model = false;  // tested on its own (tests/apps/model_scene_test.cpp)
      p.compare_resolution = {48, 27};
      p.compare_repeats = 1;
      p.compare_sides = {2};
      p.compare_step_factors = {2.0, 1.0};
      p.compare_kls = {1.5};
      p.light_samples = {1, 2};
      p.crossover_resolution = {32, 18};
      p.crossover_lights = {1, 4};
      p.crossover_triangles = {1000};
      p.crossover_refracted_lights = {1};
      p.crossover_glass_triangles = {200};
      p.frames = 2;
      break;
    case BenchPreset::Quick:
      p.light_grid_sides = {1, 2, 4, 8, 16};
      p.refracted_grid_sides = {1, 2, 4};
      p.triangles = {1000, 10000, 100000, 1000000};
      p.resolutions = {{320, 180}, {640, 360}, {1280, 720}, {1920, 1080}};
      p.frontier_steps = {0.6, 0.3, 0.15, 0.075};
      p.frontier_kls = {1.0, 1.5, 2.5};
      p.base_resolution = {640, 360};
      p.repeats = 3;
      p.compare_resolution = {320, 180};
      p.compare_repeats = 1;
      p.compare_sides = {2, 4, 8, 16};
      p.compare_refracted_sides = {1, 2, 4};
      p.compare_field_triangles = 100000;
      p.compare_field_lights = {16, 256};
      p.compare_step_factors = {2.0, 1.0, 0.5};
      p.compare_kls = {1.5};
      p.light_samples = {1, 2, 4, 8, 16, 32, 64};
      p.crossover_resolution = {320, 180};
      p.crossover_lights = {1, 4, 16, 64, 256};
      p.crossover_triangles = {1000, 10000, 100000};
      // 16 lights through the glass mesh take a minute a run here: full only.
      p.crossover_refracted_lights = {1, 4};
      p.crossover_glass_triangles = {1000, 10000};
      p.frames = 8;
      break;
    case BenchPreset::Full:
      p.light_grid_sides = {1, 2, 4, 8, 16};
      p.refracted_grid_sides = {1, 2, 4};
      p.triangles = {1000, 10000, 100000, 1000000, 10000000};
      p.resolutions = {{640, 360}, {1280, 720}, {1920, 1080}, {3840, 2160}};
      p.frontier_steps = {0.6, 0.3, 0.15, 0.075, 0.05};
      p.frontier_kls = {1.0, 1.5, 2.5, 4.0};
      p.base_resolution = {1280, 720};
      p.repeats = 3;
      p.target = true;
      p.compare_resolution = {1280, 720};
      p.compare_repeats = 3;
      p.compare_sides = {2, 4, 8, 16};
      p.compare_refracted_sides = {1, 2, 4};
      p.compare_field_triangles = 1000000;
      p.compare_field_lights = {16, 256};
      p.compare_step_factors = {4.0, 2.0, 1.0, 0.5};
      p.compare_kls = {1.0, 1.5, 2.5};
      p.light_samples = {1, 2, 4, 8, 16, 32, 64, 128};
      p.crossover_resolution = {640, 360};
      p.crossover_lights = {1, 4, 16, 64, 256};
      p.crossover_triangles = {1000, 10000, 100000, 1000000, 10000000};
      p.crossover_refracted_lights = {1, 4, 16};
      p.crossover_glass_triangles = {1000, 10000, 100000};
      p.frames = 24;
      break;
  }
  return p;
}

// The paper scene with its light replaced by an n x n grid over a 4 x 4 patch centred on
// (0, 10, 4), total intensity 120 (scenes/paper/make_many_light_scenes.py).
Scene with_light_grid(Scene scene, int n) {
  const std::vector<PointLight> original = scene.lights;
  scene.lights.clear();
  const double total = original.empty() ? 120.0 : original.front().intensity.r;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      PointLight l;
      l.position = {-2.0 + 4.0 * (i + 0.5) / n, 10.0, 2.0 + 4.0 * (j + 0.5) / n};
      l.intensity = Rgb(total / double(n * n));
      scene.lights.push_back(l);
    }
  scene.name += fmt::format("_{}_lights", n * n);
  return scene;
}

Scene at_resolution(Scene scene, std::pair<int, int> r) {
  scene.camera.width = r.first;
  scene.camera.height = r.second;
  return scene;
}


Config ConfigMaker::paper(const std::string& sweep, int side, std::pair<int, int> res,
                          ShadowMode shadows, std::vector<LmmSetting> lmm) {
  Config c;
  c.sweep = sweep;
  if (!paper_) {
    const Timer timer;
    paper_ = load_scene((std::filesystem::path(options_.scenes_dir) / "spheres.json").string());
    paper_load_s_ = timer.seconds();
  }
  c.scene = at_resolution(with_light_grid(*paper_, side), res);
  c.label = c.scene.name;
  c.size = c.scene.lights.size();
  c.load_s = paper_load_s_;
  c.shadows = shadows;
  c.lmm = std::move(lmm);
  return c;
}

Config ConfigMaker::generated(const std::string& sweep, size_t n, int lights,
                              std::pair<int, int> res, GeneratedKind kind, double step) {
  // Named by kind, size and lights: the target and the triangles sweep share a size.
  const std::string prefix = kind == GeneratedKind::SphereField
                                 ? std::string("spheres")
                                 : std::string(generated_kind_name(kind));
  const GeneratedScene g = write_generated_scene(options_.work_dir + "/scenes", kind, n, lights,
                                                 fmt::format("{}_{}_{}_lights", prefix, n, lights));
  Config c;
  c.sweep = sweep;
  c.scene_file = g.scene_path;
  c.resolution = res;
  c.size = g.triangles;
  c.label = std::filesystem::path(g.scene_path).stem().string();
  c.lmm = {{step, 1.5}};
  return c;
}

std::string missing_file(const std::string& scene_path) {
  std::ifstream in(scene_path);
  if (!in) return scene_path;
  std::stringstream text;
  text << in.rdbuf();
  const JsonValue root = parse_json(text.str(), scene_path);
  const JsonValue* shapes = root.find("shapes");
  if (!shapes || !shapes->is_array()) return {};
  const std::string dir = std::filesystem::path(scene_path).parent_path().string();
  for (const JsonValue& shape : shapes->items()) {
    const JsonValue* file = shape.is_object() ? shape.find("file") : nullptr;
    if (!file || !file->is_string()) continue;
    const std::string path = resolve_scene_path(dir.empty() ? "." : dir, file->as_string());
    if (!std::filesystem::is_regular_file(path)) return path;
  }
  return {};
}

}  // namespace lmm::bench
