// Shaft proofs: every value they decide is the tracer's, and the light mesh built with them is
// the one built without.

#include "lightmesh/shaft_proofs.h"

#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "accel/ray_tracer.h"
#include "core/shapes.h"
#include "lightmesh/light_mesh.h"
#include "tests/lightmesh/test_scenes.h"

namespace lmm {
namespace {

// A floor, a field of tessellated balls (closed convex meshes), analytic spheres and a tilted
// quad, under lights at several heights; `kt` is the material of one ball and one sphere.
// With `meshes_too` false, only the analytic sphere takes kt, and a box (a convex mesh of 12
// triangles) lies on the floor.
Scene field_scene(double kt, bool meshes_too = true) {
  Scene scene;
  const uint32_t opaque = lmtest::add_material(scene, 0.0);
  const uint32_t other = lmtest::add_material(scene, kt);
  if (!meshes_too) lmtest::add_box(scene, {3.2, -1.5, 0}, {4.6, 1.2, 1.1}, opaque);
  lmtest::add_quad(scene, {-6, -6, 0}, {12, 0, 0}, {0, 12, 0}, opaque);
  int n = 0;
  for (int i = -2; i <= 2; ++i)
    for (int j = -2; j <= 2; ++j, ++n)
      lmtest::add_shape(scene, make_uv_sphere({2.0 * i, 2.0 * j, 0.8}, 0.8, 16, 8),
                        n == 7 && meshes_too ? other : opaque);
  lmtest::add_sphere(scene, {1, 1, 2.2}, 0.5, opaque);
  lmtest::add_sphere(scene, {-3, 1, 2.0}, 0.6, other);
  lmtest::add_quad(scene, {-1, -4, 2.5}, {2, 0, 0.5}, {0, 1.5, 0}, opaque);
  lmtest::add_light(scene, {3, 2, 9});
  lmtest::add_light(scene, {-20, 5, 3});
  lmtest::add_light(scene, {0.2, 0.1, 1.9});  // low, among the balls
  return scene;
}

struct Tally {
  size_t lit = 0, blocked = 0, transmitted = 0, traced = 0;
};

// Clusters of 64 lattice-like points (a 4 x 4 x 4 block of step h) across the scene, each
// segment's verdict checked against the Embree tracer (whose values the light mesh stores) and
// the double-precision brute-force tracer.
// `lo`, `hi`: where the clusters' corners go.
Tally check_verdicts(const Scene& scene, const Vec3& lo = {-5, -5, -0.3},
                     const Vec3& hi = {5, 5, 2.8}, int clusters = 150) {
  const auto embree = make_embree_tracer(scene);
  const auto exact = make_brute_force_tracer(scene);
  const double h = 0.11;
  const ShaftProofs proofs(scene, 4 * h);
  std::mt19937_64 rng(5);
  Tally tally;
  for (int cluster = 0; cluster < clusters; ++cluster) {
    const Vec3 corner = lmtest::random_in_box(rng, lo, hi);
    for (size_t l = 0; l < scene.lights.size(); ++l) {
      const PointLight& light = scene.lights[l];
      std::vector<Vec3> points;
      std::vector<Segment> segments;
      for (int a = 0; a < 4; ++a)
        for (int b = 0; b < 4; ++b)
          for (int c = 0; c < 4; ++c) {
            const Vec3 x = corner + Vec3{a * h, b * h, c * h};
            points.push_back(x);
            segments.push_back({shadow_segment_end(x, light.position), x});
          }
      std::vector<ShaftProofs::Verdict> verdicts(points.size());
      std::vector<float> values(points.size(), -1.0f);
      proofs.decide(points, l, verdicts, values);
      std::vector<float> traced(segments.size()), reference(segments.size());
      embree->transmittance(segments, traced);
      exact->transmittance(segments, reference);
      for (size_t i = 0; i < segments.size(); ++i) {
        if (verdicts[i] == ShaftProofs::Verdict::Trace) {
          ++tally.traced;
          continue;
        }
        const ShaftProofs::Verdict v = verdicts[i];
        const float proven = v == ShaftProofs::Verdict::Lit       ? 1.0f
                             : v == ShaftProofs::Verdict::Blocked ? 0.0f
                                                                  : values[i];
        EXPECT_EQ(proven, traced[i]) << "cluster " << cluster << " point " << i;
        EXPECT_EQ(proven, reference[i]) << "cluster " << cluster << " point " << i;
        ++(v == ShaftProofs::Verdict::Lit       ? tally.lit
           : v == ShaftProofs::Verdict::Blocked ? tally.blocked
                                                : tally.transmitted);
      }
    }
  }
  return tally;
}

TEST(ShaftProofs, DecidedValuesAreTheTracersInAnOpaqueScene) {
  const Tally t = check_verdicts(field_scene(0.0));
  // Most values are decided, both ways; the rest are traced.
  EXPECT_GT(t.lit, 10 * t.traced);
  EXPECT_GT(t.blocked, t.traced);
  EXPECT_GT(t.traced, 0u);
}

TEST(ShaftProofs, SemitransparentScenesProveMissesBlocksAndOneSpheresProduct) {
  // A kt > 0 surface: a segment through the semitransparent analytic sphere alone gets its kt
  // once or twice, as the tracers multiply it; opaque spheres, balls and quads still block
  // (the tracer stops at an opaque hit), unless a semitransparent mesh is in the scene.
  const Tally t = check_verdicts(field_scene(0.3));
  EXPECT_GT(t.lit, t.traced);
  EXPECT_GT(t.transmitted, 50u);
  EXPECT_GT(t.blocked, 50u);
}

TEST(ShaftProofs, OpaqueMeshesBlockBesideASemitransparentSphere) {
  // Every mesh opaque: a segment into the box, across a quad or through a ball blocks, as the
  // tracer stops at the opaque hit, whatever the semitransparent sphere adds.
  const Tally t = check_verdicts(field_scene(0.3, false));
  EXPECT_GT(t.transmitted, 50u);
  EXPECT_GT(t.blocked, 2 * check_verdicts(field_scene(0.3)).blocked);
  EXPECT_GT(t.lit, t.traced);
}

TEST(ShaftProofs, ClustersInsideOrAboveABoxAreDecidedWhole) {
  // Clusters of 0.33 inside the box (3.2..4.6, -1.5..1.2, 0..1.1) are blocked whole, those above
  // it see past its top face, and every decided value is the tracers'.
  const Scene scene = field_scene(0.3, false);
  const Tally inside = check_verdicts(scene, {3.3, -1.4, 0.05}, {4.1, 0.7, 0.65}, 30);
  EXPECT_EQ(inside.traced, 0u);
  EXPECT_EQ(inside.lit + inside.transmitted, 0u);
  const Tally above = check_verdicts(scene, {3.3, -1.4, 1.2}, {4.1, 0.7, 1.5}, 30);
  EXPECT_GT(above.lit + above.transmitted, above.traced);
  // Beside it, its +x face between the clusters and two of the lights: those segments cross it.
  const Tally beside = check_verdicts(scene, {4.7, -1.2, 0.1}, {5.0, 0.6, 0.6}, 30);
  EXPECT_GT(beside.blocked, 0u);
}

TEST(ShaftProofs, LightsOfARunGetTheVerdictsEachGetsAlone) {
  // Eight close lights high above the field form one run, whose hull queries serve each of
  // them: every verdict is the one a scene lit by that light alone gets.
  Scene together = field_scene(0.0);
  together.lights.clear();
  for (int i = 0; i < 8; ++i) lmtest::add_light(together, {2.0 + 0.15 * i, 1.5 - 0.1 * i, 9});
  const double h = 0.11;
  const ShaftProofs run(together, 4 * h);
  EXPECT_EQ(run.light_runs(), 1u);
  std::mt19937_64 rng(9);
  std::vector<std::vector<Vec3>> clusters;
  for (int k = 0; k < 120; ++k) {
    const Vec3 corner = lmtest::random_in_box(rng, {-5, -5, -0.3}, {5, 5, 2.8});
    std::vector<Vec3>& points = clusters.emplace_back();
    for (int a = 0; a < 4; ++a)
      for (int b = 0; b < 4; ++b)
        for (int c = 0; c < 4; ++c) points.push_back(corner + Vec3{a * h, b * h, c * h});
  }
  size_t decided = 0, traced = 0;
  for (size_t l = 0; l < together.lights.size(); ++l) {
    Scene alone = together;
    alone.lights = {together.lights[l]};
    const ShaftProofs single(alone, 4 * h);
    EXPECT_EQ(single.light_runs(), 0u);
    for (const std::vector<Vec3>& points : clusters) {
      std::vector<ShaftProofs::Verdict> a(points.size()), b(points.size());
      std::vector<float> va(points.size(), -1.0f), vb(points.size(), -1.0f);
      run.decide(points, l, a, va);
      single.decide(points, 0, b, vb);
      ASSERT_EQ(a, b) << "light " << l;
      ASSERT_EQ(va, vb) << "light " << l;
      for (ShaftProofs::Verdict v : a) ++(v == ShaftProofs::Verdict::Trace ? traced : decided);
    }
  }
  EXPECT_GT(decided, 5 * traced);
  EXPECT_GT(traced, 0u);
}

class ShaftProofMesh : public ::testing::TestWithParam<double> {};

TEST_P(ShaftProofMesh, IsTheSameWithAndWithout) {
  const Scene scene = field_scene(GetParam());
  const auto tracer = make_embree_tracer(scene);
  const Lattice lattice(0.2, 1.5);
  const ShaftProofs proofs(scene, 4 * lattice.step());
  const StraightTransmittanceSource traced(scene, *tracer), proven(scene, *tracer, &proofs);
  LightMeshData a = LightMesh::find_points(scene, lattice);
  LightMeshData b = a;
  compute_light_mesh_values(a, traced);
  compute_light_mesh_values(b, proven);
  EXPECT_EQ(a.values, b.values);
  EXPECT_EQ(a.palette, b.palette);
  const uint64_t values = a.points.point_count() * scene.lights.size();
  EXPECT_EQ(a.stats.preprocessing_segments, values);
  // A semitransparent scene proves nothing blocked: its opaque balls' shadows are traced.
  EXPECT_LT(double(b.stats.preprocessing_segments),
            double(values) * (GetParam() > 0.0 ? 0.9 : 0.25));
  EXPECT_EQ(proven.proven_lit() + proven.proven_blocked() + proven.proven_transmitted() +
                b.stats.preprocessing_segments,
            values);
  EXPECT_EQ(proven.proven_transmitted() > 0, GetParam() > 0.0);
}

INSTANTIATE_TEST_SUITE_P(OpaqueAndSemitransparent, ShaftProofMesh, ::testing::Values(0.0, 0.3));

}  // namespace
}  // namespace lmm

namespace lmm {
namespace {

// The cluster's segment starts, all lanes at once, are shadow_segment_end()'s doubles bit for bit:
// far, near and at the light (where the segment is empty), at small and large coordinates.
TEST(ShaftProofs, SegmentStartsInLanesAreShadowSegmentEndsExactly) {
  std::mt19937_64 rng(12);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  for (const double scale : {1e-3, 1.0, 37.0, 1e6}) {
    const Vec3 light{scale * unit(rng), scale * unit(rng), scale * unit(rng)};
    const double offset = kRelativeSpawnOffset * scale;
    std::vector<Vec3> points{light, light + Vec3{0.5 * offset, 0, 0},
                             light + Vec3{0, 0, 4.0 * offset}};
    while (points.size() < 61) {
      const double reach = points.size() % 3 == 0 ? 10.0 * offset : scale;
      points.push_back(light + Vec3{unit(rng), unit(rng), unit(rng)} * reach);
    }
    std::vector<double> xx, xy, xz;
    for (const Vec3& p : points) {
      xx.push_back(p.x);
      xy.push_back(p.y);
      xz.push_back(p.z);
    }
    std::vector<double> sx(points.size()), sy(points.size()), sz(points.size());
    detail::segment_starts_lanes(xx.data(), xy.data(), xz.data(), points.size(), light.x, light.y,
                                 light.z, max_abs_component(light), sx.data(), sy.data(),
                                 sz.data());
    size_t empty = 0;
    for (size_t i = 0; i < points.size(); ++i) {
      const Vec3 expected = shadow_segment_end(points[i], light);
      ASSERT_EQ(sx[i], expected.x) << "scale " << scale << ", point " << i;
      ASSERT_EQ(sy[i], expected.y) << "scale " << scale << ", point " << i;
      ASSERT_EQ(sz[i], expected.z) << "scale " << scale << ", point " << i;
      empty += expected == points[i];
    }
    EXPECT_GE(empty, 2u);  // the light itself and the point within the offset
  }
}

}  // namespace
}  // namespace lmm
