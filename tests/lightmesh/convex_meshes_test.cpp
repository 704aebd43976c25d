// The closed convex parts of a scene's meshes: which parts qualify, and the part-by-part check
// (small parts, in parallel) agreeing with the whole-mesh check vertex by vertex, for parts
// numbered densely or scattered, with consecutive or interleaved triangles.

#include "lightmesh/convex_meshes.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>
#include <random>

#include "core/shapes.h"
#include "tests/lightmesh/test_scenes.h"

namespace lmm {
namespace {

// One mesh holding several parts: two balls (convex), a box (convex), a ball with one triangle
// turned (inconsistent winding), an open half-ball and a dented ball. `scatter` numbers the
// vertices in a random order; `interleave` mixes the balls' triangles.
TriangleMesh many_parts(bool scatter, bool interleave) {
  std::vector<TriangleMesh> parts;
  parts.push_back(make_uv_sphere({0, 0, 0}, 1.0, 16, 8));
  parts.push_back(make_uv_sphere({3, 0, 0}, 0.7, 12, 6));
  parts.push_back(make_box({5, -1, -1}, {6, 1, 2}));
  TriangleMesh turned = make_uv_sphere({0, 4, 0}, 1.0, 10, 6);
  std::swap(turned.indices[3], turned.indices[4]);
  parts.push_back(turned);
  TriangleMesh open = make_uv_sphere({4, 4, 0}, 1.0, 10, 6);
  open.indices.resize(open.indices.size() / 2);
  parts.push_back(open);
  TriangleMesh dented = make_uv_sphere({8, 4, 0}, 1.0, 16, 8);
  dented.set_vertex(20, dented.vertex(20) * 0.6 + Vec3{8, 4, 0} * 0.4);
  parts.push_back(dented);

  size_t vertices = 0;
  for (const TriangleMesh& p : parts) vertices += p.vertex_count();
  std::vector<uint32_t> order(vertices);
  std::iota(order.begin(), order.end(), 0u);
  std::mt19937 rng(3);
  if (scatter) std::shuffle(order.begin(), order.end(), rng);
  TriangleMesh mesh;
  mesh.resize_vertices(vertices);
  std::vector<std::vector<uint32_t>> triangles(parts.size());  // index triples, renumbered
  size_t next = 0;
  for (size_t k = 0; k < parts.size(); ++k) {
    std::vector<uint32_t> slot(parts[k].vertex_count());
    for (uint32_t& s : slot) s = order[next++];
    for (uint32_t v = 0; v < parts[k].vertex_count(); ++v)
      mesh.set_vertex(slot[v], parts[k].vertex(v));
    for (uint32_t i : parts[k].indices) triangles[k].push_back(slot[i]);
  }
  // Interleaved: triangle t of the first ball, then triangle t of the second, and so on.
  const size_t longest = std::max(triangles[0].size(), triangles[1].size()) / 3;
  for (size_t t = 0; t < (interleave ? longest : 0); ++t)
    for (size_t k : {0, 1})
      if (3 * t < triangles[k].size())
        mesh.indices.insert(mesh.indices.end(), triangles[k].begin() + long(3 * t),
                            triangles[k].begin() + long(3 * t + 3));
  for (size_t k = interleave ? 2 : 0; k < parts.size(); ++k)
    mesh.indices.insert(mesh.indices.end(), triangles[k].begin(), triangles[k].end());
  return mesh;
}

Scene scene_of(TriangleMesh mesh) {
  Scene scene;
  lmtest::add_material(scene, 0.0);
  lmtest::add_shape(scene, std::move(mesh), 0);
  return scene;
}

TEST(ConvexParts, PartByPartAndWholeMeshChecksAgree) {
  for (bool scatter : {false, true})
    for (bool interleave : {false, true}) {
      const Scene scene = scene_of(many_parts(scatter, interleave));
      const double tolerance = 1e-6;
      const ConvexParts by_part = find_convex_parts(scene, tolerance);
      const ConvexParts whole = find_convex_parts(scene, tolerance, 0);
      ASSERT_EQ(by_part.part_of, whole.part_of) << scatter << interleave;
      ASSERT_EQ(by_part.parts.size(), whole.parts.size());
      for (size_t k = 0; k < whole.parts.size(); ++k) {
        EXPECT_EQ(by_part.parts[k].first, whole.parts[k].first);
        EXPECT_EQ(by_part.parts[k].tolerance, whole.parts[k].tolerance);
        EXPECT_EQ(by_part.parts[k].radius, whole.parts[k].radius);
      }
      // The two balls and the box; the turned, open and dented balls are not convex parts.
      EXPECT_EQ(whole.parts.size(), 3u) << scatter << interleave;
    }
}

}  // namespace
}  // namespace lmm
