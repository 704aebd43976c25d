#include "apps/bench/bench_runner.h"

#include <fmt/format.h>
#include <sys/resource.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>

#include "accel/raw_throughput.h"
#include "apps/bench/bench_plan.h"
#include "apps/bench/bench_sheets.h"
#include "apps/bench/machine_load.h"
#include "apps/generate/mesh_generator.h"
#include "core/error.h"
#include "core/image_compare.h"
#include "core/json.h"
#include "core/scene_loader.h"
#include "core/shapes.h"
#include "core/stats.h"
#include "integrators/render_job.h"
#include "lightmesh/lattice.h"

namespace lmm {

using namespace bench;

namespace {

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n == 0 ? 0.0 : (n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]));
}

struct Timings {
  std::vector<double> build, preprocess, render, total;
  uint64_t peak_rss = 0;
  double others_cpu = 0.0;
  int reruns = 0;
  RenderJobResult last;
};

// What one row times: a method, its LMM setting (LMM only) and its sampled lights (RRTA only).
struct Run {
  std::string label;  // the row's method: rrta, lmm, lmm-smooth, rrta-sampled
  RenderMethod method = RenderMethod::Rrta;
  const LmmSetting* lmm = nullptr;
  int light_samples = 0;
};

Run rrta_run() { return {"rrta", RenderMethod::Rrta, nullptr, 0}; }
Run lmm_run(const LmmSetting& s) { return {s.method(), RenderMethod::Lmm, &s, 0}; }
Run sampled_run(int k) { return {"rrta-sampled", RenderMethod::Rrta, nullptr, k}; }

IntegratorSettings settings_of(const Config& c, const Run& run) {
  IntegratorSettings settings = c.scene.integrator;
  settings.method = run.method;
  settings.shadows = c.shadows;
  settings.light_samples = run.light_samples;
  if (run.lmm) {
    settings.light_mesh.step = run.lmm->step;
    settings.light_mesh.radius_factor = run.lmm->kl;
    settings.light_mesh.weight = run.lmm->weight;
  }
  return settings;
}

RenderJobResult run_once(const Config& c, const Run& run) {
  reset_peak_rss();
  return run_render_job(c.scene, settings_of(c, run));
}

void record(Timings& t, RenderJobResult r, double others_cpu) {
  t.others_cpu = std::max(t.others_cpu, others_cpu);
  t.build.push_back(r.build_seconds);
  t.preprocess.push_back(r.prepare_seconds);
  t.render.push_back(r.render_seconds);
  t.total.push_back(r.build_seconds + r.prepare_seconds + r.render_seconds);
  t.peak_rss = std::max(t.peak_rss, peak_rss_bytes());
  t.last = std::move(r);
}

// One repetition, run again (a bounded number of times) while other processes took more than
// kDisturbanceLimit of the machine during it.
void timed_run(Timings& t, const Config& c, const Run& run) {
  for (int attempt = 0;; ++attempt) {
    const MachineLoadMeter meter;
    RenderJobResult r = run_once(c, run);
    const double others = meter.others_fraction();
    if (others <= kDisturbanceLimit || attempt == kMaxDisturbedReruns) {
      record(t, std::move(r), others);
      return;
    }
    ++t.reruns;
  }
}

BenchRow row_of(const Config& c, const Run& run, const Timings& t, const Image* reference) {
  BenchRow row;
  row.sweep = c.sweep;
  row.scene = c.label;
  row.method = run.label;
  row.shadows = std::string(to_string(c.shadows));
  row.triangles = c.scene.triangle_count();
  row.lights = c.scene.lights.size();
  row.width = c.scene.camera.width;
  row.height = c.scene.camera.height;
  if (run.lmm) {
    row.step = run.lmm->step;
    row.kl = run.lmm->kl;
  }
  row.light_samples = run.light_samples;
  row.load_s = c.load_s;
  row.build_s = median(t.build);
  row.preprocess_s = median(t.preprocess);
  row.render_s = median(t.render);
  row.total_s = median(t.total);
  const auto spread = [](const std::vector<double>& v, double& lo, double& hi) {
    if (v.empty()) return;
    const auto [a, b] = std::minmax_element(v.begin(), v.end());
    lo = *a;
    hi = *b;
  };
  spread(t.build, row.build_min_s, row.build_max_s);
  spread(t.preprocess, row.preprocess_min_s, row.preprocess_max_s);
  spread(t.render, row.render_min_s, row.render_max_s);
  spread(t.total, row.total_min_s, row.total_max_s);
  row.others_cpu = t.others_cpu;
  row.reruns = t.reruns;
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

// The orbit's frame f of n: the camera turned about the vertical through look_at, over a 60
// degree arc centred on the scene's own view.
Scene frame_of(const Scene& scene, int f, int n) {
  Scene s = scene;
  const double angle = radians(-30.0 + 60.0 * (n > 1 ? double(f) / (n - 1) : 0.5));
  const Vec3 d = scene.camera.eye - scene.camera.look_at;
  const double c = std::cos(angle), sn = std::sin(angle);
  s.camera.eye = scene.camera.look_at + Vec3{c * d.x + sn * d.z, d.y, -sn * d.x + c * d.z};
  return s;
}

// An orbit of c.frames frames by RRTA, and by LMM from one light-mesh cache (written by the
// first frame, read by the others): each row's times are the sums over the frames, its min and
// max the fastest and slowest frame, its error the mean of the frames' RMSE against RRTA's.
void run_frames(const Config& c, const BenchOptions& o, BenchResult& result) {
  const std::string cache = o.work_dir + "/frames_light_mesh.lmmcache";
  std::filesystem::remove(cache);
  std::vector<Image> reference;
  for (const Run& run : {rrta_run(), lmm_run(c.lmm.front())}) {
    Timings frames;
    double rmse_sum = 0.0;
    for (int f = 0; f < c.frames; ++f) {
      Config frame = c;
      frame.scene = frame_of(c.scene, f, c.frames);
      IntegratorSettings settings = settings_of(frame, run);
      if (run.lmm) settings.light_mesh.cache = cache;
      reset_peak_rss();
      const MachineLoadMeter meter;
      RenderJobResult r = run_render_job(frame.scene, settings);
      if (run.lmm)
        rmse_sum += compare_images(r.image, reference[size_t(f)]).rmse;
      else
        reference.push_back(r.image);
      record(frames, std::move(r), meter.others_fraction());
    }
    BenchRow row = row_of(c, run, frames, nullptr);
    const auto sum = [](const std::vector<double>& v) {
      double total = 0.0;
      for (double x : v) total += x;
      return total;
    };
    row.build_s = sum(frames.build);
    row.preprocess_s = sum(frames.preprocess);
    row.render_s = sum(frames.render);
    row.total_s = sum(frames.total);
    row.rmse = run.lmm ? rmse_sum / c.frames : 0.0;
    row.frames = c.frames;
    row.repeats = 1;
    result.rows.push_back(row);
  }
  std::filesystem::remove(cache);
}

void run_config(const Config& c, int repeats, const BenchOptions& o, BenchResult& result) {
  if (c.frames > 0) return run_frames(c, o, result);
  std::vector<BenchRow>& rows = result.rows;
  std::vector<Run> others;
  for (const LmmSetting& s : c.lmm) others.push_back(lmm_run(s));
  for (int k : c.light_samples) others.push_back(sampled_run(k));
  Timings rrta;
  std::vector<Timings> timings(others.size());
  for (int r = 0; r < repeats; ++r) {
    // Interleaved, the order alternating, so that a slow phase of the machine hits both.
    if (r % 2 == 0) timed_run(rrta, c, rrta_run());
    for (size_t i = 0; i < others.size(); ++i) timed_run(timings[i], c, others[i]);
    if (r % 2 == 1) timed_run(rrta, c, rrta_run());
  }
  const size_t first = rows.size();
  rows.push_back(row_of(c, rrta_run(), rrta, &rrta.last.image));
  for (size_t i = 0; i < others.size(); ++i)
    rows.push_back(row_of(c, others[i], timings[i], &rrta.last.image));
  if (c.lmm.empty()) return;
  const BenchRow& r = rows[first];
  const BenchRow& l = rows[first + 1];
  if (c.sheet) {
    std::string warning;
    result.sheets.push_back(
        write_bench_sheet(o.work_dir, r, l, rrta.last.image, timings[0].last.image, &warning)
            .string());
    if (!warning.empty()) result.notes.push_back(result.sheets.back() + ": " + warning);
  }
  if (!c.light_samples.empty()) {
    // The viewer's renders: exact RRTA, default LMM, and the sampling baseline with the most
    // samples that still fits in LMM's time (else the fewest).
    size_t pick = c.lmm.size();
    for (size_t i = c.lmm.size(); i < others.size(); ++i)
      if (rows[first + 1 + i].total_s <= l.total_s) pick = i;
    write_bench_images(o.work_dir, r,
                       {{"rrta", &rrta.last.image},
                        {"lmm", &timings[0].last.image},
                        {"sampled", &timings[pick].last.image}});
  }
}

std::vector<Config> configs(const BenchOptions& o, const Plan& p, std::vector<std::string>& notes) {
  const auto wanted = [&](const std::string& sweep) {
    return o.sweeps.empty() || std::find(o.sweeps.begin(), o.sweeps.end(), sweep) != o.sweeps.end();
  };
  std::vector<Config> out;
  // The paper scene is read only when a paper sweep is wanted, so that `--sweep model` needs no
  // scenes folder.
  ConfigMaker make(o);
  auto paper_config = [&](const std::string& sweep, int side, std::pair<int, int> res,
                          ShadowMode shadows, std::vector<LmmSetting> lmm) {
    return make.paper(sweep, side, res, shadows, std::move(lmm));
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
  // A step fixed against the unit spheres rather than the scene's own 1/100 of the diagonal,
  // which grows with the field and would blur the big scenes more than the small ones.
  auto generated = [&](const std::string& sweep, size_t n, int lights, std::pair<int, int> res,
                       GeneratedKind kind = GeneratedKind::SphereField) {
    return make.generated(sweep, n, lights, res, kind, p.triangle_step);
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
  if (p.target && wanted("target"))
    for (int lights : p.target_lights) {
      out.push_back(generated("target", 1000000, lights, {1920, 1080}));
      out.back().sheet = lights == 256;
    }
  // The same target seen close: few spheres of many triangles fill the frame, so that many
  // pixels share each lattice point (the far view's lattice has about one per lit pixel). Unit
  // spheres again, so the same step.
  if (p.target && wanted("target_closeup"))
    for (int lights : p.target_lights) {
      out.push_back(generated("target_closeup", 1000000, lights, {1920, 1080},
                              GeneratedKind::CloseUpSpheres));
      out.back().sheet = lights == 256;
    }
  // Ten times the triangles: where the needed-point search and the BVH grow with the scene.
  if (p.target && wanted("target_large"))
    for (int lights : p.target_large_lights)
      out.push_back(generated("target_large", 10000000, lights, {1280, 720}));
  add_comparison_configs(make, p, wanted, out, notes);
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
  return {"lights", "refracted",      "resolution",   "frontier", "triangles", "model",
          "target", "target_closeup", "target_large", "compare",  "crossover", "frames"};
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
    // A comparison's own repeats, where its sweep sets them, override the run's.
    const int runs = options.repeats > 0 ? options.repeats : c.repeats > 0 ? c.repeats : repeats;
    if (options.progress)
      options.progress(fmt::format(
          "[{}/{}] {} {} {}x{} {} ({} LMM settings{}, {} {} each)", i + 1, all.size(), c.sweep,
          c.label, c.scene.camera.width, c.scene.camera.height, to_string(c.shadows), c.lmm.size(),
          c.light_samples.empty()
              ? std::string()
              : fmt::format(", {} sampled-light counts", c.light_samples.size()),
          c.frames > 0 ? c.frames : runs, c.frames > 0 ? "frames" : "runs"));
    run_config(c, runs, options, result);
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
