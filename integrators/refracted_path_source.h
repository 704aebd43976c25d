#pragma once
// The light mesh's values with refraction: formula (4) summed over the light paths the refracted
// path solver finds. An adapter between two sibling libraries (lightmesh/ stores and
// interpolates values, integrators/light_paths/ finds paths), so it lives above both.

#include <mutex>
#include <optional>
#include <span>
#include <string>

#include "core/scene.h"
#include "integrators/light_paths/light_paths.h"
#include "lightmesh/value_source.h"

namespace lmm {

// Formula (4) with refraction: v(i, x) = sum over the light paths from light i to x of their
// weight, relative to an unobstructed light at the straight distance |L - x| (the distance Q of
// formula 5 uses): the product of kt (paper), times F / falloff(|L - x|) (physical, so that
// v * Q(i, P) is the path's irradiance). Values may exceed 1 where several paths meet.
//
// With arrival_directions the values are split into kRefractedChannels channels, so that the
// refracted part of v can be seen along the mean direction it arrives from (see
// kRefractedChannels) rather than along the straight direction to the light.
class RefractedPathSource final : public LatticeValueSource {
 public:
  // Both must outlive the source.
  RefractedPathSource(const Scene& scene, const LightPathFinder& paths, CausticWeight weight,
                      bool arrival_directions = false)
      : scene_(scene), paths_(paths), weight_(weight), arrival_directions_(arrival_directions) {}

  std::string mode() const override;
  std::optional<double> max_value() const override { return std::nullopt; }
  size_t channels() const override { return arrival_directions_ ? kRefractedChannels : 1; }
  uint64_t evaluate(std::span<const Vec3> points, size_t light,
                    std::span<float> out) const override;

  // Summed over every evaluate() so far.
  LightPathCounters counters() const;

 private:
  const Scene& scene_;
  const LightPathFinder& paths_;
  CausticWeight weight_;
  bool arrival_directions_;
  mutable std::mutex mutex_;
  mutable LightPathCounters counters_;
};

}  // namespace lmm
