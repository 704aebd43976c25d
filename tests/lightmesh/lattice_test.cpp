#include "lightmesh/lattice.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "core/error.h"
#include "lightmesh/candidates.h"
#include "lightmesh/distance.h"
#include "lightmesh/point_key_table.h"
#include "lightmesh/sparse_lattice.h"
#include "tests/lightmesh/test_scenes.h"

namespace lmm {
namespace {

TEST(Lattice, RejectsRadiusFactorBelowHalfCellDiagonal) {
  EXPECT_THROW(Lattice(0.1, 0.866), UsageError);
  EXPECT_THROW(Lattice(0.1, 0.5), UsageError);
  EXPECT_THROW(Lattice(0.1, std::nan("")), UsageError);
  try {
    Lattice(0.1, 0.8);
    FAIL() << "kl = 0.8 accepted";
  } catch (const UsageError& e) {
    EXPECT_NE(std::string(e.what()).find("sqrt(3)/2"), std::string::npos) << e.what();
  }
  // sqrt(3)/2 itself is the smallest radius with a lattice point in every sphere: accepted.
  EXPECT_NO_THROW(Lattice(0.1, std::sqrt(3.0) / 2.0));
  EXPECT_NO_THROW(Lattice(0.1, 1.5));
}

TEST(Lattice, RejectsNonPositiveStep) {
  EXPECT_THROW(Lattice(0.0, 1.5), UsageError);
  EXPECT_THROW(Lattice(-0.1, 1.5), UsageError);
  EXPECT_THROW(Lattice(std::numeric_limits<double>::infinity(), 1.5), UsageError);
  EXPECT_THROW(Lattice(std::nan(""), 1.5), UsageError);
  LightMeshSettings s;
  s.step = -1;
  EXPECT_THROW(Lattice::for_scene(s, Bounds3{}), UsageError);
}

TEST(Lattice, RejectsRadiusFactorAboveTheWorkLimit) {
  EXPECT_NO_THROW(Lattice(0.1, kMaxRadiusFactor));
  EXPECT_THROW(Lattice(0.1, 101), UsageError);
  EXPECT_THROW(Lattice(0.1, 1e6), UsageError);
}

// A step of 1e300 made r^2 infinite, and Psi's row extents then converted infinity to int64
// (undefined; UBSan in for_each_candidate). The lattice refuses a radius whose square
// overflows, and a scene's lattice any step longer than the scene.
TEST(Lattice, RejectsStepsWhoseRadiusOverflowsOrThatExceedTheScene) {
  EXPECT_THROW(Lattice(1e300, 1.5), UsageError);
  EXPECT_NO_THROW(Lattice(1e150, 1.5));
  LightMeshSettings s;
  Bounds3 scene;
  scene.extend({-6, -0.5, -6});
  scene.extend({6, 4, 6});
  s.step = 1e300;
  EXPECT_THROW(Lattice::for_scene(s, scene), UsageError);
  s.step = 20;  // longer than the diagonal, 17.6
  EXPECT_THROW(Lattice::for_scene(s, scene), UsageError);
  s.step = 17;
  EXPECT_NO_THROW(Lattice::for_scene(s, scene));
  // A huge but accepted radius still gives a well-defined query: the four lattice points within
  // r of P (the corner near P and its neighbours towards P) are found.
  const Lattice huge(1e150, 1.0);
  size_t visited = 0;
  const Vec3 p = huge.point({0, 0, 0}) + Vec3{1e149, 1e149, 1e149};
  for_each_candidate(nullptr, huge, p, [&](uint32_t, const LatticeCoord&, const Vec3&,
                                           const Vec3&) { ++visited; });
  EXPECT_EQ(visited, 4u);
}

// Keys count from the anchor near the scene's centre, which is a multiple of the brick edge:
// the same points as unanchored (positions bit for bit), the same bricks, and a scene far from
// world 0 keys as compactly as one at the origin.
TEST(Lattice, ScenesKeyFromTheirCentreWithoutMovingPoints) {
  LightMeshSettings s;
  s.step = 0.15;
  Bounds3 near_origin;
  near_origin.extend({-6, -0.5, -6});
  near_origin.extend({6, 4, 6});
  const Lattice plain(0.15, 1.5);
  for (const Vec3& offset : {Vec3{0, 0, 0}, Vec3{1e6, -5e5, 2.5e5}, Vec3{-3e9, 1, 7e12}}) {
    Bounds3 b;
    b.extend(near_origin.lo + offset);
    b.extend(near_origin.hi + offset);
    const Lattice l = Lattice::for_scene(s, b);
    for (int axis = 0; axis < 3; ++axis) EXPECT_EQ(l.anchor()[axis] % kBrickEdge, 0);
    const Vec3 centre = (b.lo + b.hi) * 0.5;
    for (int axis = 0; axis < 3; ++axis) {
      const int64_t i = l.index_at_or_above(axis, centre[axis]);
      ASSERT_TRUE(packable(l.key_index(axis, i), 0, 0));
      EXPECT_LE(std::abs(l.key_index(axis, i)), 8);
    }
    if (std::abs(offset.z) > 1e9) continue;  // absolute indices beyond int32 below
    const LatticeCoord k{3, -7, 11};
    const LatticeCoord absolute{int32_t(l.absolute_index(0, 3)), int32_t(l.absolute_index(1, -7)),
                                int32_t(l.absolute_index(2, 11))};
    EXPECT_EQ(l.point(k), plain.point(absolute));
    EXPECT_EQ(local_index_of(k), local_index_of(absolute));
  }
}

TEST(Lattice, PointsAreTheOriginPlusMultiplesOfTheStep) {
  const Lattice lattice(0.15, 1.5);
  EXPECT_EQ(lattice.radius(), 0.15 * 1.5);
  // The default origin is a fixed fraction of h, not derived from any scene.
  EXPECT_EQ(lattice.origin(), kDefaultOriginInSteps * 0.15);
  EXPECT_EQ(lattice.point({0, 0, 0}), lattice.origin());
  EXPECT_EQ(lattice.point({2, -3, 7}), lattice.origin() + Vec3(0.15 * 2, 0.15 * -3, 0.15 * 7));
  const Lattice at_zero(0.15, 1.5, {0, 0, 0});
  EXPECT_EQ(at_zero.point({2, -3, 7}), Vec3(0.15 * 2, 0.15 * -3, 0.15 * 7));
  EXPECT_EQ(at_zero.index_at_or_above(0, 0.0), 0);
  EXPECT_EQ(at_zero.index_at_or_above(0, 0.01), 1);
  EXPECT_EQ(at_zero.index_at_or_below(1, -0.01), -1);
  EXPECT_EQ(lattice.index_at_or_above(0, lattice.origin().x + 0.01), 1);
  EXPECT_THROW(Lattice(0.1, 1.5, {0, NAN, 0}), UsageError);
  // [0,1]^3 at h = 0.25 holds 5 x 5 x 5 lattice points with the origin at 0, 4 x 4 x 4 with the
  // default (offset) origin.
  Bounds3 box;
  box.extend({0, 0, 0});
  box.extend({1, 1, 1});
  EXPECT_EQ(Lattice(0.25, 1.0, {0, 0, 0}).dense_point_count(box), 125u);
  EXPECT_EQ(Lattice(0.25, 1.0).dense_point_count(box), 64u);
  EXPECT_EQ(Lattice(0.25, 1.0).dense_point_count(Bounds3{}), 0u);
}

// The default origin keeps lattice points off planes at round coordinates: at least 0.006 h
// from any axis plane at a multiple of h/8, for these steps and offsets of up to 50 steps.
TEST(Lattice, DefaultOriginMissesRoundPlanes) {
  for (double h : {0.05, 0.1, 0.15, 0.2, 0.25, 0.3, 0.5, 1.0}) {
    const Lattice lattice(h, 1.5);
    for (int axis = 0; axis < 3; ++axis)
      for (int eighths = -400; eighths <= 400; ++eighths) {
        const double plane = eighths * h / 8.0;
        const double t = (plane - lattice.origin()[axis]) / h;
        ASSERT_GT(std::abs(t - std::round(t)), 0.006) << h << " " << axis << " " << plane;
      }
  }
}

TEST(LatticeKeys, RoundTripAndBrickOrder) {
  std::mt19937_64 rng(7);
  std::uniform_int_distribution<int32_t> coord(-int32_t(kMaxLatticeIndex),
                                               int32_t(kMaxLatticeIndex) - 1);
  std::vector<PointKey> keys;
  for (int i = 0; i < 20000; ++i) {
    const LatticeCoord k{coord(rng), coord(rng), i % 3 == 0 ? coord(rng) % 9 : coord(rng)};
    ASSERT_TRUE(packable(k.a, k.b, k.c));
    const PointKey key = point_key_of(k);
    ASSERT_EQ(coord_of(key), k);
    ASSERT_EQ(coord_of(brick_key_of(k), local_index_of(k)), k);
    keys.push_back(key);
  }
  EXPECT_FALSE(packable(kMaxLatticeIndex, 0, 0));
  EXPECT_FALSE(packable(0, -kMaxLatticeIndex - 1, 0));
  // Sorted keys keep each 4x4x4 brick contiguous: a brick key never reappears after another.
  std::sort(keys.begin(), keys.end());
  for (size_t i = 2; i < keys.size(); ++i) {
    const BrickKey b0 = keys[i - 2] >> 6, b1 = keys[i - 1] >> 6, b2 = keys[i] >> 6;
    ASSERT_FALSE(b0 == b2 && b1 != b0);
  }
  // Negative coordinates floor-divide into bricks: -1 and -4 share a brick, -5 does not.
  EXPECT_EQ(brick_key_of({-1, 0, 0}), brick_key_of({-4, 0, 0}));
  EXPECT_NE(brick_key_of({-1, 0, 0}), brick_key_of({0, 0, 0}));
  EXPECT_NE(brick_key_of({-4, 0, 0}), brick_key_of({-5, 0, 0}));
}

TEST(SparseLattice, FindsExactlyTheStoredPoints) {
  std::mt19937_64 rng(3);
  std::uniform_int_distribution<int32_t> coord(-40, 40);
  std::vector<LatticeCoord> stored;
  for (int i = 0; i < 5000; ++i) stored.push_back({coord(rng), coord(rng), coord(rng)});
  std::vector<PointKey> keys;
  for (const auto& k : stored) keys.push_back(point_key_of(k));
  std::sort(keys.begin(), keys.end());
  keys.erase(std::unique(keys.begin(), keys.end()), keys.end());

  const SparseLattice s(keys);
  ASSERT_EQ(s.point_count(), keys.size());
  EXPECT_GT(s.bytes(), 0u);
  // Every stored point is found at its rank in key order, and coord() inverts it.
  for (uint32_t i = 0; i < keys.size(); ++i) {
    const LatticeCoord k = coord_of(keys[i]);
    ASSERT_EQ(s.find(k), i);
    ASSERT_EQ(s.coord(i), k);
  }
  // Points not stored are absent.
  int absent = 0;
  for (int i = 0; i < 20000; ++i) {
    const LatticeCoord k{coord(rng), coord(rng), coord(rng)};
    const bool is_stored = std::binary_search(keys.begin(), keys.end(), point_key_of(k));
    ASSERT_EQ(s.find(k) != SparseLattice::kAbsent, is_stored);
    absent += !is_stored;
  }
  EXPECT_GT(absent, 0);
  // Rebuilding from its bricks (the cache path) gives the same numbering.
  const SparseLattice t(std::vector<Brick>(s.bricks().begin(), s.bricks().end()));
  for (uint32_t i = 0; i < keys.size(); i += 17) ASSERT_EQ(t.find(coord_of(keys[i])), i);
  std::vector<Brick> unsorted(s.bricks().begin(), s.bricks().end());
  std::swap(unsorted[0], unsorted[1]);
  EXPECT_THROW(SparseLattice{std::move(unsorted)}, Error);
}

TEST(SparseLattice, BricksInARangeComeInItsNumbering) {
  // Points in the bricks (0, 0, 0) and (1, 0, 1) of the range over indices [-3, 7] x [0, 3] x
  // [0, 7], which touches 3 x 1 x 2 bricks from brick (-1, 0, 0).
  const SparseLattice s(std::vector<PointKey>{point_key_of({0, 0, 0}), point_key_of({5, 1, 6})});
  const int64_t lo[3] = {-3, 0, 0}, hi[3] = {7, 3, 7};
  const BrickRange range(lo, hi);
  ASSERT_EQ(range.count[0], 3);
  ASSERT_EQ(range.count[1], 1);
  ASSERT_EQ(range.count[2], 2);
  std::vector<const Brick*> seen;
  s.for_each_brick_in(range, [&](const Brick* b) { seen.push_back(b); });
  ASSERT_EQ(seen.size(), 6u);
  for (size_t n = 0; n < seen.size(); ++n) {
    const bool stored = n == range.number({0, 0, 0}) || n == range.number({5, 1, 6});
    EXPECT_EQ(seen[n] != nullptr, stored) << "brick " << n;
  }
  EXPECT_EQ(range.number({0, 0, 0}), 2u);  // x brick 1 of the range, z brick 0
  EXPECT_EQ(range.number({5, 1, 6}), 5u);  // x brick 2, z brick 1
  EXPECT_EQ(range.row(-3, 3), 0u);
  EXPECT_EQ(seen[2]->key, brick_key_of({0, 0, 0}));
}

TEST(PointKeyTable, KeepsInsertionOrderThroughGrowthAndClear) {
  PointKeyTable<uint64_t> table;
  EXPECT_EQ(table.find(7), nullptr);
  std::mt19937_64 rng(11);
  std::vector<PointKey> keys;
  for (int i = 0; i < 5000; ++i) keys.push_back(point_key_of({int32_t(rng() % 200), 3, -5}));
  for (int round = 0; round < 2; ++round) {  // the second round reuses the cleared table
    std::vector<PointKey> order;
    for (const PointKey key : keys) {
      auto [value, inserted] = table.insert(key, 0);
      if (inserted) order.push_back(key);
      value += 1;
    }
    ASSERT_EQ(table.size(), order.size());
    ASSERT_LT(order.size(), keys.size());  // repeats were found, not inserted again
    for (size_t i = 0; i < order.size(); ++i) {
      EXPECT_EQ(table.entries()[i].key, order[i]);
      const auto count = uint64_t(std::count(keys.begin(), keys.end(), order[i]));
      ASSERT_NE(table.find(order[i]), nullptr);
      EXPECT_EQ(*table.find(order[i]), count);
    }
    EXPECT_EQ(table.find(point_key_of({500, 3, -5})), nullptr);
    table.clear();
    EXPECT_TRUE(table.empty());
    for (const PointKey key : order) ASSERT_EQ(table.find(key), nullptr);
  }
  // Enough distinct keys to grow the table several times.
  for (int32_t a = 0; a < 3000; ++a) table.insert(point_key_of({a, a % 7, -a}), uint64_t(a));
  ASSERT_EQ(table.size(), 3000u);
  for (int32_t a = 0; a < 3000; a += 97)
    EXPECT_EQ(*table.find(point_key_of({a, a % 7, -a})), uint64_t(a));
}

// The exact distance against a dense sampling of the triangle: never larger than any sample's
// distance, and within the sampling resolution of the closest one.
TEST(Distance, PointTriangleMatchesDenseSampling) {
  std::mt19937_64 rng(11);
  for (int trial = 0; trial < 60; ++trial) {
    const Vec3 a = lmtest::random_in_box(rng, {-1, -1, -1}, {1, 1, 1});
    const Vec3 b = lmtest::random_in_box(rng, {-1, -1, -1}, {1, 1, 1});
    const Vec3 c =
        trial % 10 == 0 ? a + (b - a) * 0.3 : lmtest::random_in_box(rng, {-1, -1, -1}, {1, 1, 1});
    for (int q = 0; q < 20; ++q) {
      const Vec3 p = lmtest::random_in_box(rng, {-2, -2, -2}, {2, 2, 2});
      const double exact = std::sqrt(squared_distance_to_triangle(p, a, b, c));
      double sampled = INFINITY;
      const int n = 200;
      for (int i = 0; i <= n; ++i)
        for (int j = 0; i + j <= n; ++j) {
          const Vec3 s = a + (b - a) * (double(i) / n) + (c - a) * (double(j) / n);
          sampled = std::min(sampled, length(p - s));
        }
      const double resolution = 2.0 * std::max({length(b - a), length(c - a)}) / n;
      ASSERT_LE(exact, sampled + 1e-12) << "trial " << trial;
      ASSERT_GE(exact, sampled - resolution) << "trial " << trial;
    }
  }
  // A point straight above the interior: the plane distance.
  EXPECT_NEAR(squared_distance_to_triangle({0.2, 0.2, 0.7}, {0, 0, 0}, {1, 0, 0}, {0, 1, 0}), 0.49,
              1e-15);
  EXPECT_DOUBLE_EQ(distance_to_sphere_surface({0, 0, 3}, {0, 0, 0}, 2.0), 1.0);
  EXPECT_DOUBLE_EQ(distance_to_sphere_surface({0, 0.5, 0}, {0, 0, 0}, 2.0), 1.5);
}

// The front candidates (rows clipped to the half-space) are exactly the sphere's candidates that
// pass Psi's front test, for normals of every direction, axis-aligned ones and positions on
// lattice planes included.
TEST(Candidates, FrontCandidatesAreTheSpheresFrontPoints) {
  std::mt19937_64 rng(12);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (double kl : {std::sqrt(3.0) / 2.0, 1.5, 3.0}) {
    const Lattice lattice(0.1, kl);
    size_t visited = 0;
    for (int i = 0; i < 3000; ++i) {
      Vec3 p{u(rng) * 5, u(rng) * 5, u(rng) * 5};
      if (i % 7 == 0) p = lattice.point({i % 13, -i % 5, 3});  // exactly on lattice points
      Vec3 n = normalize(Vec3{u(rng), u(rng), u(rng)});
      if (i % 5 == 0) n = Vec3{0, 0, i % 2 ? 1.0 : -1.0};
      if (i % 5 == 1) n = Vec3{1, 0, 0};
      if (i % 5 == 2) n = normalize(Vec3{0.0, 1.0, 1e-12});
      std::vector<LatticeCoord> expected, got;
      for_each_candidate(nullptr, lattice, p,
                         [&](uint32_t, const LatticeCoord& k, const Vec3&, const Vec3& d) {
                           if (dot(n, d) >= 0.0) expected.push_back(k);
                         });
      for_each_front_candidate(lattice, p, n,
                               [&](const LatticeCoord& k, const Vec3&) { got.push_back(k); });
      ASSERT_EQ(got, expected) << "kl " << kl << " case " << i;
      visited += got.size();
    }
    EXPECT_GT(visited, 3000u);
  }
}

}  // namespace
// Psi's candidate buffer keeps every element through several growths past its inline capacity
// (a radius factor of 7 holds about 1,400 candidates against 320 inline); the second growth once
// copied from the block it had just freed.
TEST(InlineBuffer, KeepsEveryElementThroughRepeatedGrowth) {
  InlineBuffer<uint32_t, 4> buffer;
  for (uint32_t i = 0; i < 37; ++i) buffer.push_back(i * 7919u);
  ASSERT_EQ(buffer.size(), 37u);
  for (uint32_t i = 0; i < 37; ++i) EXPECT_EQ(buffer[i], i * 7919u) << i;
  EXPECT_EQ(buffer.span().size(), 37u);
}

}  // namespace lmm

namespace lmm {
namespace {

TEST(Lattice, AnAutoStepIsTheScenesDiagonalOver200AndScalesWithIt) {
  LightMeshSettings s;
  s.auto_step = true;
  Bounds3 b;
  b.extend({0, 0, 0});
  b.extend({300, 400, 0});  // diagonal 500
  EXPECT_DOUBLE_EQ(resolved_step(s, b), 500.0 / kAutoStepDivisor);
  EXPECT_DOUBLE_EQ(Lattice::for_scene(s, b).step(), 2.5);
  Bounds3 big;
  big.extend({0, 0, 0});
  big.extend({3000, 4000, 0});
  EXPECT_DOUBLE_EQ(Lattice::for_scene(s, big).step(), 10.0 * Lattice::for_scene(s, b).step());
  s.auto_step = false;
  EXPECT_EQ(Lattice::for_scene(s, big).step(), s.step);  // a given step is kept
  s.auto_step = true;
  EXPECT_EQ(resolved_step(s, Bounds3()), s.step);  // nothing to measure: the fixed default
}

}  // namespace
}  // namespace lmm
