// A render's window and its trace: a crop is the whole render's rectangle bit for bit (tiles and
// packets stay on the whole image's grid), the alpha plane is the primary hits' coverage, progress
// reporting changes no pixel, and a traced pixel's tree shows what its lights did.

#include <gtest/gtest.h>

#include <atomic>
#include <cstring>
#include <ostream>
#include <string>
#include <vector>

#include "accel/ray_tracer.h"
#include "core/camera.h"
#include "core/image_io.h"
#include "integrators/render_job.h"
#include "integrators/shading.h"
#include "integrators/trace_observer.h"
#include "test_scenes.h"

namespace lmm {
namespace {

IntegratorSettings settings_for(RenderMethod method, ShadowMode shadows) {
  IntegratorSettings s;
  s.method = method;
  s.shadows = shadows;
  s.light_mesh.step = 0.3;
  s.light_mesh.lattice_points = LatticePoints::View;
  return s;
}

// The window's pixels of every plane of `whole`, bit for bit, in `crop`.
void expect_crop_of(const Image& whole, const Image& crop, const PixelRect& w) {
  ASSERT_EQ(crop.width(), w.width());
  ASSERT_EQ(crop.height(), w.height());
  std::vector<std::pair<const ImagePlane*, const ImagePlane*>> planes{
      {&whole.beauty(), &crop.beauty()}};
  for (const ImagePlane& p : whole.planes()) planes.emplace_back(&p, crop.find_plane(p.name()));
  for (const auto& [a, b] : planes) {
    ASSERT_NE(b, nullptr) << a->name();
    for (int y = 0; y < w.height(); ++y)
      for (int x = 0; x < w.width(); ++x) {
        const auto pa = a->pixel(w.x0 + x, w.y0 + y), pb = b->pixel(x, y);
        ASSERT_EQ(std::memcmp(pa.data(), pb.data(), pa.size_bytes()), 0)
            << "plane '" << a->name() << "' pixel " << w.x0 + x << "," << w.y0 + y;
      }
  }
}

struct Case {
  RenderMethod method;
  ShadowMode shadows;
};

void PrintTo(const Case& c, std::ostream* os) {
  *os << to_string(c.method) << " " << to_string(c.shadows);
}

class CropWindow : public ::testing::TestWithParam<Case> {};

TEST_P(CropWindow, IsTheWholeRendersRectangleBitForBit) {
  Scene scene = test::paper_scene(1.0, 70, 52);
  scene.render.samples_per_pixel = 2;
  RenderJobOptions options;
  options.tiles.aov_depth = options.tiles.aov_shadow_rays = options.tiles.alpha = true;
  const IntegratorSettings settings = settings_for(GetParam().method, GetParam().shadows);
  const Image whole = run_render_job(scene, settings, options).image;
  // Edges off the 16-pixel tiles and the 4-pixel packets, one pixel wide, and a corner.
  for (const PixelRect w :
       {PixelRect{13, 50, 7, 41}, PixelRect{17, 18, 0, 52}, PixelRect{60, 70, 45, 52}}) {
    options.tiles.window = w;
    expect_crop_of(whole, run_render_job(scene, settings, options).image, w);
  }
}

INSTANTIATE_TEST_SUITE_P(Methods, CropWindow,
                         ::testing::Values(Case{RenderMethod::Rrta, ShadowMode::Straight},
                                           Case{RenderMethod::Lmm, ShadowMode::Straight},
                                           Case{RenderMethod::Rrta, ShadowMode::Refracted},
                                           Case{RenderMethod::Lmm, ShadowMode::Refracted}),
                         [](const ::testing::TestParamInfo<Case>& param) {
                           return std::string(to_string(param.param.method)) + "_" +
                                  std::string(to_string(param.param.shadows));
                         });

TEST(CropWindow, OutsideTheImageIsAUsageError) {
  const Scene scene = test::paper_scene(1.0, 32, 24);
  RenderJobOptions options;
  options.tiles.window = {0, 33, 0, 24};
  EXPECT_THROW(run_render_job(scene, scene.integrator, options), UsageError);
}

TEST(AlphaPlane, IsOneWherePrimaryRaysHitAndZeroOnTheBackground) {
  const Scene scene = test::paper_scene(1.0, 64, 48);
  RenderJobOptions options;
  options.tiles.alpha = options.tiles.aov_depth = true;
  const Image image = run_render_job(scene, scene.integrator, options).image;
  const ImagePlane& alpha = image.plane(kAlphaPlane);
  const ImagePlane& depth = image.plane("depth");
  int covered = 0, background = 0;
  for (int y = 0; y < image.height(); ++y)
    for (int x = 0; x < image.width(); ++x) {
      const bool hit = depth.at(x, y) > 0.0f;  // one sample: the depth's own sample
      EXPECT_EQ(alpha.at(x, y), hit ? 1.0f : 0.0f) << x << "," << y;
      (hit ? covered : background) += 1;
    }
  EXPECT_GT(covered, 0);
  EXPECT_GT(background, 0);  // the sky above the floor's far edge
}

TEST(RenderProgress, PlainLinesStayFewAndChangeNoPixel) {
  const Scene scene = test::paper_scene(1.0, 160, 120);  // 80 tiles
  std::atomic<int> ticks{0};
  std::string text;
  RenderJobOptions options;
  options.tiles.progress =
      ProgressSink([&](std::string_view t) { text += t; }, ProgressStyle::Plain,
                   [&] { return 0.25 * double(ticks++); });
  const Image with = run_render_job(scene, scene.integrator, options).image;
  const Image without = run_render_job(scene, scene.integrator, {}).image;
  EXPECT_TRUE(test::bit_identical(with, without));
  const auto lines = std::count(text.begin(), text.end(), '\n');
  EXPECT_GE(lines, 2) << text;  // the clock passes the quiet first second
  EXPECT_LE(lines, 10) << text;
  EXPECT_EQ(text.find('\r'), std::string::npos) << text;
  EXPECT_NE(text.find("render 100% (80/80)"), std::string::npos) << text;
}

// Records the trees' hits.
class HitRecorder final : public TraceObserver {
 public:
  void on_hit(const TraceHit& hit) override {
    hits.push_back(hit);
    points.push_back(*hit.point);
  }
  void on_miss(const TraceMiss&) override { ++misses; }
  std::vector<TraceHit> hits;
  std::vector<ShadingPoint> points;
  int misses = 0;
};

// The pixel whose camera ray meets the floor (y = 0) closest to `target`.
PixelRect floor_pixel_nearest(const Scene& scene, const Vec3& target) {
  const auto tracer = make_embree_tracer(scene);
  const PinholeCamera camera(scene.camera);
  PixelRect best;
  double best_distance = 1e300;
  for (int y = 0; y < camera.height(); ++y)
    for (int x = 0; x < camera.width(); ++x) {
      const Ray ray = camera.ray(x + 0.5, y + 0.5);
      const SurfaceHit hit = tracer->intersect(ray);
      if (!hit.hit) continue;
      const Vec3 p = ray.origin + ray.direction * hit.t;
      if (std::abs(p.y) > 1e-6) continue;
      if (const double d = length(p - target); d < best_distance)
        best_distance = d, best = {x, x + 1, y, y + 1};
    }
  return best;
}

struct TracedPixel {
  HitRecorder trace;
  Rgb value;
};

void trace_pixel(const Scene& scene, const IntegratorSettings& settings, const PixelRect& pixel,
                 TracedPixel& out) {
  RenderJobOptions options;
  options.tiles.window = pixel;
  options.tiles.observer = &out.trace;
  out.value = run_render_job(scene, settings, options).image.rgb(0, 0);
  // The observer changes nothing.
  options.tiles.observer = nullptr;
  const Rgb plain = run_render_job(scene, settings, options).image.rgb(0, 0);
  EXPECT_EQ(std::memcmp(&plain, &out.value, sizeof plain), 0);
}

TEST(PixelTrace, AFloorPointInTheOpaqueSpheresShadowSeesNoLight) {
  const Scene scene = test::paper_scene(1.0, 80, 60);
  // The light (0, 10, 4) through (-2, 1.3, -0.5), inside the opaque sphere, meets the floor
  // here, clear of where the sphere touches the floor (and hides every lattice point around);
  // (-4, 0, -3) sees the light past both spheres.
  const Vec3 shadow{-2.0 - 2.0 / 8.7, 0.0, 4.0 - 4.5 * 10.0 / 8.7};
  const Vec3 lit{-4.0, 0.0, -3.0};
  for (const RenderMethod method : {RenderMethod::Rrta, RenderMethod::Lmm}) {
    SCOPED_TRACE(std::string(to_string(method)));
    const IntegratorSettings settings = settings_for(method, ShadowMode::Straight);
    for (const bool in_shadow : {true, false}) {
      TracedPixel traced;
      trace_pixel(scene, settings, floor_pixel_nearest(scene, in_shadow ? shadow : lit), traced);
      ASSERT_FALSE(traced.trace.hits.empty());
      const TraceHit& first = traced.trace.hits.front();
      EXPECT_EQ(first.depth, 1);
      EXPECT_EQ(first.kind, RayKind::Camera);
      EXPECT_EQ(first.material, "floor");
      EXPECT_NEAR(traced.trace.points.front().normal.y, 1.0, 1e-9);
      ASSERT_EQ(first.explanation.lights.size(), 1u);
      const LightTerm& light = first.explanation.lights[0];
      EXPECT_GT(light.q.r, 0.0);  // the floor faces the light
      EXPECT_EQ(light.visibility, in_shadow ? 0.0 : 1.0);
      if (method == RenderMethod::Lmm) {
        ASSERT_TRUE(first.explanation.interpolation_set.has_value());
        ASSERT_GT(*first.explanation.interpolation_set, 0u);
        ASSERT_TRUE(light.interpolated.has_value());
        // An average over lattice points up to 1.5 h away: near the exact value, not at it.
        if (in_shadow) {
          EXPECT_LT(*light.interpolated, 0.25);
        } else {
          EXPECT_GT(*light.interpolated, 0.75);
        }
      } else {
        EXPECT_FALSE(light.interpolated.has_value());
      }
      // The direct light is the lights' contributions.
      EXPECT_NEAR(first.direct.r, light.contribution.r, 1e-5 * (1.0 + light.contribution.r));
    }
  }
}

TEST(PixelTrace, BranchesFollowTheirParentsOneLevelDeeper) {
  const Scene scene = test::paper_scene(1.0, 80, 60);
  // On the glass sphere: a refraction and a reflection below the hit.
  TracedPixel traced;
  trace_pixel(scene, settings_for(RenderMethod::Rrta, ShadowMode::Straight),
              PixelRect{55, 56, 24, 25}, traced);
  const auto& hits = traced.trace.hits;
  ASSERT_FALSE(hits.empty());
  EXPECT_EQ(hits.front().depth, 1);
  bool refraction = false;
  for (size_t i = 1; i < hits.size(); ++i) {
    EXPECT_NE(hits[i].kind, RayKind::Camera);
    EXPECT_GE(hits[i].depth, 2);
    EXPECT_LE(hits[i].depth, hits[i - 1].depth + 1);  // depth-first order
    EXPECT_LE(hits[i].weight, 1.0);
    refraction = refraction || hits[i].kind == RayKind::Refraction;
  }
  EXPECT_EQ(hits.front().material, "glass");
  EXPECT_TRUE(refraction);
}

}  // namespace
}  // namespace lmm
