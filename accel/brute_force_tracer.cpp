// The test oracle: every primitive against every ray, in double precision, written independently
// of the Embree path (no shared intersection code) so that agreement means something.

#include <algorithm>
#include <cmath>
#include <vector>

#include "accel/ray_tracer.h"
#include "core/error.h"

namespace lmm {

namespace {

// A triangle in world space; an instance's are its prototype's, transformed here in double and
// kept in the prototype's winding (so barycentrics are the prototype triangle's, as Embree's).
struct Triangle {
  Vec3 p0, e1, e2;
  ShapeKind kind;
  uint32_t shape;  // mesh or instance
  uint32_t primitive;
  uint32_t material;
};

struct TriangleHit {
  double t, u, v;
};

// Moller-Trumbore with inclusive edges, so a ray through a shared edge hits both triangles (the
// transmittance rule then merges them into one crossing, as the Embree filter does).
bool hit_triangle(const Triangle& tri, const Vec3& o, const Vec3& d, TriangleHit& hit) {
  const Vec3 p = cross(d, tri.e2);
  const double det = dot(tri.e1, p);
  if (det == 0.0 || !std::isfinite(det)) return false;
  const double inv = 1.0 / det;
  const Vec3 s = o - tri.p0;
  const double u = dot(s, p) * inv;
  if (u < 0.0 || u > 1.0) return false;
  const Vec3 q = cross(s, tri.e1);
  const double v = dot(d, q) * inv;
  if (v < 0.0 || u + v > 1.0) return false;
  hit = {dot(tri.e2, q) * inv, u, v};
  return true;
}

// Real roots t0 <= t1 of |o + t d - c| = r, by the textbook quadratic with the stable q form.
bool hit_sphere(const Sphere& s, const Vec3& o, const Vec3& d, double& t0, double& t1) {
  const Vec3 f = o - s.centre;
  const double a = dot(d, d);
  const double b = 2.0 * dot(f, d);
  const double c = dot(f, f) - s.radius * s.radius;
  const double disc = b * b - 4.0 * a * c;
  if (disc < 0.0 || a == 0.0) return false;
  const double q = -0.5 * (b + std::copysign(std::sqrt(disc), b));
  if (q == 0.0) {
    t0 = t1 = 0.0;
    return true;
  }
  t0 = q / a;
  t1 = c / q;
  if (t0 > t1) std::swap(t0, t1);
  return true;
}

class BruteForceTracer final : public RayTracer {
 public:
  explicit BruteForceTracer(const Scene& scene) : scene_(scene) {
    auto add = [&](const TriangleMesh& mesh, const Transform* to_world, ShapeKind kind,
                   uint32_t shape, uint32_t material, const SourceLocation& where) {
      if (material >= scene.materials.size())
        throw SceneError(where, "mesh material index out of range");
      for (uint32_t i = 0; i < mesh.triangle_count(); ++i) {
        const uint32_t* idx = &mesh.indices[3 * size_t(i)];
        Vec3 p[3];
        for (int k = 0; k < 3; ++k) {
          if (idx[k] >= mesh.vertex_count()) throw SceneError(where, "vertex index out of range");
          p[k] = to_world ? to_world->point(mesh.vertex(idx[k])) : mesh.vertex(idx[k]);
        }
        triangles_.push_back({p[0], p[1] - p[0], p[2] - p[0], kind, shape, i, material});
      }
    };
    for (uint32_t m = 0; m < scene.meshes.size(); ++m) {
      const TriangleMesh& mesh = scene.meshes[m];
      add(mesh, nullptr, ShapeKind::Mesh, m, mesh.material, mesh.where);
    }
    for (uint32_t i = 0; i < scene.instances.size(); ++i) {
      const MeshInstance& instance = scene.instances[i];
      if (instance.prototype >= scene.prototypes.size())
        throw SceneError(instance.where, "instance prototype index out of range");
      add(scene.prototypes[instance.prototype], &instance.object_to_world, ShapeKind::Instance, i,
          instance.material, instance.where);
    }
    for (const Sphere& s : scene.spheres)
      if (s.material >= scene.materials.size())
        throw SceneError(s.where, "sphere material index out of range");
  }

  SurfaceHit intersect(const Ray& ray) const override {
    SurfaceHit best;
    double t_best = ray.tmax;
    for (const Triangle& tri : triangles_) {
      TriangleHit h;
      if (!hit_triangle(tri, ray.origin, ray.direction, h)) continue;
      if (!(h.t > ray.tmin && h.t <= t_best)) continue;
      t_best = h.t;
      best = {true, h.t, tri.kind, tri.shape, tri.primitive, h.u, h.v};
    }
    for (uint32_t i = 0; i < scene_.spheres.size(); ++i) {
      double t0, t1;
      if (!hit_sphere(scene_.spheres[i], ray.origin, ray.direction, t0, t1)) continue;
      for (double t : {t0, t1}) {
        if (t > ray.tmin && t <= t_best) {
          t_best = t;
          best = {true, t, ShapeKind::Sphere, i, 0, 0.0, 0.0};
          break;
        }
      }
    }
    return best;
  }

  bool occluded(const Segment& segment) const override {
    return crossings(segment, /*stop_at_first=*/true).blocked;
  }

  double transmittance(const Segment& segment) const override {
    const Crossings c = crossings(segment, false);
    return c.blocked ? 0.0 : c.transmittance;
  }

  std::string name() const override { return "brute-force"; }

 private:
  struct Crossings {
    bool blocked = false;  // opaque surface (or, with stop_at_first, any surface) on the segment
    double transmittance = 1.0;
  };

  double kt(uint32_t material) const { return scene_.materials[material].kt; }

  // Every surface crossing strictly inside the segment (t in (0, 1), `to` excluded).
  Crossings crossings(const Segment& segment, bool stop_at_first) const {
    Crossings result;
    const Vec3 o = segment.from, d = segment.to - segment.from;
    if (d == Vec3{}) return result;
    auto inside = [](double t) { return t > 0.0 && t < 1.0; };

    struct MeshHit {
      ShapeKind kind;
      uint32_t shape;
      double t;
      double kt;
      bool operator<(const MeshHit& o) const {
        return kind != o.kind ? kind < o.kind : shape != o.shape ? shape < o.shape : t < o.t;
      }
    };
    std::vector<MeshHit> mesh_hits;
    for (const Triangle& tri : triangles_) {
      TriangleHit h;
      if (!hit_triangle(tri, o, d, h) || !inside(h.t)) continue;
      const double k = kt(tri.material);
      if (stop_at_first || !(k > 0.0)) {
        result.blocked = true;
        return result;
      }
      mesh_hits.push_back({tri.kind, tri.shape, h.t, k});
    }
    // Triangles of one mesh (or instance) hit at the same point (shared edge or vertex) are one
    // crossing.
    std::sort(mesh_hits.begin(), mesh_hits.end());
    constexpr double kSameCrossing = 1e-6;  // in t, i.e. relative to the segment length
    for (size_t i = 0; i < mesh_hits.size(); ++i) {
      const bool repeat = i > 0 && mesh_hits[i].kind == mesh_hits[i - 1].kind &&
                          mesh_hits[i].shape == mesh_hits[i - 1].shape &&
                          mesh_hits[i].t - mesh_hits[i - 1].t <= kSameCrossing;
      if (!repeat) result.transmittance *= mesh_hits[i].kt;
    }

    for (const Sphere& s : scene_.spheres) {
      double t0, t1;
      if (!hit_sphere(s, o, d, t0, t1)) continue;
      const int count = int(inside(t0)) + int(inside(t1));
      if (count == 0) continue;
      const double k = kt(s.material);
      if (stop_at_first || !(k > 0.0)) {
        result.blocked = true;
        return result;
      }
      result.transmittance *= count == 2 ? k * k : k;
    }
    return result;
  }

  const Scene& scene_;
  std::vector<Triangle> triangles_;
};

}  // namespace

std::unique_ptr<RayTracer> make_brute_force_tracer(const Scene& scene) {
  return std::make_unique<BruteForceTracer>(scene);
}

}  // namespace lmm
