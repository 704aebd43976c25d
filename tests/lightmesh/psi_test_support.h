#pragma once
// What the tests of algorithm Psi share: shading points as an integrator finds them, Psi written
// out by brute force, and the scene they run on.

#include <algorithm>
#include <random>
#include <vector>

#include "accel/ray_tracer.h"
#include "lightmesh/light_mesh.h"
#include "tests/lightmesh/test_scenes.h"

namespace lmm::psitest {

struct ShadingPoint {
  SurfacePoint sp;
  Vec3 side_normal;  // the geometric normal turned towards the ray that found the point
};

// Surface points as an integrator finds them: hits of rays from random eyes. With `tilt`, the
// side normal leans away from the geometric one as an interpolated shading normal does, so that
// some front points lie behind the surface itself and must be found blocked.
inline std::vector<ShadingPoint> shading_points(const Scene& scene, const RayTracer& tracer,
                                                int count, uint64_t seed, bool tilt = false) {
  std::mt19937_64 rng(seed);
  std::vector<ShadingPoint> out;
  while (int(out.size()) < count) {
    Ray ray;
    ray.origin = lmtest::random_in_box(rng, {-5, -5, 0.5}, {5, 5, 7});
    ray.direction = normalize(lmtest::random_in_box(rng, {-3, -3, -0.5}, {3, 3, 3}) - ray.origin);
    const SurfaceHit hit = tracer.intersect(ray);
    if (!hit.hit) continue;
    ShadingPoint p;
    p.sp = scene.surface_at(ray, hit);
    p.side_normal = p.sp.geometric_normal;
    if (dot(p.side_normal, ray.direction) > 0.0) p.side_normal = -p.side_normal;
    if (tilt) {
      const Vec3 n = normalize(p.side_normal + lmtest::random_unit(rng) * 0.7);
      if (dot(n, p.side_normal) < 0.3) continue;
      p.side_normal = n;
    }
    out.push_back(p);
  }
  return out;
}

// Algorithm Psi written out over all stored points, with a segment test for every front point.
inline std::vector<LatticeCoord> brute_force_set(const LightMesh& mesh, const RayTracer& tracer,
                                                 const ShadingPoint& p) {
  const Vec3 origin = p.sp.spawn_point(p.side_normal);
  const double r = mesh.lattice().radius();
  std::vector<LatticeCoord> set;
  mesh.points().for_each_point([&](uint32_t, const LatticeCoord& k) {
    const Vec3 x = mesh.lattice().point(k);
    if (length(x - p.sp.position) >= r) return;
    if (dot(p.side_normal, x - p.sp.position) < 0.0) return;
    if (tracer.occluded(Segment{origin, x})) return;
    set.push_back(k);
  });
  std::sort(set.begin(), set.end());
  return set;
}

// Psi's survivors for P, sorted into `got`, and the query's result; `means` with the paper's
// plain mean, which callers can check by hand.
inline InterpolationResult interpolation_set(const LightMesh& mesh, const RayTracer& tracer,
                                             const ShadingPoint& p, std::vector<double>& means,
                                             std::vector<LatticeCoord>& got, bool skip = true) {
  InterpolationOptions options;
  options.weight = PsiWeight::Mean;
  options.skip_provably_visible = skip;
  options.survivors = &got;
  const InterpolationResult r = mesh.interpolate(p.sp, p.side_normal, tracer, means, options);
  std::sort(got.begin(), got.end());
  return r;
}

// The reference scene with a wall and a box added, for creases and occluders inside the sphere.
inline Scene reference_scene() {
  Scene scene = lmtest::floor_and_two_spheres(2);
  lmtest::add_quad(scene, {-4, 3.2, 0}, {8, 0, 0}, {0, 0.3, 3}, 0);  // a leaning wall
  lmtest::add_box(scene, {2.4, 1.6, 0}, {3.0, 2.2, 0.5}, 0);
  return scene;
}

}  // namespace lmm::psitest
