#include "integrators/rrta.h"

#include <algorithm>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "core/error.h"
#include "integrators/light_path_setup.h"
#include "integrators/light_sampling.h"

namespace lmm {

namespace {

// Below this many lights a shading point's shadow rays go one by one; above, as one batch
// (Embree streams beat single rays once there are enough of them to fill its packets).
constexpr size_t kBatchShadowRaysFrom = 8;

class RrtaIntegrator final : public Integrator {
 public:
  RrtaIntegrator(const Scene& scene, const RayTracer& tracer, const IntegratorSettings& settings,
                 const IntegratorContext& context)
      : scene_(scene), tracer_(tracer), settings_(settings), context_(context) {
    // Straight shadows need no preparation; refracted ones need the path finder first.
    if (settings_.shadows == ShadowMode::Straight)
      lighting_.emplace(scene_, tracer_, nullptr, settings_.caustic_weight,
                        settings_.light_samples);
  }
  std::string name() const override { return "rrta"; }
  void record_settings(SettingsRecord& record) const override {
    // 0: every light (also when K is at least the number of lights).
    const bool sampled = size_t(settings_.light_samples) < scene_.lights.size();
    record.set("light_samples", sampled ? settings_.light_samples : 0);
  }

  void prepare(Stats& stats) override {
    if (settings_.shadows == ShadowMode::Refracted)
      paths_ = prepare_light_paths(scene_, tracer_, settings_, context_, stats);
    lighting_.emplace(scene_, tracer_, paths_.get(), settings_.caustic_weight,
                      settings_.light_samples);
  }

  const DirectLighting& direct_lighting() const override {
    if (!lighting_)
      throw Error("internal: refracted RRTA was used before prepare() built its path finder");
    return *lighting_;
  }

 private:
  const Scene& scene_;
  const RayTracer& tracer_;
  IntegratorSettings settings_;
  IntegratorContext context_;
  std::unique_ptr<LightPathFinder> paths_;
  std::optional<ShadowRayLighting> lighting_;
};

}  // namespace

ShadowRayLighting::ShadowRayLighting(const Scene& scene, const RayTracer& tracer,
                                     const LightPathFinder* paths, CausticWeight weight,
                                     int light_samples)
    : scene_(scene),
      tracer_(tracer),
      paths_(paths),
      weight_(weight),
      // Sampling at least as many lights as there are is tracing them all, exactly.
      light_samples_(size_t(std::max(light_samples, 0)) < scene.lights.size() ? light_samples : 0),
      lights_(scene.lights) {}

std::span<const double> ShadowRayLighting::selection(const ShadingPoint& sp) const {
  if (light_samples_ == 0) return {};
  thread_local std::vector<double> drawn;
  drawn.resize(scene_.lights.size());
  draw_lights(sp, scene_.lights, light_samples_, drawn);
  return drawn;
}

Rgb ShadowRayLighting::shade_refracted(const ShadingPoint& sp, RenderCounters& counters) const {
  thread_local std::vector<LightPath> found;
  const Timer timer;
  // The receiver just off the surface on the shaded side, so that the surface itself does not
  // end the last segment a rounding error early.
  const Vec3 x = sp.surface.spawn_point(sp.geometric_normal);
  thread_local std::vector<double> weights, factors;
  const std::span<const double> drawn = selection(sp);
  Rgb sum;
  for (size_t i = 0; i < scene_.lights.size(); ++i) {
    if (!drawn.empty() && drawn[i] == 0.0) continue;
    const double drawn_weight = drawn.empty() ? 1.0 : drawn[i];
    found.clear();
    paths_->find(x, i, found, counters.paths);
    weights.resize(found.size());
    for (size_t k = 0; k < found.size(); ++k) weights[k] = found[k].weight(weight_);
    // A pixel's caustic is its footprint's mean, not its centre's sample of a singular density.
    if (weight_ == CausticWeight::Physical && !sp.footprint.empty()) {
      const Vec3 axes[2] = {sp.footprint.u, sp.footprint.v};
      factors.resize(found.size());
      footprint_mean_factors(*paths_, x, i, axes, found, factors, counters.paths);
      for (size_t k = 0; k < found.size(); ++k) weights[k] *= factors[k];
    }
    for (size_t k = 0; k < found.size(); ++k) {
      if (!(weights[k] > 0.0)) continue;
      const LightPath& path = found[k];
      sum += local_illumination(sp, scene_.lights[i], -path.arrival_direction, path.length) *
             (weights[k] * drawn_weight);
    }
  }
  counters.path_search_ns += uint64_t(timer.nanoseconds());
  return sum;
}

Rgb ShadowRayLighting::shade(const ShadingPoint& sp, RenderCounters& counters) const {
  if (reflects_no_direct_light(*sp.material)) return {};
  if (paths_) return shade_refracted(sp, counters);
  const size_t n_lights = scene_.lights.size();
  thread_local std::vector<double> visibility;
  thread_local std::vector<Segment> segments;
  thread_local std::vector<uint32_t> light_of;
  thread_local std::vector<float> batch;
  visibility.assign(n_lights, 0.0);
  segments.clear();
  light_of.clear();
  const std::span<const double> drawn = selection(sp);
  // Shadow rays only towards lights in front of the shaded side (Q is zero for the others), and
  // when sampling, only towards the lights drawn.
  for (size_t i = 0; i < n_lights; ++i) {
    if (!drawn.empty() && drawn[i] == 0.0) continue;
    const Vec3 to_light = scene_.lights[i].position - sp.surface.position;
    if (dot(to_light, sp.normal) <= 0.0) continue;
    const Vec3 from = sp.surface.spawn_point(to_light);
    segments.push_back({from, shadow_segment_end(from, scene_.lights[i].position)});
    light_of.push_back(uint32_t(i));
  }
  counters.shadow_rays += segments.size();
  if (segments.size() < kBatchShadowRaysFrom) {
    for (size_t k = 0; k < segments.size(); ++k)
      visibility[light_of[k]] = tracer_.transmittance(segments[k]);
  } else {
    batch.resize(segments.size());
    tracer_.transmittance(segments, batch);
    for (size_t k = 0; k < segments.size(); ++k) visibility[light_of[k]] = double(batch[k]);
  }
  if (!drawn.empty())
    for (size_t i = 0; i < n_lights; ++i) visibility[i] *= drawn[i];
  return weighted_local_illumination(sp, lights_, visibility);
}

void ShadowRayLighting::explain(const ShadingPoint& sp, ShadeExplanation& out) const {
  if (light_samples_ > 0)
    out.note = "every light is shown; the render traces " + std::to_string(light_samples_) +
               " drawn by their unshadowed contribution";
  if (paths_ && weight_ == CausticWeight::Physical && !sp.footprint.empty())
    out.note =
        "the render weighs each path by its mean over the pixel's footprint; shown: at "
        "the point";
  const bool dark = reflects_no_direct_light(*sp.material);
  const Vec3 receiver = sp.surface.spawn_point(sp.geometric_normal);
  std::vector<LightPath> found;
  LightPathCounters counters;
  for (size_t i = 0; i < scene_.lights.size(); ++i) {
    const PointLight& light = scene_.lights[i];
    LightTerm term;
    term.light = i;
    const Vec3 to_light = light.position - sp.surface.position;
    const double distance = length(to_light);
    term.q = local_illumination(sp, light, to_light / distance, distance);
    if (paths_) {
      found.clear();
      paths_->find(receiver, i, found, counters);
      term.paths = int(found.size());
      for (const LightPath& path : found) {
        const double w = path.weight(weight_);
        term.visibility += w;
        if (w > 0.0)
          term.contribution +=
              local_illumination(sp, light, -path.arrival_direction, path.length) * w;
      }
    } else if (dot(to_light, sp.normal) > 0.0) {
      const Vec3 from = sp.surface.spawn_point(to_light);
      term.visibility = tracer_.transmittance({from, shadow_segment_end(from, light.position)});
      term.contribution = term.q * term.visibility;
    }
    if (dark) term.contribution = {};
    out.lights.push_back(term);
  }
}

std::unique_ptr<Integrator> make_rrta_integrator(const Scene& scene, const RayTracer& tracer,
                                                 const IntegratorSettings& settings,
                                                 const IntegratorContext& context) {
  return std::make_unique<RrtaIntegrator>(scene, tracer, settings, context);
}

}  // namespace lmm
