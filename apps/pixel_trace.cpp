#include "apps/pixel_trace.h"

#include <fmt/format.h>

#include <cstdio>
#include <string>

#include "integrators/shading.h"
#include "integrators/trace_observer.h"

namespace lmm {

namespace {

std::string vec(const Vec3& v) { return fmt::format("({:.6g}, {:.6g}, {:.6g})", v.x, v.y, v.z); }
std::string rgb(const Rgb& c) { return fmt::format("({:.6g}, {:.6g}, {:.6g})", c.r, c.g, c.b); }

const char* kind_name(RayKind kind) {
  switch (kind) {
    case RayKind::Camera:
      return "camera";
    case RayKind::Reflection:
      return "reflection";
    case RayKind::Refraction:
      return "refraction";
  }
  return "?";
}

// The tree as text, indented by depth; a new sample starts at each camera ray.
class TreePrinter final : public TraceObserver {
 public:
  TreePrinter(const Scene& scene, int samples) : scene_(scene), samples_(samples) {}

  void on_hit(const TraceHit& hit) override {
    start(hit.depth);
    const ShadingPoint& sp = *hit.point;
    const std::string pad = indent(hit.depth);
    text_ += fmt::format("{}depth {} {} ray from {} dir {} (weight {:.6g})\n", pad, hit.depth,
                         kind_name(hit.kind), vec(hit.origin), vec(hit.direction), hit.weight);
    text_ += fmt::format("{}  hit {} normal {} material \"{}\"\n", pad, vec(sp.surface.position),
                         vec(sp.normal), hit.material);
    text_ += fmt::format("{}  ambient {} direct {}", pad, rgb(hit.ambient), rgb(hit.direct));
    const ShadeExplanation& e = hit.explanation;
    if (e.interpolation_set)
      text_ += *e.interpolation_set == 0
                   ? std::string(" (light mesh: empty interpolation set, shadow rays)")
                   : fmt::format(" (light mesh: m = {})", *e.interpolation_set);
    text_ += "\n";
    for (const LightTerm& t : e.lights) {
      const PointLight& light = scene_.lights[t.light];
      text_ += fmt::format("{}  light {} at {}: Q {} visibility {:.6g}", pad, t.light,
                           vec(light.position), rgb(t.q), t.visibility);
      if (t.paths) text_ += fmt::format(" ({} refracted paths)", *t.paths);
      if (t.interpolated) text_ += fmt::format(" interpolated {:.6g}", *t.interpolated);
      if (t.interpolated_refracted)
        text_ += fmt::format(" (refracted {:.6g})", *t.interpolated_refracted);
      text_ += fmt::format(" -> {}\n", rgb(t.contribution));
    }
    if (!e.note.empty()) text_ += fmt::format("{}  note: {}\n", pad, e.note);
  }

  void on_miss(const TraceMiss& miss) override {
    start(miss.depth);
    text_ += fmt::format("{}depth {} {} ray from {} dir {} (weight {:.6g}) misses: background {}\n",
                         indent(miss.depth), miss.depth, kind_name(miss.kind), vec(miss.origin),
                         vec(miss.direction), miss.weight, rgb(miss.background));
  }

  const std::string& text() const { return text_; }

 private:
  void start(int depth) {
    if (depth != 1 || samples_ == 1) return;
    text_ += fmt::format("sample {}\n", sample_++);
  }
  std::string indent(int depth) const { return std::string(size_t(2 * (depth - 1)), ' '); }

  const Scene& scene_;
  const int samples_;
  int sample_ = 0;
  std::string text_;
};

}  // namespace

void print_pixel_trace(const Scene& scene, RenderJobOptions job, int x, int y) {
  TreePrinter printer(scene, scene.render.samples_per_pixel);
  job.tiles.observer = &printer;
  job.tiles.window = {x, x + 1, y, y + 1};
  const RenderJobResult result = run_render_job(scene, scene.integrator, job);
  const Rgb value = result.image.rgb(0, 0);
  std::printf("pixel (%d, %d) of %dx%d, %s, %s shadows, %d spp: %s\n", x, y, scene.camera.width,
              scene.camera.height, scene.integrator.method == RenderMethod::Lmm ? "lmm" : "rrta",
              std::string(to_string(scene.integrator.shadows)).c_str(),
              scene.render.samples_per_pixel, rgb(value).c_str());
  std::fputs(printer.text().c_str(), stdout);
}

}  // namespace lmm
