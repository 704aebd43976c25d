#pragma once
// The scene description every module shares: camera, point lights, Whitted materials, and the
// geometry in a backend-neutral form (triangle meshes and analytic spheres). Boxes and quads are
// triangle meshes by the time a Scene exists.

#include <cstdint>
#include <string>
#include <vector>

#include "core/colour.h"
#include "core/error.h"
#include "core/math.h"

namespace lmm {

enum class Falloff { InverseSquare, None };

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

// The smallest interpolation radius factor kl: below sqrt(3)/2 a point at the centre of a lattice
// cell has no lattice point within kl * h.
inline constexpr double kMinRadiusFactor = 0.86602540378443864676;

// Parameters of the light meshes method (section 3 of the method document).
struct LightMeshSettings {
  double step = 0.15;          // lattice step h
  double radius_factor = 1.5;  // kl: interpolation sphere radius r = kl * h
};

struct TriangleMesh {
  std::string name;
  uint32_t material = 0;
  size_t vertex_count = 0;
  // xyz per vertex followed by one padding float: Embree reads the last vertex with a 16-byte load,
  // and the buffer is shared with it rather than copied.
  std::vector<float> positions;
  std::vector<uint32_t> indices;  // three per triangle
  std::vector<float> normals;     // xyz per vertex, or empty (the facet normal is used)
  SourceLocation where;

  size_t triangle_count() const { return indices.size() / 3; }
  Vec3 vertex(uint32_t i) const {
    return {positions[3 * i], positions[3 * i + 1], positions[3 * i + 2]};
  }
  bool has_normals() const { return !normals.empty(); }
};

struct Sphere {
  Vec3 centre;
  double radius = 1.0;
  uint32_t material = 0;
  SourceLocation where;
};

enum class ShapeKind : uint8_t { Mesh, Sphere };

// What a ray hit, in the scene's terms. accel/ fills it; core turns it into a SurfacePoint.
struct SurfaceHit {
  bool hit = false;
  double t = 0.0;
  ShapeKind kind = ShapeKind::Mesh;
  uint32_t shape = 0;      // index into Scene::meshes or Scene::spheres
  uint32_t primitive = 0;  // triangle index within the mesh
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
  RenderSettings render;
  LightMeshSettings light_mesh;

  Bounds3 bounds() const;
  size_t triangle_count() const;
  bool has_semitransparent_surfaces() const;
  const Material& material_of(const SurfaceHit& hit) const;
  // Exact hit geometry: triangle points from barycentrics, sphere points projected on the sphere.
  SurfacePoint surface_at(const Ray& ray, const SurfaceHit& hit) const;
};

// Relative distance a spawned ray origin is moved off its surface, times SurfacePoint::error_scale.
// 16 float ulps: above the rounding of Embree's float intersection and of the barycentric hit
// point (a few ulps), small against any feature of the scene.
inline constexpr double kRelativeSpawnOffset = 1.0 / (1 << 20);

}  // namespace lmm
