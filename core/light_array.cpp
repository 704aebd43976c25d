#include "core/light_array.h"

#include <cmath>
#include <numbers>

#include "core/random.h"

namespace lmm {
namespace {

// A number in [-0.5, 0.5) for light `index`, coordinate `axis`.
double jitter_offset(uint64_t seed, uint64_t index, int axis) {
  return uniform01(seed, index * 2 + uint64_t(axis)) - 0.5;
}

}  // namespace

std::vector<PointLight> expand_light_array(const LightArray& a) {
  const int n = a.count[0], m = a.count[1];
  std::vector<PointLight> lights;
  lights.reserve(size_t(n) * size_t(m));
  const Rgb each = a.total_intensity / double(n * m);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < m; ++j) {
      const uint64_t index = uint64_t(i) * uint64_t(m) + uint64_t(j);
      const double s = (i + 0.5 + a.jitter * jitter_offset(a.seed, index, 0)) / n;
      const double t = (j + 0.5 + a.jitter * jitter_offset(a.seed, index, 1)) / m;
      Vec3 p;
      if (a.shape == LightArray::Shape::Rectangle) {
        p = a.centre + a.u * (s - 0.5) + a.v * (t - 0.5);
      } else {
        // Rings of equal area: radius sqrt(s); every other ring turned by half a step.
        const double angle = 2.0 * std::numbers::pi * (t + (i % 2 ? 0.5 / m : 0.0));
        const double r = std::sqrt(s);
        p = a.centre + a.u * (r * std::cos(angle)) + a.v * (r * std::sin(angle));
      }
      lights.push_back({p, each, a.falloff});
    }
  return lights;
}

}  // namespace lmm
