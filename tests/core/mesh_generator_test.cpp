// The close-up benchmark scene: 16 finely tessellated spheres that fill a 16:9 frame (the sphere
// field and the terrain are tested in mesh_loader_test.cpp).

#include <gtest/gtest.h>

#include <cmath>

#include "core/camera.h"
#include "apps/generate/mesh_generator.h"
#include "core/scene_loader.h"
#include "tests/core/scene_test_support.h"

namespace lmm {
namespace {

using namespace lmm::test;

// The generator's layout: 4 x 4 unit spheres, centres 2.2 apart, 0.25 above the floor.
Vec3 closeup_centre(int row, int col) { return {col * 2.2 - 3.3, 1.25, row * 2.2 - 3.3}; }

TEST(CloseUpSpheres, HitsTheTargetWithSixteenSpheresOnAWideFloor) {
  const TriangleMesh m = generate_closeup_spheres(1'000'000);
  EXPECT_NEAR(double(m.triangle_count()), 1e6, 0.02 * 1e6);
  ASSERT_TRUE(m.has_normals());
  ASSERT_EQ(m.normals.size(), 3 * m.vertex_count());
  for (const uint32_t i : m.indices) ASSERT_LT(i, m.vertex_count());
  // Every vertex but the floor's four lies on one of the 16 spheres (float positions).
  for (uint32_t i = 0; i + 4 < m.vertex_count(); ++i) {
    const Vec3 p = m.vertex(i);
    double nearest = 1e300;
    for (int row = 0; row < 4; ++row)
      for (int col = 0; col < 4; ++col)
        nearest = std::min(nearest, std::abs(length(p - closeup_centre(row, col)) - 1.0));
    ASSERT_LT(nearest, 1e-5) << "vertex " << i;
  }
  Bounds3 spheres, floor;
  for (uint32_t i = 0; i + 4 < m.vertex_count(); ++i) spheres.extend(m.vertex(i));
  for (uint32_t i = uint32_t(m.vertex_count()) - 4; i < m.vertex_count(); ++i)
    floor.extend(m.vertex(i));
  // The tessellation's vertices reach the spheres' extremes to within a slice's sag.
  EXPECT_NEAR(spheres.lo.x, -4.3, 1e-3);
  EXPECT_NEAR(spheres.hi.z, 4.3, 1e-3);
  EXPECT_NEAR(spheres.lo.y, 0.25, 1e-5);
  EXPECT_NEAR(spheres.hi.y, 2.25, 1e-5);
  EXPECT_EQ(floor.lo.y, 0.0);
  EXPECT_EQ(floor.hi.y, 0.0);
  EXPECT_NEAR(floor.hi.x, 100.0, 1e-5);
  // Fewer triangles scale the tessellation, not the layout.
  const TriangleMesh small = generate_closeup_spheres(20'000);
  EXPECT_NEAR(double(small.triangle_count()), 20'000.0, 0.05 * 20'000);
  EXPECT_THROW(generate_closeup_spheres(kMaxGeneratedTriangles + 1), UsageError);
  EXPECT_EQ(parse_generated_kind("closeup"), GeneratedKind::CloseUpSpheres);
  EXPECT_EQ(generated_kind_name(GeneratedKind::CloseUpSpheres), "closeup");
}

TEST(CloseUpSpheres, TheSceneFillsMostOfA16By9FrameWithSpheres) {
  TempDir tmp;
  const GeneratedScene g =
      write_generated_scene(tmp.path("gen"), GeneratedKind::CloseUpSpheres, 20'000, 8);
  const Scene scene = load_scene(g.scene_path);
  EXPECT_EQ(scene.triangle_count(), g.triangles);
  EXPECT_EQ(scene.lights.size(), 8u);
  // Framed on the spheres, not on the 200 x 200 floor.
  EXPECT_NEAR(scene.camera.look_at.x, 0.0, 0.01);
  EXPECT_NEAR(scene.camera.look_at.y, 1.25, 0.01);
  // The pixels whose camera ray meets a sphere (analytic spheres in place of the tessellated
  // ones, at the bench's 1080p aspect).
  Camera camera = scene.camera;
  camera.width = 160;
  camera.height = 90;
  const PinholeCamera pinhole(camera);
  int on_spheres = 0;
  for (int y = 0; y < camera.height; ++y)
    for (int x = 0; x < camera.width; ++x) {
      const Ray r = pinhole.ray(x + 0.5, y + 0.5);
      bool hit = false;
      for (int row = 0; row < 4 && !hit; ++row)
        for (int col = 0; col < 4 && !hit; ++col) {
          const Vec3 oc = r.origin - closeup_centre(row, col);
          const double b = dot(oc, r.direction), c = dot(oc, oc) - 1.0;
          hit = b * b - c >= 0.0 && -b + std::sqrt(b * b - c) > 0.0;
        }
      on_spheres += hit;
    }
  const double fraction = double(on_spheres) / (camera.width * camera.height);
  EXPECT_GT(fraction, 0.6) << "spheres cover " << fraction << " of the frame";
  // Every sphere centre is in view: a close-up of all sixteen, not of a few.
  const Vec3 forward = normalize(camera.look_at - camera.eye);
  const Vec3 right = normalize(cross(camera.up, forward)), up = cross(forward, right);
  const double t = std::tan(radians(0.5 * camera.vertical_fov_degrees));
  for (int row = 0; row < 4; ++row)
    for (int col = 0; col < 4; ++col) {
      const Vec3 d = closeup_centre(row, col) - camera.eye;
      EXPECT_LT(std::abs(dot(d, right) / dot(d, forward)), t * 16.0 / 9.0) << row << "," << col;
      EXPECT_LT(std::abs(dot(d, up) / dot(d, forward)), t) << row << "," << col;
    }
}

}  // namespace
}  // namespace lmm
