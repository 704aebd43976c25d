#include "integrators/rrta.h"

#include <vector>

#include "core/error.h"

namespace lmm {

namespace {

// Below this many lights a shading point's shadow rays go one by one; above, as one batch
// (Embree streams beat single rays once there are enough of them to fill its packets).
constexpr size_t kBatchShadowRaysFrom = 8;

class RrtaIntegrator final : public Integrator {
 public:
  RrtaIntegrator(const Scene& scene, const RayTracer& tracer) : lighting_(scene, tracer) {}
  std::string name() const override { return "rrta"; }
  const DirectLighting& direct_lighting() const override { return lighting_; }

 private:
  ShadowRayLighting lighting_;
};

}  // namespace

ShadowRayLighting::ShadowRayLighting(const Scene& scene, const RayTracer& tracer)
    : scene_(scene), tracer_(tracer), lights_(scene.lights) {}

Rgb ShadowRayLighting::shade(const ShadingPoint& sp, RenderCounters& counters) const {
  if (reflects_no_direct_light(*sp.material)) return {};
  const size_t n_lights = scene_.lights.size();
  thread_local std::vector<double> visibility;
  thread_local std::vector<Segment> segments;
  thread_local std::vector<uint32_t> light_of;
  thread_local std::vector<float> batch;
  visibility.assign(n_lights, 0.0);
  segments.clear();
  light_of.clear();
  // Shadow rays only towards lights in front of the shaded side: Q is zero for the others.
  for (size_t i = 0; i < n_lights; ++i) {
    const Vec3 to_light = scene_.lights[i].position - sp.surface.position;
    if (dot(to_light, sp.normal) <= 0.0) continue;
    segments.push_back({sp.surface.spawn_point(to_light), scene_.lights[i].position});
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
  return weighted_local_illumination(sp, lights_, visibility);
}

std::unique_ptr<Integrator> make_rrta_integrator(const Scene& scene, const RayTracer& tracer,
                                                 const IntegratorSettings& settings) {
  if (settings.shadows == ShadowMode::Refracted)
    throw UsageError(
        "--shadows refracted is not implemented yet: RRTA renders shadow rays in 'straight' mode "
        "only (refracted light paths are tracked as issue 4)");
  return std::make_unique<RrtaIntegrator>(scene, tracer);
}

}  // namespace lmm
