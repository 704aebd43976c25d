#include "accel/ray_tracer.h"

#include "core/error.h"

namespace lmm {

// One query per segment: what a backend without a batch path offers (the brute-force oracle).
void RayTracer::intersect_coherent(std::span<const Ray> rays, std::span<SurfaceHit> hits) const {
  if (rays.size() != hits.size()) throw Error("RayTracer::intersect_coherent: span sizes differ");
  for (size_t i = 0; i < rays.size(); ++i) hits[i] = intersect(rays[i]);
}

void RayTracer::occluded(std::span<const Segment> segments, std::span<uint8_t> out) const {
  if (segments.size() != out.size()) throw Error("RayTracer::occluded: span sizes differ");
  for (size_t i = 0; i < segments.size(); ++i) out[i] = occluded(segments[i]) ? 1 : 0;
}

void RayTracer::transmittance(std::span<const Segment> segments, std::span<float> out) const {
  if (segments.size() != out.size()) throw Error("RayTracer::transmittance: span sizes differ");
  for (size_t i = 0; i < segments.size(); ++i) out[i] = float(transmittance(segments[i]));
}

}  // namespace lmm
