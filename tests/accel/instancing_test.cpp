// Instances through Embree's two-level BVH: the kt filter on instanced meshes, agreement with the
// oracle and with the same scene flattened into copies, and what instancing saves.

#include <gtest/gtest.h>

#include <set>

#include "accel/ray_tracer.h"
#include "core/error.h"
#include "core/shapes.h"
#include "tests/accel/test_scenes.h"

namespace lmm {
namespace {

using test::add_material;

Scene flattened(Scene scene) {
  flatten_instances(scene);
  return scene;
}

TEST(Instancing, TransmittanceMatchesBruteForce) {
  const Scene scene = test::random_instanced_scene(11, 300, 8, 30, 0.7);
  const auto tracer = make_embree_tracer(scene);
  const auto oracle = make_brute_force_tracer(scene);
  ASSERT_FALSE(tracer->stats().filtered_instances.empty());
  const auto segments = test::random_segments(12, 20000, scene.bounds(), 0.05, 2.0);
  const test::OracleAgreement agreement = test::agreement_with_oracle(*tracer, *oracle, segments);
  EXPECT_GT(agreement.partial, 2000);  // many segments cross semitransparent instances
  EXPECT_LE(agreement.differ, 5);  // only primitive-boundary cases may differ (float/double)
  // The batch (stream) form runs the same filter.
  std::vector<float> batch(segments.size());
  tracer->transmittance(segments, batch);
  for (size_t i = 0; i < segments.size(); i += 97)
    ASSERT_FLOAT_EQ(batch[i], float(tracer->transmittance(segments[i]))) << i;
}

TEST(Instancing, InstancedSceneTracesAsItsFlattenedCopies) {
  const Scene scene = test::random_instanced_scene(13, 300, 6, 20, 0.7);
  const Scene flat = flattened(scene);
  ASSERT_EQ(flat.meshes.size(), scene.meshes.size() + scene.instances.size());
  const auto instanced = make_embree_tracer(scene);
  const auto copies = make_embree_tracer(flat);
  int hits = 0, differ = 0;
  for (const Ray& ray : test::random_rays(14, 20000)) {
    const SurfaceHit a = instanced->intersect(ray), b = copies->intersect(ray);
    if (a.hit != b.hit) {
      ++differ;
      continue;
    }
    if (!a.hit) continue;
    ++hits;
    // Instance i is mesh (plain meshes + i) of the flattened scene.
    const uint32_t as_mesh = a.kind == ShapeKind::Instance
                                 ? uint32_t(scene.meshes.size()) + a.shape
                                 : a.shape;
    const bool same_triangle =
        a.kind != ShapeKind::Sphere ? b.kind == ShapeKind::Mesh && b.shape == as_mesh &&
                                          b.primitive == a.primitive
                                    : b.kind == ShapeKind::Sphere && b.shape == a.shape;
    if (!same_triangle || std::abs(a.t - b.t) > 1e-5 * (1.0 + std::abs(b.t))) ++differ;
  }
  EXPECT_GT(hits, 5000);
  // Embree intersects an instance in its object space: rounding differs at triangle edges only.
  EXPECT_LE(differ, 10);
  const auto segments = test::random_segments(15, 20000, scene.bounds(), 0.05, 2.0);
  int partial = 0;
  differ = 0;
  for (const Segment& s : segments) {
    const double a = instanced->transmittance(s), b = copies->transmittance(s);
    partial += b > 0.0 && b < 1.0;
    differ += std::abs(a - b) > 1e-12;
  }
  EXPECT_GT(partial, 1000);
  EXPECT_LE(differ, 5);
}

// One closed box placed four times: opaque, semitransparent, semitransparent and mirrored, and
// opaque again. The semitransparent placements trace through a filtered copy of the prototype's
// BVH, the opaque ones through an unfiltered one.
TEST(Instancing, KtFilterFindsEachInstancesMaterial) {
  Scene scene;
  const uint32_t stone = add_material(scene, 0.0), glass = add_material(scene, 0.5),
                 tinted = add_material(scene, 0.8);
  scene.prototypes.push_back(make_box({-0.5, -0.5, -0.5}, {0.5, 0.5, 0.5}));
  auto place = [&](double z, uint32_t material, bool mirrored) {
    const Transform t = Transform::translate({0, 0, z}) *
                        Transform::rotate({0, 1, 0}, 30) *
                        Transform::scale({mirrored ? -1.0 : 1.0, 1, 1});
    scene.instances.push_back({"box", 0, material, t, {}});
  };
  place(2, stone, false);
  place(4, glass, false);
  place(6, tinted, true);
  place(8, stone, false);
  const auto tracer = make_embree_tracer(scene);
  const RayTracer::Stats stats = tracer->stats();
  EXPECT_EQ(stats.geometries, 4u);
  EXPECT_EQ(stats.prototype_scenes, 2u);
  EXPECT_EQ(stats.filtered_instances, (std::vector<uint32_t>{1, 2}));
  EXPECT_TRUE(stats.filtered_meshes.empty());
  auto along = [](double z0, double z1) { return Segment{{0.01, 0.02, z0}, {0.01, 0.02, z1}}; };
  EXPECT_DOUBLE_EQ(tracer->transmittance(along(3, 5)), 0.5 * 0.5);  // in and out of one box
  EXPECT_DOUBLE_EQ(tracer->transmittance(along(3, 7)), 0.5 * 0.5 * 0.8 * 0.8);
  EXPECT_DOUBLE_EQ(tracer->transmittance(along(4, 6)), 0.5 * 0.8);  // from inside to inside
  EXPECT_EQ(tracer->transmittance(along(3, 9)), 0.0);                // the last box is opaque
  EXPECT_EQ(tracer->transmittance(along(0, 3)), 0.0);
  EXPECT_TRUE(tracer->occluded(along(3, 5)));
  EXPECT_FALSE(tracer->occluded(along(4.7, 5.3)));
  const auto oracle = make_brute_force_tracer(scene);
  for (double z1 : {5.0, 7.0, 9.0}) EXPECT_DOUBLE_EQ(oracle->transmittance(along(3, z1)),
                                                     tracer->transmittance(along(3, z1)));
  // Closest hits name the instance and the prototype's triangle.
  const SurfaceHit h = tracer->intersect({{0.01, 0.02, 5}, {0, 0, 1}});
  ASSERT_TRUE(h.hit);
  EXPECT_EQ(h.kind, ShapeKind::Instance);
  EXPECT_EQ(h.shape, 2u);
  EXPECT_LT(h.primitive, 12u);
  EXPECT_EQ(&scene.material_of(h), &scene.materials[tinted]);
}

TEST(Instancing, RejectsBrokenInstancesWithSceneError) {
  Scene scene;
  const uint32_t m = add_material(scene, 0.0);
  scene.prototypes.push_back(make_box({0, 0, 0}, {1, 1, 1}));
  scene.instances.push_back({"box", 1, m, Transform(), {}});  // no prototype 1
  EXPECT_THROW(make_embree_tracer(scene), SceneError);
  scene.instances[0].prototype = 0;
  scene.instances[0].material = 3;
  EXPECT_THROW(make_embree_tracer(scene), SceneError);
  scene.instances[0].material = m;
  scene.instances[0].object_to_world = Transform::scale({1, 1e-30, 1e-30});  // singular in float
  EXPECT_THROW(make_embree_tracer(scene), SceneError);
  scene.instances[0].object_to_world = Transform::translate({0, 1e300, 0});
  EXPECT_THROW(make_embree_tracer(scene), SceneError);
}

// 1000 placements of a 10k-triangle sphere: 9.9M rendered triangles, built within a memory limit
// that a tenth of them as copies exceeds.
TEST(Instancing, TenMillionRenderedTrianglesFitWhereAMillionCopiesDoNot) {
  Scene scene;
  const uint32_t white = add_material(scene, 0.0);
  scene.prototypes.push_back(make_uv_sphere({0, 0, 0}, 0.4, 71, 71));  // 9940 triangles
  for (int i = 0; i < 1000; ++i)
    scene.instances.push_back(
        {"sphere", 0, white,
         Transform::translate({double(i % 10), double(i / 10 % 10), double(i / 100)}), {}});
  EXPECT_EQ(scene.triangle_count(), 9'940'000u);
  EXPECT_EQ(scene.stored_triangle_count(), 9'940u);
  AccelOptions limited;
  limited.memory_limit_bytes = size_t(48) << 20;
  const auto tracer = make_embree_tracer(scene, limited);
  // Rays down the z axis through every (x, y) column hit the first sphere of the column.
  std::set<uint32_t> seen;
  for (int x = 0; x < 10; ++x)
    for (int y = 0; y < 10; ++y) {
      const SurfaceHit h = tracer->intersect({{x + 0.01, y + 0.02, -5}, {0, 0, 1}});
      ASSERT_TRUE(h.hit);
      ASSERT_EQ(h.kind, ShapeKind::Instance);
      EXPECT_NEAR(h.t, 5.0 - 0.4, 5e-3);  // the tessellation is within 5e-3 of the sphere
      seen.insert(h.shape);
      EXPECT_TRUE(tracer->occluded({{x + 0.01, y + 0.02, -5}, {x + 0.01, y + 0.02, 20}}));
      EXPECT_FALSE(tracer->occluded({{x + 0.5, y + 0.5, -5}, {x + 0.5, y + 0.5, 20}}));
    }
  EXPECT_EQ(seen.size(), 100u);

  scene.instances.resize(100);  // 994k triangles, as copies
  flatten_instances(scene);
  EXPECT_EQ(scene.stored_triangle_count(), 994'000u);
  EXPECT_THROW(make_embree_tracer(scene, limited), Error);
}

}  // namespace
}  // namespace lmm
