// A scene written with instances renders as the same scene with transformed copies, in RRTA and
// LMM, straight and refracted: opaque ellipsoids (non-uniform scale: normals by the inverse
// transpose), a semitransparent non-refracting instance (the kt filter), and faceted glass, once
// mirrored (negative determinant: the faces must stay outward, or refraction turns inside out).

#include <gtest/gtest.h>

#include "core/shapes.h"
#include "integrators/render_job.h"
#include "test_scenes.h"

namespace lmm {
namespace {

using test::rmse;

Scene instanced_scene() {
  Scene scene;
  scene.name = "instances";
  scene.camera.eye = {0, 5, -9};
  scene.camera.look_at = {0, 0.8, 0};
  scene.camera.vertical_fov_degrees = 40;
  scene.camera.width = 72;
  scene.camera.height = 54;
  scene.lights.push_back({{-3, 9, -2}, Rgb(110.0), Falloff::InverseSquare});
  scene.lights.push_back({{4, 6, -5}, Rgb(40.0), Falloff::InverseSquare});
  const uint32_t floor = test::add_material(scene, Material{"floor", Rgb(1.0), 0.8});
  const uint32_t red = test::add_material(scene, Material{"red", Rgb(0.9, 0.3, 0.2), 0.7, 0.3, 40});
  const uint32_t veil = test::add_material(
      scene, Material{"veil", Rgb(0.6, 0.9, 0.6), 0.3, 0.2, 30, 0.0, 0.6, 1.0});
  const uint32_t glass = test::add_material(
      scene, Material{"glass", Rgb(0.9, 0.95, 1.0), 0.1, 0.4, 80, 0.1, 0.7, 1.5});
  test::add_box(scene, {-6, -0.5, -6}, {6, 0, 6}, floor);

  scene.prototypes.push_back(make_uv_sphere({0, 0, 0}, 1.0, 24, 12));  // smooth
  // Faceted and lopsided (the pole is off-centre), so a mirror image differs from the original.
  TriangleMesh gem = make_uv_sphere({0.3, 0, 0}, 0.8, 7, 4);
  gem.normals.clear();
  for (size_t i = 0; i < gem.vertex_count(); ++i)
    if (gem.positions()[3 * i + 1] > 0.5f) gem.positions()[3 * i] += 0.35f;
  scene.prototypes.push_back(std::move(gem));

  auto place = [&](uint32_t prototype, uint32_t material, const Transform& t) {
    scene.instances.push_back(
        {"instance" + std::to_string(scene.instances.size()), prototype, material, t, {}});
  };
  place(0, red, Transform::translate({-2.5, 0.6, 1}) * Transform::rotate({0, 0, 1}, 25) *
                    Transform::scale({1.0, 0.6, 0.8}));
  place(0, red, Transform::translate({2.6, 0.8, 2}) * Transform::rotate({1, 1, 0}, 60) *
                    Transform::scale({0.5, 0.8, 1.2}));
  place(0, veil, Transform::translate({0, 1.1, -1.5}) * Transform::scale({1.4, 0.7, 0.7}));
  place(1, glass, Transform::translate({-0.9, 1.0, 1.8}) * Transform::rotate({0, 1, 0}, 40));
  place(1, glass, Transform::translate({1.2, 1.0, 0.2}) * Transform::rotate({0, 1, 0}, 40) *
                      Transform::scale({-1, 1, 1}));
  return scene;
}

double instanced_vs_flattened(const Scene& scene, const IntegratorSettings& settings) {
  Scene flat = scene;
  flatten_instances(flat);
  const RenderJobResult a = run_render_job(scene, settings), b = run_render_job(flat, settings);
  EXPECT_EQ(a.stats.number("triangles"), b.stats.number("triangles"));
  EXPECT_LT(a.stats.number("stored_triangles"), b.stats.number("stored_triangles"));
  return rmse(a.image, b.image);
}

TEST(Instancing, RendersAsTransformedCopiesInRrtaAndLmm) {
  const Scene scene = instanced_scene();
  ASSERT_TRUE(scene.instances[4].object_to_world.flips_orientation());
  for (const char* method : {"rrta", "lmm"}) {
    IntegratorSettings settings;
    settings.method = kRenderMethodNames.parse(method);
    settings.light_mesh.step = 0.2;
    const double e = instanced_vs_flattened(scene, settings);
    EXPECT_LT(e, 1e-4) << method;
    // The comparison can tell: the mirror image of the glass gem is another picture.
    Scene unmirrored = scene;
    unmirrored.instances[4].object_to_world =
        scene.instances[4].object_to_world * Transform::scale({-1, 1, 1});
    const double mirror = rmse(run_render_job(scene, settings).image,
                               run_render_job(unmirrored, settings).image);
    EXPECT_GT(mirror, 1e-3) << method;
  }
}

TEST(Instancing, RendersAsTransformedCopiesWithRefractedShadows) {
  Scene scene = instanced_scene();
  scene.camera.width = 48;
  scene.camera.height = 36;
  for (const char* method : {"rrta", "lmm"}) {
    IntegratorSettings settings;
    settings.method = kRenderMethodNames.parse(method);
    settings.light_mesh.step = 0.3;
    settings.shadows = ShadowMode::Refracted;
    settings.paths.path_grid = 24;
    settings.paths.max_crossings = 2;
    const double e = instanced_vs_flattened(scene, settings);
    EXPECT_LT(e, 1e-4) << method;
  }
}

// 1000 placements of a 9,940-triangle sphere render within a 48 MiB BVH budget (copies of a
// tenth of them exceed it: tests/accel/instancing_test.cpp).
TEST(Instancing, TenMillionRenderedTrianglesRenderInASmallBvhBudget) {
  Scene scene;
  scene.camera.eye = {4.5, 14, -9};
  scene.camera.look_at = {4.5, 0, 4.5};
  scene.camera.width = 64;
  scene.camera.height = 36;
  scene.lights.push_back({{4.5, 30, -10}, Rgb(900.0), Falloff::InverseSquare});
  const uint32_t white = test::add_material(scene, Material{"white", Rgb(1.0), 0.8});
  scene.prototypes.push_back(make_uv_sphere({0, 0, 0}, 0.4, 71, 71));
  for (int i = 0; i < 1000; ++i)
    scene.instances.push_back(
        {"sphere", 0, white,
         Transform::translate({double(i % 10), double(i / 100), double(i / 10 % 10)}), {}});
  RenderJobOptions job;
  job.accel.memory_limit_bytes = size_t(48) << 20;
  const RenderJobResult r = run_render_job(scene, scene.integrator, job);
  EXPECT_EQ(r.stats.number("triangles"), 9'940'000.0);
  EXPECT_EQ(r.stats.number("stored_triangles"), 9'940.0);
  int lit = 0;
  for (int y = 0; y < r.image.height(); ++y)
    for (int x = 0; x < r.image.width(); ++x) lit += r.image.rgb(x, y).r > 0.01;
  EXPECT_GT(lit, r.image.width() * r.image.height() / 4);
  EXPECT_GT(r.counters.shadow_rays, 0u);
}

}  // namespace
}  // namespace lmm
