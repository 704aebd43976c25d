// The light mesh of a scene with instances: its needed points and sole surfaces are those of the
// scene flattened into copies, and its cache key covers every placement.

#include <gtest/gtest.h>

#include <algorithm>
#include <iterator>

#include "core/shapes.h"
#include "lightmesh/light_mesh_cache.h"
#include "lightmesh/needed_points.h"
#include "tests/lightmesh/test_scenes.h"

namespace lmm {
namespace {

// A floor and two prototypes placed three times each: a box (whose faces of two placements share
// planes with each other and the floor) and a smooth sphere, one placement of each mirrored.
Scene instanced_scene() {
  Scene scene;
  const uint32_t opaque = lmtest::add_material(scene, 0.0);
  const uint32_t glass = lmtest::add_material(scene, 0.5, 1.5);
  lmtest::add_quad(scene, {-4, -4, 0}, {8, 0, 0}, {0, 8, 0}, opaque);
  scene.prototypes.push_back(make_box({0, 0, 0}, {1, 1, 1}));
  scene.prototypes.push_back(make_uv_sphere({0, 0, 0}, 0.6, 16, 8));
  auto place = [&](uint32_t prototype, uint32_t material, const Transform& t) {
    scene.instances.push_back({"i", prototype, material, t, {}});
  };
  place(0, opaque, Transform::translate({-2, -2, 0}));
  place(0, glass, Transform::translate({-0.5, -2, 0}) * Transform::scale({-1, 1, 1}));
  place(0, opaque, Transform::translate({1, 1, 0}) * Transform::rotate({0, 0, 1}, 30));
  place(1, glass, Transform::translate({0, 1.5, 1.5}) * Transform::scale({1.5, 1, 0.7}));
  place(1, opaque, Transform::translate({2, -1, 0.7}) * Transform::rotate({1, 0, 0}, 20) *
                       Transform::scale({1, -1, 1}));
  place(1, glass, Transform::translate({-2, 2, 1}));
  lmtest::add_light(scene, {0.7, 0.9, 8.0});
  return scene;
}

TEST(InstancedLightMesh, NeededPointsAndSoleSurfacesAreThoseOfTheCopies) {
  const Scene scene = instanced_scene();
  Scene flat = scene;
  flatten_instances(flat);
  const Lattice lattice(0.15, 1.5);
  const NeededPoints a = find_needed_points(scene, lattice);
  const NeededPoints b = find_needed_points(flat, lattice);
  ASSERT_GT(a.keys.size(), 10000u);
  // Copies hold float-rounded corners, instances transform in double: a point within a rounding
  // error of the needed distance may go either way. Nearly every point is in both.
  std::vector<PointKey> common;
  std::set_intersection(a.keys.begin(), a.keys.end(), b.keys.begin(), b.keys.end(),
                        std::back_inserter(common));
  EXPECT_GE(double(common.size()), 0.9999 * double(std::max(a.keys.size(), b.keys.size())));
  // The same points have a sole surface, and the same kind of one (the plane through the floor
  // and the bottoms of the boxes is one group in both).
  size_t same = 0, with_sole = 0;
  for (PointKey key : common) {
    const size_t i = size_t(std::lower_bound(a.keys.begin(), a.keys.end(), key) - a.keys.begin());
    const size_t j = size_t(std::lower_bound(b.keys.begin(), b.keys.end(), key) - b.keys.begin());
    const bool sa = a.sole[i] != kNoSoleSurface, sb = b.sole[j] != kNoSoleSurface;
    with_sole += sa;
    if (sa != sb) continue;
    if (sa && (a.surfaces[a.sole[i]].kind != b.surfaces[b.sole[j]].kind ||
               std::abs(a.surfaces[a.sole[i]].offset - b.surfaces[b.sole[j]].offset) > 1e-6))
      continue;
    ++same;
  }
  EXPECT_GT(with_sole, common.size() / 4);
  EXPECT_GE(double(same), 0.999 * double(common.size()));
  EXPECT_EQ(a.surfaces.size(), b.surfaces.size());
}

TEST(InstancedLightMesh, CacheKeyCoversPrototypesAndPlacements) {
  Scene scene = instanced_scene();
  LightMeshSettings settings;
  settings.step = 0.2;
  const uint64_t base = light_mesh_key(scene, settings, "straight");
  auto changed = [&](auto&& edit) {
    const Scene saved = scene;
    edit();
    const uint64_t k = light_mesh_key(scene, settings, "straight");
    scene = saved;
    return k != base;
  };
  EXPECT_FALSE(changed([] {}));
  EXPECT_TRUE(changed([&] {
    scene.instances[2].object_to_world =
        Transform::translate({0, 0, 1e-9}) * scene.instances[2].object_to_world;
  }));
  EXPECT_TRUE(changed([&] { scene.instances[1].material = 0; }));
  EXPECT_TRUE(changed([&] { scene.instances[5].prototype = 0; }));
  EXPECT_TRUE(changed([&] { scene.instances.pop_back(); }));
  EXPECT_TRUE(changed([&] { scene.prototypes[1].positions()[7] += 1e-4f; }));
  EXPECT_TRUE(changed([&] { scene.materials[1].kt = 0.55; }));  // the glass instances'
  // The same triangles as copies are another key: the cache does not know they are equal.
  Scene flat = scene;
  flatten_instances(flat);
  EXPECT_NE(light_mesh_key(flat, settings, "straight"), base);
}

}  // namespace
}  // namespace lmm
