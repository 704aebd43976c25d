// Closest-hit queries: the Embree tracer against the double-precision brute-force oracle.

#include <gtest/gtest.h>
#include <tbb/parallel_for.h>

#include <cmath>

#include "accel/ray_tracer.h"
#include "tests/accel/test_scenes.h"

namespace lmm {
namespace {

using test::add_material;
using test::add_quad;
using test::add_sphere;

double relative_error(double a, double b) {
  return std::abs(a - b) / std::max(std::abs(b), 1e-300);
}

// Embree traces the ray in float, so a triangle hit is exact to float rounding of the coordinates
// involved, not of t itself (a ray starting next to a surface has a tiny t with a large relative
// error). Distances along the ray are compared relative to those coordinates.
bool same_distance(const Ray& ray, double a, double b, double tolerance = 1e-5) {
  const double scale =
      length(ray.origin) + std::max(std::abs(a), std::abs(b)) * length(ray.direction);
  return std::abs(a - b) * length(ray.direction) <= tolerance * scale;
}

// Distance of a brute-force hit from its primitive's boundary, in barycentric (triangles) or
// relative perpendicular distance (sphere silhouettes): near a boundary float and double may
// legitimately disagree on hit versus miss.
bool near_boundary(const Scene& scene, const Ray& ray, const SurfaceHit& h) {
  if (h.kind != ShapeKind::Sphere) return std::min({h.u, h.v, 1.0 - h.u - h.v}) < 1e-5;
  const Sphere& s = scene.spheres[h.shape];
  const Vec3 d = normalize(ray.direction);
  const Vec3 f = ray.origin - s.centre;
  const Vec3 perpendicular = f - d * dot(f, d);
  return std::abs(length(perpendicular) - s.radius) < 1e-4 * s.radius;
}

struct Agreement {
  int hits = 0, boundary = 0, ties = 0, bad = 0;
};

// Fires the rays at both tracers. Hit-versus-miss and primitive disagreements are only allowed at
// primitive boundaries (rare) and at near-equal distances (ties).
Agreement compare(const Scene& scene, const std::vector<Ray>& rays) {
  const auto embree = make_embree_tracer(scene);
  const auto oracle = make_brute_force_tracer(scene);
  Agreement a;
  for (const Ray& ray : rays) {
    const SurfaceHit e = embree->intersect(ray), b = oracle->intersect(ray);
    if (b.hit) ++a.hits;
    if (e.hit != b.hit) {
      const bool ok = b.hit ? near_boundary(scene, ray, b) : near_boundary(scene, ray, e);
      (ok ? a.boundary : a.bad)++;
      continue;
    }
    if (!b.hit) continue;
    if (!same_distance(ray, e.t, b.t)) {
      // Embree may miss the true closest primitive through its boundary and find the next one.
      (near_boundary(scene, ray, b) ? a.boundary : a.bad)++;
      continue;
    }
    if (e.kind != b.kind || e.shape != b.shape || e.primitive != b.primitive) {
      ++a.ties;  // same distance, another primitive: a shared edge or an intersection line
      continue;
    }
    if (e.kind != ShapeKind::Sphere &&
        (std::abs(e.u - b.u) > 1e-4 || std::abs(e.v - b.v) > 1e-4))
      ++a.bad;
  }
  return a;
}

TEST(TracerAgreement, ClosestHitsMatchBruteForceOnTriangleSoup) {
  const Scene scene = test::random_scene(1, 2000, 0, 0.3);
  const Agreement a = compare(scene, test::random_rays(2, 20000));
  EXPECT_GT(a.hits, 8000);  // the test must exercise hits
  EXPECT_EQ(a.bad, 0);
  EXPECT_LT(a.boundary + a.ties, 20);
}

TEST(TracerAgreement, ClosestHitsMatchBruteForceOnSpheresAndTriangles) {
  const Scene scene = test::random_scene(3, 500, 200, 0.5);
  const Agreement a = compare(scene, test::random_rays(4, 20000));
  EXPECT_GT(a.hits, 8000);
  EXPECT_EQ(a.bad, 0);
  EXPECT_LT(a.boundary + a.ties, 20);
}

// Instances (rotated, scaled non-uniformly, half of them mirrored) through Embree's two-level BVH
// against the oracle's world-space copies: same instance, same prototype triangle, same
// barycentrics.
TEST(TracerAgreement, ClosestHitsMatchBruteForceOnInstances) {
  const Scene scene = test::random_instanced_scene(5, 400, 6, 40, 0.5);
  ASSERT_EQ(scene.instances.size(), 30u);
  const Agreement a = compare(scene, test::random_rays(6, 20000));
  EXPECT_GT(a.hits, 5000);
  EXPECT_EQ(a.bad, 0);
  EXPECT_LT(a.boundary + a.ties, 20);
  // The hits are spread over the instances, not all on one.
  const auto tracer = make_embree_tracer(scene);
  std::vector<int> per_instance(scene.instances.size(), 0);
  for (const Ray& ray : test::random_rays(7, 5000)) {
    const SurfaceHit h = tracer->intersect(ray);
    if (h.hit && h.kind == ShapeKind::Instance) ++per_instance[h.shape];
  }
  for (size_t i = 0; i < per_instance.size(); ++i) EXPECT_GT(per_instance[i], 0) << i;
}

TEST(TracerAgreement, ReportsSphereIndexAndMeshLocalPrimitive) {
  Scene scene;
  const uint32_t m = add_material(scene, 0.0);
  add_quad(scene, {-1, -1, 5}, {2, 0, 0}, {0, 2, 0}, m);
  add_quad(scene, {-1, -1, 3}, {2, 0, 0}, {0, 2, 0}, m);
  add_sphere(scene, {10, 0, 0}, 1, m);
  add_sphere(scene, {0, 0, 1}, 0.5, m);
  const auto tracer = make_embree_tracer(scene);

  SurfaceHit h = tracer->intersect({{0.1, 0.1, -1}, {0, 0, 1}});  // the sphere at z = 1 is first
  ASSERT_TRUE(h.hit);
  EXPECT_EQ(h.kind, ShapeKind::Sphere);
  EXPECT_EQ(h.shape, 1u);
  EXPECT_EQ(h.primitive, 0u);

  h = tracer->intersect({{0.6, -0.7, -1}, {0, 0, 1}});  // misses the sphere: quad 1, triangle 0
  ASSERT_TRUE(h.hit);
  EXPECT_EQ(h.kind, ShapeKind::Mesh);
  EXPECT_EQ(h.shape, 1u);
  EXPECT_EQ(h.primitive, 0u);
  EXPECT_NEAR(h.t, 4.0, 1e-6);
  // Triangle 0 is corners 0, 1, 2: (0.6, -0.7) = corner + 0.65 (c1 - c0) + 0.15 (c2 - c0).
  EXPECT_NEAR(h.u, 0.65, 1e-6);
  EXPECT_NEAR(h.v, 0.15, 1e-6);

  h = tracer->intersect({{-0.9, 0.9, -1}, {0, 0, 2}});  // upper-left corner: triangle 1; t in |d|
  ASSERT_TRUE(h.hit);
  EXPECT_EQ(h.shape, 1u);
  EXPECT_EQ(h.primitive, 1u);
  EXPECT_NEAR(h.t, 2.0, 1e-6);

  EXPECT_FALSE(tracer->intersect({{0, 5, -1}, {0, 0, 1}}).hit);
}

TEST(TracerAgreement, RaysStartingInsideSpheresGetTheExitHit) {
  Scene scene;
  const uint32_t m = add_material(scene, 0.5);
  const Vec3 c{0.3, -0.2, 0.1};
  const double r = 0.7;
  add_sphere(scene, c, r, m);
  const auto tracer = make_embree_tracer(scene);
  const auto oracle = make_brute_force_tracer(scene);
  std::mt19937_64 rng(5);
  for (int i = 0; i < 2000; ++i) {
    const Ray ray{c + test::random_unit(rng) * (r * 0.99 * std::cbrt(double(i % 100 + 1) / 100)),
                  test::random_unit(rng) * 1.5};
    const SurfaceHit h = tracer->intersect(ray), b = oracle->intersect(ray);
    ASSERT_TRUE(h.hit);
    ASSERT_TRUE(b.hit);
    EXPECT_LT(relative_error(h.t, b.t), 1e-5);
    const Vec3 p = ray.at(h.t);
    EXPECT_NEAR(length(p - c), r, 1e-5);
    EXPECT_GT(dot(p - c, ray.direction), 0.0);  // leaving, not the entry point behind the origin
  }
}

TEST(TracerAgreement, TminAndTmaxBoundTheHit) {
  Scene scene;
  const uint32_t m = add_material(scene, 0.0);
  add_quad(scene, {-1, -1, 1}, {2, 0, 0}, {0, 2, 0}, m);
  add_quad(scene, {-1, -1, 2}, {2, 0, 0}, {0, 2, 0}, m);
  add_sphere(scene, {0, 0, 4}, 0.5, m);
  const auto tracer = make_embree_tracer(scene);
  Ray ray{{0.1, 0.2, 0}, {0, 0, 1}};
  EXPECT_NEAR(tracer->intersect(ray).t, 1.0, 1e-6);
  ray.tmin = 1.5;
  EXPECT_NEAR(tracer->intersect(ray).t, 2.0, 1e-6);
  ray.tmin = 3.7;  // past the sphere's entry: its exit
  EXPECT_NEAR(tracer->intersect(ray).t, 4.0 + std::sqrt(0.25 - 0.05), 1e-6);
  ray.tmin = 0.0;
  ray.tmax = 0.99;
  EXPECT_FALSE(tracer->intersect(ray).hit);
  ray.tmin = 2.1;
  ray.tmax = 3.0;
  EXPECT_FALSE(tracer->intersect(ray).hit);
}

// Spheres are intersected in double: hits are as exact as double arithmetic allows, also far from
// the origin, where a float test (Embree's own spheres) is off by ~3e-6 relative.
TEST(TracerAgreement, SphereHitsAreDoublePrecision) {
  Scene scene;
  const uint32_t m = add_material(scene, 0.0);
  const Vec3 c{0.1, 0.2, 30.0};
  add_sphere(scene, c, 1.3, m);
  const auto tracer = make_embree_tracer(scene);
  std::mt19937_64 rng(6);
  double worst = 0.0;
  for (int i = 0; i < 1000; ++i) {
    const Vec3 o = test::random_in_box(rng, {-1, -1, -1}, {1, 1, 1});
    const Vec3 d = c + test::random_unit(rng) * 1.2 - o;
    const SurfaceHit h = tracer->intersect({o, d});
    ASSERT_TRUE(h.hit);
    worst = std::max(worst, std::abs(length(o + d * h.t - c) - 1.3) / 1.3);
  }
  EXPECT_LT(worst, 1e-12);
}

// Embree is float throughout: hits must not depend on the scene's unit.
TEST(TracerAgreement, ScaledScenesGiveTheSameHits) {
  const Scene base = test::random_scene(7, 1000, 50, 0.3);
  const std::vector<Ray> rays = test::random_rays(8, 5000);
  const auto reference = make_embree_tracer(base);
  for (double s : {1e-3, 1e3}) {
    const Scene scene = test::scaled(base, s);
    const auto tracer = make_embree_tracer(scene);
    int differ = 0, hits = 0;
    for (const Ray& r : rays) {
      const SurfaceHit a = reference->intersect(r);
      const SurfaceHit b = tracer->intersect({r.origin * s, r.direction * s});
      hits += a.hit;
      if (a.hit != b.hit || (a.hit && (a.shape != b.shape || a.kind != b.kind ||
                                       a.primitive != b.primitive || !same_distance(r, a.t, b.t))))
        ++differ;
    }
    EXPECT_GT(hits, 2000);
    EXPECT_LE(differ, 3) << "scale " << s;  // only boundary cases may flip with float rounding
  }
}

TEST(TracerAgreement, ConcurrentQueriesGiveSequentialResults) {
  const Scene scene = test::random_scene(9, 3000, 100, 0.4);
  const auto tracer = make_embree_tracer(scene);
  const std::vector<Ray> rays = test::random_rays(10, 40000);
  const std::vector<Segment> segments = test::random_segments(11, 40000, scene.bounds(), 0.1, 1.0);
  std::vector<SurfaceHit> hits(rays.size());
  std::vector<double> t(segments.size());
  std::vector<uint8_t> occluded(segments.size());
  tbb::parallel_for(size_t(0), rays.size(), [&](size_t i) {
    hits[i] = tracer->intersect(rays[i]);
    t[i] = tracer->transmittance(segments[i]);
    occluded[i] = tracer->occluded(segments[i]);
  });
  // Batches from many tasks at once, in small pieces so that they interleave.
  std::vector<float> batch(segments.size());
  tbb::parallel_for(size_t(0), segments.size() / 100, [&](size_t k) {
    tracer->transmittance(std::span(segments).subspan(100 * k, 100),
                          std::span(batch).subspan(100 * k, 100));
  });
  for (size_t i = 0; i < rays.size(); ++i) {
    const SurfaceHit h = tracer->intersect(rays[i]);
    ASSERT_EQ(h.hit, hits[i].hit);
    ASSERT_EQ(h.t, hits[i].t);
    ASSERT_EQ(h.primitive, hits[i].primitive);
    ASSERT_EQ(tracer->transmittance(segments[i]), t[i]);
    ASSERT_EQ(tracer->occluded(segments[i]), bool(occluded[i]));
    ASSERT_FLOAT_EQ(batch[i], float(t[i]));
  }
}

TEST(TracerAgreement, EmptySceneHasNoHits) {
  Scene scene;
  add_material(scene, 0.0);
  const auto tracer = make_embree_tracer(scene);
  EXPECT_FALSE(tracer->intersect({{0, 0, 0}, {0, 0, 1}}).hit);
  EXPECT_FALSE(tracer->occluded(Segment{{0, 0, 0}, {1, 1, 1}}));
  EXPECT_EQ(tracer->transmittance(Segment{{0, 0, 0}, {1, 1, 1}}), 1.0);
  EXPECT_EQ(tracer->stats().geometries, 0u);
}

}  // namespace
}  // namespace lmm

namespace lmm {
namespace {

// Packets of 16 (and a partial last one) give each ray the hit a single query gives it: the same
// primitive and barycentrics, t to float rounding. Rays that cannot hit (no direction, NaN, an
// empty interval) are misses inside a packet too, without spoiling their neighbours.
TEST(TracerAgreement, CoherentBatchesGiveTheSingleQueriesHits) {
  Scene scene = test::random_instanced_scene(8, 300, 4, 30, 0.5);
  const auto tracer = make_embree_tracer(scene);
  std::vector<Ray> rays;
  // A camera-like fan (coherent) and random rays, with bad rays mixed in.
  for (int y = 0; y < 40; ++y)
    for (int x = 0; x < 40; ++x)
      rays.push_back({{0, 0, -3}, {(x - 20) * 0.03, (y - 20) * 0.03, 1.0}});
  for (const Ray& r : test::random_rays(9, 3001)) rays.push_back(r);
  rays[17].direction = {};
  rays[18].origin.x = std::nan("");
  rays[19].tmin = 5.0;
  rays[19].tmax = 1.0;
  std::vector<SurfaceHit> hits(rays.size());
  tracer->intersect_coherent(rays, hits);
  int hit_count = 0;
  for (size_t i = 0; i < rays.size(); ++i) {
    const SurfaceHit single = tracer->intersect(rays[i]);
    ASSERT_EQ(hits[i].hit, single.hit) << i;
    if (!single.hit) continue;
    ++hit_count;
    EXPECT_EQ(hits[i].kind, single.kind) << i;
    EXPECT_EQ(hits[i].shape, single.shape) << i;
    EXPECT_EQ(hits[i].primitive, single.primitive) << i;
    EXPECT_TRUE(same_distance(rays[i], hits[i].t, single.t)) << i;
    EXPECT_NEAR(hits[i].u, single.u, 1e-5) << i;
    EXPECT_NEAR(hits[i].v, single.v, 1e-5) << i;
  }
  EXPECT_GT(hit_count, 1000);
  for (int i = 17; i <= 19; ++i) EXPECT_FALSE(hits[size_t(i)].hit) << i;
  std::vector<SurfaceHit> wrong(3);
  EXPECT_THROW(tracer->intersect_coherent(rays, wrong), Error);
}

}  // namespace
}  // namespace lmm
