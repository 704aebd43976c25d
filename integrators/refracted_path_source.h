#pragma once
// The light mesh's values with refraction: formula (4) summed over the light paths the refracted
// path solver finds. An adapter between two sibling libraries (lightmesh/ stores and
// interpolates values, integrators/light_paths/ finds paths), so it lives above both.

#include <mutex>
#include <optional>
#include <span>
#include <string>
#include <vector>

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
//
// The refracted part of a lattice point's value is the mean over its cell (the cube of side h
// centred on it, sampled on a kCellSamples^3 grid, each sample counted only when the point sees
// it), not the value at the point: with the physical weight the irradiance is singular on a
// caustic (F -> infinity on its folds), and a point that happens to lie next to a fold would
// otherwise light a whole disc of radius r through algorithm Psi, so that the caustic's flux
// jumps from one h to the next. Each sample is itself the mean over its part of the cell under
// the fold model of integrators/light_paths/footprint_mean.h (a point sample of the singular
// density next to a fold would still be one). The mean is what Psi's average stands for; the
// straight part, bounded by 1, stays a point value (its shadow edges stay as sharp as in straight
// mode). The paper weight (a product of kt) is bounded and needs no mean. The mean costs
// kCellSamples^3 path searches (each with up to 3 more for its fold model), so it is taken only in
// cells that may hold focused light: where refracted light reaches the point, or in the shadow of
// semitransparent surfaces only (whose cells hold the caustics' folds: a cell on a fold's dark side
// has a dark centre and a bright part).
class RefractedPathSource final : public LatticeValueSource {
 public:
  static constexpr int kCellSamples = 2;  // per axis

  // All must outlive the source; `cell` is the lattice step h.
  RefractedPathSource(const Scene& scene, const RayTracer& tracer, const LightPathFinder& paths,
                      CausticWeight weight, double cell, bool arrival_directions = false)
      : scene_(scene),
        tracer_(tracer),
        paths_(paths),
        weight_(weight),
        cell_(cell),
        arrival_directions_(arrival_directions) {}

  std::string mode() const override;
  std::optional<double> max_value() const override { return std::nullopt; }
  size_t channels() const override { return arrival_directions_ ? kRefractedChannels : 1; }
  uint64_t evaluate(std::span<const Vec3> points, size_t light,
                    std::span<float> out) const override;

  // Summed over every evaluate() so far.
  LightPathCounters counters() const;

 private:
  struct Weights {
    double straight = 0.0, refracted = 0.0;
    Vec3 towards;  // sum of the refracted paths' w_j l_j
  };
  Weights weigh(const Vec3& x, size_t light, std::vector<LightPath>& found,
                LightPathCounters& counters, double footprint = 0.0) const;
  // Whether the cell of x may hold focused light (see the class comment).
  bool may_be_focused(const Vec3& x, size_t light, const Weights& w) const;
  // The refracted part of `w` (at x) replaced by its mean over x's cell; returns rays traced.
  uint64_t average_over_cell(const Vec3& x, size_t light, Weights& w, std::vector<LightPath>& found,
                             LightPathCounters& counters) const;

  const Scene& scene_;
  const RayTracer& tracer_;
  const LightPathFinder& paths_;
  CausticWeight weight_;
  double cell_;
  bool arrival_directions_;
  mutable std::mutex mutex_;
  mutable LightPathCounters counters_;
};

}  // namespace lmm
