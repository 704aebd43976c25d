// A view's light mesh (LatticePoints::View): preprocessing only the lattice
// points and lights the frame's shaded points read must give the very same image as the whole
// light mesh, with fewer values computed.

#include <gtest/gtest.h>

#include <memory>
#include <string>

#include "accel/ray_tracer.h"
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
