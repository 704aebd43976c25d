#pragma once
// RRTA: Whitted's recursive ray tracing with point-light shadow rays (formula 1). In `straight`
// mode V(i,P) is the product of kt over the surfaces crossed by the segment P -> light.

#include <memory>

#include "integrators/integrator.h"

namespace lmm {

// Shadow rays towards every light, through the tracer's straight-segment transmittance. Also the
// light mesh's fallback when an interpolation set is empty.
class ShadowRayLighting final : public DirectLighting {
 public:
  ShadowRayLighting(const Scene& scene, const RayTracer& tracer);
  Rgb shade(const ShadingPoint& point, RenderCounters& counters) const override;

 private:
  const Scene& scene_;
  const RayTracer& tracer_;
  LightTable lights_;
};

std::unique_ptr<Integrator> make_rrta_integrator(const Scene& scene, const RayTracer& tracer,
                                                 const IntegratorSettings& settings);

}  // namespace lmm
