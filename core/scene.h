#pragma once
// The scene description every module shares: camera, point lights, Whitted materials, and the
// geometry in a backend-neutral form (triangle meshes, instances of shared meshes, and analytic
// spheres). Boxes and quads are triangle meshes by the time a Scene exists.

#include <cmath>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "core/colour.h"
#include "core/error.h"
#include "core/math.h"
#include "core/render_settings.h"
#include "core/transform.h"

namespace lmm {

enum class Falloff { InverseSquare, None };
inline constexpr EnumNames<Falloff, 2> kFalloffNames{
    "falloff", {{{Falloff::InverseSquare, "inverse_square"}, {Falloff::None, "none"}}}};

struct PointLight {
  Vec3 position;
  Rgb intensity{1.0};
  Falloff falloff = Falloff::InverseSquare;
};

// Pinhole camera. Convention of POV-Ray and pbrt: with up = +y and the view along +z, +x is to
// the right of the image.
struct Camera {
  Vec3 eye{0, 0, -5};
  Vec3 look_at{0, 0, 0};
  Vec3 up{0, 1, 0};
  double vertical_fov_degrees = 40.0;
  int width = 800;
  int height = 600;
};

// Whitted material. kd, ks, kr, kt are achromatic as in the paper; colour tints the diffuse term.
struct Material {
  std::string name;
  Rgb colour{1.0};
  double kd = 0.8;
  double ks = 0.0;
  double exponent = 20.0;  // Phong exponent of the specular term
  double kr = 0.0;         // mirror reflection weight
  double kt = 0.0;         // transmission: rays and shadow rays crossing the surface are scaled by kt
  double eta = 1.0;        // refraction index of the inside relative to the outside

  bool semitransparent() const { return kt > 0.0; }
};

struct RenderSettings {
  int max_depth = 5;          // depth of the Whitted tree (1 = primary hits only)
  double min_weight = 1e-3;   // a branch whose accumulated weight drops below this is not followed
  int samples_per_pixel = 1;  // a perfect square or not: the grid is ceil(sqrt(n)) wide, n cells
  Rgb background{0.0};
  Rgb ambient{0.0};
};

// Vertex positions are stored as floats, xyz per vertex, in the buffer Embree shares rather than
// copies. Embree reads the last vertex with a 16-byte load, so one padding float follows it:
// positions are added and changed only through the methods below, which keep it there.
class TriangleMesh {
 public:
  std::string name;
  uint32_t material = 0;
  std::vector<uint32_t> indices;  // three per triangle
  std::vector<float> normals;     // xyz per vertex, or empty (the facet normal is used)
  SourceLocation where;

  size_t vertex_count() const { return vertex_count_; }
  size_t triangle_count() const { return indices.size() / 3; }
  bool has_normals() const { return !normals.empty(); }
  Vec3 vertex(uint32_t i) const {
    return {positions_[3 * i], positions_[3 * i + 1], positions_[3 * i + 2]};
  }

  // Appends a vertex at p (rounded to float) and returns its index.
  uint32_t add_vertex(const Vec3& p);
  // The same, with its vertex normal (rounded to float) appended to `normals`.
  uint32_t add_vertex(const Vec3& p, const Vec3& normal);
  void set_vertex(size_t i, const Vec3& p);  // i < vertex_count()
  // Keeps the first n vertices, or adds vertices at the origin up to n; `normals` is untouched.
  void resize_vertices(size_t n);
  void reserve_vertices(size_t n) { positions_.reserve(3 * n + 1); }

  // xyz per vertex (3 * vertex_count() floats, no padding), to read or write in place.
  std::span<float> positions() { return {positions_.data(), 3 * vertex_count_}; }
  std::span<const float> positions() const { return {positions_.data(), 3 * vertex_count_}; }
  // The same floats followed by the padding float: what Embree may read.
  const float* padded_positions() const { return positions_.data(); }

 private:
  size_t vertex_count_ = 0;
  std::vector<float> positions_ = {0.0f};  // xyz per vertex, then the padding float
};

struct Sphere {
  Vec3 centre;
  double radius = 1.0;
  uint32_t material = 0;
  SourceLocation where;
};

// One placement of a shared mesh: the prototype's triangles are stored once and traced through
// the transform (a two-level BVH), so a scene repeating a mesh costs its triangles once.
struct MeshInstance {
  std::string name;
  uint32_t prototype = 0;  // index into Scene::prototypes
  uint32_t material = 0;
  Transform object_to_world;  // invertible; a mirror (negative determinant) keeps faces outward
  SourceLocation where;
};

enum class ShapeKind : uint8_t { Mesh, Sphere, Instance };

// What a ray hit, in the scene's terms. accel/ fills it; core turns it into a SurfacePoint.
struct SurfaceHit {
  bool hit = false;
  double t = 0.0;
  ShapeKind kind = ShapeKind::Mesh;
  uint32_t shape = 0;      // index into Scene::meshes, Scene::spheres or Scene::instances
  uint32_t primitive = 0;  // triangle index within the mesh (an instance's: its prototype's)
  double u = 0.0, v = 0.0;  // barycentrics of vertices 1 and 2 (triangles only)
};

// Local geometry at a hit point.
struct SurfacePoint {
  Vec3 position;
  // Unit and outward: for spheres away from the centre; for triangles (v1-v0)x(v2-v0), turned
  // to agree with the interpolated vertex normal where the mesh has normals.
  Vec3 geometric_normal;
  Vec3 shading_normal;  // unit, interpolated where the mesh has normals, same side as geometric
  uint32_t material = 0;
  double error_scale = 0.0;  // magnitude of the coordinates the hit was computed from

  // A ray origin off the surface on the side that `direction` leaves towards. The offset is
  // relative to error_scale, so scaling a scene scales it too (no absolute epsilon).
  Vec3 spawn_point(const Vec3& direction) const;
};

struct Scene {
  std::string name;
  std::string source_path;
  Camera camera;
  std::vector<PointLight> lights;
  std::vector<Material> materials;
  std::vector<TriangleMesh> meshes;
  std::vector<Sphere> spheres;
  // Meshes placed only through instances, in object space; their `material` is unused (each
  // instance has its own).
  std::vector<TriangleMesh> prototypes;
  std::vector<MeshInstance> instances;
  RenderSettings render;
  IntegratorSettings integrator;  // the file's "integrator" block, flags applied

  Bounds3 bounds() const;
  size_t triangle_count() const;         // as rendered: every instance counts its prototype's
  size_t stored_triangle_count() const;  // as stored: meshes and prototypes, each once
  bool has_semitransparent_surfaces() const;
  const Material& material_of(const SurfaceHit& hit) const;
  // The stored mesh holding a triangle hit (kind Mesh or Instance): for an instance, its prototype.
  const TriangleMesh& mesh_of(const SurfaceHit& hit) const;
  // World-space corners of a triangle hit (kind Mesh or Instance), in the stored winding: an
  // instance's corners are its prototype's, transformed (in double), not re-ordered by a mirror.
  void triangle_corners(const SurfaceHit& hit, Vec3 corners[3]) const;
  // Exact hit geometry: triangle points from barycentrics, sphere points projected on the sphere.
  SurfacePoint surface_at(const Ray& ray, const SurfaceHit& hit) const;
};

// Every triangle the scene renders under one global index: the meshes' in scene order, then
// each instance's (its prototype's triangles in world space). Corners are computed on demand, so
// a scene of many instances is never expanded into world-space copies.
class SceneTriangles {
 public:
  explicit SceneTriangles(const Scene& scene);
  size_t size() const { return count_; }
  // The world-space corners of triangle `global` (< size()), in stored winding.
  void corners(size_t global, Vec3 v[3]) const;

 private:
  const Scene& scene_;
  std::vector<size_t> first_;  // first global index of each mesh, then of each instance
  size_t count_ = 0;
};

// The largest coordinate magnitude a scene may hold. Embree's float rays abort the process (a
// validity assertion) past about 1.8e18 in origin and direction; 1e15 leaves room for the sums
// and products of ray setup. The loader refuses positions and radii beyond it, and accel/
// traces no ray beyond it.
inline constexpr double kMaxCoordinate = 1e15;
inline bool in_scene_range(double v) { return std::abs(v) <= kMaxCoordinate; }  // false for NaN
inline bool in_scene_range(const Vec3& p) {
  return in_scene_range(p.x) && in_scene_range(p.y) && in_scene_range(p.z);
}

// Refraction indices the tracer is meant for: far beyond every real material, short of values
// whose Snell ratios overflow float (an eta of 1e34 reached Embree as an infinite direction).
inline constexpr double kMinEta = 1e-3, kMaxEta = 1e3;

// Relative distance a spawned ray origin is moved off its surface, times SurfacePoint::error_scale.
// 16 float ulps: above the rounding of Embree's float intersection and of the barycentric hit
// point (a few ulps), small against any feature of the scene.
inline constexpr double kRelativeSpawnOffset = 1.0 / (1 << 20);

// Where a shadow segment from `from` towards a point light at `light` stops: short of the light
// by kRelativeSpawnOffset times the magnitude of the coordinates involved. A light may lie
// exactly on a surface (a lamp put on the floor at y = 0): the segment then ends, or starts, on
// that surface, and float rounding decided pixel by pixel whether the surface through the light
// blocked its own light. Stopped short, the surface through the light never counts, on either
// side, as it would not for a light a hair above it. A `from` closer to the light than that
// returns `from` itself (an empty segment: visible).
Vec3 shadow_segment_end(const Vec3& from, const Vec3& light);

}  // namespace lmm
