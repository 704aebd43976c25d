// The caustic of a glass ball under the physical weight, measured as the direct light delivered
// to a disc of the floor (integrators/surface_flux.h): LMM's flux converges to RRTA's as h
// shrinks, smoothly, and the 16-bit values keep the lit floor exact beside the caustic's peak.
// The paper scene's sweep is scripts/caustic_flux_sweep.sh.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <vector>

#include "integrators/integrator.h"
#include "integrators/shading.h"
#include "integrators/surface_flux.h"
#include "integrators/tile_renderer.h"
#include "test_scenes.h"

namespace lmm {
namespace {

// A glass ball of radius 1 three units above a small floor, a light straight above it: the ball
// focuses the light about 1.9 below its centre, so on the floor the paths through it have
// crossed: a bright ring (a fold) and a core lit from several directions at once, inside its
// shadow (radius about 1.4).
// With `shelf`, a lit quad level with the ball's top beside it: light leaves a ball of eta 1.5
// at most 6 degrees above the horizontal, so no refracted path reaches it.
Scene caustic_scene(bool shelf = false) {
  Scene scene;
  scene.name = "caustic";
  scene.camera.width = 16;
  scene.camera.height = 12;
  scene.camera.eye = {0, 8, -6};
  scene.camera.look_at = {0, 0, 0};
  scene.lights.push_back({{0, 10, 0}, Rgb(100.0), Falloff::InverseSquare});
  const uint32_t floor = test::add_material(scene, Material{"floor", Rgb(1.0), 0.8});
  const uint32_t glass =
      test::add_material(scene, Material{"glass", Rgb(1.0), 0.0, 0.0, 20, 0.0, 0.9, 1.5});
  test::add_box(scene, {-1.5, -0.5, -1.5}, {1.5, 0, 1.5}, floor);
  test::add_sphere(scene, {0, 3, 0}, 1.0, glass);
  if (shelf) test::add_quad(scene, {1.3, 4.0, 1.0}, {1.7, 0, 0}, {0, 0, -2.0}, floor);
  return scene;
}

struct Method {
  RenderMethod method = RenderMethod::Rrta;
  double step = 0.1;
  LmmDirections directions = LmmDirections::Arrival;
  ShadowMode shadows = ShadowMode::Refracted;
};

std::unique_ptr<Integrator> prepared(const Scene& scene, const RayTracer& tracer, const Method& m) {
  IntegratorSettings settings;
  settings.method = m.method;
  settings.shadows = m.shadows;
  settings.caustic_weight = CausticWeight::Physical;
  settings.light_mesh.step = m.step;
  settings.light_mesh.radius_factor = 1.5;
  settings.light_mesh.directions = m.directions;
  settings.light_mesh.lattice_points = LatticePoints::All;
  auto integrator = make_integrator(scene, tracer, settings);
  Stats stats;
  integrator->prepare(stats);
  return integrator;
}

double caustic_flux(const Method& m, int samples_per_radius = 40) {
  const Scene scene = caustic_scene();
  const auto tracer = make_embree_tracer(scene);
  const auto integrator = prepared(scene, *tracer, m);
  FluxDisc disc;
  disc.centre = {0, 0, 0};
  disc.radius = 1.4;
  disc.samples_per_radius = samples_per_radius;
  const SurfaceFlux f = integrate_direct_light(scene, *tracer, integrator->direct_lighting(), disc);
  EXPECT_EQ(f.missed, 0u);
  return f.flux;
}

// One sweep for both tests below (the lattice values are most of their time).
const std::map<double, double>& lmm_fluxes() {
  static const std::map<double, double> fluxes = [] {
    std::map<double, double> f;
    for (double h : {0.15, 0.1, 0.075, 0.05}) f[h] = caustic_flux({RenderMethod::Lmm, h});
    return f;
  }();
  return fluxes;
}

// A lattice point next to a fold of the caustic is a point sample of a singular density: as a
// point value it could light a whole disc of radius r, and the flux jump from one h to the next.
// As the mean over its cell the flux settles smoothly: monotone in h, or steps within 2 %.
TEST(CausticFlux, LmmFluxVariesSmoothlyWithTheStep) {
  std::vector<double> f;
  for (auto it = lmm_fluxes().rbegin(); it != lmm_fluxes().rend(); ++it) f.push_back(it->second);
  bool rising = true, falling = true, small_steps = true;
  for (size_t i = 1; i < f.size(); ++i) {
    rising = rising && f[i] >= f[i - 1];
    falling = falling && f[i] <= f[i - 1];
    small_steps = small_steps && std::abs(f[i] / f[i - 1] - 1.0) < 0.02;
  }
  EXPECT_TRUE(rising || falling || small_steps) << "fluxes for h 0.15, 0.1, 0.075, 0.05: " << f[0]
                                                << " " << f[1] << " " << f[2] << " " << f[3];
}

// The diffuse term of the refracted light is n.m, m the interpolated irradiance vector: with
// r n.(m/|m|) the focused core, where paths cross, came out brighter by r/|m|, and the flux
// settled 10-14 % above RRTA's.
TEST(CausticFlux, LmmFluxConvergesToRrtas) {
  const double rrta = caustic_flux({RenderMethod::Rrta}, 160);
  const double finest = lmm_fluxes().at(0.05);
  EXPECT_NEAR(finest / rrta, 1.0, 0.01) << "LMM " << finest << ", RRTA " << rrta;
}

// RRTA's physical caustic at 1 spp against 16, in close views of the paper scene's glass-ball
// caustic (the paper's camera, 8 degrees wide: its pixels are those of the paper's 800 x 600
// view) moved by fractions of a pixel between views. A sample's weight as a point value of the
// singular density at the caustic's fold put single pixels at 100-400 times the lit floor beside
// neighbours at a few per cent, and moved the caustic's flux by 2.5-10 %; as the mean over the
// sample's footprint (integrators/light_paths/footprint_mean.h) it stays within 2 %, and no 1 spp
// pixel is far above the brightest of the 16 spp image, whose samples' footprints are 16 times
// smaller.
TEST(CausticFlux, RrtaCausticAtOneSamplePerPixelMatchesSixteen) {
  for (int view = 0; view < 3; ++view) {
    Scene scene = test::paper_scene(1.0, 160, 120);
    scene.camera.look_at = {2.3 + 0.0054 * view, 0, -1.2 + 0.0038 * view};
    scene.camera.vertical_fov_degrees = 8;
    const auto tracer = make_embree_tracer(scene);
    const auto integrator = prepared(scene, *tracer, {RenderMethod::Rrta});
    double flux[2], brightest[2];
    for (int spp : {1, 16}) {
      scene.render.samples_per_pixel = spp;
      const Image image = render_tiles(scene, *tracer, integrator->direct_lighting(), {}).image;
      double sum = 0.0, max = 0.0;
      for (int y = 0; y < image.height(); ++y)
        for (int x = 0; x < image.width(); ++x) {
          sum += image.rgb(x, y).g;
          max = std::max(max, image.rgb(x, y).g);
        }
      flux[spp == 16] = sum;
      brightest[spp == 16] = max;
    }
    EXPECT_NEAR(flux[0] / flux[1], 1.0, 0.02) << "view " << view;
    EXPECT_LT(brightest[0], 1.5 * brightest[1]) << "view " << view;
  }
}

// Where no refracted light reaches, the refracted mode's lattice values are 1 (the light seen
// directly), as in straight mode, while the caustic's peak is hundreds of times that: a 16-bit
// coding scaled by the maximum quantised them in steps of tenths of a per cent (formula 5 as
// written: one channel, v = s + r).
TEST(CausticFlux, LitFloorIsExactBesideTheCaustic) {
  const Scene scene = caustic_scene(true);
  const auto tracer = make_embree_tracer(scene);
  const double step = 0.15;
  const auto straight = prepared(
      scene, *tracer, {RenderMethod::Lmm, step, LmmDirections::Straight, ShadowMode::Straight});
  const auto refracted =
      prepared(scene, *tracer, {RenderMethod::Lmm, step, LmmDirections::Straight});
  RenderCounters counters;
  int compared = 0;
  for (int i = 0; i <= 20; ++i)
    for (int j = 0; j <= 20; ++j) {
      const Ray down{{1.35 + 1.6 * i / 20.0, 4.5, -0.95 + 1.9 * j / 20.0}, {0, -1, 0}};
      const SurfaceHit hit = tracer->intersect(down);
      ASSERT_TRUE(hit.hit);
      const ShadingPoint sp = make_shading_point(scene, down, hit);
      ASSERT_NEAR(sp.surface.position.y, 4.0, 1e-9);
      const double s = straight->direct_lighting().shade(sp, counters).r;
      const double r = refracted->direct_lighting().shade(sp, counters).r;
      ASSERT_GT(s, 0.0);
      // The issue asked for 0.1 %; 1 is a code of the logarithmic palette, so the ratio is 1 to
      // float rounding.
      EXPECT_NEAR(r / s, 1.0, 1e-6) << sp.surface.position.x << ", " << sp.surface.position.z;
      ++compared;
    }
  EXPECT_EQ(compared, 441);
}

}  // namespace
}  // namespace lmm
