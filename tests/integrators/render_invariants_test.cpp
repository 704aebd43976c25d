// Whole-image properties of the tile renderer with RRTA: determinism across thread counts, scale
// invariance, finiteness, the camera convention, and the paper scene's shadow ratios.

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <atomic>
#include <cmath>
#include <cstring>

#include "accel/ray_tracer.h"
#include "integrators/integrator.h"
#include "integrators/tile_renderer.h"
#include "test_scenes.h"

namespace lmm {
namespace {

Image render(const Scene& scene, TileRenderOptions options = {}) {
  const auto tracer = make_embree_tracer(scene);
  const auto integrator = make_integrator(scene, *tracer, IntegratorSettings{});
  return render_tiles(scene, *tracer, integrator->direct_lighting(), options).image;
}

using test::bit_identical;

TEST(RenderInvariants, IdenticalForAnyThreadCount) {
  Scene scene = test::paper_scene(1.0, 96, 72);
  scene.render.samples_per_pixel = 4;
  TileRenderOptions options;
  options.aov_depth = options.aov_normal = options.aov_shadow_rays = true;
  Image one, many;
  {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 1);
    one = render(scene, options);
  }
  many = render(scene, options);
  EXPECT_TRUE(bit_identical(one, many));
  for (const char* aov : {"depth", "normal", "shadow_rays"}) {
    const auto a = one.plane(aov).data(), b = many.plane(aov).data();
    EXPECT_EQ(std::memcmp(a.data(), b.data(), a.size_bytes()), 0) << aov;
  }
}

TEST(RenderInvariants, SceneScaledByAThousandOrAThousandthRendersTheSameImage) {
  const Image reference = render(test::paper_scene(1.0));
  for (double scale : {1e-3, 1e3}) {
    const Image scaled = render(test::paper_scene(scale));
    int differing = 0;
    double sum_sq = 0;
    for (int y = 0; y < reference.height(); ++y) {
      for (int x = 0; x < reference.width(); ++x) {
        const Rgb a = reference.rgb(x, y), b = scaled.rgb(x, y);
        const double d = std::abs(a.g - b.g);
        sum_sq += d * d;
        if (d > 1e-3 * std::max(1.0, a.g)) ++differing;
      }
    }
    const int pixels = reference.width() * reference.height();
    // Only silhouette pixels, where float rounding can flip which surface a ray hits, may differ.
    EXPECT_LT(differing, pixels / 200) << "scale " << scale;
    EXPECT_LT(std::sqrt(sum_sq / pixels), 2e-3) << "scale " << scale;
  }
}

TEST(RenderInvariants, NoNanOrInfEvenOnStiffMaterials) {
  Scene scene = test::paper_scene(1.0, 64, 48);
  scene.materials[2].eta = 4.0;  // strongly refracting, lots of total internal reflection
  scene.materials[2].kt = 1.0;
  scene.materials[2].kr = 1.0;  // weights above one per bounce: the depth limit must stop it
  scene.materials[1].exponent = 1e4;
  scene.render.max_depth = 12;
  scene.render.min_weight = 0.0;
  scene.lights.push_back({{2, 2, 0}, Rgb(5.0), Falloff::InverseSquare});  // inside the glass
  TileRenderOptions options;
  options.aov_depth = options.aov_normal = true;
  const Image image = render(scene, options);
  EXPECT_FALSE(image.has_nan_or_inf());
}

TEST(RenderInvariants, CameraConventionPutsPlusXOnTheRight) {
  // Looking along +z with up +y, the opaque red sphere at x = -2 is left of the glass at x = +2.
  const Image image = render(test::paper_scene(1.0, 160, 120));
  double red_x = 0, red_n = 0;
  for (int y = 0; y < image.height(); ++y)
    for (int x = 0; x < image.width(); ++x) {
      const Rgb c = image.rgb(x, y);
      if (c.r > 0.2 && c.r > 2.5 * c.g) red_x += x, red_n += 1;
    }
  ASSERT_GT(red_n, 50);
  EXPECT_LT(red_x / red_n, image.width() * 0.45);
}

// Acceptance of the foundation: on the paper scene the glass sphere's shadow on the floor is
// kt^2 = 0.36 of the floor lit at the same place, and the opaque sphere's shadow is 0.
TEST(RenderInvariants, PaperSceneShadowRatios) {
  Scene with = test::paper_scene(1.0, 200, 150);
  Scene without_glass = with, without_opaque = with;
  without_glass.spheres.pop_back();
  without_opaque.spheres.erase(without_opaque.spheres.begin());
  TileRenderOptions options;
  options.aov_depth = options.aov_normal = true;
  const Image a = render(with, options), no_glass = render(without_glass, options),
              no_opaque = render(without_opaque, options);
  int glass_shadow = 0, opaque_shadow = 0;
  for (int y = 0; y < a.height(); ++y) {
    for (int x = 0; x < a.width(); ++x) {
      // Only pixels that see the floor directly in all three renders.
      const float depth = a.plane("depth").at(x, y);
      if (a.plane("normal").at(x, y, 1) < 0.999f || depth <= 0.0f ||
          no_glass.plane("depth").at(x, y) != depth || no_opaque.plane("depth").at(x, y) != depth)
        continue;
      const double v = a.rgb(x, y).g;
      const double lit_without_glass = no_glass.rgb(x, y).g;
      const double lit_without_opaque = no_opaque.rgb(x, y).g;
      if (lit_without_glass > 0.0 && v != lit_without_glass) {
        EXPECT_NEAR(v / lit_without_glass, 0.36, 0.36 * 0.02) << x << "," << y;
        ++glass_shadow;
      }
      if (v != lit_without_opaque) {
        EXPECT_EQ(v, 0.0) << x << "," << y;
        ++opaque_shadow;
      }
    }
  }
  EXPECT_GT(glass_shadow, 300);
  EXPECT_GT(opaque_shadow, 100);
}

// A distributed render's pieces: the processes' tile subsets, each rendered alone, hold every
// pixel of the whole render once and add up to its counters.
// Notes whether the camera rays' hits came with a footprint.
class FootprintProbe final : public DirectLighting {
 public:
  explicit FootprintProbe(bool reads) : reads_(reads) {}
  Rgb shade(const ShadingPoint& sp, RenderCounters&) const override {
    ++(sp.footprint.empty() ? without : with);
    return {};
  }
  bool reads_footprint() const override { return reads_; }
  mutable std::atomic<uint64_t> with{0}, without{0};

 private:
  const bool reads_;
};

// The camera rays' differentials are traced only for a lighting that reads the footprints
// measured from them (RRTA's physical caustics): the others are spared two camera rays a sample.
TEST(RenderInvariants, FootprintsOnlyForALightingThatReadsThem) {
  Scene scene = test::paper_scene(1.0, 40, 30);
  const auto tracer = make_embree_tracer(scene);
  const FootprintProbe reads(true), ignores(false);
  render_tiles(scene, *tracer, reads, {});
  render_tiles(scene, *tracer, ignores, {});
  EXPECT_GT(reads.with.load(), uint64_t(40 * 30 / 2));  // most camera rays hit the floor
  EXPECT_EQ(ignores.with.load(), 0u);
  EXPECT_EQ(ignores.without.load(), reads.with.load() + reads.without.load());
}

TEST(RenderInvariants, TileSubsetsMakeUpTheWholeImage) {
  const Scene scene = test::paper_scene(1.0, 70, 45);  // tiles clipped at the right and bottom
  const auto tracer = make_embree_tracer(scene);
  const auto integrator = make_integrator(scene, *tracer, IntegratorSettings{});
  const TileRenderResult whole = render_tiles(scene, *tracer, integrator->direct_lighting(), {});
  const std::vector<PixelRect> tiles = image_tiles({}, 70, 45);
  ASSERT_EQ(tiles.size(), 5u * 3u);
  constexpr int kParts = 3;
  Image assembled(70, 45);
  assembled.beauty().fill(-1.0f);
  uint64_t primary = 0, shadow = 0;
  for (int part = 0; part < kParts; ++part) {
    TileRenderOptions options;
    options.renders_tile = [&](size_t t) { return t % kParts == size_t(part); };
    const TileRenderResult r = render_tiles(scene, *tracer, integrator->direct_lighting(), options);
    primary += r.counters.primary_rays;
    shadow += r.counters.shadow_rays;
    for (size_t t = size_t(part); t < tiles.size(); t += kParts)
      for (int y = tiles[t].y0; y < tiles[t].y1; ++y)
        for (int x = tiles[t].x0; x < tiles[t].x1; ++x) {
          EXPECT_EQ(assembled.rgb(x, y).r, -1.0f) << "pixel in two tiles: " << x << ", " << y;
          assembled.set_rgb(x, y, r.image.rgb(x, y));
        }
  }
  EXPECT_TRUE(bit_identical(assembled, whole.image));
  EXPECT_EQ(primary, whole.counters.primary_rays);
  EXPECT_EQ(shadow, whole.counters.shadow_rays);
  EXPECT_GT(shadow, 0u);
}

}  // namespace
}  // namespace lmm
