#include "integrators/refracted_path_source.h"

#include <algorithm>
#include <vector>

#include "integrators/light_paths/footprint_mean.h"

namespace lmm {

std::string RefractedPathSource::mode() const {
  const LightPathOptions& o = paths_.options();
  // Everything that changes the values enters the cache key.
  return "refracted/" + std::string(to_string(weight_)) +
         "/crossings=" + std::to_string(o.max_crossings) +
         "/grid=" + std::to_string(o.wavefront_resolution) +
         "/exact_spheres=" + std::to_string(int(o.exact_spheres)) +
         "/max_gain=" + std::to_string(o.max_focusing_gain) +
         "/max_seeds=" + std::to_string(paths_.seed_budget()) +
         (arrival_directions_ ? "/directions=arrival" : "/directions=straight") +
         "/cell_samples=" + std::to_string(kCellSamples) + "/sample_means=fold";
}

RefractedPathSource::Weights RefractedPathSource::weigh(const Vec3& x, size_t light,
                                                        std::vector<LightPath>& found,
                                                        LightPathCounters& counters,
                                                        double footprint) const {
  const PointLight& l = scene_.lights.at(light);
  found.clear();
  paths_.find(x, light, found, counters);
  const double distance = length(x - l.position);
  thread_local std::vector<double> factors;
  factors.assign(found.size(), 1.0);
  if (footprint > 0.0 && weight_ == CausticWeight::Physical) {
    const Vec3 axes[3] = {{footprint, 0, 0}, {0, footprint, 0}, {0, 0, footprint}};
    footprint_mean_factors(paths_, x, light, axes, found, factors, counters);
  }
  Weights w;
  for (size_t k = 0; k < found.size(); ++k) {
    const LightPath& p = found[k];
    double weight = p.transmittance * factors[k];
    if (weight_ == CausticWeight::Physical) {
      const double free = l.falloff == Falloff::InverseSquare ? 1.0 / (distance * distance)
                                                              : 1.0 / (p.length * p.length);
      weight *= p.focusing / free;
    }
    if (p.refractions == 0) {
      w.straight += weight;
    } else {
      w.refracted += weight;
      w.towards += -p.arrival_direction * weight;
    }
  }
  return w;
}

bool RefractedPathSource::may_be_focused(const Vec3& x, size_t light, const Weights& w) const {
  if (weight_ != CausticWeight::Physical) return false;
  if (w.refracted > 0.0) return true;
  if (w.straight >= 1.0) return false;  // lit in full: outside every shadow
  // In a shadow: of semitransparent surfaces only (where their caustics fall), not of an
  // opaque one (inside an opaque body, or behind it: refracted light reaching there is found at
  // the point itself).
  return tracer_.transmittance(Segment{x, scene_.lights.at(light).position}) > 0.0;
}

uint64_t RefractedPathSource::average_over_cell(const Vec3& x, size_t light, Weights& w,
                                                std::vector<LightPath>& found,
                                                LightPathCounters& counters) const {
  // The samples x sees: one on the far side of a surface (below the floor, inside the ball) is
  // another region's light, which Psi keeps apart by its own visibility test.
  std::vector<Segment> segments;
  std::vector<Vec3> samples;
  for (int i = 0; i < kCellSamples; ++i)
    for (int j = 0; j < kCellSamples; ++j)
      for (int k = 0; k < kCellSamples; ++k) {
        const auto offset = [&](int n) { return cell_ * ((n + 0.5) / kCellSamples - 0.5); };
        const Vec3 d{offset(i), offset(j), offset(k)};
        if (d.x == 0.0 && d.y == 0.0 && d.z == 0.0) continue;  // x itself: already weighed
        samples.push_back(x + d);
        segments.push_back({x, x + d});
      }
  std::vector<uint8_t> blocked(segments.size());
  tracer_.occluded(segments, blocked);
  // With an odd count x itself is the middle sample.
  const bool middle = kCellSamples % 2 == 1;
  double refracted = middle ? w.refracted : 0.0;
  Vec3 towards = middle ? w.towards : Vec3{};
  int count = middle ? 1 : 0;
  for (size_t s = 0; s < samples.size(); ++s) {
    if (blocked[s]) continue;
    // Each sample stands for its part of the cell: its weights are their means over that part.
    const Weights at = weigh(samples[s], light, found, counters, cell_ / kCellSamples);
    refracted += at.refracted;
    towards += at.towards;
    ++count;
  }
  if (count == 0) return segments.size();  // x sees none of its cell: keep its own value
  w.refracted = refracted / count;
  w.towards = towards / double(count);
  return segments.size();
}

uint64_t RefractedPathSource::evaluate(std::span<const Vec3> points, size_t light,
                                       std::span<float> out) const {
  LightPathCounters local;
  uint64_t segments = 0;
  std::vector<LightPath> found;
  for (size_t k = 0; k < points.size(); ++k) {
    Weights w = weigh(points[k], light, found, local);
    if (may_be_focused(points[k], light, w))
      segments += 1 + average_over_cell(points[k], light, w, found, local);
    if (!arrival_directions_) {
      out[k] = float(w.straight + w.refracted);
      continue;
    }
    float* c = &out[k * kRefractedChannels];
    c[0] = float(w.straight);
    c[1] = float(w.refracted);
    // Clamped: rounding must not push a channel below 0 or above r.
    for (int a = 0; a < 3; ++a)
      c[2 + a] = float(std::clamp(0.5 * (w.refracted + w.towards[a]), 0.0, w.refracted));
  }
  std::lock_guard lock(mutex_);
  counters_.add(local);
  return local.traces + segments;
}

LightPathCounters RefractedPathSource::counters() const {
  std::lock_guard lock(mutex_);
  return counters_;
}

}  // namespace lmm
