// The box hierarchy's shaft query: the exact hull test against samples of the hull, and the
// hierarchy's answer against testing every box.

#include "accel/box_hierarchy.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <vector>

namespace lmm {
namespace {

Vec3 uniform_in(std::mt19937_64& rng, const Vec3& lo, const Vec3& hi) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  return {lo.x + u(rng) * (hi.x - lo.x), lo.y + u(rng) * (hi.y - lo.y),
          lo.z + u(rng) * (hi.z - lo.z)};
}

Bounds3 random_box(std::mt19937_64& rng, double size) {
  const Vec3 c = uniform_in(rng, {-10, -10, -10}, {10, 10, 10});
  const Vec3 h = uniform_in(rng, {0, 0, 0}, {size, size, size});
  return {c - h, c + h};
}

bool inside(const Bounds3& b, const Vec3& p) {
  return p.x >= b.lo.x && p.x <= b.hi.x && p.y >= b.lo.y && p.y <= b.hi.y && p.z >= b.lo.z &&
         p.z <= b.hi.z;
}

TEST(BoxMeetsShaft, AgreesWithSamplesOfTheHull) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int met = 0, missed = 0;
  for (int trial = 0; trial < 400; ++trial) {
    const Bounds3 box = random_box(rng, 1.0);
    const Vec3 apex = uniform_in(rng, {-12, -12, -12}, {12, 12, 12});
    // A node near the hull: about half meet it.
    const Vec3 near = box.centre() + (apex - box.centre()) * u(rng) +
                      uniform_in(rng, {-2.5, -2.5, -2.5}, {2.5, 2.5, 2.5});
    const Vec3 half = uniform_in(rng, {0.1, 0.1, 0.1}, {1, 1, 1});
    const Bounds3 node{near - half, near + half};
    const bool meets = box_meets_shaft(node, box, apex);
    // A sample of the hull inside the node proves they meet.
    bool sampled = false;
    for (int s = 0; s < 4000 && !sampled; ++s) {
      const Vec3 x = uniform_in(rng, box.lo, box.hi);
      sampled = inside(node, x + (apex - x) * u(rng));
    }
    if (sampled) {
      EXPECT_TRUE(meets) << "trial " << trial;
    }
    // A node said to miss holds no point of the segments from the box to the apex.
    if (!meets) {
      for (int s = 0; s < 2000; ++s) {
        const Vec3 x = uniform_in(rng, box.lo, box.hi);
        for (int k = 0; k <= 50; ++k) {
          ASSERT_FALSE(inside(node, x + (apex - x) * (k / 50.0)));
        }
      }
      ++missed;
    } else {
      ++met;
    }
  }
  EXPECT_GT(met, 40);  // both answers were exercised
  EXPECT_GT(missed, 40);
}

TEST(BoxMeetsShaft, AnApexInsideOrTheBoxItselfMeets) {
  const Bounds3 node{{0, 0, 0}, {1, 1, 1}};
  EXPECT_TRUE(box_meets_shaft(node, {{5, 5, 5}, {6, 6, 6}}, {0.5, 0.5, 0.5}));
  EXPECT_TRUE(box_meets_shaft(node, {{0.9, 0.9, 0.9}, {3, 3, 3}}, {9, 9, 9}));
  EXPECT_FALSE(box_meets_shaft(node, {{5, 5, 5}, {6, 6, 6}}, {9, 5, 5}));
}

TEST(BoxHierarchy, FindsExactlyTheBoxesEveryBoxTestFinds) {
  std::mt19937_64 rng(11);
  std::vector<Bounds3> boxes;
  for (int i = 0; i < 5000; ++i) boxes.push_back(random_box(rng, 0.3));
  boxes.push_back(Bounds3{});  // empty: never found
  const BoxHierarchy hierarchy(boxes);
  EXPECT_EQ(hierarchy.box_count(), 5000u);
  std::vector<uint32_t> found(boxes.size());
  size_t total = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const Bounds3 box = random_box(rng, 0.5);
    const Vec3 apex = uniform_in(rng, {-15, -15, -15}, {15, 15, 15});
    const size_t n = hierarchy.boxes_in_shaft(box, apex, found);
    ASSERT_LE(n, found.size());
    std::vector<uint32_t> got(found.begin(), found.begin() + long(n)), want;
    for (uint32_t i = 0; i < boxes.size(); ++i)
      if (!boxes[i].empty() && box_meets_shaft(boxes[i], box, apex)) want.push_back(i);
    std::sort(got.begin(), got.end());
    // The hierarchy tests float boxes widened outwards: it may add a box touching the shaft
    // within float rounding, never lose one.
    EXPECT_TRUE(std::includes(got.begin(), got.end(), want.begin(), want.end()));
    EXPECT_LE(got.size(), want.size() + 1);
    total += want.size();
  }
  EXPECT_GT(total, 200u);
}

TEST(BoxHierarchy, ReportsOverflowPastTheSpaceGiven) {
  std::vector<Bounds3> boxes;
  for (int i = 0; i < 10; ++i) boxes.push_back({{double(i), 0, 0}, {i + 0.5, 1, 1}});
  const BoxHierarchy hierarchy(boxes);
  std::vector<uint32_t> found(3);
  EXPECT_EQ(hierarchy.boxes_in_shaft({{-1, 0, 0}, {0, 1, 1}}, {20, 0.5, 0.5}, found), 4u);
  std::vector<uint32_t> room(10);
  EXPECT_EQ(hierarchy.boxes_in_shaft({{-1, 0, 0}, {0, 1, 1}}, {20, 0.5, 0.5}, room), 10u);
  const BoxHierarchy none(std::vector<Bounds3>{});
  EXPECT_EQ(none.boxes_in_shaft({{-1, 0, 0}, {0, 1, 1}}, {20, 0.5, 0.5}, room), 0u);
}

// The hull of a cluster box and a group of lights holds every shaft from the box to one of
// them: its query finds all the shaft's boxes, which box_in_shaft() then picks out exactly.
TEST(BoxHierarchy, AHullHoldsTheBoxesOfEveryShaftInside) {
  std::mt19937_64 rng(23);
  std::vector<Bounds3> boxes;
  for (int i = 0; i < 3000; ++i) boxes.push_back(random_box(rng, 0.3));
  const BoxHierarchy hierarchy(boxes);
  std::vector<uint32_t> in_hull(boxes.size()), in_shaft(boxes.size());
  size_t shafts_found = 0, hulls_found = 0;
  for (int trial = 0; trial < 100; ++trial) {
    const Bounds3 box = random_box(rng, 0.5);
    const Bounds3 far = random_box(rng, 2.0);
    const size_t h = hierarchy.boxes_in_hull(box, far, in_hull);
    ASSERT_LE(h, in_hull.size());
    std::vector<uint32_t> hull(in_hull.begin(), in_hull.begin() + long(h));
    std::sort(hull.begin(), hull.end());
    hulls_found += h;
    for (int light = 0; light < 8; ++light) {
      const Vec3 apex = uniform_in(rng, far.lo, far.hi);
      const size_t n = hierarchy.boxes_in_shaft(box, apex, in_shaft);
      std::vector<uint32_t> shaft(in_shaft.begin(), in_shaft.begin() + long(n));
      std::sort(shaft.begin(), shaft.end());
      ASSERT_TRUE(std::includes(hull.begin(), hull.end(), shaft.begin(), shaft.end()))
          << "trial " << trial;
      std::vector<uint32_t> picked;
      for (uint32_t k : hull)
        if (hierarchy.box_in_shaft(k, box, apex)) picked.push_back(k);
      EXPECT_EQ(picked, shaft) << "trial " << trial;
      shafts_found += n;
    }
  }
  EXPECT_GT(shafts_found, 100u);
  EXPECT_GT(hulls_found, shafts_found / 8);  // the hulls are wider than their shafts
}

TEST(BoxMeetsHull, APointFarBoxIsTheShaft) {
  std::mt19937_64 rng(5);
  for (int trial = 0; trial < 2000; ++trial) {
    const Bounds3 box = random_box(rng, 1.0), node = random_box(rng, 1.0);
    const Vec3 apex = uniform_in(rng, {-12, -12, -12}, {12, 12, 12});
    EXPECT_EQ(box_meets_hull(node, box, {apex, apex}, 1e-9), box_meets_shaft(node, box, apex));
  }
  // A node between the two boxes meets their hull, one off to the side does not.
  const Bounds3 a{{0, 0, 0}, {1, 1, 1}}, b{{10, 0, 0}, {11, 1, 1}};
  EXPECT_TRUE(box_meets_hull({{5, 0.4, 0.4}, {5.2, 0.6, 0.6}}, a, b, 1e-6));
  EXPECT_FALSE(box_meets_hull({{5, 3, 0}, {5.2, 4, 1}}, a, b, 1e-6));
}

}  // namespace
}  // namespace lmm
