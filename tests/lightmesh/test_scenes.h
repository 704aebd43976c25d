#pragma once
// Scenes for the light-mesh tests, filled in directly (no scene files, no loader).

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "core/scene.h"
#include "core/shapes.h"

namespace lmm::lmtest {

inline uint32_t add_material(Scene& scene, double kt, double eta = 1.0) {
  Material m;
  // Appended rather than "m" + to_string(): g++ 12 -O3 warns falsely (-Wrestrict) on that.
  m.name = "m";
  m.name += std::to_string(scene.materials.size());
  m.kt = kt;
  m.eta = eta;
  scene.materials.push_back(m);
  return uint32_t(scene.materials.size() - 1);
}

inline uint32_t add_mesh(Scene& scene, const std::vector<Vec3>& vertices,
                         const std::vector<uint32_t>& indices, uint32_t material) {
  TriangleMesh mesh;
  mesh.name = "mesh";
  mesh.name += std::to_string(scene.meshes.size());
  mesh.material = material;
  for (const Vec3& p : vertices) mesh.add_vertex(p);
  mesh.indices = indices;
  scene.meshes.push_back(std::move(mesh));
  return uint32_t(scene.meshes.size() - 1);
}

inline uint32_t add_shape(Scene& scene, TriangleMesh mesh, uint32_t material) {
  mesh.name += std::to_string(scene.meshes.size());
  mesh.material = material;
  scene.meshes.push_back(std::move(mesh));
  return uint32_t(scene.meshes.size() - 1);
}

// core's make_quad: corner, corner+u, corner+u+v, corner+v; normal along cross(u, v).
inline uint32_t add_quad(Scene& scene, const Vec3& corner, const Vec3& u, const Vec3& v,
                         uint32_t material) {
  return add_shape(scene, make_quad(corner, u, v), material);
}

// core's make_box: closed axis-aligned box, outward winding, one mesh of 12 triangles.
inline uint32_t add_box(Scene& scene, const Vec3& lo, const Vec3& hi, uint32_t material) {
  return add_shape(scene, make_box(lo, hi), material);
}

inline void add_sphere(Scene& scene, const Vec3& centre, double radius, uint32_t material) {
  Sphere s;
  s.centre = centre;
  s.radius = radius;
  s.material = material;
  scene.spheres.push_back(s);
}

inline void add_light(Scene& scene, const Vec3& position) {
  PointLight l;
  l.position = position;
  scene.lights.push_back(l);
}

// The project's reference scene shape: a floor (z = 0, 8 x 8), an opaque sphere and a
// semitransparent one, one or two point lights above.
inline Scene floor_and_two_spheres(int lights = 1) {
  Scene scene;
  const uint32_t opaque = add_material(scene, 0.0);
  const uint32_t glass = add_material(scene, 0.5, 1.5);
  add_quad(scene, {-4, -4, 0}, {8, 0, 0}, {0, 8, 0}, opaque);
  add_sphere(scene, {-1.2, 0.3, 1.0}, 1.0, opaque);
  add_sphere(scene, {1.5, -0.4, 2.0}, 1.7, glass);
  add_light(scene, {0.7, 0.9, 8.0});
  if (lights > 1) add_light(scene, {-3.0, 2.0, 6.0});
  return scene;
}

// A floor under a light at (0, 0, 5), with three things at height ~2 between them: a
// semitransparent quad (kt 0.6) over x < 0, an opaque quad over x > 0.5 and a sphere of kt 0.7
// on the line from the light to (0, -3.3, 0).
inline Scene shadow_casters_scene() {
  Scene scene;
  const uint32_t opaque = add_material(scene, 0.0);
  const uint32_t film = add_material(scene, 0.6);
  const uint32_t glass = add_material(scene, 0.7, 1.5);
  add_quad(scene, {-4, -4, 0}, {8, 0, 0}, {0, 8, 0}, opaque);
  add_quad(scene, {-2.5, -1.5, 2}, {2.2, 0, 0}, {0, 3, 0}, film);
  add_quad(scene, {0.5, -1.5, 2}, {2, 0, 0}, {0, 3, 0}, opaque);
  add_sphere(scene, {0, -2, 2}, 0.5, glass);
  add_light(scene, {0, 0, 5});
  return scene;
}

inline Vec3 random_in_box(std::mt19937_64& rng, const Vec3& lo, const Vec3& hi) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  return {lo.x + u(rng) * (hi.x - lo.x), lo.y + u(rng) * (hi.y - lo.y),
          lo.z + u(rng) * (hi.z - lo.z)};
}

inline Vec3 random_unit(std::mt19937_64& rng) {
  std::normal_distribution<double> n;
  for (;;) {
    const Vec3 v{n(rng), n(rng), n(rng)};
    if (length(v) > 1e-6) return normalize(v);
  }
}

}  // namespace lmm::lmtest
