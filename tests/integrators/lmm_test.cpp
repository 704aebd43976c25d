// The paper's properties of the light meshes method (section 3 of the method document), each
// checked against RRTA on the paper's scene: P1 identity away from shadow boundaries, P2 soft
// monotone penumbrae that widen with kl*h, P3 convergence as h decreases; plus the fallback.

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "accel/ray_tracer.h"
#include "core/camera.h"
#include "core/scene_loader.h"
#include "integrators/integrator.h"
#include "integrators/lmm.h"
#include "integrators/rrta.h"
#include "integrators/tile_renderer.h"
#include "test_scenes.h"

namespace lmm {
namespace {

using test::rmse;

struct Rendered {
  Image image;
  RenderCounters counters;
};

// Psi's weight when a test names none: the renderer's default.
constexpr PsiWeight kDefaultWeight = LightMeshSettings{}.weight;

// A tracer and a prepared integrator (for LMM: its light mesh built) for the scene.
struct Prepared {
  std::unique_ptr<RayTracer> tracer;
  std::unique_ptr<Integrator> integrator;
};

Prepared prepare(const Scene& scene, const std::string& method, double step, double kl,
                 PsiWeight weight = kDefaultWeight) {
  Prepared p;
  p.tracer = make_embree_tracer(scene);
  IntegratorSettings settings;
  settings.method = kRenderMethodNames.parse(method);
  settings.light_mesh.step = step;
  settings.light_mesh.radius_factor = kl;
  settings.light_mesh.weight = weight;
  p.integrator = make_integrator(scene, *p.tracer, settings);
  Stats stats;
  p.integrator->prepare(stats);
  return p;
}

Rendered render(const Scene& scene, const std::string& method, double step, double kl = 1.5,
                TileRenderOptions options = {}, PsiWeight weight = kDefaultWeight) {
  const Prepared p = prepare(scene, method, step, kl, weight);
  TileRenderResult r = render_tiles(scene, *p.tracer, p.integrator->direct_lighting(), options);
  return {std::move(r.image), r.counters};
}

// The paper's properties hold for both of Psi's weights (the plain mean and the smooth kernel).
class LightMeshWeights : public ::testing::TestWithParam<PsiWeight> {};

// P1: where the straight-segment visibility of the light is the same over the whole ball of
// radius r around a pixel's shading point (so no RRTA shadow boundary is within r), LMM and RRTA
// give the same pixel. Primary hits only, so that each pixel has one shading point.
TEST_P(LightMeshWeights, P1IdenticalFarFromShadowBoundaries) {
  Scene scene = test::paper_scene(1.0, 200, 150);
  scene.render.max_depth = 1;
  const double step = 0.15, kl = 1.5, r = step * kl;
  TileRenderOptions options;
  options.aov_depth = true;
  const Rendered rrta = render(scene, "rrta", step, kl, options);
  const Rendered lmm = render(scene, "lmm", step, kl, {}, GetParam());
  const auto tracer = make_embree_tracer(scene);
  const PinholeCamera camera(scene.camera);
  const Vec3 light = scene.lights[0].position;
  int far = 0, near = 0;
  for (int y = 0; y < 150; y += 2) {
    for (int x = 0; x < 200; x += 2) {
      const float depth = rrta.image.plane("depth").at(x, y);
      if (depth <= 0) continue;
      const Ray ray = camera.ray(x + 0.5, y + 0.5);
      const SurfaceHit hit = tracer->intersect(ray);
      const SurfacePoint sp = scene.surface_at(ray, hit);
      const double v0 = tracer->transmittance({sp.spawn_point(light - sp.position), light});
      const Vec3 n_front =
          dot(sp.geometric_normal, ray.direction) < 0 ? sp.geometric_normal : -sp.geometric_normal;
      bool uniform = true;
      const int n = 6;
      for (int i = -n; i <= n && uniform; ++i)
        for (int j = -n; j <= n && uniform; ++j)
          for (int k = -n; k <= n && uniform; ++k) {
            const Vec3 offset = Vec3{double(i), double(j), double(k)} * (r * 1.05 / n);
            // The front half-ball: Psi never uses lattice points behind the surface.
            if (length(offset) > r * 1.05 || dot(offset, n_front) < 0) continue;
            const Vec3 q = sp.spawn_point(n_front) + offset;
            uniform = tracer->transmittance({q, light}) == v0;
          }
      if (!uniform) {
        ++near;
        continue;
      }
      ++far;
      const Rgb a = lmm.image.rgb(x, y), b = rrta.image.rgb(x, y);
      for (int c = 0; c < 3; ++c) {
        const double va = c == 0 ? a.r : (c == 1 ? a.g : a.b);
        const double vb = c == 0 ? b.r : (c == 1 ? b.g : b.b);
        ASSERT_LE(std::abs(va - vb), 1e-5 * std::max(std::abs(vb), 1e-3))
            << "pixel " << x << "," << y << " channel " << c << " visibility " << v0;
      }
    }
  }
  EXPECT_GT(far, 2000);
  EXPECT_GT(near, 100);
}

// Direct light on the floor along a line that crosses the opaque sphere's shadow, divided by the
// unshadowed light: RRTA steps from 0 to 1, LMM ramps.
std::vector<double> shadow_profile(const Scene& scene, const std::string& method, double step,
                                   double kl, const std::vector<double>& xs, double z,
                                   PsiWeight weight = kDefaultWeight) {
  const Prepared p = prepare(scene, method, step, kl, weight);
  const RayTracer* tracer = p.tracer.get();
  const Integrator* integrator = p.integrator.get();
  std::vector<double> profile;
  for (double x : xs) {
    const Ray down{{x, 0.05, z}, {0, -1, 0}};
    const ShadingPoint sp = make_shading_point(scene, down, tracer->intersect(down));
    RenderCounters counters;
    const Vec3 to_light = scene.lights[0].position - sp.surface.position;
    const Rgb lit = local_illumination(sp, scene.lights[0], normalize(to_light), length(to_light));
    profile.push_back(integrator->direct_lighting().shade(sp, counters).g / lit.g);
  }
  return profile;
}

double penumbra_width(const std::vector<double>& xs, const std::vector<double>& profile) {
  double lo = 0, hi = 0;
  for (size_t i = 0; i < xs.size(); ++i) {
    if (profile[i] <= 0.02) lo = xs[i];
    if (profile[i] < 0.98) hi = xs[i];
  }
  return std::abs(hi - lo);
}

// With the paper's plain mean (the smooth weight's profile is tested for its steps below).
TEST(LightMeshProperties, P2PenumbraIsMonotoneAndWidensWithRadius) {
  Scene scene = test::paper_scene();
  scene.spheres.pop_back();  // the opaque sphere alone
  // The shadow of the sphere at (-2,1,0) from (0,10,4) is centred near (-2.22, 0, -0.44); walk
  // from inside it towards -x, across its edge.
  std::vector<double> xs;
  for (double x = -2.2; x >= -4.2; x -= 0.004) xs.push_back(x);
  const double z = -0.44;
  // Widths are averaged over a few parallel lines: along one line the lattice's alignment with
  // the shadow edge makes the width jitter by about a step.
  const std::vector<double> zs = {-0.64, -0.54, -0.44, -0.34, -0.24};
  auto mean_width = [&](const std::string& method, double step, double kl) {
    double sum = 0;
    for (double line_z : zs)
      sum +=
          penumbra_width(xs, shadow_profile(scene, method, step, kl, xs, line_z, PsiWeight::Mean));
    return sum / double(zs.size());
  };
  const double hard_width = mean_width("rrta", 0.15, 1.5);
  EXPECT_LT(hard_width, 0.01);
  double previous_width = hard_width;
  for (const auto& [step, kl] : {std::pair{0.0667, 1.5}, {0.15, 1.5}, {0.2, 2.5}}) {
    const double width = mean_width("lmm", step, kl);
    EXPECT_GT(width, previous_width * 1.5) << "h " << step << " kl " << kl;
    EXPECT_GT(width, step * kl * 0.5);
    previous_width = width;
    const std::vector<double> soft = shadow_profile(scene, "lmm", step, kl, xs, z, PsiWeight::Mean);
    // Monotone up to the lattice's discreteness: the profile never drops by more than a small
    // fraction while it climbs out of the shadow.
    double running_max = 0;
    for (double v : soft) {
      EXPECT_GE(v, running_max - 0.08) << "h " << step << " kl " << kl;
      running_max = std::max(running_max, v);
    }
    EXPECT_NEAR(soft.front(), 0.0, 1e-6);
    EXPECT_NEAR(soft.back(), 1.0, 1e-4);
  }
}

TEST_P(LightMeshWeights, P3ConvergesToRrtaAsStepDecreases) {
  const Scene scene = test::paper_scene(1.0, 160, 120);
  const Image reference = render(scene, "rrta", 0.15).image;
  double previous = 1e9;
  for (double step : {0.3, 0.15, 0.075, 0.0375}) {
    const double e = rmse(render(scene, "lmm", step, 1.5, {}, GetParam()).image, reference);
    EXPECT_LT(e, previous) << "h " << step;
    previous = e;
  }
  EXPECT_LT(previous, 0.02);
}

INSTANTIATE_TEST_SUITE_P(PsiWeights, LightMeshWeights,
                         ::testing::Values(PsiWeight::Mean, PsiWeight::Smooth),
                         [](const ::testing::TestParamInfo<PsiWeight>& weight) {
                           return std::string(to_string(weight.param));
                         });

// The plain mean changes by 1/m whenever a lattice point enters or leaves the interpolation
// sphere, so a penumbra is a staircase of grey levels; the smooth weight lets each point fade in
// from 0 at the sphere's edge. Along lines across the opaque sphere's shadow edge, the smooth
// profile's largest jump between neighbouring samples (2 mm apart) is much smaller.
TEST(LightMeshProperties, SmoothWeightRemovesPenumbraSteps) {
  Scene scene = test::paper_scene();
  scene.spheres.pop_back();  // the opaque sphere alone
  std::vector<double> xs;
  for (double x = -2.6; x >= -3.8; x -= 0.002) xs.push_back(x);
  const double step = 0.15, kl = 1.5;
  double mean_jump = 0, smooth_jump = 0;
  for (double z : {-0.54, -0.44, -0.34}) {
    const std::vector<double> mean =
        shadow_profile(scene, "lmm", step, kl, xs, z, PsiWeight::Mean);
    const std::vector<double> smooth =
        shadow_profile(scene, "lmm", step, kl, xs, z, PsiWeight::Smooth);
    for (size_t i = 1; i < xs.size(); ++i) {
      mean_jump = std::max(mean_jump, std::abs(mean[i] - mean[i - 1]));
      smooth_jump = std::max(smooth_jump, std::abs(smooth[i] - smooth[i - 1]));
    }
  }
  EXPECT_GT(mean_jump, 0.03);  // the staircase exists
  EXPECT_LT(smooth_jump, 0.5 * mean_jump);
}

// Over the paper scene's image, the smooth weight's error against RRTA is below the mean's at
// the coarse steps where the mean's steps and lone edge points show most.
TEST(LightMeshProperties, SmoothWeightIsCloserToRrtaThanTheMean) {
  const Scene scene = test::paper_scene(1.0, 160, 120);
  const Image reference = render(scene, "rrta", 0.15).image;
  for (double step : {0.3, 0.15}) {
    const double mean = rmse(render(scene, "lmm", step, 1.5, {}, PsiWeight::Mean).image, reference);
    const double smooth =
        rmse(render(scene, "lmm", step, 1.5, {}, PsiWeight::Smooth).image, reference);
    EXPECT_LT(smooth, mean) << "h " << step;
  }
}

// Issue 16's streak: on scenes/paper/spheres.json, at the opaque ball's base, pixels of one row
// inside RRTA's umbra (visibility 0) were lit with the paper's mean: half of Psi's sphere lies
// below the floor and the lattice points inside the ball are hidden, so m is 3 (h 0.3) or 6
// (h 0.15), and one lit lattice point near the sphere's edge gives 1/3 or 1/6 of the light as
// soon as it enters the set. The default weight must leave the umbra nearly dark there. The
// pixels are those of the streak in the scene's own 800x600 view; the middle one is the world
// point of the analysis (docs/results/notes.md, Issue 16).
TEST(LightMeshProperties, DefaultWeightLeavesNoStreakInTheOpaqueUmbra) {
  const Scene scene = load_scene(std::string(LMM_SOURCE_DIR) + "/scenes/paper/spheres.json");
  ASSERT_EQ(scene.camera.width, 800);
  const auto tracer = make_embree_tracer(scene);
  const PinholeCamera camera(scene.camera);
  struct Streak {
    double step;
    int y;
    std::vector<int> xs;
    Vec3 middle;  // the world point of xs[1]
    // The most light the default weight may leave there, as a fraction of the unshadowed light.
    // Lit lattice points only enter the set at the sphere's edge, where the lit side of the
    // shadow's boundary begins: at s = 0.442 of r = 0.45 (0.98 r, h 0.3) and 0.200 of r = 0.225
    // (0.89 r, h 0.15) at the middle pixels, and beyond 0.96 r and 0.87 r along the streaks. The
    // kernel (1 - s^2/r^2)^2 gives such a point at most 0.0062 and 0.059, 1/37 and 1/4 of the
    // mean weight 8/35 of a point uniform in the ball, so where the plain mean gives one lit
    // point of m = 3 (h 0.3) or 6 (h 0.15) 1/3 or 1/6, the smooth weight gives about 1/37 * 1/3
    // = 0.009 or 1/4 * 1/6 = 0.042. The bounds are twice that, for the other points' distances.
    double bound;
  };
  const Streak streaks[] = {{0.3, 353, {307, 308, 309, 310}, {-1.498, 0, 0.122}, 0.02},
                            {0.15, 346, {226, 227, 228}, {-2.875, 0, 0.385}, 0.08}};
  for (const Streak& streak : streaks) {
    IntegratorSettings settings = scene.integrator;  // as `lmm render` starts from the scene's
    settings.method = RenderMethod::Lmm;
    settings.light_mesh.step = streak.step;
    settings.light_mesh.radius_factor = 1.5;
    IntegratorSettings mean = settings;
    mean.light_mesh.weight = PsiWeight::Mean;
    const auto by_default = make_integrator(scene, *tracer, settings);
    const auto by_mean = make_integrator(scene, *tracer, mean);
    Stats stats;
    by_default->prepare(stats);
    by_mean->prepare(stats);
    for (size_t i = 0; i < streak.xs.size(); ++i) {
      const Ray ray = camera.ray(streak.xs[i] + 0.5, streak.y + 0.5);
      const ShadingPoint sp = make_shading_point(scene, ray, tracer->intersect(ray));
      const Vec3 p = sp.surface.position;
      ASSERT_NEAR(p.y, 0.0, 1e-9);  // the floor
      if (i == 1) {
        ASSERT_LT(length(p - streak.middle), 2e-3) << streak.step;
      }
      const Vec3 to_light = scene.lights[0].position - p;
      ASSERT_EQ(tracer->transmittance({sp.surface.spawn_point(to_light), scene.lights[0].position}),
                0.0);  // RRTA's umbra
      const double unshadowed =
          local_illumination(sp, scene.lights[0], normalize(to_light), length(to_light)).g;
      RenderCounters counters;
      const double smooth = by_default->direct_lighting().shade(sp, counters).g / unshadowed;
      const double plain = by_mean->direct_lighting().shade(sp, counters).g / unshadowed;
      EXPECT_GE(plain, 0.1) << "h " << streak.step << " pixel " << streak.xs[i];  // the streak
      EXPECT_LE(smooth, streak.bound) << "h " << streak.step << " pixel " << streak.xs[i];
    }
  }
}

// Under an opaque-free but semitransparent cover that sits between two lattice planes, every
// lattice point in front of the floor is hidden by the cover: Psi finds m = 0 and falls back to
// shadow rays, which then give exactly RRTA's kt-attenuated light.
TEST(LightMeshProperties, EmptyInterpolationSetFallsBackToRrta) {
  Scene scene;
  test::add_material(scene, Material{"floor", Rgb(1.0), 0.8});
  test::add_material(scene, Material{"veil", Rgb(1.0), 0.0, 0.0, 1, 0.0, 0.5, 1.0});
  test::add_quad(scene, {-3, 0.05, -3}, {0, 0, 6}, {6, 0, 0}, 0);
  test::add_quad(scene, {-4, 0.06, -4}, {0, 0, 8}, {8, 0, 0}, 1);
  scene.lights.push_back({{0.3, 5, 0.2}, Rgb(10.0), Falloff::InverseSquare});
  scene.camera.eye = {0, 0.055, 0};
  scene.camera.look_at = {0, 0.0, 0.0001};
  scene.camera.up = {0, 0, 1};
  scene.camera.vertical_fov_degrees = 90;
  scene.camera.width = 32;
  scene.camera.height = 32;
  scene.render.max_depth = 1;
  const Rendered rrta = render(scene, "rrta", 0.15);
  const Rendered lmm = render(scene, "lmm", 0.15);
  EXPECT_EQ(lmm.counters.lattice_fallbacks, lmm.counters.shading_points);
  EXPECT_GT(lmm.counters.shading_points, 500u);
  EXPECT_EQ(std::memcmp(lmm.image.beauty().data().data(), rrta.image.beauty().data().data(),
                        rrta.image.beauty().data().size_bytes()),
            0);
  EXPECT_GT(rrta.image.rgb(16, 16).g, 0.0);
}

// The scene moved by `offset`: every position, the camera and the lights.
Scene translated(Scene scene, const Vec3& offset) {
  for (TriangleMesh& mesh : scene.meshes)
    for (uint32_t i = 0; i < mesh.vertex_count(); ++i) mesh.set_vertex(i, mesh.vertex(i) + offset);
  for (Sphere& s : scene.spheres) s.centre = s.centre + offset;
  for (PointLight& light : scene.lights) light.position = light.position + offset;
  scene.camera.eye = scene.camera.eye + offset;
  scene.camera.look_at = scene.camera.look_at + offset;
  return scene;
}

// Lattice keys count from the scene's centre, not world 0: the paper's scene (extent 12) far
// from the origin has as many lattice steps to key as at the origin. Before, 1e6 away (6.7e6
// steps of 0.15) it was refused for exceeding +-2^20 steps. The lattice does not move with the
// scene (its origin is fixed in world space), so the translated mesh samples the scene at
// shifted points: the images differ, but LMM's error against RRTA of the same scene stays at
// the untranslated level. At 1e4 float positions are exact to 1e-3 (h / 150), a tight check;
// at 1e6 to 0.06, so only the order of the error there. With the paper's mean, whose errors the
// bounds below were measured with (the smooth weight's error at 1e6 is 5x its error at the
// origin, 0.116 against 0.023; the test is about the keys, not the weight).
TEST(LightMeshKeys, DistantSceneRendersWithTheErrorOfTheSceneAtTheOrigin) {
  const Scene scene = test::paper_scene(1.0, 96, 72);
  const PsiWeight mean = PsiWeight::Mean;
  const double error =
      rmse(render(scene, "lmm", 0.15, 1.5, {}, mean).image, render(scene, "rrta", 0.15).image);
  for (double distance : {1e4, 1e6}) {
    const Scene far = translated(scene, Vec3{distance, -0.5 * distance, 0.25 * distance});
    const Rendered lmm = render(far, "lmm", 0.15, 1.5, {}, mean);
    const double far_error = rmse(lmm.image, render(far, "rrta", 0.15).image);
    if (distance == 1e4) {
      EXPECT_LT(lmm.counters.lattice_fallbacks, lmm.counters.shading_points / 100);
      EXPECT_NEAR(far_error, error, 0.25 * error);
    } else {
      // Spawn points sit 2^-20 * 1e6 ~ 1 (6.7 h) off their surface here, which hides some
      // shaded points' lattice points (measured: 4% fall back, error 2.7x); a lattice keyed
      // wrongly would miss nearly every point.
      EXPECT_LT(lmm.counters.lattice_fallbacks, lmm.counters.shading_points / 10);
      EXPECT_LT(far_error, 4.0 * error);
    }
  }
}

double mean_green(const Image& image) {
  double sum = 0;
  for (int y = 0; y < image.height(); ++y)
    for (int x = 0; x < image.width(); ++x) sum += image.rgb(x, y).g;
  return sum / (double(image.width()) * image.height());
}

// A light exactly on a surface: the paper scene's light put on the floor (y = 0) in front of the
// balls. Its segments start (LMM's lattice values and the refracted mode's light rays, traced
// from the light) or end (RRTA's shadow rays) on the floor, and the floor blocked them: LMM
// rendered black and RRTA speckled, while 1e-6 above the floor both lit the balls. On the floor,
// each must now agree with itself above it and with the other as closely as above it, with
// straight and with refracted shadows.
TEST(LightMeshProperties, ALightLyingOnASurfaceLightsAsJustAboveIt) {
  Scene on = test::paper_scene(1.0, 64, 48);
  on.lights[0].position = {0, 0, -3};
  Scene above = on;
  above.lights[0].position.y = 1e-6;
  for (ShadowMode shadows : {ShadowMode::Straight, ShadowMode::Refracted}) {
    auto image = [&](const Scene& scene, RenderMethod method) {
      IntegratorSettings settings;
      settings.method = method;
      settings.shadows = shadows;
      return test::render_direct(scene, settings);
    };
    const Image rrta_on = image(on, RenderMethod::Rrta), lmm_on = image(on, RenderMethod::Lmm);
    const Image rrta_above = image(above, RenderMethod::Rrta);
    const Image lmm_above = image(above, RenderMethod::Lmm);
    const std::string mode(to_string(shadows));
    const double lit = mean_green(rrta_above);
    ASSERT_GT(lit, 0.01) << mode;
    EXPECT_GT(mean_green(lmm_on), 0.9 * lit) << mode;
    EXPECT_LT(rmse(lmm_on, rrta_on), std::max(2.0 * rmse(lmm_above, rrta_above), 1e-6)) << mode;
    EXPECT_LT(rmse(rrta_on, rrta_above), 0.05 * lit) << mode;
    EXPECT_LT(rmse(lmm_on, lmm_above), 0.05 * lit) << mode;
  }
}

TEST(LightMeshProperties, IdenticalForAnyThreadCount) {
  const Scene scene = test::paper_scene(1.0, 96, 72);
  for (PsiWeight weight : {PsiWeight::Smooth, PsiWeight::Mean}) {
    Image one;
    {
      tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 1);
      one = render(scene, "lmm", 0.15, 1.5, {}, weight).image;
    }
    const Image many = render(scene, "lmm", 0.15, 1.5, {}, weight).image;
    EXPECT_EQ(std::memcmp(one.beauty().data().data(), many.beauty().data().data(),
                          one.beauty().data().size_bytes()),
              0)
        << to_string(weight);
  }
}

}  // namespace
}  // namespace lmm
