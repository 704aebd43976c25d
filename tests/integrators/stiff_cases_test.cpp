// Stiff and extreme scenes in all four modes (RRTA and LMM, straight and refracted shadows): every
// pixel must stay finite and >= 0. Each case is the paper scene with one thing pushed to its edge.

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include "accel/ray_tracer.h"
#include "integrators/integrator.h"
#include "integrators/tile_renderer.h"
#include "test_scenes.h"

namespace lmm {
namespace {

constexpr uint32_t kGlass = 2;  // test::paper_scene's materials: floor, opaque, glass
constexpr int kWidth = 24, kHeight = 18;

struct StiffCase {
  std::string name;
  std::function<void(Scene&)> change;
  double scale = 1.0;  // of the paper scene (and of the lattice step)
  // Refracting surfaces per path, 0 for the default. Twenty shells make the default search (4 of
  // 21 spheres) take seconds per frame; which paths exist is not what this test is about.
  int max_crossings = 0;
};

std::vector<StiffCase> stiff_cases() {
  auto glass = [](auto set) { return [set](Scene& s) { set(s.materials[kGlass]); }; };
  return {
      {"eta_1", glass([](Material& m) { m.eta = 1.0; })},
      {"eta_1_plus_1e_6", glass([](Material& m) { m.eta = 1.0 + 1e-6; })},
      {"kt_0", glass([](Material& m) { m.kt = 0.0; })},
      {"kt_1", glass([](Material& m) { m.kt = 1.0; })},
      {"radius_1e_4", [](Scene& s) { test::add_sphere(s, {0, 1e-4, -1}, 1e-4, kGlass); }},
      {"radius_1e4", [](Scene& s) { test::add_sphere(s, {0, 0, 0}, 1e4, kGlass); }},
      {"scaled_1e_3", [](Scene&) {}, 1e-3},
      {"scaled_1e3", [](Scene&) {}, 1e3},
      {"light_inside_glass", [](Scene& s) { s.lights[0].position = {2, 2, 0}; }},
      {"camera_inside_glass",
       [](Scene& s) {
         s.camera.eye = {2, 2, 0.5};
         s.camera.look_at = {-2, 1, 0};
       }},
      {"twenty_nested_shells",
       [](Scene& s) {
         for (int k = 1; k <= 20; ++k) test::add_sphere(s, {2, 2, 0}, 2.0 + 0.05 * k, kGlass);
       },
       1.0, 1},
  };
}

struct Mode {
  RenderMethod method;
  ShadowMode shadows;
};

class StiffCases : public ::testing::TestWithParam<size_t> {};

TEST_P(StiffCases, EveryPixelFiniteAndNonNegativeInAllFourModes) {
  const StiffCase c = stiff_cases()[GetParam()];
  Scene scene = test::paper_scene(c.scale, kWidth, kHeight);
  c.change(scene);
  const auto tracer = make_embree_tracer(scene);
  for (const Mode mode : {Mode{RenderMethod::Rrta, ShadowMode::Straight},
                          Mode{RenderMethod::Rrta, ShadowMode::Refracted},
                          Mode{RenderMethod::Lmm, ShadowMode::Straight},
                          Mode{RenderMethod::Lmm, ShadowMode::Refracted}}) {
    IntegratorSettings settings;
    settings.method = mode.method;
    settings.shadows = mode.shadows;
    settings.light_mesh.step = 0.15 * c.scale;
    if (c.max_crossings > 0) settings.paths.max_crossings = c.max_crossings;
    const auto integrator = make_integrator(scene, *tracer, settings);
    Stats stats;
    integrator->prepare(stats);
    const Image image = render_tiles(scene, *tracer, integrator->direct_lighting(), {}).image;
    const std::string label = c.name + " " + std::string(to_string(mode.method)) + "/" +
                              std::string(to_string(mode.shadows));
    int bad = 0;
    for (int y = 0; y < kHeight; ++y)
      for (int x = 0; x < kWidth; ++x) {
        const Rgb p = image.rgb(x, y);
        for (double v : {p.r, p.g, p.b}) bad += !(std::isfinite(v) && v >= 0.0);
      }
    EXPECT_EQ(bad, 0) << label;
  }
}

INSTANTIATE_TEST_SUITE_P(Scenes, StiffCases, ::testing::Range(size_t(0), stiff_cases().size()),
                         [](const ::testing::TestParamInfo<size_t>& case_info) {
                           return stiff_cases()[case_info.param].name;
                         });

}  // namespace
}  // namespace lmm
