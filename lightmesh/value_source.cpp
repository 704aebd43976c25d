#include "lightmesh/value_source.h"

#include <algorithm>
#include <vector>

#include "lightmesh/shaft_proofs.h"

namespace lmm {

StraightTransmittanceSource::StraightTransmittanceSource(const Scene& scene,
                                                         const RayTracer& tracer,
                                                         const ShaftProofs* proofs)
    : scene_(scene), tracer_(tracer), proofs_(proofs) {}

StraightTransmittanceSource::StraightTransmittanceSource(const Scene& scene,
                                                         const RayTracer& tracer,
                                                         double cluster_extent,
                                                         const LazySurfaceGroups& groups)
    : scene_(scene),
      tracer_(tracer),
      proofs_(nullptr),
      cluster_extent_(cluster_extent),
      groups_(&groups) {}

StraightTransmittanceSource::~StraightTransmittanceSource() = default;

const ShaftProofs* StraightTransmittanceSource::proofs_for_use() const {
  if (cluster_extent_ > 0.0)
    std::call_once(build_once_, [&] {
      owned_proofs_ = std::make_unique<ShaftProofs>(scene_, groups_->get(), cluster_extent_);
      proofs_ = owned_proofs_.get();
    });
  return proofs_;
}

uint64_t StraightTransmittanceSource::evaluate(std::span<const Vec3> points, size_t light,
                                               std::span<float> out) const {
  const Vec3 l = scene_.lights.at(light).position;
  // From the light to the lattice point: a segment's end point does not count as a crossing, so
  // a lattice point lying exactly on a surface (a floor at y = 0 and the lattice origin at 0)
  // gets the value of the light's side instead of a coin toss of self-intersection. The start is
  // moved off the light as RRTA's segments end short of it, so that a light lying on a surface is
  // not blocked by that surface here either.
  const auto segment_to = [&](const Vec3& x) { return Segment{shadow_segment_end(x, l), x}; };
  const ShaftProofs* proofs = proofs_for_use();
  // This thread's buffers: a call per light and batch of points.
  thread_local std::vector<Segment> segments;
  thread_local std::vector<ShaftProofs::Verdict> verdicts;
  thread_local std::vector<float> values;
  segments.clear();
  if (!proofs) {
    for (const Vec3& x : points) segments.push_back(segment_to(x));
    tracer_.transmittance(segments, out);
    return points.size();
  }
  verdicts.resize(points.size());
  proofs->decide(points, light, verdicts, out);
  size_t lit = 0, transmitted = 0;
  for (size_t k = 0; k < points.size(); ++k) {
    switch (verdicts[k]) {
      case ShaftProofs::Verdict::Trace:
        segments.push_back(segment_to(points[k]));
        break;
      case ShaftProofs::Verdict::Lit:
        out[k] = 1.0f;
        ++lit;
        break;
      case ShaftProofs::Verdict::Blocked:
        out[k] = 0.0f;
        break;
      case ShaftProofs::Verdict::Transmitted:
        ++transmitted;
        break;  // decide() wrote out[k]
    }
  }
  const size_t traced = segments.size();
  ProvenCounts& counts = proven_.local();
  counts.lit += lit;
  counts.transmitted += transmitted;
  counts.blocked += points.size() - traced - lit - transmitted;
  if (traced == 0) return 0;
  values.resize(traced);
  tracer_.transmittance(segments, values);
  for (size_t k = 0, j = 0; k < points.size(); ++k)
    if (verdicts[k] == ShaftProofs::Verdict::Trace) out[k] = values[j++];
  return traced;
}

}  // namespace lmm
