#pragma once
// The direct light a method delivers to a disc of a surface: the integral of the direct-lighting
// term over the disc, summed on a regular grid of surface points. A measure that does not depend
// on a camera, for comparing methods on a caustic: the flux of LMM's interpolated values against
// RRTA's point samples (tests/integrators/caustic_flux_test.cpp, apps/flux_main.cpp).

#include "accel/ray_tracer.h"
#include "core/scene.h"
#include "integrators/integrator.h"

namespace lmm {

struct FluxDisc {
  Vec3 centre;               // on (or just off) the measured surface
  Vec3 normal{0, 1, 0};      // unit; the side the surface is seen and lit from
  double radius = 1.0;
  int samples_per_radius = 64;  // grid points per radius along each axis of the disc's plane
};

struct SurfaceFlux {
  double flux = 0.0;      // sum of the grey (mean of R, G, B) direct light times the cell area
  uint64_t points = 0;    // grid points inside the disc that hit a surface
  uint64_t missed = 0;    // grid points inside the disc whose probe ray hit nothing
};

// Integrates `lighting` over the disc: each grid point is found by a ray along -normal from
// 1e-3 radius above the disc's plane, shaded as seen from above. Deterministic for any thread count.
SurfaceFlux integrate_direct_light(const Scene& scene, const RayTracer& tracer,
                                   const DirectLighting& lighting, const FluxDisc& disc);

}  // namespace lmm
