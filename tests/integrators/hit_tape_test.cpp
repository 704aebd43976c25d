// The view pass's hits read back by the render (integrators/hit_tape.h): every hit comes back as
// traced, what a tape cannot hold exactly is left to the tracer, and a render that replays a
// pass's tape is the traced render bit for bit without tracing the kept tiles.

#include "integrators/hit_tape.h"

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <memory>

#include "accel/ray_tracer.h"
#include "integrators/integrator.h"
#include "integrators/tile_renderer.h"
#include "test_scenes.h"

namespace lmm {
namespace {

using test::bit_identical;

SurfaceHit hit_of(ShapeKind kind, uint32_t shape, uint32_t primitive, double t, double u,
                  double v) {
  SurfaceHit h;
  h.hit = true;
  h.kind = kind;
  h.shape = shape;
  h.primitive = primitive;
  h.t = t;
  h.u = u;
  h.v = v;
  return h;
}

void expect_same(const SurfaceHit& a, const SurfaceHit& b) {
  EXPECT_EQ(a.hit, b.hit);
  EXPECT_EQ(a.kind, b.kind);
  EXPECT_EQ(a.shape, b.shape);
  EXPECT_EQ(a.primitive, b.primitive);
  EXPECT_EQ(a.t, b.t);
  EXPECT_EQ(a.u, b.u);
  EXPECT_EQ(a.v, b.v);
}

TEST(HitTape, GivesBackEveryKindOfHitExactlyAndInOrder) {
  const std::vector<SurfaceHit> hits{
      hit_of(ShapeKind::Mesh, 7, 123456, 2.5, 0.25, 0.125),
      // A sphere's distance is refined in double: no float holds it.
      hit_of(ShapeKind::Sphere, 3, 0, 1.0 / 3.0, 0.0, 0.0),
      hit_of(ShapeKind::Instance, (uint32_t(1) << 30) - 1, 4000000000u, 1e-7, 0.5, 0.0),
      SurfaceHit{},  // a miss
  };
  HitTape tape(4, 1 << 20);
  HitTape::Track track = tape.start_recording();
  for (const SurfaceHit& h : hits) track.record(h);
  const PixelRect rect{16, 32, 0, 16};
  tape.keep(2, rect, track);
  EXPECT_EQ(tape.kept_tiles(), 1u);
  EXPECT_EQ(tape.bytes(), hits.size() * sizeof(HitTape::Entry));

  HitTape::Track replay;
  ASSERT_TRUE(tape.replay(2, rect, replay));
  EXPECT_TRUE(replay.replaying());
  for (const SurfaceHit& h : hits) expect_same(replay.next(), h);
  EXPECT_THROW(replay.next(), Error);  // a tree that asks for more than its pass traced
  // Only the tile kept, and only over the rectangle it was recorded for.
  EXPECT_FALSE(tape.replay(1, rect, replay));
  EXPECT_FALSE(tape.replay(2, PixelRect{16, 30, 0, 16}, replay));
}

TEST(HitTape, LeavesToTheTracerWhatItCannotHoldExactly) {
  HitTape tape(3, 2 * sizeof(HitTape::Entry));
  const SurfaceHit exact = hit_of(ShapeKind::Mesh, 0, 0, 1.0, 0.5, 0.25);
  const PixelRect rect{0, 16, 0, 16};
  HitTape::Track replay;

  // A barycentric no float holds (a tracer of doubles).
  HitTape::Track doubles = tape.start_recording();
  doubles.record(exact);
  doubles.record(hit_of(ShapeKind::Mesh, 0, 0, 1.0, 0.1, 0.2));
  tape.keep(0, rect, doubles);
  EXPECT_FALSE(tape.replay(0, rect, replay));

  // A shape index past the 30 bits the kind leaves.
  HitTape::Track wide = tape.start_recording();
  wide.record(hit_of(ShapeKind::Mesh, uint32_t(1) << 30, 0, 1.0, 0.5, 0.25));
  tape.keep(0, rect, wide);
  EXPECT_FALSE(tape.replay(0, rect, replay));

  // Past the byte limit: three entries do not fit two, two do, and then nothing more.
  HitTape::Track three = tape.start_recording();
  for (int i = 0; i < 3; ++i) three.record(exact);
  tape.keep(0, rect, three);
  EXPECT_FALSE(tape.replay(0, rect, replay));
  HitTape::Track two = tape.start_recording();
  for (int i = 0; i < 2; ++i) two.record(exact);
  tape.keep(1, rect, two);
  EXPECT_TRUE(tape.replay(1, rect, replay));
  HitTape::Track one = tape.start_recording();
  one.record(exact);
  tape.keep(2, rect, one);
  EXPECT_FALSE(tape.replay(2, rect, replay));
  EXPECT_EQ(tape.kept_tiles(), 1u);
}

// Counts the closest-hit queries it passes on.
class CountingTracer final : public RayTracer {
 public:
  explicit CountingTracer(const RayTracer& inner) : inner_(inner) {}
  SurfaceHit intersect(const Ray& ray) const override {
    ++queries;
    return inner_.intersect(ray);
  }
  void intersect_coherent(std::span<const Ray> rays, std::span<SurfaceHit> hits) const override {
    queries += rays.size();
    inner_.intersect_coherent(rays, hits);
  }
  bool occluded(const Segment& s) const override { return inner_.occluded(s); }
  double transmittance(const Segment& s) const override { return inner_.transmittance(s); }
  void occluded(std::span<const Segment> s, std::span<uint8_t> out) const override {
    inner_.occluded(s, out);
  }
  void transmittance(std::span<const Segment> s, std::span<float> out) const override {
    inner_.transmittance(s, out);
  }
  std::string name() const override { return "counting " + inner_.name(); }

  mutable std::atomic<uint64_t> queries{0};

 private:
  const RayTracer& inner_;
};

TEST(HitTape, AReplayedRenderIsTheTracedOneWithoutItsQueries) {
  // Reflections and refraction (the glass sphere), two samples a pixel, and a width that
  // leaves the last column of tiles partial.
  Scene scene = test::paper_scene(1.0, 72, 40);
  scene.render.samples_per_pixel = 2;
  const auto embree = make_embree_tracer(scene);
  IntegratorSettings settings;
  settings.method = RenderMethod::Rrta;
  const auto integrator = make_integrator(scene, *embree, settings);
  Stats stats;
  integrator->prepare(stats);
  const DirectLighting& lighting = integrator->direct_lighting();
  const Image traced = render_tiles(scene, *embree, lighting, {}).image;

  HitTape tape(hit_tape_tiles(72, 40), size_t(64) << 20);
  TileRenderOptions record;
  record.record_hits = &tape;
  const TileRenderResult recorded = render_tiles(scene, *embree, lighting, record);
  EXPECT_TRUE(bit_identical(recorded.image, traced));
  EXPECT_EQ(tape.kept_tiles(), hit_tape_tiles(72, 40));
  EXPECT_EQ(tape.bytes(),
            recorded.counters.primary_rays * sizeof(HitTape::Entry) +
                (recorded.counters.reflection_rays + recorded.counters.refraction_rays) *
                    sizeof(HitTape::Entry));
  EXPECT_GT(recorded.counters.refraction_rays, 0u);

  const CountingTracer counting(*embree);
  TileRenderOptions replay;
  replay.replay_hits = &tape;
  const TileRenderResult replayed = render_tiles(scene, counting, lighting, replay);
  EXPECT_TRUE(bit_identical(replayed.image, traced));
  EXPECT_EQ(counting.queries.load(), 0u);
  EXPECT_EQ(replayed.counters.primary_rays, recorded.counters.primary_rays);
  EXPECT_EQ(replayed.counters.shadow_rays, recorded.counters.shadow_rays);

  // A crop cuts tiles: those it cuts are traced (their recorded trees cover other pixels), the
  // whole ones read back, and the crop is the traced render's.
  TileRenderOptions crop = replay;
  crop.window = PixelRect{5, 50, 3, 33};
  const TileRenderResult cropped = render_tiles(scene, counting, lighting, crop);
  TileRenderOptions crop_traced;
  crop_traced.window = crop.window;
  EXPECT_TRUE(
      bit_identical(cropped.image, render_tiles(scene, *embree, lighting, crop_traced).image));
  const RenderCounters& c = cropped.counters;
  EXPECT_GT(counting.queries.load(), 0u);
  EXPECT_LT(counting.queries.load(), c.primary_rays + c.reflection_rays + c.refraction_rays);
}

}  // namespace
}  // namespace lmm
