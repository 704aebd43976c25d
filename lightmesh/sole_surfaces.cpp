#include "lightmesh/sole_surfaces.h"

#include <tbb/parallel_for.h>
#include <tbb/parallel_sort.h>

#include <algorithm>
#include <cmath>

#include "core/error.h"
#include "core/hash.h"
#include "lightmesh/convex_meshes.h"

namespace lmm {
namespace {

struct TrianglePlane {
  bool valid = false;
  Vec3 normal;  // unit, sign chosen so that the largest-magnitude component is positive
  double offset = 0.0;
  double area = 0.0;
  uint64_t bucket = 0;  // hash of the plane rounded to 2^-16 (normal, offset / scale)
};

// Not core/hash.h's hash_combine, on purpose: triangles are sorted by this bucket, which fixes
// the order of the plane group ids, and a pair's lower group id becomes its first member, from
// which its slab is computed (pair_surface). Another mixer would renumber the Pair surfaces,
// flip some slabs and, beyond 65535 surfaces, change which pairs get an id at all.
uint64_t plane_bucket_mix(uint64_t h, int64_t v) {
  uint64_t x = h ^ (uint64_t(v) + kGoldenGamma + (h << 6) + (h >> 2));
  x ^= x >> 31;
  x *= 0xbf58476d1ce4e5b9ull;
  return x ^ (x >> 29);
}

TrianglePlane plane_of(const Vec3 v[3], double scale) {
  TrianglePlane p;
  const Vec3 n = cross(v[1] - v[0], v[2] - v[0]);
  const double len = length(n);
  if (!(len > 0.0) || !std::isfinite(len)) return p;
  p.normal = n / len;
  int axis = 0;
  for (int i = 1; i < 3; ++i)
    if (std::abs(p.normal[i]) > std::abs(p.normal[axis])) axis = i;
  if (p.normal[axis] < 0.0) p.normal = -p.normal;
  p.offset = dot(p.normal, v[0]);
  p.area = 0.5 * len;
  // A hash collision only puts two planes in one bucket, where the vertex test separates them.
  const double q = std::ldexp(1.0, 16);
  uint64_t h = 0;
  for (double c : {p.normal.x, p.normal.y, p.normal.z, p.offset / scale})
    h = plane_bucket_mix(h, std::llround(c * q));
  p.bucket = h;
  p.valid = true;
  return p;
}

double max_deviation(const Vec3 v[3], const Vec3& normal, double offset) {
  double dev = 0.0;
  for (int i = 0; i < 3; ++i) dev = std::max(dev, std::abs(dot(normal, v[i]) - offset));
  return dev;
}

}  // namespace

double coordinate_scale(const Scene& scene) {
  const Bounds3 b = scene.bounds();
  if (b.empty()) return 1.0;
  return std::max(max_abs_component(b.lo), max_abs_component(b.hi)) + b.extent();
}

// Triangles outside closed convex parts are bucketed by their plane rounded to 2^-16, then join
// the first group of their bucket whose plane (its first triangle's) all three vertices lie within
// 2^-20 of the scene's coordinate scale (the float rounding of vertex positions is 2^-24 of it).
// Nearly equal planes that land in different buckets simply stay separate groups: that only
// costs skipped work, never correctness. The group's tolerance records the largest vertex deviation, so that Psi
// treats the group as a slab of that half-width.
SurfaceGroups group_surfaces(const Scene& scene) {
  const double scale = coordinate_scale(scene);
  const double deviation_limit = scale * std::ldexp(1.0, -20);
  const SceneTriangles tris(scene);
  // Closed convex parts first: their triangles take the part's group, so grouping them by plane
  // too would be wasted (a tessellated ball has one plane per triangle).
  ConvexParts convex = find_convex_parts(scene, deviation_limit);
  std::vector<uint32_t> planar;  // the other triangles
  for (uint32_t t = 0; t < tris.size(); ++t)
    if (convex.part_of[t] == kNoGroup) planar.push_back(t);

  // (bucket, index) pairs, 16 bytes per triangle, sorted: each bucket's triangles in order.
  struct Entry {
    uint64_t bucket;
    uint32_t index;
  };
  std::vector<Entry> entries(planar.size());
  tbb::parallel_for(size_t(0), planar.size(), [&](size_t k) {
    Vec3 v[3];
    tris.corners(planar[k], v);
    const TrianglePlane p = plane_of(v, scale);
    entries[k] = {p.valid ? p.bucket : UINT64_MAX, planar[k]};
  });
  std::vector<uint32_t>().swap(planar);
  tbb::parallel_sort(entries.begin(), entries.end(), [](const Entry& x, const Entry& y) {
    return x.bucket != y.bucket ? x.bucket < y.bucket : x.index < y.index;
  });

  // Chunks of whole buckets, grouped in parallel; group ids follow the chunk order.
  constexpr size_t kChunk = 1 << 14;
  std::vector<size_t> starts;
  for (size_t pos = 0; pos < entries.size();) {
    starts.push_back(pos);
    pos = std::min(entries.size(), pos + kChunk);
    while (pos < entries.size() && entries[pos].bucket == entries[pos - 1].bucket) ++pos;
  }
  starts.push_back(entries.size());
  const size_t chunks = starts.size() - 1;
  std::vector<std::vector<SurfaceGroups::Plane>> chunk_planes(chunks);
  std::vector<uint32_t> local(entries.size(), kNoGroup);  // group within the chunk, per entry
  tbb::parallel_for(size_t(0), chunks, [&](size_t c) {
    std::vector<SurfaceGroups::Plane>& planes = chunk_planes[c];
    planes.reserve(starts[c + 1] - starts[c]);  // at most a group per entry: no regrowth
    struct Reference {
      Vec3 normal;
      double offset;
    };
    std::vector<Reference> bucket_groups;  // planes of the current bucket's groups
    size_t bucket_first = 0;               // index in `planes` of the bucket's first group
    for (size_t k = starts[c]; k < starts[c + 1]; ++k) {
      if (k == starts[c] || entries[k].bucket != entries[k - 1].bucket) {
        bucket_groups.clear();
        bucket_first = planes.size();
        // Alone in a bucket of valid planes: a group of its own, whose tolerance and area
        // number_sole_surfaces() computes if it needs them (no vertex fetch in bucket order).
        if (entries[k].bucket != UINT64_MAX &&
            (k + 1 == starts[c + 1] || entries[k + 1].bucket != entries[k].bucket)) {
          local[k] = uint32_t(planes.size());
          planes.push_back({entries[k].index, 0.0, SurfaceGroups::kSingle});
          continue;
        }
      }
      Vec3 v[3];
      tris.corners(entries[k].index, v);
      const TrianglePlane p = plane_of(v, scale);
      if (!p.valid) continue;  // the degenerate triangles' bucket
      for (size_t g = 0; g < bucket_groups.size() && local[k] == kNoGroup; ++g) {
        const double dev = max_deviation(v, bucket_groups[g].normal, bucket_groups[g].offset);
        if (dev <= deviation_limit && dot(bucket_groups[g].normal, p.normal) > 0.0) {
          SurfaceGroups::Plane& plane = planes[bucket_first + g];
          plane.tolerance = std::max(plane.tolerance, dev);
          plane.area += p.area;
          local[k] = uint32_t(bucket_first + g);
        }
      }
      if (local[k] == kNoGroup) {
        local[k] = uint32_t(planes.size());
        planes.push_back({entries[k].index, max_deviation(v, p.normal, p.offset), p.area});
        bucket_groups.push_back({p.normal, p.offset});
      }
    }
  });

  SurfaceGroups out;
  std::vector<size_t> offset(chunks + 1, 0);
  for (size_t c = 0; c < chunks; ++c) offset[c + 1] = offset[c] + chunk_planes[c].size();
  // Two ids are reserved: kNoGroup and needed_points_detail::kNoSecondGroup.
  if (offset[chunks] + scene.spheres.size() + convex.parts.size() >= kNoGroup - 1)
    throw UsageError("scene has too many distinct triangle planes (>= 2^32)");
  out.planes.reserve(offset[chunks]);
  for (auto& p : chunk_planes) out.planes.insert(out.planes.end(), p.begin(), p.end());
  out.triangle.assign(tris.size(), kNoGroup);
  tbb::parallel_for(size_t(0), chunks, [&](size_t c) {
    for (size_t k = starts[c]; k < starts[c + 1]; ++k)
      if (local[k] != kNoGroup) out.triangle[entries[k].index] = uint32_t(offset[c] + local[k]);
  });
  out.sphere_count = scene.spheres.size();
  out.convex = std::move(convex.parts);
  tbb::parallel_for(size_t(0), tris.size(), [&](size_t t) {
    if (convex.part_of[t] != kNoGroup) out.triangle[t] = out.convex_group(convex.part_of[t]);
  });
  return out;
}

std::optional<SoleSurface> pair_surface(const SoleSurface& a, uint16_t a_id, const SoleSurface& b,
                                        uint16_t b_id) {
  using Kind = SoleSurface::Kind;
  auto ball = [](const SoleSurface& s) {
    return s.kind == Kind::Sphere || s.kind == Kind::ConvexMesh;
  };
  // A convex mesh's vertices lie within its radius of the centre, its faces within the hull.
  auto ball_radius = [](const SoleSurface& s) {
    return s.kind == Kind::Sphere ? s.radius : s.radius + s.tolerance;
  };
  SoleSurface p;
  p.kind = Kind::Pair;
  p.members[0] = a_id;
  p.members[1] = b_id;
  if (ball(a) && ball(b)) {
    const Vec3 d = b.centre - a.centre;
    const double len = length(d);
    if (!(len > 0.0) || !std::isfinite(len)) return std::nullopt;
    p.normal = d / len;
    p.first_max = dot(p.normal, a.centre) + ball_radius(a);
    p.second_min = dot(p.normal, b.centre) - ball_radius(b);
  } else if (ball(a) && b.kind == Kind::Plane) {
    // From the ball's side of the plane across it.
    const double side = dot(b.normal, a.centre) - b.offset >= 0.0 ? 1.0 : -1.0;
    p.normal = b.normal * -side;
    p.first_max = dot(p.normal, a.centre) + ball_radius(a);
    p.second_min = -side * b.offset - b.tolerance;
  } else if (a.kind == Kind::Plane && ball(b)) {
    const double side = dot(a.normal, b.centre) - a.offset >= 0.0 ? 1.0 : -1.0;
    p.normal = a.normal * side;
    p.first_max = side * a.offset + a.tolerance;
    p.second_min = dot(p.normal, b.centre) - ball_radius(b);
  } else {
    return std::nullopt;
  }
  // Widened for the rounding of these sums: a narrower rule, never a wrong one.
  const double slack = 1e-9 * (1.0 + std::abs(p.first_max) + std::abs(p.second_min));
  p.first_max += slack;
  p.second_min -= slack;
  if (!std::isfinite(p.first_max) || !std::isfinite(p.second_min)) return std::nullopt;
  return p;
}

SoleSurfaceTable number_sole_surfaces(const Scene& scene, const SurfaceGroups& groups,
                                      std::span<const uint32_t> used,
                                      std::span<const std::pair<uint32_t, uint32_t>> pairs) {
  const double scale = coordinate_scale(scene);
  const size_t triangles = groups.triangle.size();
  const SceneTriangles tris(scene);
  // Area and tolerance of each used plane group, computing those of single-triangle groups
  // exactly as group_surfaces() would have.
  const size_t first_convex = groups.planes.size() + groups.sphere_count;
  std::vector<SurfaceGroups::Plane> plane(used.size());
  for (size_t i = 0; i < used.size(); ++i) {
    if (used[i] >= groups.planes.size()) continue;
    plane[i] = groups.planes[used[i]];
    if (plane[i].area == SurfaceGroups::kSingle) {
      Vec3 v[3];
      tris.corners(plane[i].first, v);
      const TrianglePlane p = plane_of(v, scale);
      plane[i].tolerance = max_deviation(v, p.normal, p.offset);
      plane[i].area = p.area;
    }
  }
  auto area = [&](uint32_t i) {  // of used[i]
    const uint32_t g = used[i];
    if (g < groups.planes.size()) return plane[i].area;
    if (g >= first_convex) return groups.convex[g - first_convex].area;
    const double r = scene.spheres[g - groups.planes.size()].radius;
    return 4.0 * kPi * r * r;
  };
  auto first = [&](uint32_t g) {
    if (g >= first_convex) return size_t(groups.convex[g - first_convex].first);
    return g < groups.planes.size() ? size_t(groups.planes[g].first)
                                    : triangles + (g - groups.planes.size());
  };
  std::vector<uint32_t> order(used.size());
  for (uint32_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](uint32_t x, uint32_t y) {
    const double ax = area(x), ay = area(y);
    return ax != ay ? ax > ay : first(used[x]) < first(used[y]);
  });

  SoleSurfaceTable out;
  out.id.assign(used.size(), kNoSoleSurface);
  for (size_t rank = 0; rank < order.size() && rank < kNoSoleSurface; ++rank) {
    const uint32_t g = used[order[rank]];
    SoleSurface s;
    if (g < groups.planes.size()) {
      Vec3 v[3];
      tris.corners(groups.planes[g].first, v);
      const TrianglePlane p = plane_of(v, scale);  // the group's reference plane
      s.kind = SoleSurface::Kind::Plane;
      s.normal = p.normal;
      s.offset = p.offset;
      s.tolerance = plane[order[rank]].tolerance;
    } else if (g >= first_convex) {
      const SurfaceGroups::Convex& c = groups.convex[g - first_convex];
      s.kind = SoleSurface::Kind::ConvexMesh;
      s.centre = c.centroid;
      s.tolerance = c.tolerance;
      s.radius = c.radius;
    } else {
      const Sphere& sphere = scene.spheres[g - groups.planes.size()];
      s.kind = SoleSurface::Kind::Sphere;
      s.centre = sphere.centre;
      s.radius = sphere.radius;
    }
    out.id[order[rank]] = uint16_t(rank);
    out.surfaces.push_back(s);
  }
  out.pair_id.assign(pairs.size(), kNoSoleSurface);
  auto id_of = [&](uint32_t g) {
    return out.id[size_t(std::lower_bound(used.begin(), used.end(), g) - used.begin())];
  };
  for (size_t i = 0; i < pairs.size() && out.surfaces.size() < kNoSoleSurface; ++i) {
    const uint16_t a = id_of(pairs[i].first), b = id_of(pairs[i].second);
    if (a == kNoSoleSurface || b == kNoSoleSurface) continue;
    const std::optional<SoleSurface> p = pair_surface(out.surfaces[a], a, out.surfaces[b], b);
    if (!p) continue;
    out.pair_id[i] = uint16_t(out.surfaces.size());
    out.surfaces.push_back(*p);
  }
  return out;
}

}  // namespace lmm
