#pragma once
// Scenes and helpers for the light-path finder tests (accel/light_paths.h).

#include <memory>
#include <vector>

#include "accel/light_paths.h"
#include "accel/ray_tracer.h"
#include "core/mesh_generator.h"
#include "core/scene.h"

namespace lmm::test {

inline uint32_t add_glass(Scene& scene, double kt, double eta) {
  Material m;
  m.name = "glass";
  m.kd = 0.1;
  m.kt = kt;
  m.eta = eta;
  scene.materials.push_back(m);
  return uint32_t(scene.materials.size() - 1);
}

inline Scene one_light_scene(const Vec3& light) {
  Scene scene;
  scene.name = "light paths";
  scene.lights.push_back({light, Rgb(1.0), Falloff::InverseSquare});
  return scene;
}

// A glass sphere: analytic, or a UV sphere of `slices` x slices/2 with smooth normals.
inline void add_glass_sphere(Scene& scene, const Vec3& centre, double radius, double kt,
                             double eta, int slices = 0) {
  const uint32_t glass = add_glass(scene, kt, eta);
  if (slices == 0) {
    Sphere s;
    s.centre = centre;
    s.radius = radius;
    s.material = glass;
    scene.spheres.push_back(s);
    return;
  }
  TriangleMesh mesh = make_uv_sphere(centre, radius, slices, slices / 2);
  mesh.material = glass;
  mesh.name = "glass sphere";
  scene.meshes.push_back(std::move(mesh));
}

// The finder together with the tracer it needs (the scene must outlive it).
struct PathQuery {
  PathQuery(const Scene& scene, const LightPathOptions& options = {})
      : tracer(make_embree_tracer(scene)), finder(scene, *tracer, options) {}
  std::vector<LightPath> at(const Vec3& x, size_t light = 0) {
    std::vector<LightPath> out;
    finder.find(x, light, out, counters);
    return out;
  }
  std::unique_ptr<RayTracer> tracer;
  LightPathFinder finder;
  LightPathCounters counters;
};

inline size_t refracted_count(const std::vector<LightPath>& paths) {
  size_t n = 0;
  for (const LightPath& p : paths) n += p.refractions > 0;
  return n;
}

}  // namespace lmm::test
