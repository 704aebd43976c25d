// Known analytic answers for the Whitted walker and RRTA's formula (1).

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "accel/ray_tracer.h"
#include "integrators/rrta.h"
#include "integrators/whitted_walker.h"
#include "test_scenes.h"

namespace lmm {
namespace {

using test::add_box;
using test::add_material;
using test::add_quad;
using test::add_sphere;

double relative_error(double got, double want) {
  return std::abs(got - want) / std::max(std::abs(want), 1e-12);
}

// Records where the walker shaded, and returns black.
class RecordingLighting final : public DirectLighting {
 public:
  Rgb shade(const ShadingPoint& p, RenderCounters&) const override {
    points.push_back(p.surface.position);
    return {};
  }
  mutable std::vector<Vec3> points;
};

Rgb expected_phong(const Material& m, const PointLight& light, const Vec3& p, const Vec3& n,
                   const Vec3& view_dir) {
  const Vec3 to_light = light.position - p;
  const double d = length(to_light);
  const Vec3 l = to_light / d;
  const double ndl = dot(n, l);
  if (ndl <= 0) return {};
  const Vec3 r = l * -1.0 - n * (2.0 * dot(l * -1.0, n));
  const double rdv = std::max(0.0, dot(r, -view_dir));
  return light.intensity * (m.colour * (m.kd * ndl) + Rgb(m.ks * std::pow(rdv, m.exponent))) /
         (d * d);
}

TEST(Analytic, LitQuadMatchesFormulaOne) {
  Scene scene;
  Material m{"white", Rgb(0.9, 0.6, 0.3), 0.8, 0.5, 10};
  add_material(scene, m);
  add_quad(scene, {-5, 0, -5}, {0, 0, 10}, {10, 0, 0}, 0);  // normal +y
  scene.lights.push_back({{0.3, 4, 0.7}, Rgb(10, 8, 6), Falloff::InverseSquare});
  scene.render.max_depth = 1;
  const auto tracer = make_embree_tracer(scene);
  const ShadowRayLighting lighting(scene, *tracer);
  const WhittedWalker walker(scene, *tracer, lighting);
  RenderCounters counters;
  int checked = 0;
  for (double x = -3; x <= 3; x += 0.37) {
    for (double z = -3; z <= 3; z += 0.41) {
      const Vec3 eye{0.1, 5, -6};
      const Vec3 target{x, 0, z};
      const Ray ray{eye, normalize(target - eye)};
      const Rgb got = walker.trace_camera_ray(ray, counters, nullptr);
      const Rgb want = expected_phong(m, scene.lights[0], target, {0, 1, 0}, ray.direction);
      ASSERT_LT(relative_error(got.r, want.r), 1e-4) << x << " " << z;
      ASSERT_LT(relative_error(got.g, want.g), 1e-4);
      ASSERT_LT(relative_error(got.b, want.b), 1e-4);
      ++checked;
    }
  }
  EXPECT_GT(checked, 200);
  EXPECT_EQ(counters.shadow_rays, uint64_t(checked));
}

TEST(Analytic, LitSphereMatchesFormulaOneWithNoFalloff) {
  Scene scene;
  Material m{"red", Rgb(1, 0.2, 0.1), 0.7, 0.3, 40};
  add_material(scene, m);
  const Vec3 c{0.5, 1, 2};
  const double radius = 1.5;
  add_sphere(scene, c, radius, 0);
  scene.lights.push_back({{-3, 6, -4}, Rgb(2.0), Falloff::None});
  scene.render.max_depth = 1;
  const auto tracer = make_embree_tracer(scene);
  const ShadowRayLighting lighting(scene, *tracer);
  const WhittedWalker walker(scene, *tracer, lighting);
  RenderCounters counters;
  const Vec3 eye{0, 0, -8};
  int lit = 0;
  for (double sx = -0.18; sx <= 0.18; sx += 0.013) {
    for (double sy = -0.1; sy <= 0.25; sy += 0.013) {
      const Ray ray{eye, normalize(Vec3{sx, sy, 1})};
      // Closest root of |o + t d - c| = R.
      const Vec3 oc = ray.origin - c;
      const double b = dot(oc, ray.direction);
      const double disc = b * b - (dot(oc, oc) - radius * radius);
      if (disc <= 0.05) continue;  // skip silhouette rays
      const Vec3 p = ray.at(-b - std::sqrt(disc));
      const Vec3 n = normalize(p - c);
      const Rgb want = expected_phong(m, {{-3, 6, -4}, Rgb(1.0), Falloff::None}, p, n,
                                      ray.direction) * 2.0;
      // Falloff none: the expected_phong above divided by d^2; undo it.
      const double d = length(Vec3{-3, 6, -4} - p);
      const Rgb want_none = want * (d * d);
      const Rgb got = walker.trace_camera_ray(ray, counters, nullptr);
      ASSERT_LT(std::abs(got.r - want_none.r), 1e-4 * std::max(1.0, want_none.r));
      ASSERT_LT(std::abs(got.g - want_none.g), 1e-4 * std::max(1.0, want_none.g));
      if (want_none.r > 0) ++lit;
    }
  }
  EXPECT_GT(lit, 50);
}

// A floor point whose segment to the light passes through a semitransparent sphere sees kt^2
// (two crossings) of its unshadowed light, whatever eta is (straight mode ignores refraction).
TEST(Analytic, SemitransparentSphereShadowIsKtSquared) {
  for (double kt : {0.6, 0.25, 1.0}) {
    Scene scene;
    add_material(scene, Material{"floor", Rgb(1.0), 0.8});
    add_material(scene, Material{"glass", Rgb(1.0), 0.1, 0.4, 80, 0.1, kt, 1.5});
    add_box(scene, {-6, -0.5, -6}, {6, 0, 6}, 0);
    const Vec3 light{0, 10, 4};
    scene.lights.push_back({light, Rgb(120.0), Falloff::InverseSquare});
    const Vec3 floor_point{1.0, 0.0, -0.5};
    add_sphere(scene, floor_point + normalize(light - floor_point) * 3.0, 1.0, 1);
    const auto tracer = make_embree_tracer(scene);
    const ShadowRayLighting lighting(scene, *tracer);
    RenderCounters counters;
    const Ray down{floor_point + Vec3{0, 0.1, 0}, {0, -1, 0}};
    const SurfaceHit hit = tracer->intersect(down);
    ASSERT_TRUE(hit.hit);
    const ShadingPoint sp = make_shading_point(scene, down, hit);
    const Rgb shadowed = lighting.shade(sp, counters);
    const Rgb unshadowed = local_illumination(sp, scene.lights[0], normalize(light - floor_point),
                                              length(light - floor_point));
    EXPECT_NEAR(shadowed.r / unshadowed.r, kt * kt, 1e-6) << "kt " << kt;
  }
}

TEST(Analytic, OpaqueSphereShadowIsBlack) {
  Scene scene;
  add_material(scene, Material{"floor", Rgb(1.0), 0.8});
  add_material(scene, Material{"opaque", Rgb(1.0), 0.7});
  add_box(scene, {-6, -0.5, -6}, {6, 0, 6}, 0);
  scene.lights.push_back({{0, 10, 4}, Rgb(120.0), Falloff::InverseSquare});
  add_sphere(scene, {0, 2, 2}, 1.0, 1);
  const auto tracer = make_embree_tracer(scene);
  const ShadowRayLighting lighting(scene, *tracer);
  RenderCounters counters;
  // The floor point straight below the line light -> sphere centre.
  const Vec3 light{0, 10, 4}, c{0, 2, 2};
  const Vec3 p = light + (c - light) * (10.0 / 8.0);
  const Ray down{p + Vec3{0, 0.1, 0}, {0, -1, 0}};
  const ShadingPoint sp = make_shading_point(scene, down, tracer->intersect(down));
  EXPECT_EQ(lighting.shade(sp, counters), Rgb());
}

// A ray through a glass slab of thickness t at incidence theta leaves parallel to itself, shifted
// sideways by t sin(theta - theta_t) / cos(theta_t).
TEST(Analytic, GlassSlabShiftsRayByTextbookAmount) {
  const double thickness = 0.5, eta = 1.5;
  Scene scene;
  add_material(scene, Material{"glass", Rgb(1.0), 0.0, 0.0, 1, 0.0, 1.0, eta});
  add_material(scene, Material{"wall", Rgb(1.0), 0.8});
  add_box(scene, {-5, -thickness, -5}, {5, 0, 5}, 0);  // slab between y = -t and 0
  add_quad(scene, {-20, -3, -20}, {0, 0, 40}, {40, 0, 0}, 1);  // receiver at y = -3
  scene.render.max_depth = 3;
  scene.render.min_weight = 0.0;
  const auto tracer = make_embree_tracer(scene);
  for (double theta_deg : {0.0, 15.0, 30.0, 45.0, 60.0, 75.0}) {
    const double theta = radians(theta_deg);
    RecordingLighting recorder;
    const WhittedWalker walker(scene, *tracer, recorder);
    RenderCounters counters;
    const Vec3 entry{0.2, 0, 0.1};
    const Vec3 dir{std::sin(theta), -std::cos(theta), 0};
    walker.trace_camera_ray({entry - dir * 2.0, dir}, counters, nullptr);
    ASSERT_EQ(recorder.points.size(), 3u) << theta_deg;  // slab top, slab bottom, receiver
    const Vec3 straight = entry + dir * (3.0 / std::cos(theta));
    const double theta_t = std::asin(std::sin(theta) / eta);
    const double shift = thickness * std::sin(theta - theta_t) / std::cos(theta_t);
    // The shift is perpendicular to the ray; on the receiver plane it spans shift / cos(theta).
    const double along_plane = shift / std::cos(theta);
    // Each refracted ray starts off its surface by the spawn offset (relative to the slab's size,
    // 10), which moves its line sideways by at most that much per interface.
    const double tolerance = 4 * kRelativeSpawnOffset * 10 / std::max(0.1, std::cos(theta));
    EXPECT_NEAR(straight.x - recorder.points[2].x, along_plane, tolerance) << theta_deg;
    EXPECT_NEAR(recorder.points[2].z, entry.z, 1e-5);
  }
}

// Inside glass (eta 1.5) a ray steeper than the critical angle asin(1/1.5) leaves; past it all of
// the transmitted weight goes into the reflected branch.
TEST(Analytic, TotalInternalReflectionAtTheCriticalAngle) {
  const double eta = 1.5;
  const double critical = std::asin(1.0 / eta);
  Vec3 out;
  const Vec3 n{0, -1, 0};  // facing the inside ray that travels upwards
  auto dir_at = [](double a) { return Vec3{std::sin(a), std::cos(a), 0}; };
  EXPECT_TRUE(refract(dir_at(critical - 1e-6), n, eta, out));
  EXPECT_NEAR(out.y, 0.0, 1e-2);  // leaves grazing
  EXPECT_FALSE(refract(dir_at(critical + 1e-6), n, eta, out));

  Scene scene;
  add_material(scene, Material{"glass", Rgb(1.0), 0.0, 0.0, 1, 0.0, 1.0, eta});
  add_box(scene, {-50, -1, -50}, {50, 0, 50}, 0);
  scene.render.max_depth = 2;
  scene.render.min_weight = 0.0;
  const auto tracer = make_embree_tracer(scene);
  RecordingLighting recorder;
  const WhittedWalker walker(scene, *tracer, recorder);
  for (double delta : {-0.01, 0.01}) {
    RenderCounters counters;
    const Vec3 start{0, -0.5, 0};
    walker.trace_camera_ray({start, dir_at(critical + delta)}, counters, nullptr);
    if (delta < 0) {
      EXPECT_EQ(counters.refraction_rays, 1u);
      EXPECT_EQ(counters.reflection_rays, 0u);  // kr = 0 and no TIR: nothing reflected
    } else {
      EXPECT_EQ(counters.refraction_rays, 0u);
      EXPECT_EQ(counters.reflection_rays, 1u);  // the kt share went into reflection
    }
  }
}

TEST(Analytic, AmbientTermIsColourTimesKd) {
  Scene scene;
  add_material(scene, Material{"m", Rgb(0.5, 0.25, 1.0), 0.8});
  add_quad(scene, {-5, 0, -5}, {0, 0, 10}, {10, 0, 0}, 0);
  scene.render.ambient = Rgb(0.1, 0.2, 0.3);
  const auto tracer = make_embree_tracer(scene);
  const ShadowRayLighting lighting(scene, *tracer);
  const WhittedWalker walker(scene, *tracer, lighting);
  RenderCounters counters;
  const Rgb got = walker.trace_camera_ray({{0, 1, 0}, {0, -1, 0}}, counters, nullptr);
  EXPECT_NEAR(got.r, 0.1 * 0.5 * 0.8, 1e-12);
  EXPECT_NEAR(got.g, 0.2 * 0.25 * 0.8, 1e-12);
  EXPECT_NEAR(got.b, 0.3 * 1.0 * 0.8, 1e-12);
}

TEST(Analytic, MirrorReflectionWeightAndDepthLimit) {
  Scene scene;
  add_material(scene, Material{"mirror", Rgb(1.0), 0.0, 0.0, 1, 0.5});
  add_quad(scene, {-5, 0, -5}, {0, 0, 10}, {10, 0, 0}, 0);
  scene.render.background = Rgb(2.0);
  const auto tracer = make_embree_tracer(scene);
  const ShadowRayLighting lighting(scene, *tracer);
  const WhittedWalker walker(scene, *tracer, lighting);
  RenderCounters counters;
  const Ray ray{{0, 1, -1}, normalize(Vec3{0, -1, 1})};
  EXPECT_NEAR(walker.trace_camera_ray(ray, counters, nullptr).g, 0.5 * 2.0, 1e-12);
  scene.render.max_depth = 1;  // primary hit only: the reflected background is not seen
  EXPECT_EQ(walker.trace_camera_ray(ray, counters, nullptr), Rgb());
  scene.render.max_depth = 5;
  scene.render.min_weight = 0.6;  // the branch weight 0.5 is below it
  EXPECT_EQ(walker.trace_camera_ray(ray, counters, nullptr), Rgb());
}

}  // namespace
}  // namespace lmm
