#include "lightmesh/value_source.h"

#include <algorithm>
#include <vector>

namespace lmm {

uint64_t StraightTransmittanceSource::evaluate(std::span<const Vec3> points, size_t light,
                                               std::span<float> out) const {
  const Vec3 l = scene_.lights.at(light).position;
  std::vector<Segment> segments(points.size());
  // From the light to the lattice point: a segment's end point does not count as a crossing, so
  // a lattice point lying exactly on a surface (a floor at y = 0 and the lattice origin at 0)
  // gets the value of the light's side instead of a coin toss of self-intersection. The start is
  // moved off the light as RRTA's segments end short of it, so that a light lying on a surface is
  // not blocked by that surface here either.
  for (size_t k = 0; k < points.size(); ++k)
    segments[k] = {shadow_segment_end(points[k], l), points[k]};
  tracer_.transmittance(segments, out);
  return points.size();
}

}  // namespace lmm
