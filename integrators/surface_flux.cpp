#include "integrators/surface_flux.h"

#include <tbb/parallel_for.h>

#include <vector>

#include "core/error.h"
#include "integrators/shading.h"

namespace lmm {

SurfaceFlux integrate_direct_light(const Scene& scene, const RayTracer& tracer,
                                   const DirectLighting& lighting, const FluxDisc& disc) {
  if (!(disc.radius > 0.0) || disc.samples_per_radius < 1)
    throw UsageError("flux disc needs a positive radius and at least one sample per radius");
  const Vec3 n = normalize(disc.normal);
  // Any unit vector not along n spans the disc's plane with it.
  const Vec3 helper = std::abs(n.x) < 0.9 ? Vec3{1, 0, 0} : Vec3{0, 1, 0};
  const Vec3 u = normalize(cross(helper, n));
  const Vec3 v = cross(n, u);
  const int side = 2 * disc.samples_per_radius;
  const double cell = disc.radius / disc.samples_per_radius;
  // Just above the plane, so that nothing resting on the surface (a ball touching the floor)
  // stands between the probe's origin and the surface.
  const double lift = 1e-3 * disc.radius;
  // One sum per grid row, added in row order afterwards: the total does not depend on threads.
  std::vector<SurfaceFlux> rows(static_cast<size_t>(side));
  tbb::parallel_for(0, side, [&](int row) {
    RenderCounters counters;
    SurfaceFlux& sum = rows[size_t(row)];
    const double b = (row + 0.5) * cell - disc.radius;
    for (int column = 0; column < side; ++column) {
      const double a = (column + 0.5) * cell - disc.radius;
      if (a * a + b * b > disc.radius * disc.radius) continue;
      const Ray probe{disc.centre + u * a + v * b + n * lift, -n};
      const SurfaceHit hit = tracer.intersect(probe);
      if (!hit.hit) {
        ++sum.missed;
        continue;
      }
      ShadingPoint sp = make_shading_point(scene, probe, hit);
      sp.footprint = {u * cell, v * cell};  // the grid cell the point stands for
      const Rgb light = lighting.shade(sp, counters);
      sum.flux += (light.r + light.g + light.b) / 3.0;
      ++sum.points;
    }
  });
  SurfaceFlux total;
  for (const SurfaceFlux& r : rows) {
    total.flux += r.flux;
    total.points += r.points;
    total.missed += r.missed;
  }
  total.flux *= cell * cell;
  return total;
}

}  // namespace lmm
