#include "lightmesh/sole_surfaces.h"

#include <tbb/parallel_for.h>
#include <tbb/parallel_sort.h>

#include <algorithm>
#include <cmath>

namespace lmm {
namespace {

struct TrianglePlane {
  bool valid = false;
  Vec3 normal;  // unit, sign chosen so that the largest-magnitude component is positive
  double offset = 0.0;
  double area = 0.0;
  uint64_t bucket = 0;  // hash of the plane rounded to 2^-16 (normal, offset / scale)
};

uint64_t mix(uint64_t h, int64_t v) {
  uint64_t x = h ^ (uint64_t(v) + 0x9E3779B97F4A7C15ull + (h << 6) + (h >> 2));
  x ^= x >> 31;
  x *= 0xbf58476d1ce4e5b9ull;
  return x ^ (x >> 29);
}

TrianglePlane plane_of(const Vec3& a, const Vec3& b, const Vec3& c, double scale) {
  TrianglePlane p;
  const Vec3 n = cross(b - a, c - a);
  const double len = length(n);
  if (!(len > 0.0) || !std::isfinite(len)) return p;
  p.normal = n / len;
  int axis = 0;
  for (int i = 1; i < 3; ++i)
    if (std::abs(p.normal[i]) > std::abs(p.normal[axis])) axis = i;
  if (p.normal[axis] < 0.0) p.normal = -p.normal;
  p.offset = dot(p.normal, a);
  p.area = 0.5 * len;
  // A hash collision only puts two planes in one bucket, where the vertex test separates them.
  const double q = std::ldexp(1.0, 16);
  uint64_t h = 0;
  for (double v : {p.normal.x, p.normal.y, p.normal.z, p.offset / scale})
    h = mix(h, std::llround(v * q));
  p.bucket = h;
  p.valid = true;
  return p;
}

// The triangles of all meshes under one global index, in scene order.
class Triangles {
 public:
  explicit Triangles(const Scene& scene) : scene_(scene) {
    for (const TriangleMesh& mesh : scene.meshes) {
      first_.push_back(count_);
      count_ += mesh.triangle_count();
    }
  }
  size_t count() const { return count_; }
  void get(size_t global, Vec3 v[3]) const {
    const size_t m =
        size_t(std::upper_bound(first_.begin(), first_.end(), global) - first_.begin()) - 1;
    const TriangleMesh& mesh = scene_.meshes[m];
    const uint32_t* idx = &mesh.indices[3 * (global - first_[m])];
    for (int i = 0; i < 3; ++i) v[i] = mesh.vertex(idx[i]);
  }

 private:
  const Scene& scene_;
  std::vector<size_t> first_;
  size_t count_ = 0;
};

struct Group {
  SoleSurface surface;
  double area = 0.0;
  size_t first = 0;  // first triangle (or triangle count + sphere index): the tie-break
};

}  // namespace

double coordinate_scale(const Scene& scene) {
  const Bounds3 b = scene.bounds();
  if (b.empty()) return 1.0;
  return std::max(max_abs_component(b.lo), max_abs_component(b.hi)) + b.extent();
}

// Triangles are bucketed by their plane rounded to 2^-16, then join the first group of their
// bucket whose plane all three vertices lie within 2^-20 of the scene's coordinate scale (the
// float rounding of vertex positions is 2^-24 of it). Nearly equal planes that land in
// different buckets simply stay separate groups: that only costs skipped work, never
// correctness. The plane's tolerance records the largest vertex deviation, so that Psi treats
// the group as a slab of that half-width.
SurfaceNumbering number_surfaces(const Scene& scene) {
  const double scale = coordinate_scale(scene);
  const double max_deviation = scale * std::ldexp(1.0, -20);

  // Sort (bucket, index) pairs: 16 bytes per triangle, then one sequential pass over the
  // buckets that recomputes each plane from its vertices.
  const Triangles tris(scene);
  struct Entry {
    uint64_t bucket;
    uint32_t index;
  };
  std::vector<Entry> entries(tris.count());
  tbb::parallel_for(size_t(0), tris.count(), [&](size_t t) {
    Vec3 v[3];
    tris.get(t, v);
    const TrianglePlane p = plane_of(v[0], v[1], v[2], scale);
    entries[t] = {p.valid ? p.bucket : UINT64_MAX, uint32_t(t)};
  });
  tbb::parallel_sort(entries.begin(), entries.end(), [](const Entry& x, const Entry& y) {
    return x.bucket != y.bucket ? x.bucket < y.bucket : x.index < y.index;
  });

  std::vector<Group> groups;
  std::vector<uint32_t> group_of(tris.count(), UINT32_MAX);
  for (size_t begin = 0; begin < entries.size();) {
    size_t end = begin + 1;
    while (end < entries.size() && entries[end].bucket == entries[begin].bucket) ++end;
    const size_t bucket_first_group = groups.size();
    for (size_t k = begin; k < end; ++k) {
      const uint32_t t = entries[k].index;
      Vec3 v[3];
      tris.get(t, v);
      const TrianglePlane p = plane_of(v[0], v[1], v[2], scale);
      if (!p.valid) continue;  // the degenerate triangles' bucket
      for (size_t g = bucket_first_group; g < groups.size() && group_of[t] == UINT32_MAX; ++g) {
        SoleSurface& gp = groups[g].surface;
        double dev = 0.0;
        for (const Vec3& x : v) dev = std::max(dev, std::abs(dot(gp.normal, x) - gp.offset));
        if (dev <= max_deviation && dot(gp.normal, p.normal) > 0.0) {
          gp.tolerance = std::max(gp.tolerance, dev);
          groups[g].area += p.area;
          group_of[t] = uint32_t(g);
        }
      }
      if (group_of[t] == UINT32_MAX) {
        Group g;
        g.surface.kind = SoleSurface::Kind::Plane;
        g.surface.normal = p.normal;
        g.surface.offset = p.offset;
        for (const Vec3& x : v)
          g.surface.tolerance =
              std::max(g.surface.tolerance, std::abs(dot(p.normal, x) - p.offset));
        g.area = p.area;
        g.first = t;
        group_of[t] = uint32_t(groups.size());
        groups.push_back(g);
      }
    }
    begin = end;
  }
  const size_t plane_groups = groups.size();
  for (size_t i = 0; i < scene.spheres.size(); ++i) {
    Group g;
    g.surface.kind = SoleSurface::Kind::Sphere;
    g.surface.centre = scene.spheres[i].centre;
    g.surface.radius = scene.spheres[i].radius;
    g.area = 4.0 * kPi * g.surface.radius * g.surface.radius;
    g.first = tris.count() + i;
    groups.push_back(g);
  }

  std::vector<uint32_t> rank(groups.size());
  for (uint32_t i = 0; i < rank.size(); ++i) rank[i] = i;
  std::sort(rank.begin(), rank.end(), [&](uint32_t x, uint32_t y) {
    return groups[x].area != groups[y].area ? groups[x].area > groups[y].area
                                            : groups[x].first < groups[y].first;
  });
  SurfaceNumbering out;
  std::vector<uint16_t> id_of_group(groups.size(), kNoSoleSurface);
  for (size_t r = 0; r < rank.size() && r < kNoSoleSurface; ++r) {
    id_of_group[rank[r]] = uint16_t(r);
    out.surfaces.push_back(groups[rank[r]].surface);
  }
  out.triangle.resize(tris.count());
  for (size_t i = 0; i < tris.count(); ++i)
    out.triangle[i] = group_of[i] == UINT32_MAX ? kNoSoleSurface : id_of_group[group_of[i]];
  out.sphere.resize(scene.spheres.size());
  for (size_t i = 0; i < scene.spheres.size(); ++i) out.sphere[i] = id_of_group[plane_groups + i];
  return out;
}

}  // namespace lmm
