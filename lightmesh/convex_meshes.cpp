#include "lightmesh/convex_meshes.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <bit>
#include <cmath>
#include <numeric>
#include <span>

#include "lightmesh/large_arrays.h"

namespace lmm {
namespace {

uint32_t find_root(std::span<uint32_t> parent, uint32_t v) {
  while (parent[v] != v) v = parent[v] = parent[parent[v]];
  return v;
}

struct Part {
  Vec3 weighted;  // sum of area * triangle centroid
  double area = 0.0;
  uint32_t first = UINT32_MAX;
};

// A part's verdicts, set from any thread: the flag only ever clears and the violation only ever
// grows, so the result does not depend on the order of the updates.
struct PartChecks {
  std::atomic<bool> convex{true};
  std::atomic<uint64_t> violation_bits{0};  // a double >= 0: its bits order like its values

  void violate() { convex.store(false, std::memory_order_relaxed); }
  // The largest height of a far corner over a neighbour's plane.
  void raise(double height) { raise_bits(violation_bits, height); }
  double violation() const { return std::bit_cast<double>(violation_bits.load()); }

  std::atomic<uint64_t> radius_bits{0};  // the largest vertex distance from the centroid
  void reach(double distance) { raise_bits(radius_bits, distance); }
  double radius() const { return std::bit_cast<double>(radius_bits.load()); }

 private:
  static void raise_bits(std::atomic<uint64_t>& slot, double value) {
    if (!(value > 0.0)) return;
    const uint64_t bits = std::bit_cast<uint64_t>(value);
    uint64_t seen = slot.load(std::memory_order_relaxed);
    while (seen < bits && !slot.compare_exchange_weak(seen, bits, std::memory_order_relaxed)) {
    }
  }
};

// `outward` is -1 for a mirrored placement, whose stored winding faces inward in world space.
// Face normals are recomputed where needed rather than stored: on a large mesh, fresh memory
// costs more than the arithmetic.
template <class Vertex>
void find_in_mesh(const TriangleMesh& mesh, Vertex&& vertex, double outward, size_t first_global,
                  double tolerance, size_t local_part_limit, ConvexParts& out) {
  const size_t n = mesh.triangle_count();
  if (n < 4 || mesh.vertex_count() == 0) return;
  const uint32_t* index = mesh.indices.data();
  // The unit outward normal of triangle t, or 0 for a degenerate one.
  auto face_normal = [&](size_t t) {
    const Vec3 v0 = vertex(index[3 * t]), v1 = vertex(index[3 * t + 1]),
               v2 = vertex(index[3 * t + 2]);
    const Vec3 c = cross(v1 - v0, v2 - v0) * outward;
    const double twice_area = length(c);
    return twice_area > 0.0 ? c / twice_area : Vec3{};
  };
  LargeVector<uint32_t> parent(mesh.vertex_count());
  std::iota(parent.begin(), parent.end(), 0u);
  for (size_t t = 0; t < n; ++t) {
    const uint32_t* i = &index[3 * t];
    for (int k = 0; k < 2; ++k) {
      const uint32_t a = find_root(parent, i[k]), b = find_root(parent, i[k + 1]);
      if (a != b) parent[std::max(a, b)] = std::min(a, b);
    }
  }
  LargeVector<uint32_t> part_of(n);
  std::vector<Part> parts;
  {
    LargeVector<int32_t> part_of_root(mesh.vertex_count(), -1);
    for (size_t t = 0; t < n; ++t) {
      const uint32_t root = find_root(parent, index[3 * t]);
      if (part_of_root[root] < 0) {
        part_of_root[root] = int32_t(parts.size());
        parts.emplace_back();
        parts.back().first = uint32_t(t);
      }
      part_of[t] = uint32_t(part_of_root[root]);
    }
  }
  LargeVector<uint32_t>().swap(parent);
  std::vector<PartChecks> checks(parts.size());
  for (size_t t = 0; t < n; ++t) {
    const Vec3 v0 = vertex(index[3 * t]), v1 = vertex(index[3 * t + 1]),
               v2 = vertex(index[3 * t + 2]);
    const double twice_area = length(cross(v1 - v0, v2 - v0));
    if (!(twice_area > 0.0)) {
      checks[part_of[t]].violate();
      continue;
    }
    Part& p = parts[part_of[t]];
    p.weighted += (v0 + v1 + v2) * (twice_area / 6.0);
    p.area += 0.5 * twice_area;
  }
  auto next = [&](uint32_t c) { return index[c - c % 3 + (c + 1) % 3]; };
  auto previous = [&](uint32_t c) { return index[c - c % 3 + (c + 2) % 3]; };
  auto far_vertex = [&](uint32_t t, uint32_t a, uint32_t b) {  // the corner of t off edge ab
    const uint32_t* i = &index[3 * size_t(t)];
    for (int q = 0; q < 3; ++q)
      if (i[q] != a && i[q] != b) return i[q];
    return i[0];
  };
  // The edges leaving vertex a, whose corners are `at_a` (corners 3t + k with index a). Edge
  // a->b of a closed, consistently wound mesh is the outgoing edge of exactly one corner at a,
  // and b->a the incoming edge of exactly one other: both are found among a's few corners. The
  // verdicts only count and take maxima, so the order of the corners does not matter.
  auto check_vertex = [&](uint32_t a, std::span<const uint32_t> at_a, auto&& normal_of) {
    // Each corner's next and previous vertex, once: a vertex has a handful of corners, and each
    // is compared against all of them.
    constexpr size_t kFewCorners = 32;
    uint32_t nexts[kFewCorners], previouses[kFewCorners];
    const bool few = at_a.size() <= kFewCorners;
    if (few)
      for (size_t f = 0; f < at_a.size(); ++f) {
        nexts[f] = next(at_a[f]);
        previouses[f] = previous(at_a[f]);
      }
    for (size_t e = 0; e < at_a.size(); ++e) {
      const uint32_t corner = at_a[e];
      const uint32_t b = few ? nexts[e] : next(corner), t1 = corner / 3;
      PartChecks& p = checks[part_of[t1]];
      uint32_t same = 0, reverse = 0, t2 = 0;
      for (size_t f = 0; f < at_a.size(); ++f) {
        same += (few ? nexts[f] : next(at_a[f])) == b;
        if ((few ? previouses[f] : previous(at_a[f])) == b) {
          ++reverse;
          t2 = at_a[f] / 3;
        }
      }
      if (same != 1 || reverse != 1) {
        p.violate();  // open, non-manifold or inconsistently wound
        continue;
      }
      if (b < a) continue;  // each shared edge once
      const Vec3 on_edge = vertex(a);
      const double h1 = dot(normal_of(t1), vertex(far_vertex(t2, a, b)) - on_edge);
      const double h2 = dot(normal_of(t2), vertex(far_vertex(t1, a, b)) - on_edge);
      p.raise(std::max(h1, h2));
      if (h1 > tolerance || h2 > tolerance) p.violate();
    }
  };
  // Each part's triangle count, then (prefix sums) where its triangles start.
  std::vector<uint32_t> part_start(parts.size() + 1, 0);
  for (size_t t = 0; t < n; ++t) ++part_start[part_of[t] + 1];
  const size_t largest = *std::max_element(part_start.begin(), part_start.end());
  if (largest <= local_part_limit) {
    // Small parts (the balls of a field), each in parallel with its own vertex rows: the
    // corners of a part's vertices are all its own, and its rows stay in cache.
    LargeVector<uint32_t> part_triangles(n);
    for (size_t k = 0; k < parts.size(); ++k) part_start[k + 1] += part_start[k];
    {
      std::vector<uint32_t> fill(part_start.begin(), part_start.end() - 1);
      for (size_t t = 0; t < n; ++t) part_triangles[fill[part_of[t]]++] = uint32_t(t);
    }
    tbb::parallel_for(
        tbb::blocked_range<size_t>(0, parts.size(), 16), [&](const tbb::blocked_range<size_t>& r) {
          std::vector<uint32_t> vertices, start, corners, fill;
          std::vector<Vec3> normals;
          for (size_t k = r.begin(); k != r.end(); ++k) {
            const std::span<const uint32_t> triangles(part_triangles.data() + part_start[k],
                                                      part_start[k + 1] - part_start[k]);
            // The part's vertices as a dense range (a generated or merged mesh
            // numbers each part's vertices together), or sorted when scattered.
            uint32_t lo = UINT32_MAX, hi = 0;
            for (const uint32_t t : triangles)
              for (int q = 0; q < 3; ++q) {
                lo = std::min(lo, index[3 * t + q]);
                hi = std::max(hi, index[3 * t + q]);
              }
            const bool dense = size_t(hi - lo) < 8 * 3 * triangles.size();
            vertices.clear();
            if (!dense) {
              for (const uint32_t t : triangles)
                for (int q = 0; q < 3; ++q) vertices.push_back(index[3 * t + q]);
              std::sort(vertices.begin(), vertices.end());
              vertices.erase(std::unique(vertices.begin(), vertices.end()), vertices.end());
            }
            const size_t rows = dense ? size_t(hi - lo) + 1 : vertices.size();
            const auto local = [&](uint32_t v) {
              return dense ? size_t(v - lo)
                           : size_t(std::lower_bound(vertices.begin(), vertices.end(), v) -
                                    vertices.begin());
            };
            start.assign(rows + 1, 0);
            for (const uint32_t t : triangles)
              for (int q = 0; q < 3; ++q) ++start[local(index[3 * t + q]) + 1];
            for (size_t v = 0; v < rows; ++v) start[v + 1] += start[v];
            corners.resize(3 * triangles.size());
            fill.assign(start.begin(), start.end() - 1);
            for (const uint32_t t : triangles)
              for (int q = 0; q < 3; ++q)
                corners[fill[local(index[3 * t + q])]++] = 3 * t + uint32_t(q);
            // A part whose triangles are consecutive keeps their normals.
            const uint32_t t0 = triangles.front();
            const bool consecutive = triangles.back() - t0 + 1 == uint32_t(triangles.size());
            normals.clear();
            if (consecutive)
              for (const uint32_t t : triangles) normals.push_back(face_normal(t));
            const auto normal_of = [&](uint32_t t) {
              return consecutive ? normals[t - t0] : face_normal(t);
            };
            for (size_t v = 0; v < rows; ++v)
              if (start[v + 1] > start[v])
                check_vertex(
                    dense ? lo + uint32_t(v) : vertices[v],
                    std::span<const uint32_t>(corners.data() + start[v], start[v + 1] - start[v]),
                    normal_of);
          }
        });
  } else {
    // Each vertex's corners as compressed rows over the whole mesh, checked in parallel.
    LargeVector<uint32_t> start(mesh.vertex_count() + 1, 0);
    for (size_t c = 0; c < 3 * n; ++c) ++start[index[c] + 1];
    for (size_t v = 0; v < mesh.vertex_count(); ++v) start[v + 1] += start[v];
    LargeVector<uint32_t> corners(3 * n);
    {
      std::vector<uint32_t> fill(start.begin(), start.end() - 1);
      for (size_t c = 0; c < 3 * n; ++c) corners[fill[index[c]]++] = uint32_t(c);
    }
    tbb::parallel_for(
        tbb::blocked_range<uint32_t>(0, uint32_t(mesh.vertex_count()), 2048),
        [&](const tbb::blocked_range<uint32_t>& r) {
          for (uint32_t a = r.begin(); a != r.end(); ++a)
            check_vertex(
                a, std::span<const uint32_t>(corners.data() + start[a], start[a + 1] - start[a]),
                face_normal);
        });
  }
  // The centroid must lie clearly behind every face: this rejects inward winding and surfaces
  // that are convex edge by edge but wrap around more than once.
  std::vector<Vec3> centroid(parts.size());
  for (size_t k = 0; k < parts.size(); ++k)
    if (parts[k].area > 0.0) centroid[k] = parts[k].weighted / parts[k].area;
  tbb::parallel_for(tbb::blocked_range<size_t>(0, n, 4096),
                    [&](const tbb::blocked_range<size_t>& r) {
                      for (size_t t = r.begin(); t != r.end(); ++t) {
                        PartChecks& p = checks[part_of[t]];
                        if (!p.convex.load(std::memory_order_relaxed)) continue;
                        const Vec3& c = centroid[part_of[t]];
                        const Vec3 v0 = vertex(index[3 * t]);
                        if (!(dot(face_normal(t), c - v0) < -tolerance)) p.violate();
                        for (int k = 0; k < 3; ++k) p.reach(length(vertex(index[3 * t + k]) - c));
                      }
                    });
  std::vector<uint32_t> kept(parts.size(), kNoGroup);
  for (size_t k = 0; k < parts.size(); ++k) {
    if (!checks[k].convex.load()) continue;
    kept[k] = uint32_t(out.parts.size());
    out.parts.push_back({uint32_t(first_global + parts[k].first), centroid[k],
                         checks[k].violation() + tolerance, parts[k].area, checks[k].radius()});
  }
  for (size_t t = 0; t < n; ++t) out.part_of[first_global + t] = kept[part_of[t]];
}

}  // namespace

ConvexParts find_convex_parts(const Scene& scene, double tolerance, size_t local_part_limit) {
  ConvexParts out;
  // Global triangle indices as SceneTriangles numbers them: meshes, then instances.
  out.part_of.assign(SceneTriangles(scene).size(), kNoGroup);
  size_t first = 0;
  for (const TriangleMesh& mesh : scene.meshes) {
    find_in_mesh(
        mesh, [&](uint32_t i) { return mesh.vertex(i); }, 1.0, first, tolerance, local_part_limit,
        out);
    first += mesh.triangle_count();
  }
  for (const MeshInstance& instance : scene.instances) {
    const TriangleMesh& mesh = scene.prototypes[instance.prototype];
    const Transform& to_world = instance.object_to_world;
    find_in_mesh(
        mesh, [&](uint32_t i) { return to_world.point(mesh.vertex(i)); },
        to_world.flips_orientation() ? -1.0 : 1.0, first, tolerance, local_part_limit, out);
    first += mesh.triangle_count();
  }
  return out;
}

}  // namespace lmm
