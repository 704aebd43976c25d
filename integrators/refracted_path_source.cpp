#include "integrators/refracted_path_source.h"

#include <algorithm>
#include <vector>

namespace lmm {

std::string RefractedPathSource::mode() const {
  const LightPathOptions& o = paths_.options();
  // Everything that changes the values enters the cache key.
  return "refracted/" + std::string(to_string(weight_)) +
         "/crossings=" + std::to_string(o.max_crossings) +
         "/grid=" + std::to_string(o.wavefront_resolution) +
         "/exact_spheres=" + std::to_string(int(o.exact_spheres)) +
         "/max_gain=" + std::to_string(o.max_focusing_gain) +
         (arrival_directions_ ? "/directions=arrival" : "/directions=straight");
}

uint64_t RefractedPathSource::evaluate(std::span<const Vec3> points, size_t light,
                                       std::span<float> out) const {
  const PointLight& l = scene_.lights.at(light);
  LightPathCounters local;
  std::vector<LightPath> found;
  for (size_t k = 0; k < points.size(); ++k) {
    found.clear();
    paths_.find(points[k], light, found, local);
    const double distance = length(points[k] - l.position);
    double straight = 0.0, refracted = 0.0;
    Vec3 towards{};
    for (const LightPath& p : found) {
      double w = p.transmittance;
      if (weight_ == CausticWeight::Physical) {
        const double free = l.falloff == Falloff::InverseSquare ? 1.0 / (distance * distance)
                                                                : 1.0 / (p.length * p.length);
        w *= p.focusing / free;
      }
      if (p.refractions == 0) {
        straight += w;
      } else {
        refracted += w;
        towards += -p.arrival_direction * w;
      }
    }
    if (!arrival_directions_) {
      out[k] = float(straight + refracted);
      continue;
    }
    float* c = &out[k * kRefractedChannels];
    c[0] = float(straight);
    c[1] = float(refracted);
    // Clamped: rounding must not push a channel below 0 or above r.
    for (int a = 0; a < 3; ++a)
      c[2 + a] = float(std::clamp(0.5 * (refracted + towards[a]), 0.0, refracted));
  }
  std::lock_guard lock(mutex_);
  counters_.add(local);
  return local.traces;
}

LightPathCounters RefractedPathSource::counters() const {
  std::lock_guard lock(mutex_);
  return counters_;
}

}  // namespace lmm
