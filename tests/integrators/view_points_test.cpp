// A view's light mesh (LatticePoints::View): preprocessing only the lattice
// points and lights the frame's shaded points read must give the very same image as the whole
// light mesh, with fewer values computed.

#include <gtest/gtest.h>

#include <memory>
#include <string>

#include "accel/ray_tracer.h"
#include "core/stats.h"
#include "integrators/integrator.h"
#include "integrators/tile_renderer.h"
#include "test_scenes.h"

namespace lmm {
namespace {

using test::bit_identical;

struct ViewRender {
  Image image;
  Stats stats;
};

ViewRender render(const Scene& scene, LatticePoints points, ShadowMode shadows, double step) {
  const auto tracer = make_embree_tracer(scene);
  IntegratorSettings settings;
  settings.method = RenderMethod::Lmm;
  settings.light_mesh.step = step;
  settings.light_mesh.lattice_points = points;
  settings.shadows = shadows;
  const auto integrator = make_integrator(scene, *tracer, settings);
  ViewRender out;
  integrator->prepare(out.stats);
  out.image = render_tiles(scene, *tracer, integrator->direct_lighting(), {}).image;
  return out;
}

double light_mesh_number(const Stats& stats, const char* key) {
  return stats.find_section("light_mesh")->number(key);
}

// The paper scene with a second light under the floor: no shaded point above the floor weighs
// it, so its values are masked out of the view's mesh.
Scene two_light_paper_scene(int width, int height) {
  Scene scene = test::paper_scene(1.0, width, height);
  scene.lights.push_back({Vec3{1, -3, 1}, Rgb(40.0), Falloff::InverseSquare});
  return scene;
}

TEST(ViewLatticePoints, StraightShadowsGiveTheSameImageWithFewerValues) {
  const Scene scene = two_light_paper_scene(96, 72);
  const ViewRender all = render(scene, LatticePoints::All, ShadowMode::Straight, 0.15);
  const ViewRender view = render(scene, LatticePoints::View, ShadowMode::Straight, 0.15);
  EXPECT_TRUE(bit_identical(all.image, view.image));
  const double kept = light_mesh_number(view.stats, "needed_points");
  // Every point the view reads is near a surface: the view's search keeps them all.
  EXPECT_EQ(light_mesh_number(view.stats, "view_points"), kept);
  EXPECT_LT(kept, 0.7 * light_mesh_number(all.stats, "needed_points"));
  // The light under the floor: at least the floor's kept points need none of its values.
  EXPECT_GT(light_mesh_number(view.stats, "masked_values"), 0.1 * kept);
  EXPECT_LT(light_mesh_number(view.stats, "segments"), light_mesh_number(all.stats, "segments"));
  EXPECT_GT(view.stats.find_section("light_mesh_view_pass")->number("shading_points"), 96 * 72 / 2);
}

TEST(ViewLatticePoints, SeveralSamplesPerPixelAndRefractedShadowsGiveTheSameImage) {
  Scene scene = test::paper_scene(1.0, 48, 36);
  scene.render.samples_per_pixel = 4;
  for (ShadowMode shadows : {ShadowMode::Straight, ShadowMode::Refracted}) {
    const ViewRender all = render(scene, LatticePoints::All, shadows, 0.2);
    const ViewRender view = render(scene, LatticePoints::View, shadows, 0.2);
    EXPECT_TRUE(bit_identical(all.image, view.image)) << to_string(shadows);
    EXPECT_LT(light_mesh_number(view.stats, "needed_points"),
              light_mesh_number(all.stats, "needed_points"));
    // Refracted values are seen along their arrival directions: no light is masked there.
    if (shadows == ShadowMode::Refracted) {
      EXPECT_EQ(light_mesh_number(view.stats, "masked_values"), 0.0);
    }
  }
}

TEST(ViewLatticePoints, AutoChoosesTheViewOnlyWhenValuesOutnumberTheSamples) {
  // 16x12 samples against tens of thousands of points: the pass is cheap.
  const ViewRender small = render(test::paper_scene(1.0, 16, 12), LatticePoints::Auto,
                                  ShadowMode::Straight, 0.15);
  EXPECT_NE(small.stats.find_section("light_mesh_view_pass"), nullptr);
  // Far more samples than points at a coarse step: every point, no pass.
  const ViewRender large = render(test::paper_scene(1.0, 320, 240), LatticePoints::Auto,
                                  ShadowMode::Straight, 0.6);
  EXPECT_EQ(large.stats.find_section("light_mesh_view_pass"), nullptr);
}

// The search for every point walks every triangle, at about the cost of a sample of the pass: a
// scene with more triangles than the frame has samples takes the view, however few its values.
TEST(ViewLatticePoints, AutoChoosesTheViewWhenTrianglesOutnumberTheSamples) {
  Scene scene = test::paper_scene(1.0, 320, 240);
  // A 0.5 x 0.5 patch above the floor in 2 x 220 x 220 triangles: a few lattice points, more
  // triangles (96,800) than the 76,800 samples.
  TriangleMesh patch;
  constexpr int kSide = 220;
  for (int i = 0; i <= kSide; ++i)
    for (int j = 0; j <= kSide; ++j)
      patch.add_vertex({-4.0 + 0.5 * i / kSide, 0.3, -3.0 + 0.5 * j / kSide});
  for (uint32_t i = 0; i < kSide; ++i)
    for (uint32_t j = 0; j < kSide; ++j) {
      const uint32_t a = i * (kSide + 1) + j, b = a + 1, c = a + kSide + 1, d = c + 1;
      patch.indices.insert(patch.indices.end(), {a, b, d, a, d, c});
    }
  scene.meshes.push_back(std::move(patch));
  const ViewRender with_patch = render(scene, LatticePoints::Auto, ShadowMode::Straight, 0.6);
  EXPECT_NE(with_patch.stats.find_section("light_mesh_view_pass"), nullptr);
}

// A sky dome (an opaque sphere of radius 1e4 around the scene) has 1.7e11 lattice points near it
// at h = 0.15, and a frame reads a few thousand of them. The view's search walked every lattice
// column of the dome's box (1.8e10) and took minutes even at 32x24; RRTA takes a fraction of a
// second. Auto must take the view, and the view's mesh must hold only what the frame reads.
TEST(ViewLatticePoints, ASkyDomeAddsOnlyThePointsTheFrameReads) {
  Scene scene = test::paper_scene(1.0, 32, 24);
  const ViewRender without = render(scene, LatticePoints::View, ShadowMode::Straight, 0.15);
  const uint32_t sky = test::add_material(scene, Material{"sky", Rgb(0.5, 0.6, 0.8), 0.5});
  test::add_sphere(scene, {0, 0, 0}, 1e4, sky);
  const Timer timer;
  const ViewRender with = render(scene, LatticePoints::Auto, ShadowMode::Straight, 0.15);
  const double seconds = timer.seconds();
  ASSERT_NE(with.stats.find_section("light_mesh_view_pass"), nullptr);  // auto took the view
  const double added = light_mesh_number(with.stats, "needed_points") -
                       light_mesh_number(without.stats, "needed_points");
  // A shaded point reads at most the 7^3 lattice points of its box at kl = 1.5; the dome is seen
  // in about half the pixels.
  EXPECT_GT(added, 0.0);
  EXPECT_LT(added, 32.0 * 24.0 * 343.0);
  EXPECT_LT(seconds, 30.0);  // about 0.1 s; minutes before
  // The dome is lit: the light's values were computed for the dome points the frame reads.
  double sky_pixels = 0;
  for (int y = 0; y < 4; ++y)
    for (int x = 0; x < 32; ++x) sky_pixels += with.image.rgb(x, y).g > 0.0;
  EXPECT_GT(sky_pixels, 0.0);
}

TEST(ViewLatticePoints, AViewOfNothingNeedsNoPoints) {
  Scene scene = test::paper_scene(1.0, 24, 18);
  scene.camera.look_at = scene.camera.eye + Vec3{0, 1, 0};  // straight up, at the sky
  scene.camera.up = {0, 0, 1};
  const ViewRender view = render(scene, LatticePoints::View, ShadowMode::Straight, 0.2);
  EXPECT_EQ(light_mesh_number(view.stats, "needed_points"), 0.0);
  EXPECT_EQ(light_mesh_number(view.stats, "segments"), 0.0);
}

}  // namespace
}  // namespace lmm
