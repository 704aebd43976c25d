// Psi's sphere query from the threads' cell cache (candidate_cells.h) against the walk it stands
// in for, and the shortcut of sets that hold one row of values.

#include "lightmesh/candidate_cells.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <map>
#include <random>
#include <string>
#include <tuple>
#include <vector>

#include "accel/ray_tracer.h"
#include "lightmesh/candidates.h"
#include "lightmesh/lattice_use.h"
#include "lightmesh/light_mesh.h"
#include "tests/lightmesh/psi_test_support.h"
#include "tests/lightmesh/test_scenes.h"

namespace lmm {
namespace {

using psitest::reference_scene;
using psitest::shading_points;
using psitest::ShadingPoint;

struct Visit {
  uint32_t index;
  Vec3 x, d;
};

bool same_bits(const Vec3& a, const Vec3& b) { return std::memcmp(&a, &b, sizeof a) == 0; }

// The walk's stored front points of P, in its order.
std::vector<Visit> walked(const SparseLattice& points, const Lattice& lattice, const Vec3& p,
                          const Vec3& normal, int64_t& inside) {
  std::vector<Visit> out;
  inside = 0;
  for_each_candidate(&points, lattice, p,
                     [&](uint32_t index, const LatticeCoord&, const Vec3& x, const Vec3& d) {
                       if (index == SparseLattice::kAbsent) return;
                       ++inside;
                       if (!(dot(normal, d) < 0.0)) out.push_back({index, x, d});
                     });
  return out;
}

std::vector<Visit> cached(uint64_t owner, const SparseLattice& points, const Lattice& lattice,
                          const Vec3& p, const Vec3& normal, int64_t& inside) {
  std::vector<Visit> out;
  inside = for_each_cached_front_candidate(owner, points, lattice, p, normal,
                                           [&](uint32_t index, const Vec3& x, const Vec3& d) {
                                             out.push_back({index, x, d});
                                           });
  return out;
}

// Positions where the cell's list is easy to get wrong: on lattice points, on cell faces and a
// rounding's width either side of them, as well as anywhere near the surfaces.
std::vector<Vec3> hard_positions(const Lattice& lattice, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::vector<Vec3> out;
  const double h = lattice.step();
  const Vec3& o = lattice.origin();
  for (int i = 0; i < 600; ++i) {
    Vec3 p = lmtest::random_in_box(rng, {-4.5, -4.5, -0.5}, {4.5, 4.5, 4.0});
    const int kind = i % 4;
    if (kind > 0) {
      const int axis = i % 3;
      const double on_face = o[axis] + h * std::round((p[axis] - o[axis]) / h);
      p[axis] = kind == 1 ? on_face : std::nextafter(on_face, kind == 2 ? -1e300 : 1e300);
    }
    out.push_back(p);
  }
  return out;
}

class CachedCandidates : public ::testing::TestWithParam<double> {};

TEST_P(CachedCandidates, VisitTheWalksStoredFrontPointsInItsOrderBitForBit) {
  const Scene scene = reference_scene();
  const Lattice lattice(0.15, GetParam());
  const LightMeshData data = LightMesh::find_points(scene, lattice);
  const uint64_t owner = CandidateCells::new_owner();
  const auto tracer = make_brute_force_tracer(scene);
  std::vector<Vec3> positions = hard_positions(lattice, 7);
  for (const ShadingPoint& s : shading_points(scene, *tracer, 300, 3))
    positions.push_back(s.sp.position);
  std::mt19937_64 rng(11);
  size_t served = 0, nonempty = 0;
  // Twice, the second time in the cache's state after the first: hits and misses both.
  for (int round = 0; round < 2; ++round) {
    for (const Vec3& p : positions) {
      const Vec3 normal = lmtest::random_unit(rng);
      int64_t inside_walk = 0, inside_cached = 0;
      const std::vector<Visit> want = walked(data.points, lattice, p, normal, inside_walk);
      const std::vector<Visit> got = cached(owner, data.points, lattice, p, normal, inside_cached);
      ASSERT_GE(inside_cached, 0) << "kl " << GetParam() << " should be served";
      ++served;
      nonempty += !want.empty();
      ASSERT_EQ(inside_cached, inside_walk);
      ASSERT_EQ(got.size(), want.size()) << p.x << " " << p.y << " " << p.z;
      for (size_t i = 0; i < want.size(); ++i) {
        ASSERT_EQ(got[i].index, want[i].index);
        ASSERT_TRUE(same_bits(got[i].x, want[i].x) && same_bits(got[i].d, want[i].d));
      }
    }
  }
  EXPECT_EQ(served, 2 * positions.size());
  EXPECT_GT(nonempty, positions.size() / 2);
}

INSTANTIATE_TEST_SUITE_P(RadiusFactors, CachedCandidates, ::testing::Values(1.0, 1.5, 2.0, 2.5));

TEST(CachedCandidates, OwnersKeepTheirOwnLists) {
  // Two meshes of the same lattice but different points, queried alternately at the same cells:
  // each must see its own points only.
  const Scene scene = reference_scene();
  const Lattice lattice(0.15, 1.5);
  const LightMeshData all = LightMesh::find_points(scene, lattice);
  std::vector<PointKey> half_keys;
  all.points.for_each_point([&](uint32_t index, const LatticeCoord& k) {
    if (index % 2 == 0) half_keys.push_back(point_key_of(k));
  });
  std::sort(half_keys.begin(), half_keys.end());
  const SparseLattice half(half_keys);
  const uint64_t owner_all = CandidateCells::new_owner(), owner_half = CandidateCells::new_owner();
  std::mt19937_64 rng(5);
  for (const Vec3& p : hard_positions(lattice, 9)) {
    const Vec3 normal = lmtest::random_unit(rng);
    for (int which = 0; which < 2; ++which) {
      const SparseLattice& points = which ? half : all.points;
      int64_t a = 0, b = 0;
      const std::vector<Visit> want = walked(points, lattice, p, normal, a);
      const std::vector<Visit> got =
          cached(which ? owner_half : owner_all, points, lattice, p, normal, b);
      ASSERT_EQ(got.size(), want.size());
      for (size_t i = 0; i < want.size(); ++i) ASSERT_EQ(got[i].index, want[i].index);
    }
  }
}

TEST(CachedCandidates, LeaveLargeRadiiAndFarPointsToTheWalk) {
  const Scene scene = reference_scene();
  const Lattice wide(0.3, 3.0);
  const LightMeshData data = LightMesh::find_points(scene, wide);
  const uint64_t owner = CandidateCells::new_owner();
  int64_t inside = 0;
  cached(owner, data.points, wide, {0, 0, 0.01}, {0, 0, 1}, inside);
  EXPECT_EQ(inside, -1);
  const Lattice lattice(0.15, 1.5);
  const LightMeshData near = LightMesh::find_points(scene, lattice);
  cached(owner + 1, near.points, lattice, {1e12, 0, 0}, {0, 0, 1}, inside);
  EXPECT_EQ(inside, -1);
  cached(owner + 1, near.points, lattice, {NAN, 0, 0}, {0, 0, 1}, inside);
  EXPECT_EQ(inside, -1);
}

// The view pass's recorder marks, from the cell lists and their mark words, the walk's front
// points with the OR of the direction bins of the shaded points that reach them, whatever the
// order of the shaded points and however often one recurs.
TEST(CachedCandidates, TheRecorderMarksTheWalksFrontPointsWithEveryBin) {
  const Scene scene = reference_scene();
  const Lattice lattice(0.15, 1.5);
  const auto tracer = make_brute_force_tracer(scene);
  struct Sample {
    Vec3 position, side_normal, shading_normal;
  };
  std::vector<Sample> samples;
  std::mt19937_64 rng(17);
  for (const ShadingPoint& s : shading_points(scene, *tracer, 400, 13)) {
    // Shading normals leaning every way, so the points of one cell get several bins.
    const Vec3 lean = normalize(s.side_normal + lmtest::random_unit(rng) * 0.8);
    samples.push_back({s.sp.position, s.side_normal, lean});
  }
  samples.push_back({{0.5, 0.5, 0.01}, {0, 0, 1}, {NAN, 0, 1}});  // no usable shading normal
  samples.push_back({{0.5, 0.5, 0.01}, {NAN, 0, 1}, {0, 0, 1}});  // nothing is in front
  std::map<PointKey, uint64_t> expected;
  for (const Sample& s : samples) {
    LatticeUse one(lattice, scene.lights);
    one.record(s.position, s.side_normal, s.shading_normal);
    const LatticeUse::Points p = one.take();
    std::vector<PointKey> walked_keys;
    for_each_front_candidate(
        lattice, s.position, s.side_normal,
        [&](const LatticeCoord& k, const Vec3&) { walked_keys.push_back(point_key_of(k)); });
    std::sort(walked_keys.begin(), walked_keys.end());
    ASSERT_EQ(p.points.point_count(), walked_keys.size());
    size_t i = 0;
    p.points.for_each_point([&](uint32_t index, const LatticeCoord& k) {
      EXPECT_EQ(point_key_of(k), walked_keys[i++]);
      expected[point_key_of(k)] |= p.directions[index];
    });
  }
  // All samples, twice, in two orders.
  LatticeUse use(lattice, scene.lights);
  for (int round = 0; round < 2; ++round) {
    for (const Sample& s : samples) use.record(s.position, s.side_normal, s.shading_normal);
    std::shuffle(samples.begin(), samples.end(), rng);
  }
  const LatticeUse::Points all = use.take();
  ASSERT_EQ(all.points.point_count(), expected.size());
  size_t mixed = 0;
  all.points.for_each_point([&](uint32_t index, const LatticeCoord& k) {
    ASSERT_EQ(all.directions[index], expected.at(point_key_of(k)));
    mixed += std::popcount(all.directions[index]) > 1;
  });
  EXPECT_GT(mixed, expected.size() / 10);
}

// A set whose front points all hold one row of values stops at its first proven survivor; the
// means must be the whole query's, bit for bit, in every value coding: the opaque scene's
// affine codes and the semitransparent one's decoded palette. The plain mean stops only where
// its means come out in float, which must then be the whole query's doubles rounded.
class AlikeSets : public ::testing::TestWithParam<std::tuple<bool, PsiWeight>> {};

TEST_P(AlikeSets, GiveTheWholeQuerysMeansBitForBit) {
  const auto [semitransparent, weight] = GetParam();
  const bool smooth = weight == PsiWeight::Smooth;
  Scene scene = reference_scene();
  if (!semitransparent)
    for (Material& m : scene.materials) m.kt = 0.0;
  const auto tracer = make_brute_force_tracer(scene);
  const LightMesh mesh =
      LightMesh::build(scene, Lattice(0.15, 1.5), StraightTransmittanceSource(scene, *tracer));
  std::vector<ShadingPoint> points = shading_points(scene, *tracer, 600, 21);
  const std::vector<ShadingPoint> tilted = shading_points(scene, *tracer, 200, 22, true);
  points.insert(points.end(), tilted.begin(), tilted.end());
  std::vector<double> shortcut(mesh.columns()), whole(mesh.columns()), unwritten(mesh.columns());
  InterpolationOptions in_double;
  in_double.weight = weight;
  InterpolationOptions full = in_double;
  full.shortcut_alike_sets = false;
  InterpolationOptions in_float = in_double;  // the means in float, an alike row as it is
  in_float.float_means = true;
  size_t alike = 0, mixed = 0, floats = 0;
  for (const ShadingPoint& p : points) {
    const InterpolationResult a =
        mesh.interpolate(p.sp, p.side_normal, *tracer, shortcut, in_double);
    const InterpolationResult b = mesh.interpolate(p.sp, p.side_normal, *tracer, whole, full);
    ASSERT_FALSE(b.alike);
    ASSERT_EQ(a.m == 0, b.m == 0);
    ASSERT_EQ(std::memcmp(shortcut.data(), whole.data(), whole.size() * sizeof(double)), 0)
        << "P = " << p.sp.position.x << " " << p.sp.position.y << " " << p.sp.position.z;
    if (!smooth) {
      ASSERT_FALSE(a.alike);  // its doubles would differ in the last bit
    }
    if (a.alike) {
      EXPECT_EQ(a.segment_tests, 0u);
    }
    std::fill(unwritten.begin(), unwritten.end(), -1.0);
    const InterpolationResult c =
        mesh.interpolate(p.sp, p.side_normal, *tracer, unwritten, in_float);
    if (smooth) {
      ASSERT_EQ(c.alike, a.alike);
      ASSERT_EQ(c.m, a.m);
    }
    ASSERT_EQ(c.m == 0, b.m == 0);
    if (c.alike) {
      ++alike;
      EXPECT_EQ(c.segment_tests, 0u);
      EXPECT_EQ(c.m, 1u);
    } else if (b.m > 1) {
      ++mixed;
    }
    if (c.float_means) {
      ++floats;
      for (size_t i = 0; i < whole.size(); ++i) ASSERT_EQ(c.float_means[i], float(whole[i]));
      EXPECT_EQ(unwritten[0], -1.0);  // the floats instead of the doubles
    } else {
      ASSERT_EQ(std::memcmp(unwritten.data(), whole.data(), whole.size() * sizeof(double)), 0);
    }
    EXPECT_EQ(a.float_means, nullptr);  // only when asked for
  }
  // Both codings (affine codes, a decoded palette) give their means in float wherever a
  // survivor weighs more than 0, which is nearly everywhere.
  EXPECT_GT(floats, points.size() / 2);
  // Both kinds of sets occur: most points are lit or in shadow throughout their sphere.
  EXPECT_GT(alike, points.size() / 3);
  EXPECT_GT(mixed, points.size() / 20);
}

INSTANTIATE_TEST_SUITE_P(CodingsAndWeights, AlikeSets,
                         ::testing::Combine(::testing::Values(false, true),
                                            ::testing::Values(PsiWeight::Smooth, PsiWeight::Mean)),
                         [](const auto& param_info) {
                           return std::string(std::get<0>(param_info.param) ? "Semitransparent"
                                                                            : "Opaque") +
                                  (std::get<1>(param_info.param) == PsiWeight::Smooth ? "Smooth"
                                                                                      : "Mean");
                         });

}  // namespace
}  // namespace lmm
