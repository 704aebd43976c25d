// Algorithm Psi: the interpolation set and the means of formula 5.

#include <gtest/gtest.h>
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <ctime>
#include <random>

#include "accel/ray_tracer.h"
#include "core/camera.h"
#include "core/scene_loader.h"
#include "core/shapes.h"
#include "lightmesh/light_mesh.h"
#include "tests/lightmesh/test_scenes.h"

namespace lmm {
namespace {

using lmtest::add_light;
using lmtest::add_material;
using lmtest::add_quad;

struct ShadingPoint {
  SurfacePoint sp;
  Vec3 side_normal;  // the geometric normal turned towards the ray that found the point
};

// Surface points as an integrator finds them: hits of rays from random eyes. With `tilt`, the
// side normal leans away from the geometric one as an interpolated shading normal does, so that
// some front points lie behind the surface itself and must be found blocked.
std::vector<ShadingPoint> shading_points(const Scene& scene, const RayTracer& tracer, int count,
                                         uint64_t seed, bool tilt = false) {
  std::mt19937_64 rng(seed);
  std::vector<ShadingPoint> out;
  while (int(out.size()) < count) {
    Ray ray;
    ray.origin = lmtest::random_in_box(rng, {-5, -5, 0.5}, {5, 5, 7});
    ray.direction = normalize(lmtest::random_in_box(rng, {-3, -3, -0.5}, {3, 3, 3}) - ray.origin);
    const SurfaceHit hit = tracer.intersect(ray);
    if (!hit.hit) continue;
    ShadingPoint p;
    p.sp = scene.surface_at(ray, hit);
    p.side_normal = p.sp.geometric_normal;
    if (dot(p.side_normal, ray.direction) > 0.0) p.side_normal = -p.side_normal;
    if (tilt) {
      const Vec3 n = normalize(p.side_normal + lmtest::random_unit(rng) * 0.7);
      if (dot(n, p.side_normal) < 0.3) continue;
      p.side_normal = n;
    }
    out.push_back(p);
  }
  return out;
}

// Algorithm Psi written out over all stored points, with a segment test for every front point.
std::vector<LatticeCoord> brute_force_set(const LightMesh& mesh, const RayTracer& tracer,
                                          const ShadingPoint& p) {
  const Vec3 origin = p.sp.spawn_point(p.side_normal);
  const double r = mesh.lattice().radius();
  std::vector<LatticeCoord> set;
  mesh.points().for_each_point([&](uint32_t, const LatticeCoord& k) {
    const Vec3 x = mesh.lattice().point(k);
    if (length(x - p.sp.position) >= r) return;
    if (dot(p.side_normal, x - p.sp.position) < 0.0) return;
    if (tracer.occluded(Segment{origin, x})) return;
    set.push_back(k);
  });
  std::sort(set.begin(), set.end());
  return set;
}

// Psi's survivors for P, sorted into `got`, and the query's result; `means` with the paper's
// plain mean, which callers can check by hand.
InterpolationResult interpolation_set(const LightMesh& mesh, const RayTracer& tracer,
                                      const ShadingPoint& p, std::vector<double>& means,
                                      std::vector<LatticeCoord>& got, bool skip = true) {
  InterpolationOptions options;
  options.weight = PsiWeight::Mean;
  options.skip_provably_visible = skip;
  options.survivors = &got;
  const InterpolationResult r = mesh.interpolate(p.sp, p.side_normal, tracer, means, options);
  std::sort(got.begin(), got.end());
  return r;
}

// The reference scene with a wall and a box added, for creases and occluders inside the sphere.
Scene reference_scene() {
  Scene scene = lmtest::floor_and_two_spheres(2);
  add_quad(scene, {-4, 3.2, 0}, {8, 0, 0}, {0, 0.3, 3}, 0);  // a leaning wall
  lmtest::add_box(scene, {2.4, 1.6, 0}, {3.0, 2.2, 0.5}, 0);
  return scene;
}

class Psi : public ::testing::TestWithParam<double> {};

TEST_P(Psi, InterpolationSetEqualsBruteForceFilter) {
  const Scene scene = reference_scene();
  const auto tracer = make_brute_force_tracer(scene);
  const Lattice lattice(0.15, GetParam());
  const LightMesh mesh =
      LightMesh::build(scene, lattice, StraightTransmittanceSource(scene, *tracer));
  std::vector<double> means(scene.lights.size());
  uint64_t tests = 0, skipped = 0;
  size_t nonempty = 0;
  std::vector<ShadingPoint> points = shading_points(scene, *tracer, 400, 5);
  const std::vector<ShadingPoint> tilted = shading_points(scene, *tracer, 200, 6, true);
  points.insert(points.end(), tilted.begin(), tilted.end());
  size_t behind = 0;  // tilted-normal front points behind the surface: blocked by P's own surface
  for (const ShadingPoint& p : points) {
    const std::vector<LatticeCoord> expected = brute_force_set(mesh, *tracer, p);
    for (bool skip : {true, false}) {
      std::vector<LatticeCoord> got;
      const InterpolationResult r = interpolation_set(mesh, *tracer, p, means, got, skip);
      ASSERT_TRUE(got == expected) << "P = " << p.sp.position.x << " " << p.sp.position.y << " "
                                   << p.sp.position.z << " skip " << skip;
      ASSERT_EQ(r.m, expected.size());
      ASSERT_EQ(r.unstored, 0u);  // P is on a surface: every point within r is stored
      ASSERT_EQ(r.segment_tests + r.skipped_tests, r.front);
      ASSERT_LE(r.front, r.candidates);
      if (!skip) {
        ASSERT_EQ(r.skipped_tests, 0u);
      }
      if (skip) {
        tests += r.segment_tests;
        skipped += r.skipped_tests;
      }
    }
    nonempty += !expected.empty();
    mesh.points().for_each_point([&](uint32_t, const LatticeCoord& k) {
      const Vec3 d = lattice.point(k) - p.sp.position;
      behind += length(d) < lattice.radius() && dot(p.side_normal, d) >= 0.0 &&
                dot(p.sp.geometric_normal, d) * dot(p.sp.geometric_normal, p.side_normal) < 0.0;
    });
  }
  EXPECT_GT(behind, 20u);
  // With kl = sqrt(3)/2 some points on curved surfaces or in creases keep no point (m = 0).
  EXPECT_GT(nonempty, 500u);
  // The shading points lie on the spheres, the floor, the wall and the box; those on open floor
  // or wall need no test at all.
  EXPECT_GT(skipped, (tests + skipped) / 4);
  std::printf("kl %.2f: %llu segment tests traced, %llu skipped (%.0f %%)\n", GetParam(),
              (unsigned long long)tests, (unsigned long long)skipped,
              100.0 * double(skipped) / double(tests + skipped));
}

// kl = 5 holds about 520 points per sphere: the candidate buffers move to the heap.
INSTANTIATE_TEST_SUITE_P(RadiusFactors, Psi,
                         ::testing::Values(std::sqrt(3.0) / 2.0, 1.5, 2.5, 5.0));

// Tessellated balls and a box (closed convex meshes) next to each other and above a floor: Psi
// skips the segments the convex-mesh rule proves clear, and keeps exactly the brute-force set,
// for face normals (as LMM shades) and for tilted ones (where the rule must not apply).
TEST(PsiConvexMeshes, SkippedTestsKeepTheBruteForceSet) {
  Scene scene;
  const uint32_t m = add_material(scene, 0.0);
  add_quad(scene, {-4, -4, 0}, {8, 0, 0}, {0, 8, 0}, m);
  for (const Vec3& c : {Vec3{-0.9, 0, 1.1}, Vec3{0.9, 0.2, 1.0}, Vec3{0, 1.5, 0.6}}) {
    TriangleMesh ball = make_uv_sphere(c, c.z == 0.6 ? 0.5 : 0.9, 40, 20);
    ball.material = m;
    scene.meshes.push_back(std::move(ball));
  }
  lmtest::add_box(scene, {-2.2, 1.2, 0.3}, {-1.4, 2.0, 1.1}, m);
  scene.lights.push_back({Vec3{1, -2, 6}, Rgb(30.0), Falloff::InverseSquare});
  const auto tracer = make_brute_force_tracer(scene);
  const LightMesh mesh =
      LightMesh::build(scene, Lattice(0.15, 1.5), StraightTransmittanceSource(scene, *tracer));
  std::vector<double> means(1);
  std::vector<ShadingPoint> points = shading_points(scene, *tracer, 500, 41);
  const std::vector<ShadingPoint> tilted = shading_points(scene, *tracer, 300, 42, true);
  points.insert(points.end(), tilted.begin(), tilted.end());
  uint64_t skipped_face = 0, front_face = 0, skipped_tilted = 0;
  for (size_t i = 0; i < points.size(); ++i) {
    const ShadingPoint& p = points[i];
    const std::vector<LatticeCoord> expected = brute_force_set(mesh, *tracer, p);
    std::vector<LatticeCoord> got;
    const InterpolationResult r = interpolation_set(mesh, *tracer, p, means, got);
    ASSERT_TRUE(got == expected) << "P = " << p.sp.position.x << " " << p.sp.position.y << " "
                                 << p.sp.position.z << (i >= 500 ? " tilted" : "");
    if (i < 500) {
      skipped_face += r.skipped_tests;
      front_face += r.front;
    } else {
      skipped_tilted += r.skipped_tests;
    }
  }
  // Most front points of the balls, the box and the open floor need no segment.
  EXPECT_GT(skipped_face, front_face / 2);
  EXPECT_GT(skipped_tilted, 0u);  // the floor's plane rule still applies to tilted normals
}

// Where two balls nearly touch, and where a ball nearly touches the floor, the lattice points
// have a Pair sole surface: Psi skips the segments that stay on one side of the pair's slab and
// keeps exactly the brute-force set. Shaded points are taken in those contact zones, where a
// wrong slab would let a segment through the other ball or the floor.
TEST(PsiConvexMeshes, PairsOfNearlyTouchingSurfacesKeepTheBruteForceSet) {
  Scene scene;
  const uint32_t m = add_material(scene, 0.0);
  add_quad(scene, {-3, -3, 0}, {6, 0, 0}, {0, 6, 0}, m);
  const Vec3 a{-0.61, 0, 0.65}, b{0.61, 0.05, 0.7};  // radius 0.6: gaps of 0.02 to 0.05
  for (const Vec3& c : {a, b}) {
    TriangleMesh ball = make_uv_sphere(c, 0.6, 64, 32);
    ball.material = m;
    scene.meshes.push_back(std::move(ball));
  }
  scene.lights.push_back({Vec3{0.3, -2, 5}, Rgb(30.0), Falloff::InverseSquare});
  const auto tracer = make_brute_force_tracer(scene);
  const LightMesh mesh =
      LightMesh::build(scene, Lattice(0.1, 1.5), StraightTransmittanceSource(scene, *tracer));
  std::vector<double> means(1);
  std::mt19937_64 rng(43);
  uint64_t skipped = 0, front = 0, checked = 0;
  // Rays at the contact zones: the gap between the balls, and under each ball.
  const Vec3 targets[3] = {(a + b) * 0.5, a - Vec3{0, 0, 0.6}, b - Vec3{0, 0, 0.6}};
  while (checked < 600) {
    const Vec3 target = targets[checked % 3] + lmtest::random_in_box(rng, {-0.15, -0.3, -0.05},
                                                                     {0.15, 0.3, 0.3});
    Ray ray;
    ray.origin = target + normalize(lmtest::random_unit(rng) + Vec3{0, -1.5, 0.5}) * 3.0;
    ray.direction = normalize(target - ray.origin);
    const SurfaceHit hit = tracer->intersect(ray);
    if (!hit.hit) continue;
    ShadingPoint p;
    p.sp = scene.surface_at(ray, hit);
    p.side_normal = p.sp.geometric_normal;
    if (dot(p.side_normal, ray.direction) > 0.0) p.side_normal = -p.side_normal;
    const std::vector<LatticeCoord> expected = brute_force_set(mesh, *tracer, p);
    std::vector<LatticeCoord> got;
    const InterpolationResult r = interpolation_set(mesh, *tracer, p, means, got);
    ASSERT_TRUE(got == expected) << "P = " << p.sp.position.x << " " << p.sp.position.y << " "
                                 << p.sp.position.z;
    skipped += r.skipped_tests;
    front += r.front;
    ++checked;
  }
  EXPECT_GT(skipped, front / 2);  // most segments in the contact zones need no test
}

TEST(PsiMeans, EqualTheMeanOfTheSurvivorsValues) {
  const Scene scene = reference_scene();
  const auto tracer = make_brute_force_tracer(scene);
  const LightMesh mesh =
      LightMesh::build(scene, Lattice(0.15, 1.5), StraightTransmittanceSource(scene, *tracer));
  std::vector<double> means(2);
  size_t fractional = 0;
  for (const ShadingPoint& p : shading_points(scene, *tracer, 300, 9)) {
    std::vector<LatticeCoord> set;
    InterpolationOptions options;
    options.weight = PsiWeight::Mean;
    options.survivors = &set;
    const InterpolationResult r = mesh.interpolate(p.sp, p.side_normal, *tracer, means, options);
    for (size_t light = 0; light < 2; ++light) {
      double sum = 0.0;
      for (const LatticeCoord& k : set) sum += mesh.value(mesh.points().find(k), light);
      const double expected = set.empty() ? 0.0 : sum / double(set.size());
      ASSERT_NEAR(means[light], expected, 1e-12);
      fractional += means[light] > 0.0 && means[light] < 1.0;
    }
    ASSERT_EQ(r.m, set.size());
  }
  EXPECT_GT(fractional, 10u);  // some points lie in penumbrae
}

// The smooth weight: the survivors' values weighted by (1 - |x - P|^2 / r^2)^2, normalised, over
// the same interpolation set as the mean (semitransparent values, so the float paths run too).
TEST(PsiSmoothWeight, EqualsTheKernelWeightedMeanOfTheSameSet) {
  const Scene scene = reference_scene();
  const auto tracer = make_brute_force_tracer(scene);
  const LightMesh mesh =
      LightMesh::build(scene, Lattice(0.15, 1.5), StraightTransmittanceSource(scene, *tracer));
  const double r2 = mesh.lattice().radius() * mesh.lattice().radius();
  std::vector<double> mean(2), smooth(2);
  size_t differ = 0;
  for (const ShadingPoint& p : shading_points(scene, *tracer, 300, 9)) {
    std::vector<LatticeCoord> mean_set, smooth_set;
    InterpolationOptions options;
    options.weight = PsiWeight::Mean;
    options.survivors = &mean_set;
    const InterpolationResult a = mesh.interpolate(p.sp, p.side_normal, *tracer, mean, options);
    options.survivors = &smooth_set;
    options.weight = PsiWeight::Smooth;
    const InterpolationResult b = mesh.interpolate(p.sp, p.side_normal, *tracer, smooth, options);
    ASSERT_EQ(a.m, b.m);
    ASSERT_EQ(mean_set, smooth_set);
    for (size_t light = 0; light < 2; ++light) {
      double sum = 0.0, total = 0.0, lo = 1e9, hi = -1e9;
      for (const LatticeCoord& k : smooth_set) {
        const double w = smooth_psi_weight(length_squared(mesh.lattice().point(k) - p.sp.position), r2);
        const double v = mesh.value(mesh.points().find(k), light);
        sum += w * v;
        total += w;
        lo = std::min(lo, v);
        hi = std::max(hi, v);
      }
      if (smooth_set.empty()) {
        ASSERT_EQ(smooth[light], 0.0);
        continue;
      }
      ASSERT_NEAR(smooth[light], sum / total, 1e-12);
      ASSERT_GE(smooth[light], lo - 1e-15);
      ASSERT_LE(smooth[light], hi + 1e-15);
      differ += std::abs(smooth[light] - mean[light]) > 1e-3;
    }
  }
  EXPECT_GT(differ, 10u);  // in penumbrae the two weights differ
}

// P1 for the smooth weight: where every survivor holds the same value, Psi gives exactly that
// value, also a fractional one (a floor under a semitransparent sheet of kt 0.6, whose values are
// kt as stored), whatever the rounding of the weights.
TEST(PsiSmoothWeight, UniformValuesGiveThatValueExactly) {
  Scene scene;
  const uint32_t floor = add_material(scene, 0.0);
  const uint32_t sheet = add_material(scene, 0.6);
  add_quad(scene, {-3, -3, 0}, {6, 0, 0}, {0, 6, 0}, floor);
  add_quad(scene, {-1, -1, 2}, {2, 0, 0}, {0, 2, 0}, sheet);
  add_light(scene, {0.0, 0.0, 6.0});
  const auto tracer = make_brute_force_tracer(scene);
  const LightMesh mesh =
      LightMesh::build(scene, Lattice(0.15, 1.5), StraightTransmittanceSource(scene, *tracer));
  std::mt19937_64 rng(21);
  InterpolationOptions options;
  options.weight = PsiWeight::Smooth;
  int lit = 0, covered = 0;
  for (int i = 0; i < 400; ++i) {
    SurfacePoint sp;
    sp.position = lmtest::random_in_box(rng, {-2.8, -2.8, 0}, {2.8, 2.8, 0});
    sp.geometric_normal = sp.shading_normal = {0, 0, 1};
    sp.error_scale = 3.0;
    // The sheet's shadow on the floor is [-1.5, 1.5]^2; keep r = 0.225 clear of its edge.
    const double edge = std::max(std::abs(sp.position.x), std::abs(sp.position.y));
    if (std::abs(edge - 1.5) < 0.3) continue;
    double v = -1.0;
    std::vector<LatticeCoord> set;
    options.survivors = &set;
    ASSERT_GT(mesh.interpolate(sp, {0, 0, 1}, *tracer, {&v, 1}, options).m, 3u);
    const double stored = mesh.value(mesh.points().find(set[0]), 0);
    for (const LatticeCoord& k : set) ASSERT_EQ(mesh.value(mesh.points().find(k), 0), stored);
    ASSERT_EQ(v, stored) << sp.position.x << "," << sp.position.y;
    if (edge < 1.5) {
      ASSERT_NEAR(v, 0.6, 1e-6);
      ++covered;
    } else {
      ASSERT_EQ(v, 1.0);
      ++lit;
    }
  }
  EXPECT_GT(covered, 50);
  EXPECT_GT(lit, 50);
}

// The smooth weight sums rows in each coding of the values: fixed point, an affine palette (codes
// summed as integers) and one that is not (decoded to floats). Each must give the kernel-weighted
// mean of value() over the survivors, in every column.
TEST(PsiSmoothWeight, EveryValueCodingGivesTheKernelWeightedMean) {
  Scene scene;
  add_quad(scene, {-1, -1, 0}, {2, 0, 0}, {0, 2, 0}, add_material(scene, 0.0));
  add_light(scene, {0.0, 0.0, 3.0});
  const auto tracer = make_brute_force_tracer(scene);
  const LightMesh built =
      LightMesh::build(scene, Lattice(0.15, 1.5), StraightTransmittanceSource(scene, *tracer));
  const double r2 = built.lattice().radius() * built.lattice().radius();
  struct Coding {
    const char* name;
    std::vector<float> palette;  // empty: fixed point
  };
  const Coding codings[] = {{"fixed point", {}},
                            {"affine palette", {0.0f, 0.25f, 0.5f, 0.75f, 1.0f}},
                            {"palette", {0.0f, 0.1f, 0.3f, 0.7f, 1.0f}}};
  for (const Coding& coding : codings) {
    LightMeshData d = built.data();
    d.channels = 5;
    d.palette = coding.palette;
    d.scale.resize(d.columns());
    for (size_t c = 0; c < d.columns(); ++c) d.scale[c] = 1.0 + double(c);
    d.values.resize(d.points.point_count() * d.columns());
    // Values that change from point to point and column to column: five levels.
    for (size_t i = 0; i < d.values.size(); ++i) {
      const uint16_t level = uint16_t((i / d.columns() * 7 + i % d.columns() * 3) % 5);
      d.values[i] = coding.palette.empty() ? uint16_t(level * 16000) : level;
    }
    const LightMesh mesh(std::move(d));
    std::mt19937_64 rng(5);
    std::vector<double> means(mesh.columns());
    int mixed = 0;
    for (int n = 0; n < 200; ++n) {
      SurfacePoint sp;
      sp.position = lmtest::random_in_box(rng, {-0.8, -0.8, 0}, {0.8, 0.8, 0});
      sp.geometric_normal = sp.shading_normal = {0, 0, 1};
      sp.error_scale = 3.0;
      std::vector<LatticeCoord> set;
      InterpolationOptions options;
      options.weight = PsiWeight::Smooth;
      options.survivors = &set;
      ASSERT_GT(mesh.interpolate(sp, {0, 0, 1}, *tracer, means, options).m, 1u);
      for (size_t c = 0; c < mesh.columns(); ++c) {
        double sum = 0.0, total = 0.0, lo = 1e9, hi = -1e9;
        for (const LatticeCoord& k : set) {
          const double w = smooth_psi_weight(length_squared(mesh.lattice().point(k) - sp.position), r2);
          const double v = mesh.value(mesh.points().find(k), c);
          sum += w * v;
          total += w;
          lo = std::min(lo, v);
          hi = std::max(hi, v);
        }
        ASSERT_NEAR(means[c], sum / total, 1e-12 * mesh.value_scale(c)) << coding.name << " " << c;
        mixed += hi > lo;
      }
    }
    EXPECT_GT(mixed, 100) << coding.name;  // most sets hold several levels
  }
}

// Issue 16's "light inside the opaque umbra": on the paper scene at h 0.3, the floor point seen
// by pixel (308, 353) lies 0.25 inside RRTA's umbra of the opaque ball, within r = 0.45 of its
// edge. Psi's set there has 3 points (the rest lie below the floor or inside the ball), one of
// them lit and at the sphere's very edge: the plain mean gives 1/3, a streak; the smooth weight
// gives that point almost nothing. Every survivor is a correct one (the brute-force filter).
TEST(PsiSmoothWeight, LoneLitPointAtTheSpheresEdgeBarelyCounts) {
  const Scene scene = load_scene(std::string(LMM_SOURCE_DIR) + "/scenes/paper/spheres.json");
  const auto tracer = make_embree_tracer(scene);
  const LightMesh mesh =
      LightMesh::build(scene, Lattice(0.3, 1.5), StraightTransmittanceSource(scene, *tracer));
  const PinholeCamera camera(scene.camera);
  const Ray ray = camera.ray(308.5, 353.5);
  ShadingPoint p;
  p.sp = scene.surface_at(ray, tracer->intersect(ray));
  p.side_normal = p.sp.geometric_normal;
  ASSERT_NEAR(p.sp.position.y, 0.0, 1e-9);  // the floor
  const Vec3 light = scene.lights[0].position;
  ASSERT_EQ(tracer->transmittance({p.sp.spawn_point(light - p.sp.position), light}), 0.0);
  std::vector<double> mean(1), smooth(1);
  std::vector<LatticeCoord> set;
  const InterpolationResult r = interpolation_set(mesh, *tracer, p, mean, set);
  EXPECT_EQ(set, brute_force_set(mesh, *tracer, p));
  ASSERT_EQ(r.m, 3u);
  int lit = 0;
  for (const LatticeCoord& k : set)
    if (mesh.value(mesh.points().find(k), 0) > 0.0) {
      ++lit;
      EXPECT_GT(length(mesh.lattice().point(k) - p.sp.position), 0.98 * mesh.lattice().radius());
    }
  EXPECT_EQ(lit, 1);
  EXPECT_DOUBLE_EQ(mean[0], 1.0 / 3.0);
  InterpolationOptions options;
  options.weight = PsiWeight::Smooth;
  mesh.interpolate(p.sp, p.side_normal, *tracer, smooth, options);
  EXPECT_LT(smooth[0], 0.01);
  EXPECT_GT(smooth[0], 0.0);
}

// A light straight above the edge x = e of an opaque half-plane, e midway between two lattice
// columns: lattice points with x < e are in its shadow, those with x > e are lit, and no lattice
// point is on the boundary.
TEST(PsiMeans, HandComputedHalfShadow) {
  const Lattice lattice(0.15, 1.5);
  const double h = lattice.step(), e = lattice.origin().x + h / 2;  // between a = 0 and a = 1
  Scene scene;
  const uint32_t m = add_material(scene, 0.0);
  add_quad(scene, {-3, -3, 0}, {6, 0, 0}, {0, 6, 0}, m);
  add_quad(scene, {-3, -3, 2}, {3 + e, 0, 0}, {0, 6, 0}, m);
  add_light(scene, {e, 0, 4});
  const auto tracer = make_brute_force_tracer(scene);
  const LightMesh mesh =
      LightMesh::build(scene, lattice, StraightTransmittanceSource(scene, *tracer));

  for (double offset : {0.0, 0.05, -0.11}) {
    const Vec3 p{e + offset, 0.0371, 0.0};
    // By hand: the lattice points within r of P with z >= 0 (the front side of the floor); all
    // of them are visible from P, and a point is lit iff a >= 1 (x > e).
    int all = 0, lit = 0;
    for (int a = -4; a <= 4; ++a)
      for (int b = -4; b <= 4; ++b)
        for (int c = -4; c <= 4; ++c) {
          const Vec3 x = lattice.point({a, b, c});
          if (length(x - p) < lattice.radius() && x.z >= 0.0) {
            ++all;
            lit += a >= 1;
          }
        }
    ASSERT_GT(all, 3);
    SurfacePoint sp;
    sp.position = p;
    sp.geometric_normal = sp.shading_normal = {0, 0, 1};
    sp.error_scale = 3.0;
    double mean = -1.0;
    InterpolationOptions options;
    options.weight = PsiWeight::Mean;  // the count by hand is the plain mean's
    const InterpolationResult r = mesh.interpolate(sp, {0, 0, 1}, *tracer, {&mean, 1}, options);
    EXPECT_EQ(r.m, uint32_t(all));
    EXPECT_EQ(r.segment_tests, 0u);  // nothing but the floor near P: every test skipped
    EXPECT_DOUBLE_EQ(mean, double(lit) / all) << offset;
    if (offset == 0.0) {
      EXPECT_DOUBLE_EQ(mean, 0.5);  // symmetric about the shadow boundary
    }
  }
}

// A closed box lit from inside: its outside stays dark and its inside lit. With the lattice
// origin at 0 the walls at +-2 would hold whole layers of lattice points (valued lit, kept for
// both sides) and the outside would read a mean visibility of about 0.64.
TEST(LatticeOrigin, NoLeakThroughWalls) {
  Scene scene;
  lmtest::add_box(scene, {-2, -2, -2}, {2, 2, 2}, add_material(scene, 0.0));
  add_light(scene, {0.3, 0.2, 1.0});
  const auto tracer = make_brute_force_tracer(scene);
  for (double h : {0.1, 0.2, 0.25}) {
    const LightMesh mesh =
        LightMesh::build(scene, Lattice(h, 1.5), StraightTransmittanceSource(scene, *tracer));
    std::mt19937_64 rng(4);
    double outside = 0.0, inside = 0.0;
    for (int i = 0; i < 500; ++i) {
      SurfacePoint sp;
      sp.position = lmtest::random_in_box(rng, {-1.9, -1.9, 2}, {1.9, 1.9, 2});
      sp.geometric_normal = sp.shading_normal = {0, 0, 1};
      sp.error_scale = 4.0;
      double v = 0.0;
      mesh.interpolate(sp, {0, 0, 1}, *tracer, {&v, 1});
      outside = std::max(outside, v);
      mesh.interpolate(sp, {0, 0, -1}, *tracer, {&v, 1});
      inside += v;
    }
    EXPECT_EQ(outside, 0.0) << h;
    EXPECT_EQ(inside, 500.0) << h;
  }
}

TEST(PsiMeans, NoLatticePointsNearPGivesMZero) {
  Scene scene;
  add_quad(scene, {-1, -1, 0}, {2, 0, 0}, {0, 2, 0}, add_material(scene, 0.0));
  add_light(scene, {0, 0, 3});
  const auto tracer = make_brute_force_tracer(scene);
  const LightMesh mesh =
      LightMesh::build(scene, Lattice(0.1, 1.5), StraightTransmittanceSource(scene, *tracer));
  double mean = 7.0;
  SurfacePoint sp;
  sp.position = {5.0, 5.0, 5.0};
  sp.geometric_normal = sp.shading_normal = {0, 0, 1};
  sp.error_scale = 5.0;
  const InterpolationResult r = mesh.interpolate(sp, {0, 0, 1}, *tracer, {&mean, 1});
  EXPECT_EQ(r.m, 0u);
  EXPECT_EQ(r.candidates, 0u);
  EXPECT_EQ(r.segment_tests, 0u);
  EXPECT_GT(r.unstored, 0u);  // lattice points are there, but no surface is near them
  EXPECT_EQ(mean, 0.0);
  // Far outside the packable lattice range.
  sp.position = {1e9, 0, 0};
  EXPECT_EQ(mesh.interpolate(sp, {0, 0, 1}, *tracer, {&mean, 1}).m, 0u);
  // The wrong number of outputs is a usage error.
  std::vector<double> two(2);
  EXPECT_THROW(mesh.interpolate(sp, {0, 0, 1}, *tracer, two), UsageError);
}

TEST(PsiMeans, SameResultsWithOneThreadOrMany) {
  const Scene scene = reference_scene();
  const auto tracer = make_brute_force_tracer(scene);
  const std::vector<ShadingPoint> points = shading_points(scene, *tracer, 2000, 21);
  auto run = [&] {
    const LightMesh mesh =
        LightMesh::build(scene, Lattice(0.15, 1.5), StraightTransmittanceSource(scene, *tracer));
    std::vector<double> out(points.size() * 2);
    std::vector<uint32_t> m(points.size());
    tbb::parallel_for(size_t(0), points.size(), [&](size_t i) {
      m[i] = mesh.interpolate(points[i].sp, points[i].side_normal, *tracer,
                              std::span<double>(&out[2 * i], 2))
                 .m;
    });
    return std::make_pair(out, m);
  };
  const auto many = run();
  const auto one = [&] {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 1);
    return run();
  }();
  EXPECT_TRUE(one.first == many.first);  // bitwise
  EXPECT_TRUE(one.second == many.second);
}

// The production path: Embree builds the values and tests the segments. It must agree with the
// double-precision oracle except for ties, segments that graze an edge or a silhouette, which
// float rounding decides either way.
TEST(PsiWithEmbree, AgreesWithTheBruteForceTracer) {
  const Scene scene = reference_scene();
  const auto oracle = make_brute_force_tracer(scene);
  const auto embree = make_embree_tracer(scene);
  const Lattice lattice(0.1, 1.5);
  const LightMesh exact =
      LightMesh::build(scene, lattice, StraightTransmittanceSource(scene, *oracle));
  const LightMesh fast =
      LightMesh::build(scene, lattice, StraightTransmittanceSource(scene, *embree));
  ASSERT_TRUE(exact.data().sole == fast.data().sole);  // geometry only, no tracer involved
  size_t values_differ = 0;
  for (size_t i = 0; i < exact.data().values.size(); ++i)
    values_differ += exact.data().values[i] != fast.data().values[i];
  EXPECT_LT(values_differ, exact.data().values.size() / 5000);

  size_t sets_differ = 0, points = 0;
  std::vector<double> a(2), b(2);
  for (const ShadingPoint& p : shading_points(scene, *embree, 1000, 33)) {
    for (bool skip : {true, false}) {
      std::vector<LatticeCoord> sa, sb;
      InterpolationOptions oa, ob;
      oa.skip_provably_visible = ob.skip_provably_visible = skip;
      oa.survivors = &sa;
      ob.survivors = &sb;
      exact.interpolate(p.sp, p.side_normal, *oracle, a, oa);
      fast.interpolate(p.sp, p.side_normal, *embree, b, ob);
      std::sort(sa.begin(), sa.end());
      std::sort(sb.begin(), sb.end());
      sets_differ += sa != sb;
      ++points;
    }
  }
  std::printf("Embree vs brute force: %zu of %zu values, %zu of %zu interpolation sets differ\n",
              values_differ, exact.data().values.size(), sets_differ, points);
  EXPECT_LE(sets_differ, points / 200);
}

// Reports the query cost of the lookup part of Psi (no segment is traced on a bare floor) and
// the size of the reference scene's mesh.
TEST(PsiCost, ReferenceSceneMeasurements) {
  const Scene scene = lmtest::floor_and_two_spheres();
  const auto tracer = make_brute_force_tracer(scene);
  const LightMesh mesh =
      LightMesh::build(scene, Lattice(0.15, 1.5), StraightTransmittanceSource(scene, *tracer));
  const LightMeshStats& s = mesh.stats();
  std::printf(
      "floor + 2 spheres, h 0.15, kl 1.5: %llu needed points of %llu dense (%.1f %%), "
      "%llu bricks, %llu bytes (%.2f per point), %llu near one surface only\n",
      (unsigned long long)s.needed_points, (unsigned long long)s.dense_points,
      100.0 * double(s.needed_points) / double(s.dense_points), (unsigned long long)s.bricks,
      (unsigned long long)s.bytes, double(s.bytes) / double(s.needed_points),
      (unsigned long long)s.sole_surface_points);
  EXPECT_LT(s.needed_points, s.dense_points / 4);

  std::mt19937_64 rng(1);
  std::vector<SurfacePoint> floor;
  for (int i = 0; i < 200000; ++i) {
    SurfacePoint sp;
    sp.position = lmtest::random_in_box(rng, {3.0, -3.5, 0}, {3.5, 3.5, 0});
    sp.geometric_normal = sp.shading_normal = {0, 0, 1};
    sp.error_scale = 8.0;
    floor.push_back(sp);
  }
  double mean = 0.0, sum = 0.0;
  uint64_t tests = 0;
  // Thread CPU time: the machines running the tests are shared and busy.
  auto cpu_ns = [] {
    timespec t;
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
    return double(t.tv_sec) * 1e9 + double(t.tv_nsec);
  };
  const double start = cpu_ns();
  for (const SurfacePoint& sp : floor) {
    tests += mesh.interpolate(sp, {0, 0, 1}, *tracer, {&mean, 1}).segment_tests;
    sum += mean;
  }
  const double ns = (cpu_ns() - start) / double(floor.size());
  std::printf("Psi lookup on open floor: %.0f ns per query (one thread), sum %.3f\n", ns, sum);
  EXPECT_EQ(tests, 0u);
}

}  // namespace
}  // namespace lmm
