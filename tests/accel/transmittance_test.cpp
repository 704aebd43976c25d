// Segment queries: occlusion and the straight-segment transmittance (product of kt per crossing).

#include <gtest/gtest.h>

#include <limits>

#include <cmath>

#include "accel/ray_tracer.h"
#include "core/error.h"
#include "tests/accel/test_scenes.h"

namespace lmm {
namespace {

using test::add_box;
using test::add_material;
using test::add_mesh;
using test::add_quad;
using test::add_sphere;

// A 2 x 2 quad in the plane z = z0, centred on the z axis.
uint32_t wall(Scene& scene, double z0, uint32_t material) {
  return add_quad(scene, {-1, -1, z0}, {2, 0, 0}, {0, 2, 0}, material);
}

const Segment kAxis{{0.13, 0.21, 0.0}, {0.13, 0.21, 10.0}};

TEST(Transmittance, IsTheProductOfKtOverOneTwoThreeSurfaces) {
  Scene scene;
  const uint32_t a = add_material(scene, 0.5), b = add_material(scene, 0.6),
                 c = add_material(scene, 0.7);
  wall(scene, 1, a);
  wall(scene, 2, b);
  wall(scene, 3, c);
  const auto tracer = make_embree_tracer(scene);
  const Vec3 o = kAxis.from;
  EXPECT_DOUBLE_EQ(tracer->transmittance(Segment{o, o + Vec3{0, 0, 0.5}}), 1.0);
  EXPECT_DOUBLE_EQ(tracer->transmittance(Segment{o, o + Vec3{0, 0, 1.5}}), 0.5);
  EXPECT_DOUBLE_EQ(tracer->transmittance(Segment{o, o + Vec3{0, 0, 2.5}}), 0.5 * 0.6);
  EXPECT_DOUBLE_EQ(tracer->transmittance(kAxis), 0.5 * 0.6 * 0.7);
  // Direction does not matter.
  EXPECT_DOUBLE_EQ(tracer->transmittance(Segment{kAxis.to, kAxis.from}), 0.5 * 0.6 * 0.7);
}

TEST(Transmittance, SphereCrossedThroughCountsTwice) {
  Scene scene;
  const uint32_t glass = add_material(scene, 0.4);
  add_sphere(scene, {0, 0, 5}, 1.0, glass);
  const auto tracer = make_embree_tracer(scene);
  EXPECT_DOUBLE_EQ(tracer->transmittance(kAxis), 0.4 * 0.4);
  EXPECT_DOUBLE_EQ(tracer->transmittance(Segment{{0, 0, 0}, {0, 0, 5}}), 0.4);      // ends inside
  EXPECT_DOUBLE_EQ(tracer->transmittance(Segment{{0, 0, 5.5}, {0, 0, 9}}), 0.4);    // starts inside
  EXPECT_DOUBLE_EQ(tracer->transmittance(Segment{{0, 0, 4.5}, {0, 0, 5.5}}), 1.0);  // inside only
  EXPECT_DOUBLE_EQ(tracer->transmittance(Segment{{0, 2, 0}, {0, 2, 10}}), 1.0);     // passes by
}

TEST(Transmittance, OpaqueSurfacesBlock) {
  Scene scene;
  const uint32_t glass = add_material(scene, 0.5), stone = add_material(scene, 0.0);
  wall(scene, 1, glass);
  wall(scene, 2, stone);
  add_sphere(scene, {0, 3, 5}, 0.5, stone);
  const auto tracer = make_embree_tracer(scene);
  EXPECT_EQ(tracer->transmittance(kAxis), 0.0);
  EXPECT_EQ(tracer->transmittance(Segment{{0, 3, 3}, {0, 3, 9}}), 0.0);  // opaque sphere
  EXPECT_DOUBLE_EQ(tracer->transmittance(Segment{{0, 0, 0}, {0, 0, 1.5}}), 0.5);
  EXPECT_TRUE(tracer->occluded(kAxis));
}

// Rays beyond Embree's float range once aborted the process in its validity assertion: now a
// ray the tracer cannot represent reports nothing, single or batched, and in-range rays beside
// it are answered as before.
TEST(Transmittance, RaysBeyondEmbreesRangeReportNothingInsteadOfAborting) {
  Scene scene;
  const uint32_t stone = add_material(scene, 0.0);
  wall(scene, 1, stone);
  const auto tracer = make_embree_tracer(scene);
  const double far = 1e30, nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(tracer->intersect(Ray{{0, 0, -far}, {0, 0, 1}}).hit);
  EXPECT_FALSE(tracer->intersect(Ray{{0, 0, 0}, {0, 0, nan}}).hit);
  EXPECT_FALSE(tracer->occluded(Segment{{0, 0, -far}, {0, 0, far}}));
  const std::vector<Segment> segments(20, Segment{{0, 0, -far}, {0, 0, far}});
  std::vector<Segment> mixed = segments;
  mixed[7] = kAxis;
  std::vector<float> out(mixed.size());
  tracer->transmittance(mixed, out);
  for (size_t i = 0; i < out.size(); ++i) EXPECT_EQ(out[i], i == 7 ? 0.0f : 1.0f) << i;
}

TEST(Transmittance, OccludedCountsEverySurface) {
  Scene scene;
  const uint32_t glass = add_material(scene, 0.9);
  wall(scene, 1, glass);
  add_sphere(scene, {0, 5, 5}, 1.0, glass);
  const auto tracer = make_embree_tracer(scene);
  EXPECT_TRUE(tracer->occluded(Segment{{0, 0, 0}, {0, 0, 2}}));
  EXPECT_TRUE(tracer->occluded(Segment{{0, 5, 0}, {0, 5, 10}}));
  EXPECT_TRUE(tracer->occluded(Segment{{0, 5, 5}, {0, 5, 10}}));  // from inside the sphere
  EXPECT_FALSE(tracer->occluded(Segment{{0, 0, 1.5}, {0, 0, 4}}));
  EXPECT_FALSE(tracer->occluded(Segment{{0, 5, 4.5}, {0, 5, 5.5}}));  // inside only
}

// A segment through the diagonal shared by the quad's two triangles hits both at one point.
TEST(Transmittance, SharedEdgeIsOneCrossing) {
  Scene scene;
  const uint32_t glass = add_material(scene, 0.5);
  wall(scene, 1, glass);  // diagonal from (-1, -1) to (1, 1): x = y
  const auto tracer = make_embree_tracer(scene);
  const auto oracle = make_brute_force_tracer(scene);
  for (double x : {-0.75, -0.5, 0.0, 0.25, 0.5}) {
    const Segment s{{x, x, 0}, {x, x, 2}};
    EXPECT_DOUBLE_EQ(tracer->transmittance(s), 0.5) << x;
    EXPECT_DOUBLE_EQ(oracle->transmittance(s), 0.5) << x;
  }
  // Oblique, crossing the diagonal at (0.25, 0.25, 1).
  EXPECT_DOUBLE_EQ(tracer->transmittance(Segment{{-0.25, -0.25, 0}, {0.75, 0.75, 2}}), 0.5);
}

// Through a closed semitransparent box along face diagonals: each face is one crossing.
TEST(Transmittance, ClosedBoxThroughFaceDiagonalsIsTwoCrossings) {
  Scene scene;
  const uint32_t glass = add_material(scene, 0.5);
  add_box(scene, {-1, -1, 1}, {1, 1, 3}, glass);
  const auto tracer = make_embree_tracer(scene);
  // add_box splits the z faces along the diagonal from (hi.x, lo.y) to (lo.x, hi.y).
  for (double x : {-0.5, 0.0, 0.5}) {
    const Segment s{{x, -x, 0}, {x, -x, 4}};
    EXPECT_DOUBLE_EQ(tracer->transmittance(s), 0.25) << x;
  }
  // Through the centre of a vertex fan: all six triangles meet at the centre vertex.
  std::vector<Vec3> v{{0, 0, 1}};
  std::vector<uint32_t> idx;
  for (int k = 0; k < 6; ++k) {
    const double a = 2 * kPi * k / 6;
    v.push_back({std::cos(a), std::sin(a), 1});
    idx.insert(idx.end(), {0, uint32_t(1 + k), uint32_t(1 + (k + 1) % 6)});
  }
  Scene fan;
  add_mesh(fan, v, idx, add_material(fan, 0.5));
  EXPECT_DOUBLE_EQ(make_embree_tracer(fan)->transmittance(Segment{{0, 0, 0}, {0, 0, 2}}), 0.5);
}

TEST(Transmittance, SegmentEndpointsAreExclusive) {
  Scene scene;
  const uint32_t glass = add_material(scene, 0.5), stone = add_material(scene, 0.0);
  wall(scene, 1, glass);
  wall(scene, 2, stone);
  const auto tracer = make_embree_tracer(scene);
  const Vec3 o{0.1, 0.2, 0.0};
  // The opaque wall just beyond `to` and just behind `from` does not count.
  EXPECT_DOUBLE_EQ(tracer->transmittance(Segment{o, o + Vec3{0, 0, 1.999}}), 0.5);
  EXPECT_DOUBLE_EQ(tracer->transmittance(Segment{o + Vec3{0, 0, 2.001}, o + Vec3{0, 0, 5}}), 1.0);
  EXPECT_FALSE(tracer->occluded(Segment{o + Vec3{0, 0, 1.001}, o + Vec3{0, 0, 1.999}}));
  // A surface exactly at `to` does not count either.
  EXPECT_DOUBLE_EQ(tracer->transmittance(Segment{o, o + Vec3{0, 0, 2}}), 0.5);
  EXPECT_FALSE(tracer->occluded(Segment{o + Vec3{0, 0, 1.5}, o + Vec3{0, 0, 2}}));
  // Just before `to` it does.
  EXPECT_EQ(tracer->transmittance(Segment{o, o + Vec3{0, 0, 2.001}}), 0.0);
}

TEST(Transmittance, DegenerateSegmentIsUnblocked) {
  Scene scene;
  wall(scene, 1, add_material(scene, 0.0));
  const auto tracer = make_embree_tracer(scene);
  const Segment s{{0, 0, 1}, {0, 0, 1}};
  EXPECT_EQ(tracer->transmittance(s), 1.0);
  EXPECT_FALSE(tracer->occluded(s));
  std::vector<float> t(1);
  tracer->transmittance(std::span(&s, 1), t);
  EXPECT_EQ(t[0], 1.0f);
}

TEST(Transmittance, MatchesBruteForceOnRandomScenes) {
  const Scene scene = test::random_scene(21, 1500, 150, 0.6);
  const auto tracer = make_embree_tracer(scene);
  const auto oracle = make_brute_force_tracer(scene);
  const auto segments = test::random_segments(22, 20000, scene.bounds(), 0.05, 2.0);
  const test::OracleAgreement agreement = test::agreement_with_oracle(*tracer, *oracle, segments);
  EXPECT_GT(agreement.partial, 2000);  // many segments cross semitransparent surfaces
  EXPECT_LE(agreement.differ, 5);  // only primitive-boundary cases may differ (float/double)
}

class BatchMethods : public ::testing::TestWithParam<BatchMethod> {};

TEST_P(BatchMethods, BatchEqualsSingleQueries) {
  const Scene scene = test::random_scene(31, 2000, 100, 0.5);
  const auto reference = make_embree_tracer(scene);
  AccelOptions options;
  options.batch = GetParam();
  const auto tracer = make_embree_tracer(scene, options);
  // Sizes that are not multiples of the packet or stream width, and the empty batch.
  for (size_t n : {size_t(0), size_t(1), size_t(15), size_t(17), size_t(1000 + 7)}) {
    const auto segments = test::random_segments(32 + n, int(n), scene.bounds(), 0.05, 1.5);
    std::vector<float> t(n);
    std::vector<uint8_t> occluded(n, 7);
    tracer->transmittance(segments, t);
    tracer->occluded(segments, occluded);
    int partial = 0;
    for (size_t i = 0; i < n; ++i) {
      const double single = reference->transmittance(segments[i]);
      partial += single > 0.0 && single < 1.0;
      ASSERT_FLOAT_EQ(t[i], float(single)) << i;
      ASSERT_EQ(occluded[i], reference->occluded(segments[i]) ? 1 : 0) << i;
    }
    if (n > 1000) {
      EXPECT_GT(partial, 30);
    }
  }
}

std::string method_name(const ::testing::TestParamInfo<BatchMethod>& param) {
  switch (param.param) {
    case BatchMethod::Stream:
      return "Stream";
    case BatchMethod::Packet16:
      return "Packet16";
    case BatchMethod::Single:
      return "Single";
  }
  return "Unknown";
}

INSTANTIATE_TEST_SUITE_P(AllMethods, BatchMethods,
                         ::testing::Values(BatchMethod::Stream, BatchMethod::Packet16,
                                           BatchMethod::Single),
                         method_name);

TEST(Transmittance, BatchSizeMismatchThrows) {
  Scene scene;
  add_material(scene, 0.0);
  const auto tracer = make_embree_tracer(scene);
  std::vector<Segment> segments(3);
  std::vector<float> t(2);
  std::vector<uint8_t> o(4);
  EXPECT_THROW(tracer->transmittance(segments, t), Error);
  EXPECT_THROW(tracer->occluded(segments, o), Error);
}

TEST(EmbreeTracer, InstallsTheKtFilterOnSemitransparentMeshesOnly) {
  Scene scene;
  const uint32_t stone = add_material(scene, 0.0), glass = add_material(scene, 0.5);
  wall(scene, 1, stone);
  wall(scene, 2, glass);
  add_mesh(scene, {}, {}, glass);  // empty: no geometry at all
  wall(scene, 3, stone);
  wall(scene, 4, glass);
  add_sphere(scene, {0, 0, 6}, 0.5, glass);
  add_sphere(scene, {0, 0, 8}, 0.5, stone);
  const auto tracer = make_embree_tracer(scene);
  const RayTracer::Stats stats = tracer->stats();
  EXPECT_EQ(stats.geometries, 5u);  // four walls and one user geometry for both spheres
  EXPECT_EQ(stats.filtered_meshes, (std::vector<uint32_t>{1, 4}));
  EXPECT_TRUE(make_brute_force_tracer(scene)->stats().filtered_meshes.empty());
}

// Embree reports errors through a callback; the tracer turns them into lmm::Error.
TEST(EmbreeTracer, EmbreeErrorsBecomeExceptions) {
  const Scene scene = test::random_scene(41, 5000, 10, 0.2);
  AccelOptions options;
  options.memory_limit_bytes = 64 * 1024;  // far below what the BVH needs
  try {
    make_embree_tracer(scene, options);
    FAIL() << "the build should have failed";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("out of memory"), std::string::npos) << e.what();
  }
  // The error did not leak into the next tracer built on this thread.
  EXPECT_NO_THROW(make_embree_tracer(scene));

  AccelOptions bad_config;
  bad_config.embree_config = "threads=many";
  EXPECT_THROW(make_embree_tracer(scene, bad_config), Error);
}

TEST(EmbreeTracer, RejectsInvalidMeshesWithSceneError) {
  Scene scene;
  const uint32_t m = add_material(scene, 0.0);
  add_mesh(scene, {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, {0, 1, 3}, m);
  EXPECT_THROW(make_embree_tracer(scene), SceneError);
  scene.meshes[0].indices = {0, 1};
  EXPECT_THROW(make_embree_tracer(scene), SceneError);
  scene.meshes[0].indices = {0, 1, 2};
  scene.meshes[0].material = 5;
  EXPECT_THROW(make_embree_tracer(scene), SceneError);
}

// Embree shares the mesh's own vertex buffer and reads its last vertex with a 16-byte load: a
// mesh grown, shrunk and moved through TriangleMesh's vertex methods traces where it stands.
TEST(EmbreeTracer, TracesMeshesBuiltThroughTheVertexMethods) {
  Scene scene;
  TriangleMesh mesh;
  mesh.material = add_material(scene, 0.0);
  mesh.resize_vertices(5);  // two too many, dropped again below
  mesh.set_vertex(0, {-1, -1, 1});
  mesh.set_vertex(1, {1, -1, 1});
  mesh.resize_vertices(2);
  mesh.add_vertex({1, 1, 1});
  mesh.add_vertex({-1, 1, 1});
  mesh.indices = {0, 1, 2, 0, 2, 3};
  scene.meshes.push_back(mesh);
  for (const double z : {1.0, 2.5}) {
    const auto tracer = make_embree_tracer(scene);
    for (const Vec3& at : {Vec3{0.9, 0.9, 0}, Vec3{-0.9, 0.9, 0}, Vec3{0.9, -0.9, 0}}) {
      const SurfaceHit h = tracer->intersect({at, {0, 0, 1}});
      ASSERT_TRUE(h.hit) << "at z = " << z;
      EXPECT_NEAR(h.t, z, 1e-6);
    }
    EXPECT_FALSE(tracer->intersect({{1.1, 0, 0}, {0, 0, 1}}).hit);
    TriangleMesh& moved = scene.meshes[0];
    for (uint32_t v = 0; v < moved.vertex_count(); ++v)
      moved.set_vertex(v, moved.vertex(v) + Vec3{0, 0, 1.5});
  }
}

}  // namespace
}  // namespace lmm
