#include "core/scene.h"

#include <cmath>

namespace lmm {

Vec3 SurfacePoint::spawn_point(const Vec3& direction) const {
  const double side = dot(direction, geometric_normal) >= 0.0 ? 1.0 : -1.0;
  const double offset = kRelativeSpawnOffset * error_scale;
  return position + geometric_normal * (side * offset);
}

Bounds3 Scene::bounds() const {
  Bounds3 b;
  for (const TriangleMesh& mesh : meshes)
    for (uint32_t i = 0; i < mesh.vertex_count; ++i) b.extend(mesh.vertex(i));
  for (const Sphere& s : spheres) {
    const Vec3 r{s.radius, s.radius, s.radius};
    b.extend(s.centre - r);
    b.extend(s.centre + r);
  }
  return b;
}

size_t Scene::triangle_count() const {
  size_t n = 0;
  for (const TriangleMesh& mesh : meshes) n += mesh.triangle_count();
  return n;
}

bool Scene::has_semitransparent_surfaces() const {
  auto used = [&](uint32_t m) { return materials[m].semitransparent(); };
  for (const TriangleMesh& mesh : meshes)
    if (used(mesh.material)) return true;
  for (const Sphere& s : spheres)
    if (used(s.material)) return true;
  return false;
}

const Material& Scene::material_of(const SurfaceHit& hit) const {
  return materials[hit.kind == ShapeKind::Mesh ? meshes[hit.shape].material
                                               : spheres[hit.shape].material];
}

SurfacePoint Scene::surface_at(const Ray& ray, const SurfaceHit& hit) const {
  SurfacePoint sp;
  if (hit.kind == ShapeKind::Sphere) {
    const Sphere& s = spheres[hit.shape];
    const Vec3 n = normalize(ray.at(hit.t) - s.centre);
    sp.position = s.centre + n * s.radius;
    sp.geometric_normal = n;
    sp.shading_normal = n;
    sp.material = s.material;
    sp.error_scale = max_abs_component(s.centre) + s.radius;
    return sp;
  }
  const TriangleMesh& mesh = meshes[hit.shape];
  const uint32_t* tri = &mesh.indices[3 * size_t(hit.primitive)];
  const Vec3 p0 = mesh.vertex(tri[0]), p1 = mesh.vertex(tri[1]), p2 = mesh.vertex(tri[2]);
  const double w = 1.0 - hit.u - hit.v;
  sp.position = p0 * w + p1 * hit.u + p2 * hit.v;
  sp.geometric_normal = normalize(cross(p1 - p0, p2 - p0));
  sp.shading_normal = sp.geometric_normal;
  if (mesh.has_normals()) {
    auto normal = [&](uint32_t i) {
      return Vec3{mesh.normals[3 * i], mesh.normals[3 * i + 1], mesh.normals[3 * i + 2]};
    };
    const Vec3 n = normal(tri[0]) * w + normal(tri[1]) * hit.u + normal(tri[2]) * hit.v;
    const double len = length(n);
    if (len > 0.0 && std::isfinite(len)) {
      // Vertex normals decide which side is outside: files get winding wrong more often.
      sp.shading_normal = n / len;
      if (dot(sp.shading_normal, sp.geometric_normal) < 0.0) sp.geometric_normal = -sp.geometric_normal;
    }
  }
  sp.material = mesh.material;
  sp.error_scale = std::max({max_abs_component(p0), max_abs_component(p1), max_abs_component(p2),
                             length(p1 - p0), length(p2 - p0)});
  return sp;
}

}  // namespace lmm
