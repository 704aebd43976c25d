#include "integrators/rrta.h"

#include <array>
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
    : scene_(scene), tracer_(tracer) {}

Rgb ShadowRayLighting::shade(const ShadingPoint& sp, RenderCounters& counters) const {
  const size_t n_lights = scene_.lights.size();
  Rgb sum;
  if (n_lights < kBatchShadowRaysFrom) {
    for (const PointLight& light : scene_.lights) {
      const Vec3 to_light = light.position - sp.surface.position;
      const double distance = length(to_light);
      const Vec3 l = to_light / distance;
      const Rgb q = local_illumination(sp, light, l, distance);
      if (q.is_black()) continue;
      ++counters.shadow_rays;
      const double v = tracer_.transmittance({sp.surface.spawn_point(l), light.position});
      if (v > 0.0) sum += q * v;
    }
    return sum;
  }
  thread_local std::vector<Segment> segments;
  thread_local std::vector<Rgb> terms;
  thread_local std::vector<float> visibility;
  segments.clear();
  terms.clear();
  for (const PointLight& light : scene_.lights) {
    const Vec3 to_light = light.position - sp.surface.position;
    const double distance = length(to_light);
    const Vec3 l = to_light / distance;
    const Rgb q = local_illumination(sp, light, l, distance);
    if (q.is_black()) continue;
    segments.push_back({sp.surface.spawn_point(l), light.position});
    terms.push_back(q);
  }
  visibility.resize(segments.size());
  tracer_.transmittance(segments, visibility);
  counters.shadow_rays += segments.size();
  for (size_t i = 0; i < segments.size(); ++i)
    if (visibility[i] > 0.0f) sum += terms[i] * double(visibility[i]);
  return sum;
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
