// Vector math, Snell's law, the camera convention and error formatting.

#include "core/math.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <utility>

#include "core/camera.h"
#include "core/error.h"
#include "core/scene.h"

namespace lmm {
namespace {

TEST(Math, Vec3IndexNamesTheAxes) {
  Vec3 v{1.5, -2.0, 3.25};
  const Vec3& read = v;
  EXPECT_EQ(read[0], 1.5);
  EXPECT_EQ(read[1], -2.0);
  EXPECT_EQ(read[2], 3.25);
  v[0] = 7.0;
  v[1] += 1.0;
  v[2] *= 2.0;
  EXPECT_EQ(v, (Vec3{7.0, -1.0, 6.5}));
  constexpr Vec3 fixed{4, 5, 6};
  static_assert(fixed[0] == 4 && fixed[1] == 5 && fixed[2] == 6);
}

TEST(Math, RefractObeysSnellsLaw) {
  const Vec3 n{0, 1, 0};
  for (double deg = 0; deg < 89; deg += 7) {
    const double a = radians(deg);
    const Vec3 d{std::sin(a), -std::cos(a), 0};
    Vec3 t;
    ASSERT_TRUE(refract(d, n, 1.0 / 1.5, t));
    EXPECT_NEAR(length(t), 1.0, 1e-12);
    EXPECT_NEAR(std::sin(a), 1.5 * t.x, 1e-12);  // n1 sin(theta_i) = n2 sin(theta_t)
    EXPECT_LT(t.y, 0.0);
  }
}

TEST(Math, RefractWithEtaOneIsStraight) {
  const Vec3 d = normalize(Vec3{0.3, -1, 0.2});
  Vec3 t;
  ASSERT_TRUE(refract(d, {0, 1, 0}, 1.0, t));
  EXPECT_NEAR(length(t - d), 0.0, 1e-12);
}

TEST(Math, ReflectKeepsTangentAndFlipsNormalComponent) {
  const Vec3 r = reflect({1, -2, 3}, {0, 1, 0});
  EXPECT_EQ(r, (Vec3{1, 2, 3}));
}

TEST(Math, OrthonormalBasisIsOrthonormal) {
  for (const Vec3& n :
       {Vec3{0, 0, 1}, Vec3{0, 0, -1}, normalize(Vec3{1, 2, 3}), normalize(Vec3{-1e-9, 1, 0})}) {
    Vec3 t, b;
    orthonormal_basis(n, t, b);
    EXPECT_NEAR(dot(t, n), 0, 1e-12);
    EXPECT_NEAR(dot(b, n), 0, 1e-12);
    EXPECT_NEAR(dot(t, b), 0, 1e-12);
    EXPECT_NEAR(length(t), 1, 1e-12);
    EXPECT_NEAR(length(b), 1, 1e-12);
  }
}

TEST(Camera, PlusXIsRightAndRowZeroIsTop) {
  Camera c;
  c.eye = {0, 0, 0};
  c.look_at = {0, 0, 1};
  c.width = 100;
  c.height = 50;
  const PinholeCamera cam(c);
  EXPECT_GT(cam.ray(99.5, 25).direction.x, 0.0);
  EXPECT_LT(cam.ray(0.5, 25).direction.x, 0.0);
  EXPECT_GT(cam.ray(50, 0.5).direction.y, 0.0);
  const Ray centre = cam.ray(50, 25);
  EXPECT_NEAR(centre.direction.z, 1.0, 1e-12);
  // The vertical field of view spans the image height.
  const Ray top = cam.ray(50, 0);
  EXPECT_NEAR(std::atan2(top.direction.y, top.direction.z), radians(20.0), 1e-12);
}

TEST(Camera, StratifiedSamplesAreCellCentres) {
  double dx, dy;
  stratified_sample_offset(0, 1, dx, dy);
  EXPECT_EQ(dx, 0.5);
  EXPECT_EQ(dy, 0.5);
  double sx = 0, sy = 0;
  for (int k = 0; k < 16; ++k) {
    stratified_sample_offset(k, 16, dx, dy);
    EXPECT_EQ(std::fmod(dx * 4, 1.0), 0.5);
    sx += dx, sy += dy;
  }
  EXPECT_DOUBLE_EQ(sx / 16, 0.5);
  EXPECT_DOUBLE_EQ(sy / 16, 0.5);
}

TEST(Surface, SpawnPointIsOffsetRelativeToScale) {
  for (double scale : {1e-3, 1.0, 1e3}) {
    SurfacePoint sp;
    sp.position = Vec3{1, 2, 3} * scale;
    sp.geometric_normal = {0, 1, 0};
    sp.error_scale = 3 * scale;
    const Vec3 up = sp.spawn_point({0, 1, 0});
    const Vec3 down = sp.spawn_point({0.3, -1, 0});
    EXPECT_GT(up.y, sp.position.y);
    EXPECT_LT(down.y, sp.position.y);
    EXPECT_NEAR((up.y - sp.position.y) / scale, 3 * kRelativeSpawnOffset, 1e-12);
  }
}

TEST(Errors, SceneErrorNamesFileLineAndColumn) {
  const SceneError e({"scenes/a.json", 12, 7}, "radius must be positive, found -1");
  EXPECT_STREQ(e.what(), "scenes/a.json:12:7: error: radius must be positive, found -1");
  EXPECT_EQ(SceneError({}, "x").what(), std::string("error: x"));
  EXPECT_EQ(SourceLocation({"f.ply", 0, 0}).to_string(), "f.ply");
}

}  // namespace
// OpenEXR's worldToCamera and worldToNDC (row vectors, p' = p M): the eye is the camera frame's
// origin, a point on the view axis has x = y = 0 and z = its distance, and a point along the ray
// of image position (px, py) lands on NDC (px / width, py / height) after the divide by w.
TEST(PinholeCameraMatrices, InvertTheCameraRays) {
  Camera c;
  c.eye = {1, 6, -12};
  c.look_at = {0, 1, 0.5};
  c.vertical_fov_degrees = 35;
  c.width = 320;
  c.height = 200;
  const PinholeCamera camera(c);
  const auto apply = [](const std::array<double, 16>& m, const Vec3& p, double out[4]) {
    for (int col = 0; col < 4; ++col)
      out[col] = p.x * m[col] + p.y * m[4 + col] + p.z * m[8 + col] + m[12 + col];
  };
  double q[4];
  apply(camera.world_to_camera(), c.eye, q);
  EXPECT_NEAR(q[0], 0.0, 1e-12);
  EXPECT_NEAR(q[1], 0.0, 1e-12);
  EXPECT_NEAR(q[2], 0.0, 1e-12);
  const Vec3 ahead = c.eye + normalize(c.look_at - c.eye) * 5.0;
  apply(camera.world_to_camera(), ahead, q);
  EXPECT_NEAR(q[0], 0.0, 1e-12);
  EXPECT_NEAR(q[1], 0.0, 1e-12);
  EXPECT_NEAR(q[2], 5.0, 1e-12);
  for (const auto& [px, py] : {std::pair{0.0, 0.0}, {320.0, 200.0}, {17.5, 150.25}, {300.0, 3.0}}) {
    const Ray r = camera.ray(px, py);
    apply(camera.world_to_ndc(), r.at(7.3), q);
    EXPECT_NEAR(q[0] / q[3], px / 320.0, 1e-12) << px << " " << py;
    EXPECT_NEAR(q[1] / q[3], py / 200.0, 1e-12) << px << " " << py;
  }
  // Up in the world is up in the image: a point above the look-at point has a smaller NDC y.
  apply(camera.world_to_ndc(), c.look_at + Vec3{0, 1, 0}, q);
  EXPECT_LT(q[1] / q[3], 0.5);
}

}  // namespace lmm
