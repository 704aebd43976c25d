#include "lightmesh/needed_points.h"

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <algorithm>
#include <cmath>

#include "core/error.h"
#include "core/shapes.h"
#include "lightmesh/distance.h"
#include "lightmesh/sparse_lattice.h"
#include "tests/lightmesh/test_scenes.h"

namespace lmm {
namespace {

using lmtest::add_box;
using lmtest::add_material;
using lmtest::add_quad;
using lmtest::add_sphere;

// Distance from a point to the nearest surface of the scene, by looking at every primitive.
double distance_to_scene(const Scene& scene, const Vec3& p) {
  double best = INFINITY;
  for (const TriangleMesh& m : scene.meshes)
    for (size_t t = 0; t < m.triangle_count(); ++t) {
      const uint32_t* i = &m.indices[3 * t];
      best = std::min(best, std::sqrt(squared_distance_to_triangle(
                                p, m.vertex(i[0]), m.vertex(i[1]), m.vertex(i[2]))));
    }
  for (const Sphere& s : scene.spheres)
    best = std::min(best, distance_to_sphere_surface(p, s.centre, s.radius));
  return best;
}

// Every lattice point of the scene's bounds grown by r, kept if closer than r to a surface.
std::vector<PointKey> dense_scan(const Scene& scene, const Lattice& lattice) {
  Bounds3 b = scene.bounds();
  const double r = lattice.radius();
  std::vector<PointKey> keys;
  for (int64_t a = lattice.index_at_or_above(0, b.lo.x - r);
       a <= lattice.index_at_or_below(0, b.hi.x + r); ++a)
    for (int64_t bb = lattice.index_at_or_above(1, b.lo.y - r);
         bb <= lattice.index_at_or_below(1, b.hi.y + r); ++bb)
      for (int64_t c = lattice.index_at_or_above(2, b.lo.z - r);
           c <= lattice.index_at_or_below(2, b.hi.z + r); ++c) {
        const LatticeCoord k{int32_t(a), int32_t(bb), int32_t(c)};
        if (distance_to_scene(scene, lattice.point(k)) < needed_distance(lattice))
          keys.push_back(point_key_of(k));
      }
  std::sort(keys.begin(), keys.end());
  return keys;
}

Scene small_mixed_scene() {
  Scene scene;
  const uint32_t m = add_material(scene, 0.0);
  // A tilted quad, an odd sliver triangle, a large sphere, and a sphere smaller than r.
  add_quad(scene, {-1.0, -0.8, 0.1}, {1.7, 0.3, 0.4}, {-0.2, 1.4, 0.9}, m);
  lmtest::add_mesh(scene, {{0.5, -0.5, -0.3}, {1.3, 0.9, 0.2}, {0.52, -0.47, -0.29}}, {0, 1, 2}, m);
  add_sphere(scene, {0.3, 0.2, -0.4}, 0.55, m);
  add_sphere(scene, {-0.6, 0.7, 0.8}, 0.05, m);
  return scene;
}

TEST(NeededPoints, EqualDenseScanWithExactDistances) {
  const Scene scene = small_mixed_scene();
  for (const Lattice& lattice :
       {Lattice(0.1, 1.5), Lattice(0.07, std::sqrt(3.0) / 2.0), Lattice(0.13, 3.2)}) {
    const NeededPoints needed = find_needed_points(scene, lattice);
    const std::vector<PointKey> expected = dense_scan(scene, lattice);
    ASSERT_GT(expected.size(), 100u);
    ASSERT_EQ(needed.keys.size(), expected.size()) << "h = " << lattice.step();
    EXPECT_TRUE(needed.keys == expected) << "h = " << lattice.step();
    EXPECT_EQ(needed.sole.size(), needed.keys.size());
  }
}

TEST(NeededPoints, DoublingFloorAreaDoublesThePoints) {
  auto count = [](double width) {
    Scene scene;
    add_quad(scene, {-2, -2, 0.013}, {width, 0, 0}, {0, 4, 0}, add_material(scene, 0.0));
    return double(find_needed_points(scene, Lattice(0.1, 1.5)).keys.size());
  };
  const double ratio = count(8.0) / count(4.0);
  EXPECT_NEAR(ratio, 2.0, 0.1) << ratio;  // within 5 %
  // A tilted floor too (the column walk along a non-axis normal).
  auto tilted = [](double width) {
    Scene scene;
    add_quad(scene, {-2, -2, 0}, {width, 0, width * 0.5}, {0.3, 4, -0.2}, add_material(scene, 0.0));
    return double(find_needed_points(scene, Lattice(0.1, 1.5)).keys.size());
  };
  EXPECT_NEAR(tilted(8.0) / tilted(4.0), 2.0, 0.1);
}

TEST(NeededPoints, EmptyClosedBoxNeedsNoInteriorPoints) {
  Scene scene;
  add_box(scene, {-1, -1, -1}, {1, 1, 1}, add_material(scene, 0.0));
  // Origin 0 makes the counts below simple integers; the rule does not depend on it.
  const Lattice lattice(0.1, 1.5, {0, 0, 0});
  const NeededPoints needed = find_needed_points(scene, lattice);
  size_t far_inside = 0, stored_inside = 0;
  for (PointKey key : needed.keys) {
    const Vec3 x = lattice.point(coord_of(key));
    const double to_walls = distance_to_scene(scene, x);
    ASSERT_LT(to_walls, lattice.radius() * (1 + 1e-9));
    const bool inside = std::abs(x.x) < 1 && std::abs(x.y) < 1 && std::abs(x.z) < 1;
    stored_inside += inside;
    if (inside && to_walls >= lattice.radius()) ++far_inside;
  }
  EXPECT_EQ(far_inside, 0u);
  // Of the 19^3 lattice points strictly inside, the 17^3 with |coordinate| <= 0.8 are farther
  // than r = 0.15 from every wall: only the shell of the others is stored.
  EXPECT_EQ(stored_inside, 19u * 19u * 19u - 17u * 17u * 17u);
  EXPECT_EQ(lattice.dense_point_count(scene.bounds()), 21u * 21u * 21u);
}

// A view's search (lattice_use.h) keeps exactly the needed points among the given ones, each
// with its sole surface from the whole search; given points not near any surface are dropped.
// Every third point: the primitives walk their own columns. Every 97th: the given points have
// fewer bricks than the floor and the spheres have columns, so those walk the given bricks.
TEST(NeededPoints, SearchAmongGivenPointsAgreesWithTheWholeSearch) {
  Scene scene = lmtest::floor_and_two_spheres();
  add_box(scene, {2, 2, 0}, {3, 3, 1}, 0);
  const Lattice lattice(0.1, 1.5);
  const NeededPoints whole = find_needed_points(scene, lattice);
  ASSERT_GT(whole.keys.size(), 1000u);
  for (size_t stride : {size_t(3), size_t(97)}) {
    // Every stride-th needed point, and 50 lattice points far from everything.
    std::vector<PointKey> given;
    for (size_t i = 0; i < whole.keys.size(); i += stride) given.push_back(whole.keys[i]);
    const size_t near_count = given.size();
    for (int i = 0; i < 50; ++i) given.push_back(point_key_of(LatticeCoord{i, 400, -i}));
    std::sort(given.begin(), given.end());
    const SparseLattice only(given);
    const NeededPoints some = find_needed_points(scene, lattice, &only);
    ASSERT_EQ(some.keys.size(), near_count) << stride;
    for (size_t j = 0; j < some.keys.size(); ++j) {
      ASSERT_EQ(some.keys[j], whole.keys[stride * j]);
      const uint16_t a = some.sole[j], b = whole.sole[stride * j];
      ASSERT_EQ(a == kNoSoleSurface, b == kNoSoleSurface) << j;
      if (a == kNoSoleSurface) continue;
      const SoleSurface &x = some.surfaces[a], &y = whole.surfaces[b];
      EXPECT_EQ(int(x.kind), int(y.kind));
      EXPECT_EQ(x.offset, y.offset);
      EXPECT_EQ(x.radius, y.radius);
    }
  }
  EXPECT_GT(estimated_needed_points(scene, lattice), 0.5 * double(whole.keys.size()));
  EXPECT_LT(estimated_needed_points(scene, lattice), 2.0 * double(whole.keys.size()));
}

TEST(NeededPoints, SameResultWithOneThreadOrMany) {
  Scene scene = lmtest::floor_and_two_spheres();
  add_box(scene, {2, 2, 0}, {3, 3, 1}, 0);
  const Lattice lattice(0.05, 1.5);  // large enough for the floor to be split into slabs
  NeededPoints many = find_needed_points(scene, lattice);
  NeededPoints one = [&] {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 1);
    return find_needed_points(scene, lattice);
  }();
  EXPECT_GT(many.keys.size(), 100000u);
  EXPECT_TRUE(one.keys == many.keys);
  EXPECT_TRUE(one.sole == many.sole);
  ASSERT_EQ(one.surfaces.size(), many.surfaces.size());
}

TEST(NeededPoints, StepTooSmallForTheSceneIsAUsageError) {
  Scene scene;
  add_quad(scene, {-1, -1, 0}, {2, 0, 0}, {0, 2, 0}, add_material(scene, 0.0));
  EXPECT_THROW(find_needed_points(scene, Lattice(1e-7, 1.5)), UsageError);
}

// A point's sole surface is the one plane, sphere or closed convex mesh near it; points near two
// (the box standing on the floor, or the floor and the sphere) have the pair of them.
TEST(NeededPoints, SoleSurfaceClassification) {
  Scene scene;
  const uint32_t m = add_material(scene, 0.0);
  add_quad(scene, {-4, -4, 0}, {8, 0, 0}, {0, 8, 0}, m);
  add_box(scene, {1, 1, 0}, {2, 2, 1}, m);
  add_sphere(scene, {-2, -2, 0.6}, 0.5, m);  // 0.1 above the floor: some points near both
  const Lattice lattice(0.1, 1.5);
  const NeededPoints needed = find_needed_points(scene, lattice);
  const double near = near_distance(scene, lattice);
  // The floor (an open quad: a plane), the box (closed and convex), the sphere; by decreasing
  // area.
  ASSERT_EQ(needed.surfaces.size(), 5u);  // and two pairs: floor and box, floor and sphere
  EXPECT_EQ(needed.surfaces[0].kind, SoleSurface::Kind::Plane);
  EXPECT_EQ(needed.surfaces[0].normal, Vec3(0, 0, 1));
  EXPECT_EQ(needed.surfaces[0].offset, 0.0);
  EXPECT_EQ(needed.surfaces[0].tolerance, 0.0);
  EXPECT_EQ(needed.surfaces[1].kind, SoleSurface::Kind::ConvexMesh);  // area 6 beats pi
  EXPECT_NEAR(length(needed.surfaces[1].centre - Vec3(1.5, 1.5, 0.5)), 0.0, 1e-9);
  EXPECT_EQ(needed.surfaces[2].kind, SoleSurface::Kind::Sphere);
  EXPECT_EQ(needed.surfaces[2].centre, Vec3(-2, -2, 0.6));
  // Distance from x to the face of the axis-aligned box [lo, hi] at hi or lo of `axis`.
  auto face_distance = [](const Vec3& x, const Vec3& lo, const Vec3& hi, int axis, bool high) {
    Vec3 c;
    for (int o = 0; o < 3; ++o) c[o] = std::clamp(x[o], lo[o], hi[o]);
    c[axis] = high ? hi[axis] : lo[axis];
    return length(x - c);
  };
  size_t with_plane = 0, with_box = 0, with_sphere = 0, with_none = 0;
  for (size_t i = 0; i < needed.keys.size(); ++i) {
    const Vec3 x = lattice.point(coord_of(needed.keys[i]));
    const bool sphere_near = distance_to_sphere_surface(x, {-2, -2, 0.6}, 0.5) < near;
    const bool floor_near = face_distance(x, {-4, -4, 0}, {4, 4, 0}, 2, false) < near;
    bool box_near = false;
    for (int axis = 0; axis < 3; ++axis)
      for (bool high : {false, true})
        box_near |= face_distance(x, {1, 1, 0}, {2, 2, 1}, axis, high) < near;
    const int near_count = int(floor_near) + int(box_near) + int(sphere_near);
    const uint16_t sole = needed.sole[i];
    ASSERT_EQ(sole != kNoSoleSurface, near_count == 1 || near_count == 2)
        << x.x << " " << x.y << " " << x.z;
    if (near_count == 1) {
      ASSERT_EQ(sole, floor_near ? 0 : (box_near ? 1 : 2));
    }
    if (near_count == 2) {
      const SoleSurface& pair = needed.surfaces[sole];
      ASSERT_EQ(pair.kind, SoleSurface::Kind::Pair);
      const uint16_t other = box_near ? 1 : 2;
      ASSERT_TRUE(floor_near);  // the box and the sphere are far apart
      ASSERT_TRUE((pair.members[0] == 0 && pair.members[1] == other) ||
                  (pair.members[0] == other && pair.members[1] == 0));
    }
    with_plane += near_count == 1 && floor_near;
    with_box += near_count == 1 && box_near;
    with_sphere += near_count == 1 && sphere_near;
    with_none += near_count != 1;
  }
  EXPECT_GT(with_plane, needed.keys.size() / 2);
  EXPECT_GT(with_box, 500u);  // box edges and corners included: one convex surface
  EXPECT_GT(with_sphere, 100u);
  EXPECT_GT(with_none, 100u);
  // Each pair's slab holds its members: every vertex of the box above (or below) its bound.
  for (const SoleSurface& s : needed.surfaces) {
    if (s.kind != SoleSurface::Kind::Pair) continue;
    const uint16_t box_side = s.members[0] == 1 ? 0 : (s.members[1] == 1 ? 1 : 2);
    if (box_side == 2) continue;
    for (double bx : {1.0, 2.0})
      for (double by : {1.0, 2.0})
        for (double bz : {0.0, 1.0}) {
          const double along = dot(s.normal, Vec3(bx, by, bz));
          if (box_side == 0) {
            EXPECT_LE(along, s.first_max);
          } else {
            EXPECT_GE(along, s.second_min);
          }
        }
  }
}

// A grid of triangles much smaller than h (a fine mesh, each lattice point near many of them),
// facing each axis so that every column orientation of the search is used; `bump` makes the
// grid wavy (every triangle its own plane), 0 keeps it flat (one plane group).
void add_fine_grid(Scene& scene, int facing, double bump, const Vec3& corner, uint32_t material) {
  constexpr int kN = 24;
  const double size = 0.6;
  std::vector<Vec3> vertices;
  std::vector<uint32_t> indices;
  for (int i = 0; i <= kN; ++i)
    for (int j = 0; j <= kN; ++j) {
      const double s = size * i / kN, t = size * j / kN;
      const double height = bump * std::sin(7.0 * s + 3.0 * t) * std::cos(5.0 * t);
      double c[3];
      c[(facing + 1) % 3] = s;
      c[(facing + 2) % 3] = t;
      c[facing] = height + 0.1 * s;  // tilted a little off the axis as well
      vertices.push_back(corner + Vec3{c[0], c[1], c[2]});
    }
  for (int i = 0; i < kN; ++i)
    for (int j = 0; j < kN; ++j) {
      const uint32_t a = uint32_t(i * (kN + 1) + j), b = a + 1, d = a + kN + 1, e = d + 1;
      indices.insert(indices.end(), {a, b, e, a, e, d});
    }
  lmtest::add_mesh(scene, vertices, indices, material);
}

TEST(NeededPoints, FineMeshesEqualDenseScanAndBruteForceSoleSurfaces) {
  for (double bump : {0.0, 0.04}) {
    Scene scene;
    const uint32_t m = add_material(scene, 0.0);
    add_fine_grid(scene, 0, bump, {0.0, 0.0, 0.0}, m);
    add_fine_grid(scene, 1, bump, {0.45, 0.2, 0.1}, m);
    add_fine_grid(scene, 2, bump, {0.1, 0.5, 0.35}, m);
    const Lattice lattice(0.1, 1.5);
    const NeededPoints needed = find_needed_points(scene, lattice);
    const std::vector<PointKey> expected = dense_scan(scene, lattice);
    ASSERT_GT(expected.size(), 100u);
    ASSERT_TRUE(needed.keys == expected) << "bump " << bump;
    ASSERT_EQ(needed.sole.size(), needed.keys.size());
    // Brute force: a sole surface exactly where every triangle within the near distance
    // belongs to one grid, and only a flat grid is one plane.
    const double near2 = near_distance(scene, lattice) * near_distance(scene, lattice);
    size_t with_sole = 0;
    for (size_t i = 0; i < needed.keys.size(); ++i) {
      const Vec3 x = lattice.point(coord_of(needed.keys[i]));
      int grids = 0, near_triangles = 0;
      for (const TriangleMesh& mesh : scene.meshes) {
        int here = 0;
        for (size_t t = 0; t < mesh.triangle_count(); ++t) {
          const uint32_t* k = &mesh.indices[3 * t];
          here += squared_distance_to_triangle(x, mesh.vertex(k[0]), mesh.vertex(k[1]),
                                               mesh.vertex(k[2])) < near2;
        }
        grids += here > 0;
        near_triangles += here;
      }
      const bool sole = bump == 0.0 ? grids == 1 : grids == 1 && near_triangles == 1;
      ASSERT_EQ(needed.sole[i] != kNoSoleSurface, sole) << "bump " << bump << " point " << i;
      with_sole += sole;
    }
    if (bump == 0.0) {
      EXPECT_GT(with_sole, 100u);
    }
  }
}

// Finely tessellated balls (closed convex meshes, triangles far smaller than h, searched in
// patches) touching each other and a floor: the needed points are the dense scan's, and a point
// has a sole surface exactly where the triangles within the near distance all belong to one ball
// or all to the floor. The search among given points agrees.
TEST(NeededPoints, FineBallsEqualDenseScanAndBruteForceSoleSurfaces) {
  Scene scene;
  const uint32_t m = add_material(scene, 0.0);
  add_quad(scene, {-1.2, -0.7, 0.0}, {2.4, 0, 0}, {0, 1.4, 0}, m);
  for (const Vec3& c : {Vec3{-0.45, 0.0, 0.42}, Vec3{0.42, 0.05, 0.4}}) {
    TriangleMesh ball = make_uv_sphere(c, 0.4, 48, 24);
    ball.material = m;
    scene.meshes.push_back(std::move(ball));
  }
  const Lattice lattice(0.1, 1.5);
  const NeededPoints needed = find_needed_points(scene, lattice);
  ASSERT_TRUE(needed.keys == dense_scan(scene, lattice));
  const double near2 = near_distance(scene, lattice) * near_distance(scene, lattice);
  size_t sole_points = 0, shared_points = 0;
  for (size_t i = 0; i < needed.keys.size(); ++i) {
    const Vec3 x = lattice.point(coord_of(needed.keys[i]));
    int surfaces = 0;
    for (const TriangleMesh& mesh : scene.meshes) {
      bool near = false;
      for (size_t t = 0; t < mesh.triangle_count() && !near; ++t) {
        const uint32_t* k = &mesh.indices[3 * t];
        near = squared_distance_to_triangle(x, mesh.vertex(k[0]), mesh.vertex(k[1]),
                                            mesh.vertex(k[2])) < near2;
      }
      surfaces += near;
    }
    // One surface: its own; two (the balls, or a ball and the floor): their pair; three: none.
    ASSERT_EQ(needed.sole[i] != kNoSoleSurface, surfaces == 1 || surfaces == 2) << "point " << i;
    if (surfaces == 2) {
      ASSERT_EQ(needed.surfaces[needed.sole[i]].kind, SoleSurface::Kind::Pair) << "point " << i;
    }
    (surfaces == 1 ? sole_points : shared_points)++;
  }
  EXPECT_GT(sole_points, 500u);
  EXPECT_GT(shared_points, 50u);

  std::vector<PointKey> given;
  for (size_t i = 0; i < needed.keys.size(); i += 2) given.push_back(needed.keys[i]);
  const SparseLattice only(given);
  const NeededPoints some = find_needed_points(scene, lattice, &only);
  ASSERT_EQ(some.keys, given);
  for (size_t j = 0; j < some.keys.size(); ++j)
    ASSERT_EQ(some.sole[j] == kNoSoleSurface, needed.sole[2 * j] == kNoSoleSurface) << j;
}

}  // namespace
}  // namespace lmm
