// `--shadows refracted` in both methods (formulas 3, 4, 5): the refracted light inside a glass
// sphere's shadow, equality with straight mode where nothing bends light, LMM's convergence to
// RRTA as h decreases, and a smooth glass mesh of more than 10k triangles.

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "accel/ray_tracer.h"
#include "core/shapes.h"
#include "integrators/integrator.h"
#include "integrators/light_path_setup.h"
#include "integrators/lmm.h"
#include "integrators/refracted_path_source.h"
#include "integrators/render_job.h"
#include "integrators/shading.h"
#include "lightmesh/light_mesh.h"
#include "test_scenes.h"

namespace lmm {
namespace {

using test::rmse;

// A floor, a glass ball of radius 1 at (0, 2, 0) and a light up and to the left: the ball's
// shadow falls to the right, where rays straight down see the floor.
Scene glass_ball_scene(double eta, int slices = 0) {
  Scene scene;
  scene.name = "glass ball";
  scene.camera.eye = {3, 20, 0.01};
  scene.camera.look_at = {3, 0, 0};
  scene.camera.vertical_fov_degrees = 25;
  scene.camera.width = 64;
  scene.camera.height = 48;
  scene.lights.push_back({{-8, 10, 0}, Rgb(100.0), Falloff::InverseSquare});
  const uint32_t floor = test::add_material(scene, Material{"floor", Rgb(1.0), 0.8});
  Material glass{"glass", Rgb(1.0), 0.0, 0.0, 20, 0.0, 0.5, eta};
  const uint32_t g = test::add_material(scene, glass);
  test::add_box(scene, {-10, -0.5, -10}, {10, 0, 10}, floor);
  if (slices == 0) {
    test::add_sphere(scene, {0, 2, 0}, 1.0, g);
  } else {
    TriangleMesh mesh = make_uv_sphere({0, 2, 0}, 1.0, slices, slices / 2);
    mesh.material = g;
    scene.meshes.push_back(std::move(mesh));
  }
  return scene;
}

struct Profile {
  std::vector<double> values;  // direct light at floor points x = 1.2 .. 5.2, z = 0
  Stats stats;
};

Profile floor_profile(const Scene& scene, const std::string& method, ShadowMode shadows,
                      CausticWeight weight = CausticWeight::Paper, double step = 0.15) {
  const auto tracer = make_embree_tracer(scene);
  IntegratorSettings settings;
  settings.shadows = shadows;
  settings.caustic_weight = weight;
  settings.method = kRenderMethodNames.parse(method);
  settings.light_mesh.step = step;
  auto integrator = make_integrator(scene, *tracer, settings);
  Profile p;
  integrator->prepare(p.stats);
  RenderCounters counters;
  for (int i = 0; i <= 80; ++i) {
    const double x = 1.2 + 4.0 * i / 80.0;
    const Ray down{{x, 20, 0.013}, {0, -1, 0}};
    const SurfaceHit hit = tracer->intersect(down);
    EXPECT_TRUE(hit.hit && hit.kind == ShapeKind::Mesh);
    const ShadingPoint sp = make_shading_point(scene, down, hit);
    p.values.push_back(integrator->direct_lighting().shade(sp, counters).r);
  }
  return p;
}

// The refracted spot: inside the straight shadow (where straight mode gives kt^2 * Q) the
// brightest point of the refracted profile and the darkest (the annulus).
struct ShadowSpot {
  double brightest = 0.0, darkest = 1e300;
};

ShadowSpot spot_in_shadow(const Profile& refracted, const Profile& straight) {
  const double lit = *std::max_element(straight.values.begin(), straight.values.end());
  ShadowSpot s;
  for (size_t i = 0; i < straight.values.size(); ++i) {
    if (straight.values[i] > 0.8 * lit) continue;  // not in the ball's straight shadow
    s.brightest = std::max(s.brightest, refracted.values[i]);
    s.darkest = std::min(s.darkest, refracted.values[i]);
  }
  return s;
}

TEST(RefractedShadows, NothingBendsLightMeansStraightMode) {
  const Scene scene = glass_ball_scene(1.0);  // kt > 0 but eta 1: attenuation only
  for (const char* method : {"rrta", "lmm"}) {
    const Profile a = floor_profile(scene, method, ShadowMode::Straight);
    const Profile b = floor_profile(scene, method, ShadowMode::Refracted);
    EXPECT_EQ(a.values, b.values) << method;
    const Stats* paths = b.stats.find_section("light_paths");
    ASSERT_NE(paths, nullptr);
    EXPECT_EQ(paths->number("refractors"), 0.0);
  }
}

TEST(RefractedShadows, RrtaShowsALitSpotRingedByADarkAnnulus) {
  const Scene scene = glass_ball_scene(1.5);
  const Profile straight = floor_profile(scene, "rrta", ShadowMode::Straight);
  const Profile paper = floor_profile(scene, "rrta", ShadowMode::Refracted);
  const Profile physical =
      floor_profile(scene, "rrta", ShadowMode::Refracted, CausticWeight::Physical);
  const double lit = *std::max_element(straight.values.begin(), straight.values.end());
  const ShadowSpot p = spot_in_shadow(paper, straight), f = spot_in_shadow(physical, straight);
  // Straight mode: a kt^2 shadow with the falloff's gentle slope. Refracted: dim where the bent
  // light spreads, bright where it is collected.
  const ShadowSpot s = spot_in_shadow(straight, straight);
  EXPECT_LT(s.brightest, 1.6 * s.darkest);
  EXPECT_GT(p.brightest, 2.5 * p.darkest);
  EXPECT_GT(p.brightest, 1.2 * s.brightest);
  // The physical weight concentrates the light the ball collects: a caustic brighter than the
  // unshadowed floor.
  EXPECT_GT(f.brightest, 1.5 * lit);
  for (double v : physical.values) EXPECT_TRUE(std::isfinite(v));
}

TEST(RefractedShadows, EtaNearOneApproachesStraightMode) {
  const Profile straight = floor_profile(glass_ball_scene(1.5), "rrta", ShadowMode::Straight);
  double previous = 1e300;
  for (double eta : {1.1, 1.01, 1.001}) {
    const Profile p = floor_profile(glass_ball_scene(eta), "rrta", ShadowMode::Refracted);
    // The mean difference: at the shadow's edge a sample may flip between lit and shadowed.
    double mean = 0.0;
    for (size_t i = 0; i < p.values.size(); ++i) mean += std::abs(p.values[i] - straight.values[i]);
    mean /= double(p.values.size());
    EXPECT_LT(mean, 0.5 * previous) << eta;
    previous = mean;
  }
  EXPECT_LT(previous, 0.05 * *std::max_element(straight.values.begin(), straight.values.end()));
}

// The scene's settings with refracted shadows, for LMM, and the RRTA render it is measured by.
IntegratorSettings refracted_lmm(const Scene& scene) {
  IntegratorSettings settings = scene.integrator;
  settings.shadows = ShadowMode::Refracted;
  settings.method = RenderMethod::Lmm;
  return settings;
}

Image refracted_rrta(const Scene& scene) {
  IntegratorSettings settings = refracted_lmm(scene);
  settings.method = RenderMethod::Rrta;
  return run_render_job(scene, settings).image;
}

TEST(RefractedShadows, LmmConvergesToRrtaAsTheStepShrinks) {
  const Scene scene = test::paper_scene(1.0, 160, 120);
  const Image reference = refracted_rrta(scene);
  IntegratorSettings job = refracted_lmm(scene);
  double previous = 1e300;
  for (double h : {0.3, 0.15, 0.075}) {
    job.light_mesh.step = h;
    job.light_mesh.radius_factor = 1.5;
    const RenderJobResult r = run_render_job(scene, job);
    const double e = rmse(r.image, reference);
    EXPECT_LT(e, previous) << "h = " << h;
    previous = e;
    const Stats* lattice = r.stats.find_section("light_paths");
    ASSERT_NE(lattice, nullptr);
    ASSERT_NE(lattice->find_section("lattice"), nullptr);
    EXPECT_GT(lattice->find_section("lattice")->number("exact_sphere_paths"), 0.0);
  }
}

// Near-grazing paths count in full with the paper's weight but arrive almost parallel to the
// floor: RRTA's Q' sees them so, and LMM must too (its refracted channels keep the mean arrival
// direction) rather than along the straight direction to the light.
TEST(RefractedShadows, ArrivalDirectionsBringLmmCloserToRrta) {
  const Scene scene = test::paper_scene(1.0, 160, 120);
  const Image reference = refracted_rrta(scene);
  IntegratorSettings job = refracted_lmm(scene);
  job.light_mesh.step = 0.15;
  job.light_mesh.radius_factor = 1.5;
  job.light_mesh.directions = LmmDirections::Straight;
  const double along_straight = rmse(run_render_job(scene, job).image, reference);
  job.light_mesh.directions = LmmDirections::Arrival;
  const double along_arrival = rmse(run_render_job(scene, job).image, reference);
  EXPECT_LT(along_arrival, 0.6 * along_straight);
}

// Bit-identical images for any thread count, in both methods, with the exact solver and with the
// wavefront (a glass mesh), whose build and tube tree run in parallel too.
TEST(RefractedShadows, IdenticalForAnyThreadCount) {
  for (int slices : {0, 48}) {
    const Scene scene = glass_ball_scene(1.5, slices);
    for (const char* method : {"rrta", "lmm"}) {
      IntegratorSettings job = scene.integrator;
      job.method = kRenderMethodNames.parse(method);
      job.shadows = ShadowMode::Refracted;
      job.caustic_weight = CausticWeight::Physical;
      job.light_mesh.step = 0.2;
      job.light_mesh.radius_factor = 1.5;
      Image one_thread;
      {
        tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 1);
        one_thread = run_render_job(scene, job).image;
      }
      const Image all_threads = run_render_job(scene, job).image;
      ASSERT_EQ(one_thread.width(), all_threads.width());
      for (int y = 0; y < one_thread.height(); ++y)
        for (int x = 0; x < one_thread.width(); ++x) {
          const Rgb a = one_thread.rgb(x, y), b = all_threads.rgb(x, y);
          ASSERT_TRUE(a.r == b.r && a.g == b.g && a.b == b.b)
              << method << " slices " << slices << " pixel " << x << "," << y;
        }
    }
  }
}

TEST(RefractedShadows, SmoothGlassMeshCastsARefractedShadowInBothMethods) {
  const Scene scene = glass_ball_scene(1.5, 128);  // 16k triangles, interpolated normals
  ASSERT_GE(scene.triangle_count(), 10000u);
  const Profile straight = floor_profile(scene, "rrta", ShadowMode::Straight);
  const double lit = *std::max_element(straight.values.begin(), straight.values.end());
  for (const char* method : {"rrta", "lmm"}) {
    const Profile p = floor_profile(scene, method, ShadowMode::Refracted);
    const ShadowSpot s = spot_in_shadow(p, straight);
    EXPECT_GT(s.brightest, 2.0 * s.darkest) << method;
    EXPECT_GT(s.brightest, 0.3 * lit) << method;
    const Stats* paths = p.stats.find_section("light_paths");
    ASSERT_NE(paths, nullptr);
    EXPECT_EQ(paths->number("wavefronts"), 1.0);
  }
}

// Refracted light that reaches the lattice from two directions at once: every lattice point holds
// r = 1 split evenly between the unit directions l1 and l2 of two paths, so its mean irradiance
// vector is m = (l1 + l2) / 2, shorter than r. The diffuse term is the sum over the paths of
// w_k n.l_k = n.m; r n.(m/|m|) would give 1 / cos(45 deg) = 1.41 times more here.
class TwoArrivalDirections final : public LatticeValueSource {
 public:
  static Vec3 m() { return (normalize(Vec3{1, 1, 0}) + normalize(Vec3{-1, 1, 0})) * 0.5; }
  std::string mode() const override { return "refracted/two-directions"; }
  std::optional<double> max_value() const override { return std::nullopt; }
  size_t channels() const override { return kRefractedChannels; }
  uint64_t evaluate(std::span<const Vec3> points, size_t, std::span<float> out) const override {
    const Vec3 mean = m();
    const double r = 1.0;
    for (size_t k = 0; k < points.size(); ++k) {
      float* c = &out[k * kRefractedChannels];
      c[0] = 0.0f;  // no straight path
      c[1] = float(r);
      c[2] = float(0.5 * (r + mean.x));
      c[3] = float(0.5 * (r + mean.y));
      c[4] = float(0.5 * (r + mean.z));
    }
    return points.size();
  }
};

TEST(RefractedLmm, DiffuseTermOfPathsFromSeveralDirectionsIsNDotTheMeanIrradianceVector) {
  Scene scene;
  const uint32_t floor = test::add_material(scene, Material{"floor", Rgb(1.0), 0.8});
  test::add_quad(scene, {-2, 0, 2}, {4, 0, 0}, {0, 0, -4}, floor);  // normal +y
  const PointLight light{{0.5, 4, 0}, Rgb(10.0), Falloff::InverseSquare};
  scene.lights.push_back(light);
  const std::unique_ptr<RayTracer> tracer = make_embree_tracer(scene);
  const LightMesh mesh = LightMesh::build(scene, Lattice(0.2, 1.5), TwoArrivalDirections());
  const LightMeshLighting lighting(scene, *tracer, mesh);

  const Ray down{{0.13, 3, 0.27}, {0, -1, 0}};
  const SurfaceHit hit = tracer->intersect(down);
  ASSERT_TRUE(hit.hit);
  const ShadingPoint sp = make_shading_point(scene, down, hit);
  RenderCounters counters;
  const Rgb shaded = lighting.shade(sp, counters);
  ASSERT_EQ(counters.lattice_fallbacks, 0u);

  const double distance = length(light.position - sp.surface.position);
  const double n_dot_m = dot(sp.normal, TwoArrivalDirections::m());
  ASSERT_NEAR(n_dot_m, std::sqrt(0.5), 1e-12);
  const double expected = 10.0 * 0.8 * n_dot_m / (distance * distance);
  // The values pass through the 16-bit logarithmic palette (relative error below 2e-4).
  EXPECT_NEAR(shaded.r, expected, 1e-3 * expected);
  EXPECT_NEAR(shaded.g, expected, 1e-3 * expected);
}

}  // namespace
// A ball of 16 slices without vertex normals (it refracts facet by facet), small and coarse,
// rendered by a method with the warnings the job's sink received.
struct FacetedBall {
  Scene scene;
  IntegratorSettings settings;
  std::vector<std::string> warnings;

  RenderJobResult render(RenderMethod method) {
    warnings.clear();
    settings.method = method;
    RenderJobOptions job;
    job.warn = [this](const std::string& message) { warnings.push_back(message); };
    return run_render_job(scene, settings, job);
  }
};
FacetedBall faceted_ball() {
  FacetedBall b{glass_ball_scene(1.5, 16), {}, {}};
  b.scene.meshes.back().normals.clear();
  b.scene.camera.width = 16;
  b.scene.camera.height = 12;
  b.settings = b.scene.integrator;
  b.settings.shadows = ShadowMode::Refracted;
  b.settings.paths.path_grid = 16;
  return b;
}

// Libraries do not print: a method's warnings reach the app through the job's sink.
TEST(RefractedShadows, AFacetedRefractorIsReportedThroughTheWarningSink) {
  FacetedBall ball = faceted_ball();
  for (const RenderMethod method : {RenderMethod::Rrta, RenderMethod::Lmm}) {
    ball.render(method);
    ASSERT_EQ(ball.warnings.size(), 1u) << to_string(method);
    EXPECT_EQ(ball.warnings[0], "mesh 'sphere' has no vertex normals: it refracts facet by facet");
  }
}

// Queries cut at the seed budget are counted per phase and reported once per render, with the
// count: a budget of one seed cuts every query where two tubes of the faceted ball hold x.
TEST(RefractedShadows, QueriesCutAtTheSeedBudgetAreReportedOnce) {
  FacetedBall ball = faceted_ball();
  ball.settings.paths.max_seeds = 1;
  const std::vector<std::string>& warnings = ball.warnings;
  for (const RenderMethod method : {RenderMethod::Rrta, RenderMethod::Lmm}) {
    const RenderJobResult result = ball.render(method);
    const uint64_t truncated = truncated_path_queries(result.stats);
    ASSERT_GT(truncated, 0u) << to_string(method);
    const Stats* paths = result.stats.find_section("light_paths");
    ASSERT_NE(paths, nullptr);
    const Stats* phase = paths->find_section(method == RenderMethod::Lmm ? "lattice" : "shading");
    ASSERT_NE(phase, nullptr);
    EXPECT_EQ(phase->number("most_seeds_per_query"), 1.0) << to_string(method);
    ASSERT_EQ(warnings.size(), 2u) << to_string(method);  // the faceted mesh, then the cut
    EXPECT_EQ(
        warnings[1].find(std::to_string(truncated) +
                         " refracted light-path queries were cut short at --max-path-seeds 1 "),
        0u)
        << warnings[1];
  }
}

// The budget changes the values a lattice point gets, so a cache made under another one is stale.
TEST(RefractedShadows, TheSeedBudgetIsInTheLightMeshCacheKey) {
  const Scene scene = glass_ball_scene(1.5, 16);
  const auto tracer = make_embree_tracer(scene);
  LightPathOptions options;
  options.wavefront_resolution = 16;
  const LightPathFinder ample(scene, *tracer, options);
  options.max_seeds_per_query = 7;
  const LightPathFinder small(scene, *tracer, options), same(scene, *tracer, options);
  auto mode = [&](const LightPathFinder& paths) {
    return RefractedPathSource(scene, *tracer, paths, CausticWeight::Paper, 0.15, true).mode();
  };
  EXPECT_NE(mode(ample), mode(small));
  EXPECT_EQ(mode(small), mode(same));
}

// The scene file's defaults (core) are the solver's (integrators), which core cannot include.
TEST(RefractedShadows, TheSettingsDefaultsAreTheSolversDefaults) {
  const LightPathOptions from_settings = light_path_options(RefractedPathSettings{});
  const LightPathOptions solver;
  EXPECT_EQ(from_settings.max_crossings, solver.max_crossings);
  EXPECT_EQ(from_settings.wavefront_resolution, solver.wavefront_resolution);
  EXPECT_EQ(from_settings.exact_spheres, solver.exact_spheres);
  EXPECT_EQ(from_settings.max_seeds_per_query, solver.max_seeds_per_query);
}

}  // namespace lmm
