// Closed meshes are watertight for the tracer: a ray aimed exactly at a shared vertex or edge of
// a finely tessellated sphere hits it. Without Embree's robust mode 1,464 of these 130,050 rays
// slipped through (and a camera ray that does so shades the inside black, as on the close-up
// bench scene); with it 4 did, at the float rounding of a ray aimed at a rounded vertex.

#include <gtest/gtest.h>

#include <memory>

#include "accel/ray_tracer.h"
#include "core/shapes.h"

namespace lmm {
namespace {

TEST(Watertight, RaysThroughVerticesAndEdgesOfAClosedMeshHitIt) {
  Scene scene;
  scene.materials.push_back(Material{});
  TriangleMesh sphere = make_uv_sphere({0.3, -0.2, 0.1}, 1.0, 256, 128);
  scene.meshes.push_back(std::move(sphere));
  const auto tracer = make_embree_tracer(scene);
  const TriangleMesh& mesh = scene.meshes[0];
  const Vec3 centre{0.3, -0.2, 0.1};
  size_t rays = 0, missed = 0;
  // At each vertex, and at each edge midpoint of its first triangle, from several directions
  // that cross the surface there.
  for (size_t t = 0; t < mesh.triangle_count(); t += 3) {
    const uint32_t* i = &mesh.indices[3 * t];
    const Vec3 a = mesh.vertex(i[0]), b = mesh.vertex(i[1]);
    for (const Vec3& target : {a, (a + b) * 0.5}) {
      const Vec3 out = normalize(target - centre);
      for (const Vec3& tilt : {Vec3{0, 0, 0}, Vec3{0.31, 0.17, -0.23}, Vec3{-0.29, 0.41, 0.05}}) {
        const Vec3 from = target + normalize(out + tilt) * 3.0;
        Ray ray;
        ray.origin = from;
        ray.direction = normalize(target - from);
        ray.tmin = 0.0;
        ray.tmax = 10.0;
        ++rays;
        if (!tracer->intersect(ray).hit) ++missed;
      }
    }
  }
  EXPECT_GT(rays, 100000u);
  EXPECT_LE(missed, rays / 10000) << "of " << rays;
}

}  // namespace
}  // namespace lmm
