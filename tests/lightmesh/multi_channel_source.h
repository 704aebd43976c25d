#pragma once
// Several channels per light, as refracted mode's arrival directions store (the real source
// lives above lightmesh/, in integrators/): each channel a different function of the point, so
// that a cache mixing up channels or lights fails a comparison, and the values fill a palette.

#include <cmath>
#include <optional>
#include <span>
#include <string>

#include "lightmesh/value_source.h"

namespace lmm::lmtest {

class MultiChannelSource final : public LatticeValueSource {
 public:
  std::string mode() const override { return "refracted/test"; }
  std::optional<double> max_value() const override { return std::nullopt; }
  size_t channels() const override { return kRefractedChannels; }
  uint64_t evaluate(std::span<const Vec3> points, size_t light,
                    std::span<float> out) const override {
    for (size_t k = 0; k < points.size(); ++k)
      for (size_t c = 0; c < kRefractedChannels; ++c)
        out[k * kRefractedChannels + c] =
            float(1.0 + double(light) + double(c) * std::fabs(points[k].x + 2.0 * points[k].z));
    return points.size();
  }
};

}  // namespace lmm::lmtest
