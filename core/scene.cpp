#include "core/scene.h"

#include <algorithm>
#include <cmath>

namespace lmm {

Vec3 SurfacePoint::spawn_point(const Vec3& direction) const {
  const double side = dot(direction, geometric_normal) >= 0.0 ? 1.0 : -1.0;
  const double offset = kRelativeSpawnOffset * error_scale;
  return position + geometric_normal * (side * offset);
}

Vec3 shadow_segment_end(const Vec3& from, const Vec3& light) {
  const Vec3 back = from - light;
  const double distance = length(back);
  const double magnitude =
      std::max({max_abs_component(from), max_abs_component(light), distance});
  const double offset = kRelativeSpawnOffset * magnitude;
  if (!(distance > offset)) return from;
  return light + back * (offset / distance);
}

uint32_t TriangleMesh::add_vertex(const Vec3& p) {
  const size_t i = vertex_count_;
  resize_vertices(i + 1);
  set_vertex(i, p);
  return static_cast<uint32_t>(i);
}

uint32_t TriangleMesh::add_vertex(const Vec3& p, const Vec3& normal) {
  for (int k = 0; k < 3; ++k) normals.push_back(static_cast<float>(normal[k]));
  return add_vertex(p);
}

void TriangleMesh::set_vertex(size_t i, const Vec3& p) {
  for (int k = 0; k < 3; ++k) positions_[3 * i + k] = static_cast<float>(p[k]);
}

void TriangleMesh::resize_vertices(size_t n) {
  positions_.resize(3 * n + 1);
  positions_[3 * n] = 0.0f;  // a coordinate before, when shrinking
  vertex_count_ = n;
}

Bounds3 Scene::bounds() const {
  Bounds3 b;
  for (const TriangleMesh& mesh : meshes)
    for (uint32_t i = 0; i < mesh.vertex_count(); ++i) b.extend(mesh.vertex(i));
  // Every vertex transformed, not the prototype's box: a rotated box bounds loosely, and the
  // bounds set the scene's coordinate scale, which should not depend on how a mesh is stored.
  for (const MeshInstance& instance : instances) {
    const TriangleMesh& mesh = prototypes[instance.prototype];
    for (uint32_t i = 0; i < mesh.vertex_count(); ++i)
      b.extend(instance.object_to_world.point(mesh.vertex(i)));
  }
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
  for (const MeshInstance& instance : instances)
    n += prototypes[instance.prototype].triangle_count();
  return n;
}

size_t Scene::stored_triangle_count() const {
  size_t n = 0;
  for (const TriangleMesh& mesh : meshes) n += mesh.triangle_count();
  for (const TriangleMesh& mesh : prototypes) n += mesh.triangle_count();
  return n;
}

bool Scene::has_semitransparent_surfaces() const {
  auto used = [&](uint32_t m) { return materials[m].semitransparent(); };
  for (const TriangleMesh& mesh : meshes)
    if (used(mesh.material)) return true;
  for (const MeshInstance& instance : instances)
    if (used(instance.material)) return true;
  for (const Sphere& s : spheres)
    if (used(s.material)) return true;
  return false;
}

const Material& Scene::material_of(const SurfaceHit& hit) const {
  switch (hit.kind) {
    case ShapeKind::Mesh: return materials[meshes[hit.shape].material];
    case ShapeKind::Sphere: return materials[spheres[hit.shape].material];
    case ShapeKind::Instance: break;
  }
  return materials[instances[hit.shape].material];
}

const TriangleMesh& Scene::mesh_of(const SurfaceHit& hit) const {
  return hit.kind == ShapeKind::Instance ? prototypes[instances[hit.shape].prototype]
                                         : meshes[hit.shape];
}

void Scene::triangle_corners(const SurfaceHit& hit, Vec3 corners[3]) const {
  const TriangleMesh& mesh = mesh_of(hit);
  const uint32_t* tri = &mesh.indices[3 * size_t(hit.primitive)];
  for (int k = 0; k < 3; ++k) corners[k] = mesh.vertex(tri[k]);
  if (hit.kind != ShapeKind::Instance) return;
  const Transform& to_world = instances[hit.shape].object_to_world;
  for (int k = 0; k < 3; ++k) corners[k] = to_world.point(corners[k]);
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
  const TriangleMesh& mesh = mesh_of(hit);
  const uint32_t* tri = &mesh.indices[3 * size_t(hit.primitive)];
  Vec3 corners[3];
  triangle_corners(hit, corners);
  const Vec3 p0 = corners[0], p1 = corners[1], p2 = corners[2];
  const double w = 1.0 - hit.u - hit.v;
  sp.position = p0 * w + p1 * hit.u + p2 * hit.v;
  const Transform* to_world =
      hit.kind == ShapeKind::Instance ? &instances[hit.shape].object_to_world : nullptr;
  // A mirroring instance keeps the prototype's winding, which now turns the other way: the
  // normal is turned back out, as transform_mesh() does for a mirrored copy by re-winding.
  const bool mirrored = to_world && to_world->flips_orientation();
  sp.geometric_normal = normalize(cross(p1 - p0, p2 - p0)) * (mirrored ? -1.0 : 1.0);
  sp.shading_normal = sp.geometric_normal;
  if (mesh.has_normals()) {
    // An instance's vertex normals go to world space one by one (inverse transpose, then unit
    // length) before interpolation, exactly as a transformed copy of the mesh stores them.
    auto normal = [&](uint32_t i) {
      const Vec3 n{mesh.normals[3 * i], mesh.normals[3 * i + 1], mesh.normals[3 * i + 2]};
      if (!to_world) return n;
      const Vec3 world = to_world->normal(n);
      const double len = length(world);
      return len > 0.0 && std::isfinite(len) ? world / len : Vec3{};
    };
    const Vec3 n = normal(tri[0]) * w + normal(tri[1]) * hit.u + normal(tri[2]) * hit.v;
    const double len = length(n);
    if (len > 0.0 && std::isfinite(len)) {
      // Vertex normals decide which side is outside: files get winding wrong more often.
      sp.shading_normal = n / len;
      if (dot(sp.shading_normal, sp.geometric_normal) < 0.0) sp.geometric_normal = -sp.geometric_normal;
    }
  }
  sp.material = to_world ? instances[hit.shape].material : mesh.material;
  sp.error_scale = std::max({max_abs_component(p0), max_abs_component(p1), max_abs_component(p2),
                             length(p1 - p0), length(p2 - p0)});
  return sp;
}

SceneTriangles::SceneTriangles(const Scene& scene) : scene_(scene) {
  first_.reserve(scene.meshes.size() + scene.instances.size());
  for (const TriangleMesh& mesh : scene.meshes) {
    first_.push_back(count_);
    count_ += mesh.triangle_count();
  }
  for (const MeshInstance& instance : scene.instances) {
    first_.push_back(count_);
    count_ += scene.prototypes[instance.prototype].triangle_count();
  }
}

void SceneTriangles::corners(size_t global, Vec3 v[3]) const {
  const size_t shape =
      size_t(std::upper_bound(first_.begin(), first_.end(), global) - first_.begin()) - 1;
  SurfaceHit hit;
  const size_t meshes = scene_.meshes.size();
  hit.kind = shape < meshes ? ShapeKind::Mesh : ShapeKind::Instance;
  hit.shape = uint32_t(shape < meshes ? shape : shape - meshes);
  hit.primitive = uint32_t(global - first_[shape]);
  scene_.triangle_corners(hit, v);
}

}  // namespace lmm
