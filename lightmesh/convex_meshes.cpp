#include "lightmesh/convex_meshes.h"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace lmm {
namespace {

uint32_t find_root(std::vector<uint32_t>& parent, uint32_t v) {
  while (parent[v] != v) v = parent[v] = parent[parent[v]];
  return v;
}

struct Part {
  bool convex = true;
  double violation = 0.0;  // largest height of a neighbour's far vertex over a face's plane
  Vec3 weighted;           // sum of area * triangle centroid
  double area = 0.0;
  uint32_t first = UINT32_MAX;
};

// `outward` is -1 for a mirrored placement, whose stored winding faces inward in world space.
template <class Vertex>
void mark_mesh(const TriangleMesh& mesh, Vertex&& vertex, double outward, size_t first_global,
               double tolerance, SurfaceGroups& groups) {
  const size_t n = mesh.triangle_count();
  if (n < 4 || mesh.vertex_count == 0) return;
  std::vector<uint32_t> parent(mesh.vertex_count);
  std::iota(parent.begin(), parent.end(), 0u);
  for (size_t t = 0; t < n; ++t) {
    const uint32_t* i = &mesh.indices[3 * t];
    for (int k = 0; k < 2; ++k) {
      const uint32_t a = find_root(parent, i[k]), b = find_root(parent, i[k + 1]);
      if (a != b) parent[std::max(a, b)] = std::min(a, b);
    }
  }
  std::vector<int32_t> part_of_root(mesh.vertex_count, -1);
  std::vector<Part> parts;
  std::vector<uint32_t> part_of(n);
  std::vector<Vec3> normal(n);
  for (size_t t = 0; t < n; ++t) {
    const uint32_t root = find_root(parent, mesh.indices[3 * t]);
    if (part_of_root[root] < 0) {
      part_of_root[root] = int32_t(parts.size());
      parts.emplace_back();
    }
    part_of[t] = uint32_t(part_of_root[root]);
    Part& p = parts[part_of[t]];
    p.first = std::min(p.first, uint32_t(t));
    const uint32_t* i = &mesh.indices[3 * t];
    const Vec3 v0 = vertex(i[0]), v1 = vertex(i[1]), v2 = vertex(i[2]);
    const Vec3 c = cross(v1 - v0, v2 - v0) * outward;
    const double twice_area = length(c);
    if (!(twice_area > 0.0)) {
      p.convex = false;
      continue;
    }
    normal[t] = c / twice_area;
    p.weighted += (v0 + v1 + v2) * (twice_area / 6.0);
    p.area += 0.5 * twice_area;
  }
  // Each vertex's outgoing edges (compressed rows): in a closed, consistently wound mesh edge
  // a->b of one triangle meets exactly one b->a of another, found among b's few edges.
  std::vector<uint32_t> start(mesh.vertex_count + 1, 0);
  for (size_t e = 0; e < 3 * n; ++e) ++start[mesh.indices[e] + 1];
  for (size_t v = 0; v < mesh.vertex_count; ++v) start[v + 1] += start[v];
  struct Out {
    uint32_t to, triangle;
  };
  std::vector<Out> out(3 * n);
  {
    std::vector<uint32_t> fill(start.begin(), start.end() - 1);
    for (size_t t = 0; t < n; ++t)
      for (int k = 0; k < 3; ++k) {
        const uint32_t a = mesh.indices[3 * t + k], b = mesh.indices[3 * t + (k + 1) % 3];
        out[fill[a]++] = {b, uint32_t(t)};
      }
  }
  auto far_vertex = [&](uint32_t t, uint32_t a, uint32_t b) {  // the corner of t off edge ab
    const uint32_t* i = &mesh.indices[3 * size_t(t)];
    for (int q = 0; q < 3; ++q)
      if (i[q] != a && i[q] != b) return i[q];
    return i[0];
  };
  for (uint32_t a = 0; a < mesh.vertex_count; ++a)
    for (uint32_t e = start[a]; e < start[a + 1]; ++e) {
      const uint32_t b = out[e].to, t1 = out[e].triangle;
      Part& p = parts[part_of[t1]];
      if (!p.convex) continue;
      uint32_t same = 0, reverse = 0, t2 = 0;
      for (uint32_t f = start[a]; f < start[a + 1]; ++f) same += out[f].to == b;
      for (uint32_t f = start[b]; f < start[b + 1]; ++f)
        if (out[f].to == a) {
          ++reverse;
          t2 = out[f].triangle;
        }
      if (same != 1 || reverse != 1) {
        p.convex = false;  // open, non-manifold or inconsistently wound
        continue;
      }
      if (b < a) continue;  // each shared edge once
      const Vec3 on_edge = vertex(a);
      const double h1 = dot(normal[t1], vertex(far_vertex(t2, a, b)) - on_edge);
      const double h2 = dot(normal[t2], vertex(far_vertex(t1, a, b)) - on_edge);
      p.violation = std::max({p.violation, h1, h2});
      if (h1 > tolerance || h2 > tolerance) p.convex = false;
    }
  // The centroid must lie clearly behind every face: this rejects inward winding and surfaces
  // that are convex edge by edge but wrap around more than once.
  std::vector<Vec3> centroid(parts.size());
  for (size_t k = 0; k < parts.size(); ++k)
    if (parts[k].area > 0.0) centroid[k] = parts[k].weighted / parts[k].area;
  for (size_t t = 0; t < n; ++t) {
    Part& p = parts[part_of[t]];
    if (!p.convex) continue;
    const Vec3 v0 = vertex(mesh.indices[3 * t]);
    if (!(dot(normal[t], centroid[part_of[t]] - v0) < -tolerance)) p.convex = false;
  }
  std::vector<uint32_t> group(parts.size(), kNoGroup);
  for (size_t k = 0; k < parts.size(); ++k) {
    if (!parts[k].convex) continue;
    group[k] = groups.convex_group(groups.convex.size());
    groups.convex.push_back({uint32_t(first_global + parts[k].first), centroid[k],
                             std::max(0.0, parts[k].violation) + tolerance, parts[k].area});
  }
  for (size_t t = 0; t < n; ++t)
    if (group[part_of[t]] != kNoGroup) groups.triangle[first_global + t] = group[part_of[t]];
}

}  // namespace

void mark_convex_meshes(const Scene& scene, double tolerance, SurfaceGroups& groups) {
  // Global triangle indices as SceneTriangles numbers them: meshes, then instances.
  size_t first = 0;
  for (const TriangleMesh& mesh : scene.meshes) {
    mark_mesh(mesh, [&](uint32_t i) { return mesh.vertex(i); }, 1.0, first, tolerance, groups);
    first += mesh.triangle_count();
  }
  for (const MeshInstance& instance : scene.instances) {
    const TriangleMesh& mesh = scene.prototypes[instance.prototype];
    const Transform& to_world = instance.object_to_world;
    mark_mesh(mesh, [&](uint32_t i) { return to_world.point(mesh.vertex(i)); },
              to_world.flips_orientation() ? -1.0 : 1.0, first, tolerance, groups);
    first += mesh.triangle_count();
  }
}

}  // namespace lmm
