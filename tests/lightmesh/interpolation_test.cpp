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
#include "lightmesh/candidates.h"
#include "lightmesh/light_mesh.h"
#include "tests/lightmesh/psi_test_support.h"
#include "tests/lightmesh/test_scenes.h"

namespace lmm {
namespace {

using lmtest::add_light;
using lmtest::add_material;
using lmtest::add_quad;
using psitest::brute_force_set;
using psitest::interpolation_set;
using psitest::reference_scene;
using psitest::shading_points;
using psitest::ShadingPoint;

// Lattice points within r of P that the mesh does not store.
uint32_t unstored_near(const LightMesh& mesh, const Vec3& position) {
  uint32_t unstored = 0;
  for_each_candidate(&mesh.points(), mesh.lattice(), position,
                     [&](uint32_t index, const LatticeCoord&, const Vec3&, const Vec3&) {
                       unstored += index == SparseLattice::kAbsent;
                     });
  return unstored;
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
      // P is on a surface: every point within r is stored.
      ASSERT_EQ(unstored_near(mesh, p.sp.position), 0u);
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
    const Vec3 target =
        targets[checked % 3] + lmtest::random_in_box(rng, {-0.15, -0.3, -0.05}, {0.15, 0.3, 0.3});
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
  // Lattice points are there, but no surface is near them.
  EXPECT_GT(unstored_near(mesh, sp.position), 0u);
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
