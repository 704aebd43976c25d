// "light_array" lights: a rectangle or disc of point lights expanded at load time.

#include "core/light_array.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "core/scene_loader.h"
#include "tests/core/scene_test_support.h"

namespace lmm {
namespace {

using namespace lmm::test;

std::string with_lights(const std::string& lights) {
  return scene_with("\"lights\": [" + lights + "]");
}

// The total intensity is split evenly, the lights sit at the cell centres of the grid over the
// rectangle, and their mean is the centre.
TEST(LightArray, RectangleIsAGridOfCellCentresSharingTheIntensity) {
  const Scene s = parse(with_lights(
      R"({"type": "light_array", "shape": "rectangle", "centre": [1, 10, 2],
          "edges": [[4, 0, 0], [0, 0, 2]], "count": [4, 2], "intensity": 80,
          "falloff": "none"}, {"position": [0, 5, 0]})"));
  ASSERT_EQ(s.lights.size(), 9u);
  Vec3 mean;
  for (size_t i = 0; i < 8; ++i) {
    EXPECT_EQ(s.lights[i].intensity, Rgb(10.0));
    EXPECT_EQ(s.lights[i].falloff, Falloff::None);
    mean += s.lights[i].position / 8.0;
  }
  EXPECT_NEAR(length(mean - Vec3{1, 10, 2}), 0.0, 1e-12);
  EXPECT_EQ(s.lights[0].position, Vec3(-0.5, 10, 1.5));  // corner (-1, 10, 1) + half a cell
  EXPECT_EQ(s.lights[7].position, Vec3(2.5, 10, 2.5));
  EXPECT_EQ(s.lights[8].position, Vec3(0, 5, 0));  // the point light after it keeps its place
}

// Rings of equal area: the lights are spread evenly over the disc (mean squared radius R^2 / 2,
// as for a uniform disc), all in its plane and within it.
TEST(LightArray, DiscSpreadsItsLightsEvenlyOverTheDisc) {
  const Scene s = parse(with_lights(
      R"({"type": "light_array", "shape": "disc", "centre": [0, 8, 0], "normal": [0, 1, 0],
          "radius": 2, "count": [16, 32], "intensity": [512, 0, 512]})"));
  ASSERT_EQ(s.lights.size(), 512u);
  double mean_r2 = 0.0;
  for (const PointLight& l : s.lights) {
    EXPECT_EQ(l.intensity, Rgb(1, 0, 1));
    EXPECT_NEAR(l.position.y, 8.0, 1e-12);
    const double r2 = l.position.x * l.position.x + l.position.z * l.position.z;
    EXPECT_LE(r2, 4.0 + 1e-12);
    mean_r2 += r2 / 512.0;
  }
  EXPECT_NEAR(mean_r2, 2.0, 1e-3);
}

// Jitter moves each light within its cell only, deterministically from the seed.
TEST(LightArray, JitterStaysInTheCellAndFollowsTheSeed) {
  LightArray a;
  a.centre = {0, 0, 0};
  a.u = {1, 0, 0};
  a.v = {0, 1, 0};
  a.count[0] = 10;
  a.count[1] = 10;
  a.jitter = 1.0;
  a.seed = 7;
  const auto first = expand_light_array(a);
  const auto again = expand_light_array(a);
  a.seed = 8;
  const auto other = expand_light_array(a);
  int moved = 0;
  for (int i = 0; i < 10; ++i)
    for (int j = 0; j < 10; ++j) {
      const Vec3 p = first[size_t(i * 10 + j)].position;
      EXPECT_EQ(p, again[size_t(i * 10 + j)].position);
      moved += p != other[size_t(i * 10 + j)].position;
      EXPECT_GE(p.x + 0.5, i / 10.0);
      EXPECT_LE(p.x + 0.5, (i + 1) / 10.0);
      EXPECT_GE(p.y + 0.5, j / 10.0);
      EXPECT_LE(p.y + 0.5, (j + 1) / 10.0);
    }
  EXPECT_EQ(moved, 100);
}

// The paper's many-light scenes are one light_array each: exactly the lights the explicit list
// held (written out by the formula of scenes/paper/make_many_light_scenes.py), bit for bit.
TEST(LightArray, ManyLightPaperScenesHoldTheExplicitGrid) {
  for (int n : {8, 16}) {
    const std::string file = std::string(LMM_SOURCE_DIR) + "/scenes/paper/spheres_" +
                             std::to_string(n * n) + "_lights.json";
    const Scene s = load_scene(file);
    ASSERT_EQ(s.lights.size(), size_t(n * n)) << file;
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) {
        const PointLight& l = s.lights[size_t(i * n + j)];
        EXPECT_EQ(l.position, Vec3(-2.0 + 4.0 * (i + 0.5) / n, 10, 2.0 + 4.0 * (j + 0.5) / n));
        EXPECT_EQ(l.intensity, Rgb(120.0 / (n * n)));
        EXPECT_EQ(l.falloff, Falloff::InverseSquare);
      }
  }
}

TEST(LightArray, BadArraysAreLocatedErrors) {
  const std::string base = R"({"type": "light_array", "centre": [0, 5, 0], )";
  std::string t = with_lights(base + R"("shape": "square", "count": [2, 2]})");
  expect_error(t, "unknown light_array shape 'square'", "\"square\"");
  t = with_lights(base +
                  R"("shape": "rectangle", "edges": [[1, 0, 0], [2, 0, 0]], "count": [2, 2]})");
  expect_error(t, "are parallel", "[[1, 0, 0]");
  t = with_lights(base +
                  R"("shape": "rectangle", "edges": [[1, 0, 0], [0, 0, 1]], "count": [0, 2]})");
  expect_error(t, "'count' entries must be in [1, 65536]", "0, 2]");
  t = with_lights(
      base + R"("shape": "rectangle", "edges": [[1, 0, 0], [0, 0, 1]], "count": [1000, 1000]})");
  expect_error(t, "at most 65536 lights", "[1000, 1000]");
  t = with_lights(base + R"("shape": "disc", "normal": [0, -0, 0], "radius": 1, "count": [2, 2]})");
  expect_error(t, "'normal' must be a finite, nonzero vector", "[0, -0, 0]");
  t = with_lights(base + R"("shape": "disc", "normal": [0, 1, 0], "radius": -1, "count": [2, 2]})");
  expect_error(t, "'radius' must be > 0", "-1");
  t = with_lights(
      base + R"("shape": "disc", "normal": [0, 1, 0], "radius": 1, "count": [2, 2], "jitter": 2})");
  expect_error(t, "'jitter' must be in [0, 1]", "2}");
  t = with_lights(
      base + R"("shape": "disc", "normal": [0, 1, 0], "radius": 1, "count": [2, 2], "size": 2})");
  expect_error(t, "unknown key 'size'", "\"size\"");
  t = with_lights(R"({"type": "spot", "position": [0, 1, 0]})");
  expect_error(t, "unknown light type 'spot'", "\"spot\"");
}

// The scene's "falloff" is the default of every light and light array without its own; a light's
// own value wins, and a bad scene-level value is located like any other.
TEST(LightArray, SceneLevelFalloffIsEveryLightsDefault) {
  const std::string lights = R"("lights": [
      {"type": "light_array", "shape": "rectangle", "centre": [0, 10, 0],
       "edges": [[1, 0, 0], [0, 0, 1]], "count": [2, 1]},
      {"position": [0, 5, 0]}, {"position": [0, 6, 0], "falloff": "inverse_square"}])";
  const Scene scene_default = parse(scene_with(R"("falloff": "none",)" + lights));
  ASSERT_EQ(scene_default.lights.size(), 4u);
  for (size_t i = 0; i < 3; ++i) EXPECT_EQ(scene_default.lights[i].falloff, Falloff::None) << i;
  EXPECT_EQ(scene_default.lights[3].falloff, Falloff::InverseSquare);
  const Scene without = parse(scene_with(lights));
  for (const PointLight& l : without.lights) EXPECT_EQ(l.falloff, Falloff::InverseSquare);
  const std::string bad = scene_with(R"("falloff": "linear",)" + lights);
  expect_error(bad, "unknown falloff 'linear'", "\"linear\"");
}

}  // namespace
}  // namespace lmm
