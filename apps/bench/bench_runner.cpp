#include "apps/bench/bench_runner.h"

#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <sys/resource.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "accel/raw_throughput.h"
#include "core/error.h"
#include "core/image_compare.h"
#include "core/mesh_generator.h"
#include "core/scene_loader.h"
#include "core/stats.h"
#include "integrators/render_job.h"

namespace lmm {

namespace {

struct LmmSetting {
  double step, kl;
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
  // The target configuration (full preset): 1M triangles, 256 lights, 1080p.
  bool target = false;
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
  RenderJobOptions job;
  job.method = method;
  job.integrator.shadows = c.shadows;
  if (s) job.light_mesh = LightMeshSettings{s->step, s->kl};
  return run_render_job(c.scene, job);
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

void run_config(const Config& c, int repeats, std::vector<BenchRow>& rows) {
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
    rows.push_back(row_of(c, "lmm", &c.lmm[i], lmm[i], &rrta.last.image));
}

std::vector<Config> configs(const BenchOptions& o, const Plan& p) {
  const auto wanted = [&](const std::string& sweep) {
    return o.sweeps.empty() || std::find(o.sweeps.begin(), o.sweeps.end(), sweep) != o.sweeps.end();
  };
  std::vector<Config> out;
  const Timer timer;
  const Scene paper = load_scene((std::filesystem::path(o.scenes_dir) / "spheres.json").string());
  const double paper_load = timer.seconds();
  auto paper_config = [&](const std::string& sweep, int side, std::pair<int, int> res,
                          ShadowMode shadows, std::vector<LmmSetting> lmm) {
    Config c;
    c.sweep = sweep;
    c.scene = at_resolution(with_light_grid(paper, side), res);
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
    for (double h : p.frontier_steps)
      for (double kl : p.frontier_kls) settings.push_back({h, kl});
    out.push_back(paper_config("frontier", 4, p.base_resolution, ShadowMode::Straight, settings));
  }
  auto generated = [&](const std::string& sweep, size_t n, int lights, std::pair<int, int> res) {
    // Named by size and lights: the target and the triangles sweep share a size.
    const GeneratedScene g =
        write_generated_scene(o.work_dir + "/scenes", GeneratedKind::SphereField, n, lights,
                              fmt::format("spheres_{}_{}_lights", n, lights));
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
  if (p.target && wanted("target"))
    out.push_back(generated("target", 1000000, 256, {1920, 1080}));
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
  return {"lights", "refracted", "resolution", "frontier", "triangles", "target"};
}

BenchResult run_bench(const BenchOptions& options) {
  for (const std::string& s : options.sweeps) {
    const auto names = bench_sweep_names();
    if (std::find(names.begin(), names.end(), s) == names.end())
      throw UsageError("unknown sweep '" + s +
                       "' (known: lights, refracted, resolution, frontier, triangles, target)");
  }
  const Plan plan = plan_for(options.preset);
  const int repeats = options.repeats > 0 ? options.repeats : plan.repeats;
  BenchResult result;
  std::vector<BenchRow>& rows = result.rows;
  const std::vector<Config> all = configs(options, plan);
  for (size_t i = 0; i < all.size(); ++i) {
    const Config c = all[i].loaded();
    if (options.progress)
      options.progress(fmt::format("[{}/{}] {} {} {}x{} {} ({} LMM settings, {} runs each)", i + 1,
                                   all.size(), c.sweep, c.label, c.scene.camera.width,
                                   c.scene.camera.height, to_string(c.shadows), c.lmm.size(),
                                   repeats));
    run_config(c, repeats, rows);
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

void write_limits_csv(const std::string& path, const std::vector<BenchLimit>& limits) {
  std::ofstream out(path);
  if (!out) throw IoError("cannot write " + path);
  out << "scene,kind,method,mrays_per_s\n";
  for (const BenchLimit& l : limits)
    out << fmt::format("{},{},{},{:.6g}\n", l.scene, l.kind, l.method, l.mrays_per_s);
}

std::vector<BenchLimit> read_limits_csv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw IoError("cannot read " + path);
  std::string line;
  std::getline(in, line);
  std::vector<BenchLimit> out;
  int number = 1;
  while (std::getline(in, line)) {
    ++number;
    // The method may hold commas ("M=256, kt filter"): scene and kind first, rate last.
    const size_t a = line.find(','), b = line.find(',', a + 1), z = line.rfind(',');
    if (a == std::string::npos || b == std::string::npos || z <= b)
      throw Error(fmt::format("{}:{}: expected scene,kind,method,mrays_per_s", path, number));
    try {
      out.push_back({line.substr(0, a), line.substr(a + 1, b - a - 1),
                     line.substr(b + 1, z - b - 1), std::stod(line.substr(z + 1))});
    } catch (const std::exception&) {
      throw Error(fmt::format("{}:{}: bad rate", path, number));
    }
  }
  return out;
}

namespace {

const char* kColumns =
    "sweep,scene,method,shadows,triangles,lights,width,height,step,kl,load_s,build_s,"
    "preprocess_s,render_s,total_s,rays,segments,rmse,rel_mse,psnr_db,max_err,peak_rss_bytes,"
    "repeats,intersect_rays,shadow_rays";

}  // namespace

void write_bench_csv(const std::string& path, const std::vector<BenchRow>& rows) {
  std::ofstream out(path);
  if (!out) throw IoError("cannot write " + path);
  out << kColumns << "\n";
  for (const BenchRow& r : rows)
    out << fmt::format("{},{},{},{},{},{},{},{},{},{},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{},{},"
                       "{:.6g},{:.6g},{:.6g},{:.6g},{},{},{},{}\n",
                       r.sweep, r.scene, r.method, r.shadows, r.triangles, r.lights, r.width,
                       r.height, r.step, r.kl, r.load_s, r.build_s, r.preprocess_s, r.render_s,
                       r.total_s, r.rays, r.segments, r.rmse, r.rel_mse, r.psnr_db, r.max_err,
                       r.peak_rss_bytes, r.repeats, r.intersect_rays, r.shadow_rays);
  if (!out) throw IoError("cannot write " + path);
}

void write_bench_json(const std::string& path, const std::vector<BenchRow>& rows) {
  nlohmann::json list = nlohmann::json::array();
  for (const BenchRow& r : rows) {
    // A PSNR of +inf (identical images) is not JSON: null.
    const nlohmann::json psnr = std::isfinite(r.psnr_db) ? nlohmann::json(r.psnr_db) : nullptr;
    list.push_back({{"sweep", r.sweep}, {"scene", r.scene}, {"method", r.method},
                    {"shadows", r.shadows}, {"triangles", r.triangles}, {"lights", r.lights},
                    {"width", r.width}, {"height", r.height}, {"step", r.step}, {"kl", r.kl},
                    {"load_s", r.load_s}, {"build_s", r.build_s},
                    {"preprocess_s", r.preprocess_s}, {"render_s", r.render_s},
                    {"total_s", r.total_s}, {"rays", r.rays}, {"segments", r.segments},
                    {"rmse", r.rmse}, {"rel_mse", r.rel_mse}, {"psnr_db", psnr},
                    {"max_err", r.max_err}, {"peak_rss_bytes", r.peak_rss_bytes},
                    {"repeats", r.repeats}, {"intersect_rays", r.intersect_rays},
                    {"shadow_rays", r.shadow_rays}});
  }
  std::ofstream out(path);
  if (!out) throw IoError("cannot write " + path);
  out << list.dump(1) << "\n";
}

std::vector<BenchRow> read_bench_csv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw IoError("cannot read " + path);
  std::string line;
  if (!std::getline(in, line) || line != kColumns)
    throw Error(path + ":1: not a bench CSV (expected the header '" + std::string(kColumns) + "')");
  std::vector<BenchRow> rows;
  int number = 1;
  while (std::getline(in, line)) {
    ++number;
    if (line.empty()) continue;
    std::vector<std::string> f;
    std::stringstream ss(line);
    for (std::string cell; std::getline(ss, cell, ',');) f.push_back(cell);
    if (f.size() != 25)
      throw Error(fmt::format("{}:{}: expected 25 columns, found {}", path, number, f.size()));
    try {
      BenchRow r;
      r.sweep = f[0];
      r.scene = f[1];
      r.method = f[2];
      r.shadows = f[3];
      r.triangles = std::stoull(f[4]);
      r.lights = std::stoull(f[5]);
      r.width = std::stoi(f[6]);
      r.height = std::stoi(f[7]);
      r.step = std::stod(f[8]);
      r.kl = std::stod(f[9]);
      r.load_s = std::stod(f[10]);
      r.build_s = std::stod(f[11]);
      r.preprocess_s = std::stod(f[12]);
      r.render_s = std::stod(f[13]);
      r.total_s = std::stod(f[14]);
      r.rays = std::stoull(f[15]);
      r.segments = std::stoull(f[16]);
      r.rmse = std::stod(f[17]);
      r.rel_mse = std::stod(f[18]);
      r.psnr_db = std::stod(f[19]);
      r.max_err = std::stod(f[20]);
      r.peak_rss_bytes = std::stoull(f[21]);
      r.repeats = std::stoi(f[22]);
      r.intersect_rays = std::stoull(f[23]);
      r.shadow_rays = std::stoull(f[24]);
      rows.push_back(std::move(r));
    } catch (const std::exception& e) {
      throw Error(fmt::format("{}:{}: bad number in bench row ({})", path, number, e.what()));
    }
  }
  return rows;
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
