#pragma once
// LMM: the light meshes method (sections 3 and 5 of the method document). Point-light
// visibility is precomputed on the lattice points near surfaces (formula 4) and interpolated at
// every shading point of the Whitted tree by algorithm Psi (formula 5), with RRTA's shadow rays
// as the fallback where the interpolation set is empty.

#include <memory>
#include <optional>
#include <span>

#include "integrators/integrator.h"
#include "integrators/rrta.h"
#include "lightmesh/light_mesh.h"

namespace lmm {

class LightMeshLighting final : public DirectLighting {
 public:
  // All must outlive this object. With `paths` (refracted mode) the fallback for an empty
  // interpolation set is formula (3) instead of (1). `psi_weight`: how Psi averages its set.
  LightMeshLighting(const Scene& scene, const RayTracer& tracer, const LightMesh& mesh,
                    const LightPathFinder* paths = nullptr,
                    CausticWeight weight = CausticWeight::Paper,
                    PsiWeight psi_weight = PsiWeight::Smooth);
  Rgb shade(const ShadingPoint& point, RenderCounters& counters) const override;
  // Each light's exact visibility (the shadow rays') beside the light mesh's interpolated value.
  void explain(const ShadingPoint& point, ShadeExplanation& out) const override;
  // Psi reads positions and normals; only the shadow-ray fallback may read the footprint.
  bool reads_footprint() const override { return fallback_.reads_footprint(); }

 private:
  Rgb shade_with_arrival_directions(const ShadingPoint& point, std::span<const double> means) const;

  const Scene& scene_;
  const RayTracer& tracer_;
  const LightMesh& mesh_;
  ShadowRayLighting fallback_;
  LightTable lights_;
  InterpolationOptions psi_options_;
};

std::unique_ptr<Integrator> make_lmm_integrator(const Scene& scene, const RayTracer& tracer,
                                                const IntegratorSettings& settings,
                                                const IntegratorContext& context);

}  // namespace lmm
