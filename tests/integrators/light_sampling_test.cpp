// RRTA's many-light baseline (--light-samples K, integrators/light_sampling.h): unbiased, its
// error falling as K^-1/2 (here: as samples per pixel), exact when K covers every light, and the
// same image for any thread count.

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <cmath>
#include <memory>

#include "accel/ray_tracer.h"
#include "integrators/integrator.h"
#include "integrators/tile_renderer.h"
#include "test_scenes.h"

namespace lmm {
namespace {

using test::bit_identical;
using test::rmse;

// The paper scene under a 4 x 4 patch of lights (the many-light scenes' layout), 64 x 48.
Scene sixteen_lights() {
  Scene scene = test::paper_scene(1.0, 64, 48);
  scene.lights.clear();
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j)
      scene.lights.push_back(
          {{-2.0 + (i + 0.5), 10, 2.0 + (j + 0.5)}, Rgb(120.0 / 16), Falloff::InverseSquare});
  return scene;
}

Image render(const Scene& scene, int light_samples, ShadowMode shadows = ShadowMode::Straight) {
  IntegratorSettings settings;
  settings.shadows = shadows;
  settings.light_samples = light_samples;
  return test::render_direct(scene, settings);
}

TEST(LightSampling, AsManySamplesAsLightsIsExactRrta) {
  const Scene scene = sixteen_lights();
  const Image exact = render(scene, 0);
  EXPECT_TRUE(bit_identical(render(scene, 16), exact));
  EXPECT_TRUE(bit_identical(render(scene, 1000), exact));
  EXPECT_FALSE(bit_identical(render(scene, 2), exact));
}

// Every pixel's error is an independent zero-mean draw: the image's mean error is within a few
// standard errors of 0 (a wrong 1 / (K p) weight biases it by percents), and 16 samples per pixel
// divide the RMSE by about 4.
TEST(LightSampling, UnbiasedWithErrorFallingAsTheSquareRootOfTheSamples) {
  Scene scene = sixteen_lights();
  double error[2];
  for (int spp : {1, 16}) {
    scene.render.samples_per_pixel = spp;
    const Image exact = render(scene, 0);
    const Image sampled = render(scene, 2);
    double sum = 0.0;
    const int n = exact.width() * exact.height();
    for (int y = 0; y < exact.height(); ++y)
      for (int x = 0; x < exact.width(); ++x) sum += sampled.rgb(x, y).g - exact.rgb(x, y).g;
    error[spp == 16] = rmse(sampled, exact);
    EXPECT_LT(std::abs(sum / n), 5.0 * error[spp == 16] / std::sqrt(double(n)))
        << "mean error " << sum / n << " at " << spp << " spp";
  }
  EXPECT_GT(error[0] / error[1], 3.0) << error[0] << " " << error[1];
  EXPECT_LT(error[0] / error[1], 5.3) << error[0] << " " << error[1];
}

// Lights that cannot contribute (no intensity) are never drawn and never make NaN: with one
// light that does, one sample is that light with probability 1, the exact image; with none at
// all, the direct light is 0 everywhere, as exactly.
TEST(LightSampling, LightsWithoutContributionAreNeverDrawn) {
  Scene scene = test::paper_scene(1.0, 48, 36);
  scene.lights.insert(scene.lights.begin(), {{0, 9, 3}, Rgb(0.0), Falloff::InverseSquare});
  scene.lights.push_back({{3, 7, -2}, Rgb(0.0), Falloff::None});
  const Image sampled = render(scene, 1);
  EXPECT_FALSE(sampled.has_nan_or_inf());
  EXPECT_TRUE(bit_identical(sampled, render(scene, 0)));
  for (PointLight& l : scene.lights) l.intensity = Rgb(0.0);
  const Image dark = render(scene, 1);
  EXPECT_FALSE(dark.has_nan_or_inf());
  EXPECT_TRUE(bit_identical(dark, render(scene, 0)));
}

TEST(LightSampling, IdenticalForAnyThreadCountInBothShadowModes) {
  const Scene scene = sixteen_lights();
  for (ShadowMode shadows : {ShadowMode::Straight, ShadowMode::Refracted}) {
    Image one, two;
    {
      tbb::global_control c(tbb::global_control::max_allowed_parallelism, 1);
      one = render(scene, 3, shadows);
    }
    {
      tbb::global_control c(tbb::global_control::max_allowed_parallelism, 2);
      two = render(scene, 3, shadows);
    }
    EXPECT_TRUE(bit_identical(one, two)) << to_string(shadows);
    EXPECT_FALSE(one.has_nan_or_inf());
  }
}

}  // namespace
}  // namespace lmm
