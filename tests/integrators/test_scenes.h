#pragma once
// Small scenes built in code, so integrator tests do not depend on the scene loader.

#include <cmath>
#include <cstring>
#include <string>

#include "accel/ray_tracer.h"
#include "core/image.h"
#include "core/scene.h"
#include "core/shapes.h"
#include "core/stats.h"
#include "integrators/integrator.h"
#include "integrators/tile_renderer.h"

namespace lmm::test {

inline uint32_t add_material(Scene& scene, Material m) {
  scene.materials.push_back(std::move(m));
  return uint32_t(scene.materials.size() - 1);
}

// A quad corner + s*e1 + t*e2 as two triangles with normal e1 x e2 (core's make_quad).
inline void add_quad(Scene& scene, Vec3 corner, Vec3 e1, Vec3 e2, uint32_t material) {
  TriangleMesh mesh = make_quad(corner, e1, e2);
  mesh.material = material;
  scene.meshes.push_back(std::move(mesh));
}

// An axis-aligned box, 12 triangles with outward normals (core's make_box).
inline void add_box(Scene& scene, Vec3 lo, Vec3 hi, uint32_t material) {
  TriangleMesh mesh = make_box(lo, hi);
  mesh.material = material;
  scene.meshes.push_back(std::move(mesh));
}

inline void add_sphere(Scene& scene, Vec3 centre, double radius, uint32_t material) {
  Sphere s;
  s.centre = centre;
  s.radius = radius;
  s.material = material;
  scene.spheres.push_back(s);
}

// The paper's figure 1-4 scene (scenes/paper/spheres.json), built in code, optionally scaled.
inline Scene paper_scene(double scale = 1.0, int width = 160, int height = 120) {
  Scene scene;
  scene.name = "paper";
  scene.camera.eye = Vec3{0, 6, -12} * scale;
  scene.camera.look_at = Vec3{0, 1, 0} * scale;
  scene.camera.vertical_fov_degrees = 40;
  scene.camera.width = width;
  scene.camera.height = height;
  scene.lights.push_back({Vec3{0, 10, 4} * scale, Rgb(120.0 * scale * scale), Falloff::InverseSquare});
  Material floor{"floor", Rgb(1.0), 0.8};
  Material opaque{"opaque", Rgb(0.9, 0.25, 0.2), 0.7, 0.3, 40};
  Material glass{"glass", Rgb(0.85, 0.9, 1.0), 0.1, 0.4, 80, 0.1, 0.6, 1.5};
  const uint32_t f = add_material(scene, floor);
  const uint32_t o = add_material(scene, opaque);
  const uint32_t g = add_material(scene, glass);
  add_box(scene, Vec3{-6, -0.5, -6} * scale, Vec3{6, 0, 6} * scale, f);
  add_sphere(scene, Vec3{-2, 1, 0} * scale, 1.0 * scale, o);
  add_sphere(scene, Vec3{2, 2, 0} * scale, 2.0 * scale, g);
  return scene;
}

// Root mean square difference over pixels and R, G, B.
inline double rmse(const Image& a, const Image& b) {
  double sum = 0;
  for (int y = 0; y < a.height(); ++y)
    for (int x = 0; x < a.width(); ++x) {
      const Rgb d = a.rgb(x, y) - b.rgb(x, y);
      sum += d.r * d.r + d.g * d.g + d.b * d.b;
    }
  return std::sqrt(sum / (3.0 * a.width() * a.height()));
}

// Same beauty samples, bit for bit.
inline bool bit_identical(const Image& a, const Image& b) {
  const auto da = a.beauty().data(), db = b.beauty().data();
  return da.size() == db.size() && std::memcmp(da.data(), db.data(), da.size_bytes()) == 0;
}

// The direct-lighting image of `scene` by `settings`: its own tracer, the integrator prepared,
// every tile rendered with the default tile options.
inline Image render_direct(const Scene& scene, const IntegratorSettings& settings) {
  const auto tracer = make_embree_tracer(scene);
  const auto integrator = make_integrator(scene, *tracer, settings);
  Stats stats;
  integrator->prepare(stats);
  return render_tiles(scene, *tracer, integrator->direct_lighting(), {}).image;
}

}  // namespace lmm::test
