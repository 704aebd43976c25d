// The vectorised many-light shading against the one-light reference local_illumination().

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "integrators/shading.h"

namespace lmm {
namespace {

TEST(Shading, PhongPowerInPlaceMatchesPow) {
  const std::vector<float> xs = {0.0f, 1e-3f, 0.25f, 0.5f, 0.9f, 0.999f, 1.0f};
  for (double e : {1.0, 2.0, 7.0, 40.0, 80.0, 1024.0, 2.5, 0.5}) {
    std::vector<float> v = xs;
    phong_power_in_place(v, e);
    for (size_t i = 0; i < xs.size(); ++i)
      EXPECT_NEAR(v[i], std::pow(double(xs[i]), e), 1e-5 * std::pow(double(xs[i]), e) + 1e-30)
          << "x " << xs[i] << " exponent " << e;
  }
}

TEST(Shading, WeightedSumOverManyLightsEqualsTheSumOfOneLightTerms) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  auto direction = [&] {
    for (;;) {
      const Vec3 d{u(rng), u(rng), u(rng)};
      if (length(d) > 0.1 && length(d) < 1.0) return normalize(d);
    }
  };
  for (int trial = 0; trial < 20; ++trial) {
    std::vector<PointLight> lights;
    std::vector<double> weights;
    for (int i = 0; i < 37; ++i) {  // not a multiple of any vector width
      PointLight l;
      l.position = Vec3{u(rng), u(rng), u(rng)} * 10.0;
      l.intensity = Rgb(1.0 + u(rng) * 0.5, 2.0, 0.7);
      l.falloff = i % 3 ? Falloff::InverseSquare : Falloff::None;
      lights.push_back(l);
      weights.push_back(i % 5 == 0 ? 0.0 : 0.5 + 0.5 * u(rng));
    }
    Material m{"m", Rgb(0.9, 0.5, 0.2), 0.6, 0.4, trial % 2 ? 40.0 : 12.5};
    ShadingPoint sp;
    sp.material = &m;
    sp.surface.position = Vec3{u(rng), u(rng), u(rng)};
    sp.normal = direction();
    sp.geometric_normal = sp.normal;
    sp.to_viewer = direction();
    Rgb expected;
    for (size_t i = 0; i < lights.size(); ++i) {
      const Vec3 d = lights[i].position - sp.surface.position;
      expected += local_illumination(sp, lights[i], normalize(d), length(d)) * weights[i];
    }
    const Rgb got = weighted_local_illumination(sp, LightTable(lights), weights);
    const double got_channels[3] = {got.r, got.g, got.b};
    const double expected_channels[3] = {expected.r, expected.g, expected.b};
    for (int c = 0; c < 3; ++c)
      EXPECT_NEAR(got_channels[c], expected_channels[c],
                  1e-5 * (1.0 + std::abs(expected_channels[c])))
          << "trial " << trial << " channel " << c;
  }
}

}  // namespace
}  // namespace lmm
