#pragma once
// The local illumination term Q(i,P) of formula (1) and the shading frame it is evaluated in.

#include <cstdint>
#include <span>
#include <vector>

#include "core/colour.h"
#include "core/math.h"
#include "core/scene.h"
#include "integrators/light_paths/footprint_mean.h"

namespace lmm {

// Everything about a shading point that a direct-lighting rule needs.
struct ShadingPoint {
  SurfacePoint surface;
  const Material* material = nullptr;
  Vec3 normal;            // shading normal turned towards the side the ray arrived from
  Vec3 geometric_normal;  // geometric normal turned the same way
  Vec3 to_viewer;         // unit, from the point back along the arriving ray
  // The surface patch the sample stands for, at camera rays' hits (empty elsewhere).
  ReceiverFootprint footprint;
  // Names the sample's path through the Whitted tree (pixel, sample, branch): the key of the
  // counter-based random numbers a sampling rule draws there, so that an image does not depend
  // on which thread shaded what. 0 outside camera rays.
  uint64_t sample_key = 0;
};

// Builds the shading frame for a hit of `ray`.
ShadingPoint make_shading_point(const Scene& scene, const Ray& ray, const SurfaceHit& hit);

// I * falloff(distance): the irradiance scale of a point light at `distance`.
double light_falloff(const PointLight& light, double distance);

// Q(i,P) for a light seen in unit direction `to_light` at `distance` (the path length in refracted
// modes): I * falloff(d) * (kd * colour * max(0, n.l) + ks * max(0, r.v)^exponent).
// Zero when the light is behind the shaded side (n.l <= 0).
Rgb local_illumination(const ShadingPoint& sp, const PointLight& light, const Vec3& to_light,
                       double distance);

// The Phong term's factor ks * max(0, r.v)^exponent for light from unit direction `to_light`
// (0 without a highlight); Q's and refracted LMM's specular part.
double phong_highlight(const ShadingPoint& sp, const Vec3& to_light);

// x^exponent for the Phong term (x in [0,1]).
double phong_power(double x, double exponent);

// The scene's lights as float arrays, for the per-shading-point loop over many lights: with
// formula (5) that loop is most of LMM's render time, and float lanes vectorise twice as wide.
struct LightTable {
  explicit LightTable(const std::vector<PointLight>& lights);
  size_t size() const { return x.size(); }
  std::vector<float> x, y, z;         // positions
  std::vector<float> r, g, b;         // intensities
  std::vector<float> inverse_square;  // 1 for inverse-square falloff, 0 for none
};

// True when Q(i,P) is zero for every light whatever its position (no diffuse, no specular term),
// so no visibility needs computing.
bool reflects_no_direct_light(const Material& m);

// sum_i weights[i] * Q(i,P) over lights with weights[i] > 0: formula (1) with weights = V(i,P)
// and formula (5) with weights = the interpolated lattice values. Equal to summing
// local_illumination() up to floating-point rounding.
// x[i] = x[i]^exponent for every lane (x >= 0), as phong_power() but in float and vectorised.
void phong_power_in_place(std::span<float> x, double exponent);

Rgb weighted_local_illumination(const ShadingPoint& sp, const LightTable& lights,
                                std::span<const double> weights);
// The same with the weights in float, as the loop reads them (each double weight is rounded to
// float first): the same result for the same floats.
Rgb weighted_local_illumination(const ShadingPoint& sp, const LightTable& lights,
                                std::span<const float> weights);

}  // namespace lmm
