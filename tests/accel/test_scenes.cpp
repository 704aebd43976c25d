#include "tests/accel/test_scenes.h"

#include <algorithm>
#include <cmath>

#include "core/shapes.h"

namespace lmm::test {

namespace {

// "prefix<n>", appended rather than built with operator+(const char*, string), which trips a GCC 12
// -Wrestrict false positive at -O3.
std::string numbered(const char* prefix, size_t n) {
  std::string s = prefix;
  s += std::to_string(n);
  return s;
}

}  // namespace

uint32_t add_material(Scene& scene, double kt, const std::string& name) {
  Material m;
  m.name = name.empty() ? numbered("material", scene.materials.size()) : name;
  m.kt = kt;
  scene.materials.push_back(m);
  return uint32_t(scene.materials.size() - 1);
}

uint32_t add_mesh(Scene& scene, const std::vector<Vec3>& vertices,
                  const std::vector<uint32_t>& indices, uint32_t material,
                  const std::string& name) {
  TriangleMesh mesh;
  mesh.name = name.empty() ? numbered("mesh", scene.meshes.size()) : name;
  mesh.material = material;
  mesh.reserve_vertices(vertices.size());
  for (const Vec3& p : vertices) mesh.add_vertex(p);
  mesh.indices = indices;
  scene.meshes.push_back(std::move(mesh));
  return uint32_t(scene.meshes.size() - 1);
}

namespace {

uint32_t add_shape(Scene& scene, TriangleMesh mesh, uint32_t material) {
  mesh.name = numbered(mesh.name.c_str(), scene.meshes.size());
  mesh.material = material;
  scene.meshes.push_back(std::move(mesh));
  return uint32_t(scene.meshes.size() - 1);
}

}  // namespace

uint32_t add_quad(Scene& scene, const Vec3& corner, const Vec3& u, const Vec3& v,
                  uint32_t material) {
  return add_shape(scene, make_quad(corner, u, v), material);
}

uint32_t add_box(Scene& scene, const Vec3& lo, const Vec3& hi, uint32_t material) {
  TriangleMesh box = make_box(lo, hi);
  // make_box's corners, but each face split along its other diagonal: the slab of
  // LightPathCases.SlabOnAxisClosedForm has its axis on these diagonals, and its wavefront finds
  // the on-axis path across them (not across make_box's, x = z on the y faces).
  box.indices = {0, 2, 1, 1, 2, 3,   // z = lo
                 4, 5, 6, 5, 7, 6,   // z = hi
                 0, 1, 4, 1, 5, 4,   // y = lo
                 2, 6, 3, 3, 6, 7,   // y = hi
                 0, 4, 2, 2, 4, 6,   // x = lo
                 1, 3, 5, 3, 7, 5};  // x = hi
  return add_shape(scene, std::move(box), material);
}

uint32_t add_sphere(Scene& scene, const Vec3& centre, double radius, uint32_t material) {
  Sphere s;
  s.centre = centre;
  s.radius = radius;
  s.material = material;
  scene.spheres.push_back(s);
  return uint32_t(scene.spheres.size() - 1);
}

Vec3 random_unit(std::mt19937_64& rng) {
  std::normal_distribution<double> n;
  for (;;) {
    const Vec3 v{n(rng), n(rng), n(rng)};
    const double l = length(v);
    if (l > 1e-9) return v / l;
  }
}

Vec3 random_in_box(std::mt19937_64& rng, const Vec3& lo, const Vec3& hi) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  return {lo.x + u(rng) * (hi.x - lo.x), lo.y + u(rng) * (hi.y - lo.y),
          lo.z + u(rng) * (hi.z - lo.z)};
}

Scene random_scene(uint64_t seed, int triangles, int spheres, double semitransparent_fraction) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Scene scene;
  scene.name = "random";
  const uint32_t opaque = add_material(scene, 0.0, "opaque");
  std::vector<uint32_t> clear;
  for (int i = 0; i < 4; ++i) clear.push_back(add_material(scene, 0.2 + 0.7 * u(rng)));
  auto pick = [&]() {
    return u(rng) < semitransparent_fraction ? clear[size_t(u(rng) * clear.size()) % clear.size()]
                                             : opaque;
  };
  // Several meshes, so that geomIDs and mesh-local primitive indices are both exercised.
  const int meshes = std::max(1, std::min(triangles, 5));
  for (int m = 0; m < meshes; ++m) {
    std::vector<Vec3> v;
    std::vector<uint32_t> idx;
    const int count = triangles / meshes + (m < triangles % meshes ? 1 : 0);
    for (int i = 0; i < count; ++i) {
      const Vec3 c = random_in_box(rng, {-1, -1, -1}, {1, 1, 1});
      const double size = 0.05 + 0.35 * u(rng);
      for (int k = 0; k < 3; ++k) {
        idx.push_back(uint32_t(v.size()));
        v.push_back(c + random_unit(rng) * size);
      }
    }
    add_mesh(scene, v, idx, pick());
  }
  for (int i = 0; i < spheres; ++i)
    add_sphere(scene, random_in_box(rng, {-1, -1, -1}, {1, 1, 1}), 0.05 + 0.25 * u(rng), pick());
  return scene;
}

Scene random_instanced_scene(uint64_t seed, int prototype_triangles, int placements, int spheres,
                             double semitransparent_fraction) {
  Scene scene = random_scene(seed, prototype_triangles, spheres, semitransparent_fraction);
  std::mt19937_64 rng(seed + 1000);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const std::vector<uint32_t> materials = [&] {
    std::vector<uint32_t> m;
    for (const TriangleMesh& mesh : scene.meshes) m.push_back(mesh.material);
    return m;
  }();
  scene.prototypes = std::move(scene.meshes);
  scene.meshes.clear();
  for (uint32_t p = 0; p < scene.prototypes.size(); ++p)
    for (int k = 0; k < placements; ++k) {
      const Vec3 scale{0.3 + 0.4 * u(rng), 0.3 + 0.4 * u(rng), 0.3 + 0.4 * u(rng)};
      const Transform t = Transform::translate(random_in_box(rng, {-1, -1, -1}, {1, 1, 1})) *
                          Transform::rotate(random_unit(rng), 360.0 * u(rng)) *
                          Transform::scale(k % 2 ? Vec3{-scale.x, scale.y, scale.z} : scale);
      const uint32_t material = materials[(p + size_t(k)) % materials.size()];
      scene.instances.push_back({numbered("instance", scene.instances.size()), p, material, t, {}});
    }
  add_quad(scene, {-1.2, -1.1, -1.3}, {2.5, 0.1, 0}, {0, 0.2, 2.4}, materials[0]);
  return scene;
}

Scene scaled(const Scene& scene, double s) {
  Scene out = scene;
  for (TriangleMesh& mesh : out.meshes)
    for (float& coordinate : mesh.positions()) coordinate = float(coordinate * s);
  for (Sphere& sphere : out.spheres) {
    sphere.centre *= s;
    sphere.radius *= s;
  }
  for (PointLight& light : out.lights) light.position *= s;
  out.camera.eye *= s;
  out.camera.look_at *= s;
  return out;
}

namespace {

void add_uv_sphere(std::vector<Vec3>& v, std::vector<uint32_t>& idx, const Vec3& c, double r,
                   int rings, int segments) {
  const uint32_t base = uint32_t(v.size());
  for (int i = 0; i <= rings; ++i) {
    const double theta = kPi * i / rings;
    for (int j = 0; j < segments; ++j) {
      const double phi = 2 * kPi * j / segments;
      v.push_back(c + Vec3{std::sin(theta) * std::cos(phi), std::cos(theta),
                           std::sin(theta) * std::sin(phi)} *
                          r);
    }
  }
  for (int i = 0; i < rings; ++i)
    for (int j = 0; j < segments; ++j) {
      const uint32_t a = base + uint32_t(i * segments + j);
      const uint32_t b = base + uint32_t(i * segments + (j + 1) % segments);
      const uint32_t c2 = a + uint32_t(segments), d = b + uint32_t(segments);
      idx.insert(idx.end(), {a, c2, b, b, c2, d});
    }
}

}  // namespace

Scene large_scene(size_t triangles, double semitransparent_fraction) {
  Scene scene;
  scene.name = "large";
  const uint32_t ground = add_material(scene, 0.0, "ground");
  const uint32_t opaque = add_material(scene, 0.0, "opaque");
  const uint32_t glass = add_material(scene, 0.5, "glass");

  // Half the triangles in a 10 x 10 terrain, half in 20 x 20 tessellated spheres above it.
  const int n = std::max(2, int(std::sqrt(double(triangles) / 4.0)));
  std::vector<Vec3> v;
  std::vector<uint32_t> idx;
  for (int i = 0; i <= n; ++i)
    for (int j = 0; j <= n; ++j) {
      const double x = -5.0 + 10.0 * i / n, z = -5.0 + 10.0 * j / n;
      v.push_back(
          {x, 0.3 * std::sin(1.7 * x) * std::cos(1.3 * z) + 0.05 * std::sin(9 * x + 7 * z), z});
    }
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const uint32_t a = uint32_t(i * (n + 1) + j), b = a + 1, c = a + uint32_t(n + 1), d = c + 1;
      idx.insert(idx.end(), {a, b, c, b, d, c});
    }
  add_mesh(scene, v, idx, ground, "terrain");

  const int grid = 20;
  const size_t per_sphere = std::max<size_t>(32, triangles / 2 / (grid * grid));
  const int rings = std::max(4, int(std::sqrt(per_sphere / 4.0)));
  const int segments = std::max(4, int(per_sphere / (2 * rings)));
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int k = 0; k < grid * grid; ++k) {
    v.clear();
    idx.clear();
    const Vec3 c{-4.5 + 9.0 * (k % grid) / (grid - 1), 0.6 + 0.8 * u(rng),
                 -4.5 + 9.0 * (k / grid) / (grid - 1)};
    add_uv_sphere(v, idx, c, 0.15 + 0.1 * u(rng), rings, segments);
    add_mesh(scene, v, idx, u(rng) < semitransparent_fraction ? glass : opaque);
  }
  for (int k = 0; k < 16; ++k)
    add_sphere(scene, {-4 + 8 * u(rng), 1.8 + 0.5 * u(rng), -4 + 8 * u(rng)}, 0.3,
               k % 2 ? glass : opaque);

  scene.camera.eye = {0, 4, -9};
  scene.camera.look_at = {0, 0.5, 0};
  scene.camera.vertical_fov_degrees = 45;
  scene.camera.width = 1920;
  scene.camera.height = 1080;
  scene.lights.push_back({{3, 8, -2}, Rgb(50.0), Falloff::InverseSquare});
  scene.lights.push_back({{-4, 6, 3}, Rgb(30.0), Falloff::InverseSquare});
  return scene;
}

std::vector<Ray> random_rays(uint64_t seed, int count, double scale) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.5, 2.0);
  std::vector<Ray> rays;
  for (int i = 0; i < count; ++i) {
    Ray r;
    r.origin = random_in_box(rng, {-1.5, -1.5, -1.5}, {1.5, 1.5, 1.5}) * scale;
    r.direction = random_unit(rng) * (u(rng) * scale);
    rays.push_back(r);
  }
  return rays;
}

std::vector<Segment> random_segments(uint64_t seed, int count, const Bounds3& bounds,
                                     double min_length, double max_length) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(min_length, max_length);
  std::vector<Segment> segments;
  for (int i = 0; i < count; ++i) {
    const Vec3 from = random_in_box(rng, bounds.lo, bounds.hi);
    segments.push_back({from, from + random_unit(rng) * u(rng)});
  }
  return segments;
}

OracleAgreement agreement_with_oracle(const RayTracer& tracer, const RayTracer& oracle,
                                      std::span<const Segment> segments) {
  OracleAgreement a;
  for (const Segment& s : segments) {
    const double e = tracer.transmittance(s), b = oracle.transmittance(s);
    if (b > 0.0 && b < 1.0) ++a.partial;
    if (std::abs(e - b) > 1e-12) ++a.differ;
    if (tracer.occluded(s) != oracle.occluded(s)) ++a.differ;
  }
  return a;
}

}  // namespace lmm::test
