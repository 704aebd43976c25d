#pragma once
// RRTA: Whitted's recursive ray tracing with point-light shadow rays. In `straight` mode V(i,P)
// is the product of kt over the surfaces crossed by the segment P -> light (formula 1); in
// `refracted` mode every light path refracted by semitransparent surfaces counts (formula 3).

#include <memory>

#include "integrators/integrator.h"
#include "integrators/light_paths/light_paths.h"

namespace lmm {

// Shadow rays towards every light: straight-segment transmittance, or with a path finder the sum
// over refracted paths of V(i,j,P) * Q'(i,j,P) (Q' seen along the last segment, at the path's
// length). Also the light mesh's fallback when an interpolation set is empty.
class ShadowRayLighting final : public DirectLighting {
 public:
  // scene, tracer and paths (if given) must outlive this object.
  // light_samples > 0 (and below the number of lights): K shadow queries per shading point to
  // lights drawn by their unshadowed contribution (integrators/light_sampling.h).
  ShadowRayLighting(const Scene& scene, const RayTracer& tracer,
                    const LightPathFinder* paths = nullptr,
                    CausticWeight weight = CausticWeight::Paper, int light_samples = 0);
  Rgb shade(const ShadingPoint& point, RenderCounters& counters) const override;
  void explain(const ShadingPoint& point, ShadeExplanation& out) const override;
  // Only the physical weight of refracted paths averages over the footprint.
  bool reads_footprint() const override {
    return paths_ != nullptr && weight_ == CausticWeight::Physical;
  }

 private:
  Rgb shade_refracted(const ShadingPoint& point, RenderCounters& counters) const;
  // The draw's weight per light (light_sampling.h), or empty when every light is traced.
  std::span<const double> selection(const ShadingPoint& point) const;

  const Scene& scene_;
  const RayTracer& tracer_;
  const LightPathFinder* paths_;
  CausticWeight weight_;
  int light_samples_;
  LightTable lights_;
};

std::unique_ptr<Integrator> make_rrta_integrator(const Scene& scene, const RayTracer& tracer,
                                                 const IntegratorSettings& settings,
                                                 const IntegratorContext& context);

}  // namespace lmm
