#pragma once
// Where the lattice values v(i, x) of preprocessing come from. The light mesh only stores and
// interpolates them; a source computes them. Straight-segment transmittance (formula 4 without
// refraction) is provided here; the refracted-path source (formula 4 summed over refracted paths,
// values possibly > 1; integrators/refracted_path_source.h) plugs in through the same interface.

#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <span>
#include <string>

#include <tbb/enumerable_thread_specific.h>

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

  // Values stored per (point, light): 1, or more where formula (5) needs more than the scalar
  // v (the refracted source's arrival directions). Every channel is averaged over the
  // interpolation set on its own, so a channel must be a quantity whose mean means something.
  virtual size_t channels() const { return 1; }

  // out[k * channels() + c] = channel c of v(light, points[k]) for a batch of lattice point
  // positions (a few hundred). Called concurrently from many threads with different batches:
  // must be thread-safe. Returns the number of segments (or rays) traced, for statistics.
  virtual uint64_t evaluate(std::span<const Vec3> points, size_t light,
                            std::span<float> out) const = 0;
};

// The channels of the refracted source with arrival directions (RefractedPathSource):
// 0: s = sum of the weights of the straight paths (seen along the straight direction, as in
//    formula 5);
// 1: r = sum of the weights w_j of the refracted paths;
// 2-4: (r + m) / 2 per axis, m = sum_j w_j l_j with l_j the unit direction towards the light
//    along path j's last segment. Non-negative, and linear in the paths, so the mean over an
//    interpolation set gives the mean m = 2 * mean(channel) - mean(r).
inline constexpr size_t kRefractedChannels = 5;

// v(i, x) = straight-segment transmittance between light i and x: 0 if an opaque surface blocks
// the segment, else the product of kt of the surfaces it crosses (refraction ignored; figure 3
// of the paper, "LMM without refraction").
// With shaft proofs (shaft_proofs.h), the values they decide are not traced: the same values,
// fewer segments.
class ShaftProofs;
class LazySurfaceGroups;
class StraightTransmittanceSource final : public LatticeValueSource {
 public:
  // All must outlive the source. Without proofs, every value is traced.
  StraightTransmittanceSource(const Scene& scene, const RayTracer& tracer,
                              const ShaftProofs* proofs = nullptr);
  // Shaft proofs over clusters of `cluster_extent` (4 lattice steps: a brick), built on the
  // first evaluate(): a light mesh read from its cache file needs none.
  // `groups`: the scene's surface groups, shared with the needed-point search.
  StraightTransmittanceSource(const Scene& scene, const RayTracer& tracer, double cluster_extent,
                              const LazySurfaceGroups& groups);
  ~StraightTransmittanceSource() override;

  std::string mode() const override { return "straight"; }
  std::optional<double> max_value() const override { return 1.0; }
  uint64_t evaluate(std::span<const Vec3> points, size_t light,
                    std::span<float> out) const override;

  // Values the shaft proofs decided (not traced): lit and blocked.
  // Sums over the threads: read them once no evaluate() runs.
  uint64_t proven_lit() const { return proven_total(&ProvenCounts::lit); }
  uint64_t proven_blocked() const { return proven_total(&ProvenCounts::blocked); }
  uint64_t proven_transmitted() const { return proven_total(&ProvenCounts::transmitted); }
  // The proofs, once built (null before, or without them).
  const ShaftProofs* proofs() const { return proofs_; }

 private:
  const ShaftProofs* proofs_for_use() const;

  const Scene& scene_;
  const RayTracer& tracer_;
  mutable const ShaftProofs* proofs_;
  double cluster_extent_ = 0.0;  // > 0: build owned_proofs_ on first use
  const LazySurfaceGroups* groups_ = nullptr;
  mutable std::once_flag build_once_;
  mutable std::unique_ptr<ShaftProofs> owned_proofs_;
  // Per thread: an evaluate() per light and batch of points, each adding to shared atomics,
  // kept the two threads' cores trading one cache line.
  struct ProvenCounts {
    uint64_t lit = 0, blocked = 0, transmitted = 0;
  };
  uint64_t proven_total(uint64_t ProvenCounts::*count) const {
    uint64_t total = 0;
    for (const ProvenCounts& c : proven_) total += c.*count;
    return total;
  }
  mutable tbb::enumerable_thread_specific<ProvenCounts> proven_;
};

}  // namespace lmm
