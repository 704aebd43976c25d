#pragma once
// Scenes and helpers for the light-path finder tests (integrators/light_paths/light_paths.h).

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <vector>

#include "integrators/light_paths/light_paths.h"
#include "accel/ray_tracer.h"
#include "core/shapes.h"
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

// One light and a unit glass ball (kt 0.8) at the origin: the analytic sphere, or (slices > 0)
// its smooth-normal UV mesh, the two forms the stiff cases compare.
inline Scene one_light_glass_ball(const Vec3& light, double eta, int slices = 0) {
  Scene scene = one_light_scene(light);
  add_glass_sphere(scene, {0, 0, 0}, 1.0, 0.8, eta, slices);
  return scene;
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

// Every field of a path is usable: finite, unit directions, F finite and positive, T in [0, 1].
inline void expect_sane(const LightPath& p) {
  EXPECT_TRUE(is_finite(p.emission_direction));
  EXPECT_TRUE(is_finite(p.arrival_direction));
  EXPECT_NEAR(length(p.emission_direction), 1.0, 1e-9);
  EXPECT_NEAR(length(p.arrival_direction), 1.0, 1e-9);
  EXPECT_TRUE(std::isfinite(p.length));
  EXPECT_GT(p.length, 0.0);
  EXPECT_TRUE(std::isfinite(p.focusing));
  EXPECT_GT(p.focusing, 0.0);
  EXPECT_TRUE(std::isfinite(p.focusing_gain()));
  EXPECT_GE(p.transmittance, 0.0);
  EXPECT_LE(p.transmittance, 1.0);
  EXPECT_TRUE(std::isfinite(p.weight(CausticWeight::Physical)));
}

inline void expect_sane(const std::vector<LightPath>& paths) {
  for (const LightPath& p : paths) expect_sane(p);
}

// The work a query did stays bounded (no runaway Newton or re-tracing loop).
inline void expect_bounded_work(const LightPathCounters& c, double max_traces_per_query) {
  ASSERT_GT(c.queries, 0u);
  EXPECT_LE(double(c.traces) / double(c.queries), max_traces_per_query);
}

// A coarser wavefront grid than the default 128: the build (most of it the refinement along
// silhouettes and facet edges) dominates these tests' run time, and Newton makes the paths exact
// whatever the grid.
inline LightPathOptions grid(int resolution) {
  LightPathOptions o;
  o.wavefront_resolution = resolution;
  return o;
}

inline double angle_between(const Vec3& a, const Vec3& b) {
  return std::atan2(length(cross(a, b)), dot(a, b));
}

}  // namespace lmm::test
