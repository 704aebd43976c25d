// Algorithm Psi's smooth weight (PsiWeight::Smooth): the kernel-weighted mean of the same set.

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
        const double w =
            smooth_psi_weight(length_squared(mesh.lattice().point(k) - p.sp.position), r2);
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
          const double w =
              smooth_psi_weight(length_squared(mesh.lattice().point(k) - sp.position), r2);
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

}  // namespace
}  // namespace lmm
