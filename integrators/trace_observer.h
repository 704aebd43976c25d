#pragma once
// A look inside the Whitted tree of one pixel, for debugging (lmm render --pixel): each hit with
// its shading point and, light by light, what the method's direct lighting made of it. The
// walker only calls an observer it was given: a render without one pays a null test per hit.

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/colour.h"
#include "core/math.h"

namespace lmm {

struct ShadingPoint;

enum class RayKind { Camera, Reflection, Refraction };

// One light's share of the direct lighting at a shading point.
struct LightTerm {
  size_t light = 0;
  // Q(i,P), formula (1)'s unshadowed term along the straight direction to the light.
  Rgb q;
  // Straight shadows: V(i,P), the product of kt along the segment (0 behind the shaded side).
  // Refracted: the sum of the weights of the paths found (formula 3), `paths` of them.
  double visibility = 0.0;
  std::optional<int> paths;
  // LMM: the light mesh's interpolated value (formula 5's bracket; the straight channel), and in
  // refracted LMM the refracted one; empty where no light mesh value was used.
  std::optional<double> interpolated;
  std::optional<double> interpolated_refracted;
  // What the light adds to the shading point's direct lighting by the method's own rule.
  Rgb contribution;
};

// What a direct lighting rule did at one shading point (DirectLighting::explain).
struct ShadeExplanation {
  std::vector<LightTerm> lights;
  // LMM: the interpolation set's size m (0: the shadow-ray fallback shaded the point).
  std::optional<unsigned> interpolation_set;
  std::string note;  // what the terms leave out (light sampling, a footprint's mean)
};

struct TraceHit {
  int depth = 1;  // 1: the camera ray's hit
  RayKind kind = RayKind::Camera;
  double weight = 1.0;  // the branch's weight in the pixel (product of kr and kt above it)
  Vec3 origin, direction;
  const ShadingPoint* point = nullptr;
  std::string_view material;
  Rgb direct;   // the direct lighting the method returned
  Rgb ambient;  // the ambient term
  ShadeExplanation explanation;
};

struct TraceMiss {
  int depth = 1;
  RayKind kind = RayKind::Camera;
  double weight = 1.0;
  Vec3 origin, direction;
  Rgb background;
};

class TraceObserver {
 public:
  virtual ~TraceObserver() = default;
  // In the tree's depth-first order: a hit before the branches it spawns.
  virtual void on_hit(const TraceHit& hit) = 0;
  virtual void on_miss(const TraceMiss& miss) = 0;
};

}  // namespace lmm
