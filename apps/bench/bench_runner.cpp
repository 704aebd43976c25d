#include "apps/bench/bench_runner.h"

#include <fmt/format.h>
#include <sys/resource.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>

#include "accel/raw_throughput.h"
#include "apps/bench/bench_sheets.h"
#include "core/error.h"
#include "core/image_compare.h"
#include "core/json.h"
#include "apps/generate/mesh_generator.h"
#include "core/scene_loader.h"
#include "core/shapes.h"
#include "core/stats.h"
#include "integrators/render_job.h"
#include "lightmesh/lattice.h"

namespace lmm {

namespace {

struct LmmSetting {
  double step, kl;
  PsiWeight weight = PsiWeight::Mean;
  // The row's method: "lmm" for the paper's mean, "lmm-smooth" for the smooth Psi weight.
  std::string method() const { return weight == PsiWeight::Mean ? "lmm" : "lmm-smooth"; }
};

// One scene at one resolution and shadow mode: RRTA once, LMM at each setting.
Scene at_resolution(Scene scene, std::pair<int, int> r);

struct Config {
  std::string sweep;
  std::string label;
  Scene scene;             // empty until load() for scenes from files
  std::string scene_file;  // generated scenes: loaded just before their runs, freed after, so
  std::pair<int, int> resolution{0, 0};  // that one run's peak memory is its own scene's
  size_t size = 0;         // lights (paper scenes) or triangles (generated): picks the limit runs
  double load_s = 0.0;
  ShadowMode shadows = ShadowMode::Straight;
  std::vector<LmmSetting> lmm;
  bool sheet = false;      // a representative configuration: keep its images in a contact sheet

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
  bool model = true;  // the real model (BenchOptions::model_scene) at the base resolution
};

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

std::string fs_stem(const std::string& path) { return std::filesystem::path(path).stem().string(); }

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n == 0 ? 0.0 : (n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]));
}

struct Timings {
  std::vector<double> build, preprocess, render, total;
  uint64_t peak_rss = 0;
  RenderJobResult last;
};

RenderJobResult run_once(const Config& c, const std::string& method, const LmmSetting* s) {
  reset_peak_rss();
  IntegratorSettings settings = c.scene.integrator;
  settings.method = kRenderMethodNames.parse(method);
  settings.shadows = c.shadows;
  if (s) {
    settings.light_mesh.step = s->step;
    settings.light_mesh.radius_factor = s->kl;
    settings.light_mesh.weight = s->weight;
  }
  return run_render_job(c.scene, settings);
}

void record(Timings& t, RenderJobResult r) {
  t.build.push_back(r.build_seconds);
  t.preprocess.push_back(r.prepare_seconds);
  t.render.push_back(r.render_seconds);
  t.total.push_back(r.build_seconds + r.prepare_seconds + r.render_seconds);
  t.peak_rss = std::max(t.peak_rss, peak_rss_bytes());
  t.last = std::move(r);
}

BenchRow row_of(const Config& c, const std::string& method, const LmmSetting* s, const Timings& t,
                const Image* reference) {
  BenchRow row;
  row.sweep = c.sweep;
  row.scene = c.label;
  row.method = method;
  row.shadows = std::string(to_string(c.shadows));
  row.triangles = c.scene.triangle_count();
  row.lights = c.scene.lights.size();
  row.width = c.scene.camera.width;
  row.height = c.scene.camera.height;
  if (s) {
    row.step = s->step;
    row.kl = s->kl;
  }
  row.load_s = c.load_s;
  row.build_s = median(t.build);
  row.preprocess_s = median(t.preprocess);
  row.render_s = median(t.render);
  row.total_s = median(t.total);
  row.rays = t.last.counters.rays_traced();
  row.segments = t.last.counters.segment_tests;
  const RenderCounters& rc = t.last.counters;
  row.intersect_rays = rc.primary_rays + rc.reflection_rays + rc.refraction_rays;
  row.shadow_rays = rc.shadow_rays;
  if (const Stats* mesh = t.last.stats.find_section("light_mesh"))
    row.lattice_points = uint64_t(mesh->number("needed_points"));
  if (reference) {
    const ImageComparison e = compare_images(t.last.image, *reference);
    row.rmse = e.rmse;
    row.rel_mse = e.rel_mse;
    row.psnr_db = e.psnr;
    row.max_err = e.max_abs_diff;
  }
  row.peak_rss_bytes = t.peak_rss;
  row.repeats = int(t.total.size());
  return row;
}

void run_config(const Config& c, int repeats, const BenchOptions& o, BenchResult& result) {
  std::vector<BenchRow>& rows = result.rows;
  Timings rrta;
  std::vector<Timings> lmm(c.lmm.size());
  for (int r = 0; r < repeats; ++r) {
    // Interleaved, the order alternating, so that a slow phase of the machine hits both.
    if (r % 2 == 0) record(rrta, run_once(c, "rrta", nullptr));
    for (size_t i = 0; i < c.lmm.size(); ++i) record(lmm[i], run_once(c, "lmm", &c.lmm[i]));
    if (r % 2 == 1) record(rrta, run_once(c, "rrta", nullptr));
  }
  rows.push_back(row_of(c, "rrta", nullptr, rrta, &rrta.last.image));
  for (size_t i = 0; i < c.lmm.size(); ++i)
    rows.push_back(row_of(c, c.lmm[i].method(), &c.lmm[i], lmm[i], &rrta.last.image));
  if (c.sheet && !c.lmm.empty()) {
    std::string warning;
    const BenchRow& r = rows[rows.size() - 1 - c.lmm.size()];
    const BenchRow& l = rows[rows.size() - c.lmm.size()];
    result.sheets.push_back(
        write_bench_sheet(o.work_dir, r, l, rrta.last.image, lmm[0].last.image, &warning)
            .string());
    if (!warning.empty()) result.notes.push_back(result.sheets.back() + ": " + warning);
  }
}

// The first mesh file a scene names that does not exist (or the scene file itself), else "".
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

std::vector<Config> configs(const BenchOptions& o, const Plan& p,
                            std::vector<std::string>& notes) {
  const auto wanted = [&](const std::string& sweep) {
    return o.sweeps.empty() || std::find(o.sweeps.begin(), o.sweeps.end(), sweep) != o.sweeps.end();
  };
  std::vector<Config> out;
  // Read only when a paper sweep is wanted, so that `--sweep model` needs no scenes folder.
  std::optional<Scene> paper;
  double paper_load = 0.0;
  auto paper_config = [&](const std::string& sweep, int side, std::pair<int, int> res,
                          ShadowMode shadows, std::vector<LmmSetting> lmm) {
    Config c;
    c.sweep = sweep;
    if (!paper) {
      const Timer timer;
      paper = load_scene((std::filesystem::path(o.scenes_dir) / "spheres.json").string());
      paper_load = timer.seconds();
    }
    c.scene = at_resolution(with_light_grid(*paper, side), res);
    c.label = c.scene.name;
    c.size = c.scene.lights.size();
    c.load_s = paper_load;
    c.shadows = shadows;
    c.lmm = std::move(lmm);
    return c;
  };
  const std::vector<LmmSetting> one{{p.step, 1.5}};
  if (wanted("lights"))
    for (int side : p.light_grid_sides)
      out.push_back(paper_config("lights", side, p.base_resolution, ShadowMode::Straight, one));
  if (wanted("refracted"))
    for (int side : p.refracted_grid_sides)
      out.push_back(paper_config("refracted", side, p.base_resolution, ShadowMode::Refracted, one));
  if (wanted("resolution"))
    for (const auto& res : p.resolutions)
      out.push_back(paper_config("resolution", 4, res, ShadowMode::Straight, one));
  if (wanted("frontier")) {
    std::vector<LmmSetting> settings;
    // Both of Psi's weights at every (h, kl): the paper's mean and the smooth kernel.
    for (PsiWeight weight : {PsiWeight::Mean, PsiWeight::Smooth})
      for (double h : p.frontier_steps)
        for (double kl : p.frontier_kls) settings.push_back({h, kl, weight});
    out.push_back(paper_config("frontier", 4, p.base_resolution, ShadowMode::Straight, settings));
  }
  // The representative configurations, whose images go into contact sheets: the most lights of
  // each shadow mode (the sweeps list them in growing order).
  for (const char* sweep : {"lights", "refracted"})
    for (auto it = out.rbegin(); it != out.rend(); ++it)
      if (it->sweep == sweep) {
        it->sheet = true;
        break;
      }
  auto generated = [&](const std::string& sweep, size_t n, int lights, std::pair<int, int> res,
                       GeneratedKind kind = GeneratedKind::SphereField) {
    // Named by kind, size and lights: the target and the triangles sweep share a size.
    const std::string prefix = kind == GeneratedKind::SphereField
                                   ? std::string("spheres")
                                   : std::string(generated_kind_name(kind));
    const GeneratedScene g =
        write_generated_scene(o.work_dir + "/scenes", kind, n, lights,
                              fmt::format("{}_{}_{}_lights", prefix, n, lights));
    Config c;
    c.sweep = sweep;
    c.scene_file = g.scene_path;
    c.resolution = res;
    c.size = g.triangles;
    c.label = fs_stem(g.scene_path);
    // A step fixed against the unit spheres rather than the scene's own 1/100 of the diagonal,
    // which grows with the field and would blur the big scenes more than the small ones.
    c.lmm = {{p.triangle_step, 1.5}};
    return c;
  };
  if (wanted("triangles"))
    for (size_t n : p.triangles)
      out.push_back(generated("triangles", n, p.triangle_lights, p.base_resolution));
  if (p.model && wanted("model")) {
    const std::string missing = missing_file(o.model_scene);
    if (!missing.empty()) {
      notes.push_back("model sweep skipped: " + missing +
                      " not found (Debian's assimp-testmodels installs the Wuson model)");
    } else {
      Config c;
      c.sweep = "model";
      const Timer load;
      c.scene = at_resolution(load_scene(o.model_scene), p.base_resolution);
      c.load_s = load.seconds();
      c.label = c.scene.name;
      c.size = c.scene.triangle_count();
      // The scene's own step: chosen for the model's features, not for the unit spheres.
      const LightMeshSettings& own = c.scene.integrator.light_mesh;
      c.lmm = {{resolved_step(own, c.scene.bounds()), own.radius_factor}};
      c.sheet = true;
      out.push_back(std::move(c));
    }
  }
  if (p.target && wanted("target")) {
    out.push_back(generated("target", 1000000, 256, {1920, 1080}));
    out.back().sheet = true;
  }
  // The same target seen close: few spheres of many triangles fill the frame, so that many
  // pixels share each lattice point (the far view's lattice has about one per lit pixel). Unit
  // spheres again, so the same step.
  if (p.target && wanted("target_closeup")) {
    out.push_back(
        generated("target_closeup", 1000000, 256, {1920, 1080}, GeneratedKind::CloseUpSpheres));
    out.back().sheet = true;
  }
  return out;
}

}  // namespace

BenchPreset parse_bench_preset(const std::string& name) {
  if (name == "test") return BenchPreset::Test;
  if (name == "quick") return BenchPreset::Quick;
  if (name == "full") return BenchPreset::Full;
  throw UsageError("unknown bench preset '" + name + "' (expected test, quick or full)");
}

std::vector<std::string> bench_sweep_names() {
  return {"lights", "refracted", "resolution", "frontier", "triangles", "model", "target",
          "target_closeup"};
}

BenchResult run_bench(const BenchOptions& options) {
  const auto names = bench_sweep_names();
  for (const std::string& s : options.sweeps)
    if (std::find(names.begin(), names.end(), s) == names.end()) {
      std::string known;
      for (const std::string& n : names) known += (known.empty() ? "" : ", ") + n;
      throw UsageError("unknown sweep '" + s + "' (known: " + known + ")");
    }
  const Plan plan = plan_for(options.preset);
  const int repeats = options.repeats > 0 ? options.repeats : plan.repeats;
  BenchResult result;
  const std::vector<Config> all = configs(options, plan, result.notes);
  for (size_t i = 0; i < all.size(); ++i) {
    const Config c = all[i].loaded();
    if (options.progress)
      options.progress(fmt::format("[{}/{}] {} {} {}x{} {} ({} LMM settings, {} runs each)", i + 1,
                                   all.size(), c.sweep, c.label, c.scene.camera.width,
                                   c.scene.camera.height, to_string(c.shadows), c.lmm.size(),
                                   repeats));
    run_config(c, repeats, options, result);
  }
  if (options.limits && options.preset != BenchPreset::Test) {
    // The ceiling for the renderer's rates: the raw passes on the scenes with the most rays.
    const Config* targets[2] = {nullptr, nullptr};
    for (const Config& c : all) {
      if (c.sweep == "lights" && (!targets[0] || c.size > targets[0]->size)) targets[0] = &c;
      if (c.sweep == "triangles" && (!targets[1] || c.size > targets[1]->size)) targets[1] = &c;
    }
    for (const Config* target : targets) {
      if (!target) continue;
      if (options.progress) options.progress("raw Embree limit on " + target->label);
      const Config c = target->loaded();
      RawThroughputOptions raw;
      raw.seconds_per_kind = 0.5;
      for (const RawThroughputResult& r : measure_raw_throughput(c.scene, raw).results)
        result.limits.push_back({c.label, r.kind, r.method, r.mrays_per_second()});
    }
  }
  return result;
}

uint64_t peak_rss_bytes() {
  std::ifstream status("/proc/self/status");
  for (std::string line; std::getline(status, line);)
    if (line.rfind("VmHWM:", 0) == 0) return uint64_t(std::stoull(line.substr(6))) * 1024u;
  rusage usage{};
  if (getrusage(RUSAGE_SELF, &usage) != 0) return 0;
  return uint64_t(usage.ru_maxrss) * 1024u;  // kilobytes on Linux
}

void reset_peak_rss() {
  // "5" resets the peak resident set size (VmHWM) to the current one (Linux 4.0 and later).
  std::ofstream clear("/proc/self/clear_refs");
  if (clear) clear << "5";
}

}  // namespace lmm
