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
Scene field_scene(double kt) {
  Scene scene;
  const uint32_t opaque = lmtest::add_material(scene, 0.0);
  const uint32_t other = lmtest::add_material(scene, kt);
  lmtest::add_quad(scene, {-6, -6, 0}, {12, 0, 0}, {0, 12, 0}, opaque);
  int n = 0;
  for (int i = -2; i <= 2; ++i)
    for (int j = -2; j <= 2; ++j, ++n)
      lmtest::add_shape(scene, make_uv_sphere({2.0 * i, 2.0 * j, 0.8}, 0.8, 16, 8),
                        n == 7 ? other : opaque);
  lmtest::add_sphere(scene, {1, 1, 2.2}, 0.5, opaque);
  lmtest::add_sphere(scene, {-3, 1, 2.0}, 0.6, other);
  lmtest::add_quad(scene, {-1, -4, 2.5}, {2, 0, 0.5}, {0, 1.5, 0}, opaque);
  lmtest::add_light(scene, {3, 2, 9});
  lmtest::add_light(scene, {-20, 5, 3});
  lmtest::add_light(scene, {0.2, 0.1, 1.9});  // low, among the balls
  return scene;
}

struct Tally {
  size_t lit = 0, blocked = 0, traced = 0;
};

// Clusters of 64 lattice-like points (a 4 x 4 x 4 block of step h) across the scene, each
// segment's verdict checked against the Embree tracer (whose values the light mesh stores) and
// the double-precision brute-force tracer.
Tally check_verdicts(const Scene& scene) {
  const auto embree = make_embree_tracer(scene);
  const auto exact = make_brute_force_tracer(scene);
  const double h = 0.11;
  const ShaftProofs proofs(scene, 4 * h);
  std::mt19937_64 rng(5);
  Tally tally;
  for (int cluster = 0; cluster < 150; ++cluster) {
    const Vec3 corner = lmtest::random_in_box(rng, {-5, -5, -0.3}, {5, 5, 2.8});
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
      proofs.decide(points, l, verdicts);
      std::vector<float> traced(segments.size()), reference(segments.size());
      embree->transmittance(segments, traced);
      exact->transmittance(segments, reference);
      for (size_t i = 0; i < segments.size(); ++i) {
        if (verdicts[i] == ShaftProofs::Verdict::Trace) {
          ++tally.traced;
          continue;
        }
        const float proven = verdicts[i] == ShaftProofs::Verdict::Lit ? 1.0f : 0.0f;
        EXPECT_EQ(proven, traced[i]) << "cluster " << cluster << " point " << i;
        EXPECT_EQ(proven, reference[i]) << "cluster " << cluster << " point " << i;
        ++(proven == 1.0f ? tally.lit : tally.blocked);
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

TEST(ShaftProofs, SemitransparentScenesProveOnlyMisses) {
  // A kt > 0 surface anywhere: a product of kt is the tracer's to compute, so nothing is proven
  // blocked (the opaque balls too: one rule for the scene).
  const Tally t = check_verdicts(field_scene(0.5));
  EXPECT_EQ(t.blocked, 0u);
  EXPECT_GT(t.lit, t.traced);
}

TEST(ShaftProofs, TheLightMeshIsTheSameWithAndWithout) {
  const Scene scene = field_scene(0.0);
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
  EXPECT_LT(b.stats.preprocessing_segments, values / 4);
  EXPECT_EQ(proven.proven_lit() + proven.proven_blocked() + b.stats.preprocessing_segments, values);
}

}  // namespace
}  // namespace lmm
