#pragma once
// Where the lattice values v(i, x) of preprocessing come from. The light mesh only stores and
// interpolates them; a source computes them. Straight-segment transmittance (formula 4 without
// refraction) is provided here; a refracted-path source (formula 4 summed over refracted paths,
// values possibly > 1) plugs in through the same interface.

#include <cstdint>
#include <mutex>
#include <optional>
#include <span>
#include <string>

#include "accel/light_paths.h"
#include "accel/ray_tracer.h"
#include "core/scene.h"

namespace lmm {

class LatticeValueSource {
 public:
  virtual ~LatticeValueSource() = default;

  // The shadow mode's name ("straight", "refracted"): it enters the cache key, since the same
  // scene and lattice give different values in different modes.
  virtual std::string mode() const = 0;

  // An upper bound of every value, when known before evaluating (1 for a transmittance). Without
  // one, preprocessing keeps float values until it knows each light's maximum (4 more bytes per
  // value while it runs) to choose the quantisation scale.
  virtual std::optional<double> max_value() const = 0;

  // out[k] = v(light, points[k]) for a batch of lattice point positions (a few hundred).
  // Called concurrently from many threads with different batches: must be thread-safe.
  // Returns the number of segments (or rays) traced, for statistics.
  virtual uint64_t evaluate(std::span<const Vec3> points, size_t light,
                            std::span<float> out) const = 0;
};

// v(i, x) = straight-segment transmittance between light i and x: 0 if an opaque surface blocks
// the segment, else the product of kt of the surfaces it crosses (refraction ignored; figure 3
// of the paper, "LMM without refraction").
class StraightTransmittanceSource final : public LatticeValueSource {
 public:
  // Both must outlive the source.
  StraightTransmittanceSource(const Scene& scene, const RayTracer& tracer)
      : scene_(scene), tracer_(tracer) {}

  std::string mode() const override { return "straight"; }
  std::optional<double> max_value() const override { return 1.0; }
  uint64_t evaluate(std::span<const Vec3> points, size_t light,
                    std::span<float> out) const override;

 private:
  const Scene& scene_;
  const RayTracer& tracer_;
};

// Formula (4) with refraction: v(i, x) = sum over the light paths from light i to x of their
// weight, relative to an unobstructed light at the straight distance |L - x| (the distance Q of
// formula 5 uses): the product of kt (paper), times F / falloff(|L - x|) (physical, so that
// v * Q(i, P) is the path's irradiance). Values may exceed 1 where several paths meet.
class RefractedPathSource final : public LatticeValueSource {
 public:
  // Both must outlive the source.
  RefractedPathSource(const Scene& scene, const LightPathFinder& paths, CausticWeight weight)
      : scene_(scene), paths_(paths), weight_(weight) {}

  std::string mode() const override;
  std::optional<double> max_value() const override { return std::nullopt; }
  uint64_t evaluate(std::span<const Vec3> points, size_t light,
                    std::span<float> out) const override;

  // Summed over every evaluate() so far.
  LightPathCounters counters() const;

 private:
  const Scene& scene_;
  const LightPathFinder& paths_;
  CausticWeight weight_;
  mutable std::mutex mutex_;
  mutable LightPathCounters counters_;
};

}  // namespace lmm
