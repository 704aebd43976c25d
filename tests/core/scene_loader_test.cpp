#include "core/scene_loader.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "core/mesh_io.h"
#include "core/obj_scene.h"
#include "core/shapes.h"
#include "core/transform.h"

namespace lmm {
namespace {

namespace fs = std::filesystem;

// A fresh directory per test, removed afterwards.
class TempDir {
 public:
  TempDir() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    path_ = fs::temp_directory_path() / ("lmm_scene_" + std::string(info->test_suite_name()) + "_" +
                                         info->name() + "_" + std::to_string(::getpid()));
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~TempDir() { fs::remove_all(path_); }
  std::string dir() const { return path_.string(); }
  std::string write(const std::string& name, const std::string& text) const {
    std::ofstream(path_ / name, std::ios::binary) << text;
    return (path_ / name).string();
  }

 private:
  fs::path path_;
};

// Line 1 holds the format and camera; `members` start on line 2, column 1.
std::string scene_with(const std::string& members) {
  return "{\"format\": 1, \"camera\": {\"eye\": [0, 0, -5], \"look_at\": [0, 0, 0]},\n" + members +
         "\n}";
}

const std::string kWhite = R"("materials": {"white": {}, "glass": {"kt": 0.5}},)";

Scene parse(const std::string& text, const std::string& base_dir = ".",
            const SceneLoadOptions& options = {}) {
  return parse_scene(text, "test.json", base_dir, options);
}

// The line and column of the first occurrence of `marker` in `text`: where an error must point.
std::pair<int, int> locate(const std::string& text, const std::string& marker) {
  const size_t at = text.find(marker);
  EXPECT_NE(at, std::string::npos) << "marker " << marker << " not in\n" << text;
  if (at == std::string::npos) return {0, 0};
  const size_t line_start =
      text.rfind('\n', at) == std::string::npos ? 0 : text.rfind('\n', at) + 1;
  const int line =
      1 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<long>(at), '\n'));
  return {line, static_cast<int>(at - line_start) + 1};
}

// Parsing `text` must fail with a message containing `message`, located at `marker`.
void expect_error(const std::string& text, const std::string& message, const std::string& marker,
                  const std::string& base_dir = ".", const SceneLoadOptions& options = {}) {
  const auto [line, column] = locate(text, marker);
  try {
    parse(text, base_dir, options);
    ADD_FAILURE() << "no error for:\n" << text;
  } catch (const SceneError& e) {
    EXPECT_NE(e.message().find(message), std::string::npos)
        << "message: " << e.message() << "\nwanted: " << message;
    EXPECT_EQ(e.where().line, line) << e.what() << "\nwanted at: " << marker;
    EXPECT_EQ(e.where().column, column) << e.what() << "\nwanted at: " << marker;
  }
}

const char* kPaperScene = R"({
  "format": 1,
  "name": "spheres",
  "camera": {"eye": [0, 6, -12], "look_at": [0, 1, 0], "up": [0, 1, 0],
             "fov": 40, "resolution": [800, 600]},
  "lights": [{"position": [0, 10, 4], "intensity": 120, "falloff": "inverse_square"},
             {"position": [1, 2, 3], "intensity": [1, 2, 3], "falloff": "none"}],
  "materials": {
    "white": {"colour": [1, 1, 1], "kd": 0.8},
    "glass": {"colour": [1, 0.5, 1], "kd": 0.1, "ks": 0.4, "exponent": 80, "kr": 0.1,
              "kt": 0.6, "eta": 1.5}
  },
  "shapes": [
    {"type": "box", "min": [-6, -0.5, -6], "max": [6, 0, 6], "material": "white"},
    {"type": "sphere", "centre": [2, 2, 0], "radius": 2, "material": "glass"},
    {"type": "sphere", "centre": [-2, 1, 0], "radius": 1, "material": "white"},
    {"type": "quad", "corner": [0, 0, 0], "edge1": [1, 0, 0], "edge2": [0, 0, 1],
     "material": "white"}
  ],
  "render": {"max_depth": 7, "min_weight": 0.01, "spp": 4,
             "background": [0.1, 0.2, 0.3], "ambient": [0.05, 0.05, 0.05]},
  "light_mesh": {"step": 0.05, "radius_factor": 2}
})";

TEST(SceneLoader, PaperSceneFieldsParseToTheRightNumbers) {
  const Scene s = parse(kPaperScene);
  EXPECT_EQ(s.name, "spheres");
  EXPECT_EQ(s.source_path, "test.json");
  EXPECT_EQ(s.camera.eye, Vec3(0, 6, -12));
  EXPECT_EQ(s.camera.look_at, Vec3(0, 1, 0));
  EXPECT_EQ(s.camera.vertical_fov_degrees, 40.0);
  EXPECT_EQ(s.camera.width, 800);
  EXPECT_EQ(s.camera.height, 600);
  ASSERT_EQ(s.lights.size(), 2u);
  EXPECT_EQ(s.lights[0].position, Vec3(0, 10, 4));
  EXPECT_EQ(s.lights[0].intensity, Rgb(120.0));
  EXPECT_EQ(s.lights[0].falloff, Falloff::InverseSquare);
  EXPECT_EQ(s.lights[1].intensity, Rgb(1, 2, 3));
  EXPECT_EQ(s.lights[1].falloff, Falloff::None);
  ASSERT_EQ(s.materials.size(), 2u);
  const Material& glass = s.materials[1];
  EXPECT_EQ(glass.name, "glass");
  EXPECT_EQ(glass.colour, Rgb(1, 0.5, 1));
  EXPECT_EQ(glass.kd, 0.1);
  EXPECT_EQ(glass.ks, 0.4);
  EXPECT_EQ(glass.exponent, 80.0);
  EXPECT_EQ(glass.kr, 0.1);
  EXPECT_EQ(glass.kt, 0.6);
  EXPECT_EQ(glass.eta, 1.5);
  EXPECT_EQ(s.materials[0].kd, 0.8);
  EXPECT_EQ(s.materials[0].ks, 0.0);
  ASSERT_EQ(s.spheres.size(), 2u);
  EXPECT_EQ(s.spheres[0].centre, Vec3(2, 2, 0));
  EXPECT_EQ(s.spheres[0].radius, 2.0);
  EXPECT_EQ(s.spheres[0].material, 1u);
  EXPECT_EQ(s.spheres[1].material, 0u);
  EXPECT_EQ(s.spheres[0].where.line, 15);
  EXPECT_EQ(s.spheres[0].where.column, 5);
  ASSERT_EQ(s.meshes.size(), 2u);
  EXPECT_EQ(s.meshes[0].triangle_count(), 12u);
  EXPECT_EQ(s.meshes[0].vertex_count, 8u);
  EXPECT_EQ(s.meshes[0].positions.size(), 8u * 3 + 1);
  EXPECT_FALSE(s.meshes[0].has_normals());
  EXPECT_EQ(s.meshes[1].triangle_count(), 2u);
  EXPECT_EQ(s.render.max_depth, 7);
  EXPECT_EQ(s.render.min_weight, 0.01);
  EXPECT_EQ(s.render.samples_per_pixel, 4);
  EXPECT_EQ(s.render.background, Rgb(0.1, 0.2, 0.3));
  EXPECT_EQ(s.render.ambient, Rgb(0.05));
  EXPECT_EQ(s.light_mesh.step, 0.05);
  EXPECT_EQ(s.light_mesh.radius_factor, 2.0);
  EXPECT_EQ(s.bounds().lo, Vec3(-6, -0.5, -6));
  EXPECT_EQ(s.bounds().hi, Vec3(6, 4, 6));
}

TEST(SceneLoader, DefaultsFollowTheFormat) {
  const Scene s = parse_scene(scene_with(R"("comment": "nothing else")"), "dir/my_scene.json", ".");
  EXPECT_EQ(s.name, "my_scene");
  const Camera defaults;
  EXPECT_EQ(s.camera.up, defaults.up);
  EXPECT_EQ(s.camera.vertical_fov_degrees, 40.0);
  EXPECT_EQ(s.camera.width, 800);
  EXPECT_EQ(s.camera.height, 600);
  EXPECT_TRUE(s.lights.empty());
  EXPECT_EQ(s.render.max_depth, 5);
  EXPECT_EQ(s.render.samples_per_pixel, 1);
  EXPECT_EQ(s.light_mesh.step, 0.15);
  EXPECT_EQ(s.light_mesh.radius_factor, 1.5);
  const Scene lit = parse(scene_with(R"("lights": [{"position": [1, 2, 3]}])"));
  EXPECT_EQ(lit.lights[0].intensity, Rgb(1.0));
  EXPECT_EQ(lit.lights[0].falloff, Falloff::InverseSquare);
}

TEST(SceneLoader, CommentsAndShapeNamesAreAccepted) {
  const Scene s = parse(
      scene_with(R"("materials": {"comment": "a note", "white": {"comment": "matte", "kd": 0.5}},
    "lights": [{"comment": "key", "position": [0, 1, 0]}],
    "shapes": [{"comment": "floor", "type": "box", "name": "floor", "min": [0, 0, 0], "max": [1, 1, 1], "material": "white",
                "transform": [{"comment": "up", "translate": [0, 1, 0]}]}],
    "render": {"comment": "fast"}, "light_mesh": {"comment": "coarse"})"));
  ASSERT_EQ(s.materials.size(), 1u);
  EXPECT_EQ(s.materials[0].kd, 0.5);
  EXPECT_EQ(s.meshes[0].name, "floor");
  EXPECT_EQ(s.meshes[0].vertex(0), Vec3(0, 1, 0));
  expect_error(scene_with(R"("render": {"comment": 3})"),
               "expected a string for 'comment', found number 3", "3}");
}

TEST(SceneLoader, FormatVersionIsChecked) {
  expect_error(R"({"camera": {}})", "missing key 'format' in the scene", "{");
  expect_error(R"({"format": 2})", "unsupported scene format 2 (this lmm reads format 1)", "2");
  expect_error(R"({"format": "1"})", "expected an integer for 'format', found string \"1\"",
               "\"1\"");
  expect_error("[1]", "expected an object for the scene, found array [1]", "[");
}

TEST(SceneLoader, UnknownKeysSuggestTheClosestKnownKey) {
  expect_error(
      scene_with(kWhite +
                 "\n\"shapes\": [{\"type\": \"sphere\", \"centre\": [0, 0, 0], \"radious\": 1}]"),
      "unknown key 'radious' in sphere (did you mean 'radius'?)", "\"radious\"");
  expect_error(scene_with(R"("shape": [])"),
               "unknown key 'shape' in the scene (did you mean 'shapes'?)", "\"shape\"");
  expect_error(scene_with(R"("materials": {"m": {"color": [1, 1, 1]}})"),
               "unknown key 'color' in material \"m\" (did you mean 'colour'?)", "\"color\"");
  expect_error(scene_with(R"("render": {"sp": 4})"),
               "unknown key 'sp' in render (did you mean 'spp'?)", "\"sp\"");
}

// One shape on line 3 of a scene with materials "white" and "glass".
std::string one_shape(const std::string& shape) {
  return scene_with(kWhite + "\n\"shapes\": [" + shape + "]");
}

TEST(SceneLoader, ShapeErrorsPointAtTheOffendingValue) {
  std::string text =
      one_shape(R"({"type": "sphere", "centre": [0, 0, 0], "radius": "abc", "material": "white"})");
  expect_error(text, "expected a number for 'radius', found string \"abc\"", "\"abc\"");
  text = one_shape(R"({"type": "sphere", "centre": [0, 0, 0], "radius": -1, "material": "white"})");
  expect_error(text, "'radius' must be > 0, found -1", "-1");
  text = one_shape(R"({"type": "sphere", "centre": [0, 0, 0], "radius": 0, "material": "white"})");
  expect_error(text, "'radius' must be > 0, found 0", "0, \"material\"");
  text = one_shape(R"({"type": "sphere", "centre": [0, 0], "radius": 1, "material": "white"})");
  expect_error(text, "expected an array of 3 numbers [x, y, z] for 'centre', found array [0, 0]",
               "[0, 0]");
  text = one_shape(R"({"type": "sphere", "centre": [0, 0, 0], "radius": 1, "material": "glas"})");
  expect_error(text, "unknown material \"glas\" (did you mean \"glass\"?)", "\"glas\"");
  text = one_shape(R"({"type": "sphere", "centre": [0, 0, 0], "radius": 1})");
  expect_error(text, "missing key 'material' in sphere", "{\"type\"");
  text = one_shape(R"({"type": "spere"})");
  expect_error(text, "unknown shape type \"spere\" (did you mean \"sphere\"?)", "\"spere\"");
  text = one_shape(R"({"centre": [0, 0, 0]})");
  expect_error(text, "missing key 'type' in shape", "{\"centre\"");
  text = one_shape(R"({"type": "box", "min": [0, 0, 0], "max": [1, 0, 1], "material": "white"})");
  expect_error(text, "degenerate box: max.y = 0 is not greater than min.y = 0", "0, 1]");
  text = one_shape(
      R"({"type": "quad", "corner": [0, 0, 0], "edge1": [1, 0, 0], "edge2": [2, 0, 0], "material": "white"})");
  expect_error(text, "degenerate quad: 'edge1' [1, 0, 0] and 'edge2' [2, 0, 0] are parallel",
               "[2, 0, 0]");
  text = one_shape(
      R"({"type": "quad", "corner": [1, 0, 0], "edge1": [0, 0, 0], "edge2": [2, 0, 0], "material": "white"})");
  expect_error(text, "degenerate quad: 'edge1' has zero length", "[0, 0, 0], \"edge2\"");
  text = one_shape(
      R"({"type": "sphere", "centre": [0, 0, 0], "radius": 1, "material": "white", "name": "s"})");
  expect_error(text, "unknown key 'name' in sphere", "\"name\"");
}

TEST(SceneLoader, MaterialErrors) {
  const auto material = [](const std::string& body) {
    return scene_with(R"("materials": {"m": {)" + body + "}}");
  };
  expect_error(material(R"("kd": -0.5)"), "'kd' must be >= 0, found -0.5", "-0.5");
  expect_error(material(R"("ks": -1)"), "'ks' must be >= 0, found -1", "-1");
  expect_error(material(R"("kr": -1)"), "'kr' must be >= 0, found -1", "-1");
  expect_error(material(R"("kt": -0.1)"), "'kt' must be in [0, 1], found -0.1", "-0.1");
  expect_error(material(R"("kt": 1.5)"), "'kt' must be in [0, 1], found 1.5", "1.5");
  expect_error(material(R"("eta": 0)"), "'eta' must be > 0, found 0", "0}");
  expect_error(material(R"("exponent": -3)"), "'exponent' must be > 0, found -3", "-3");
  expect_error(material(R"("colour": [1, -0.5, 1])"), "'colour[1]' must be >= 0, found -0.5",
               "-0.5");
  expect_error(material(R"("kd": "high")"), "expected a number for 'kd', found string \"high\"",
               "\"high\"");
  expect_error(scene_with(R"("materials": {"": {}})"), "a material name must not be empty", "\"\"");
  expect_error(scene_with(R"("materials": [])"),
               "expected an object (name -> material) for 'materials'", "[]");
}

TEST(SceneLoader, CameraErrors) {
  const auto camera = [](const std::string& body) {
    return "{\"format\": 1,\n\"camera\": {" + body + "}}";
  };
  const std::string base = R"("eye": [0, 0, -5], "look_at": [0, 0, 0], )";
  expect_error(camera(base + R"("resolution": [0, 600])"),
               "the width in 'resolution' must be > 0, found [0, 600]", "0, 600");
  expect_error(camera(base + R"("resolution": [800, -1])"),
               "the height in 'resolution' must be > 0, found [800, -1]", "-1");
  expect_error(camera(base + R"("resolution": [800.5, 600])"),
               "expected an integer for 'resolution[0]', found number 800.5", "800.5");
  expect_error(camera(base + R"("resolution": [800])"),
               "expected [width, height] for 'resolution', found array [800]", "[800]");
  expect_error(camera(base + R"("fov": 180)"), "'fov' must be in (0, 180) degrees, found 180",
               "180");
  expect_error(camera(base + R"("fov": 0)"), "'fov' must be in (0, 180) degrees, found 0", "0}");
  expect_error(camera(base + R"("up": [0, 0, 2])"),
               "'up' [0, 0, 2] is parallel to the view direction", "[0, 0, 2]");
  expect_error(camera(R"("eye": [0, 5, 0], "look_at": [0, 0, 0])"),
               "the default 'up' [0, 1, 0] is parallel to the view direction", "{\"eye\"");
  expect_error(camera(R"("eye": [1, 2, 3], "look_at": [1, 2, 3])"),
               "'look_at' equals 'eye' [1, 2, 3]: the view direction is undefined", "[1, 2, 3]}");
  expect_error(camera(R"("eye": [0, 0, -5])"), "missing key 'look_at' in camera", "{\"eye\"");
  expect_error("{\"format\": 1}", "missing key 'camera' in the scene", "{");
}

TEST(SceneLoader, LightRenderAndLightMeshErrors) {
  expect_error(scene_with(R"("lights": [{"position": [0, 1, 0], "intensity": -2}])"),
               "'intensity' must be >= 0, found -2", "-2");
  expect_error(scene_with(R"("lights": [{"position": [0, 1, 0], "intensity": [1, -2, 1]}])"),
               "'intensity[1]' must be >= 0, found -2", "-2");
  expect_error(scene_with(R"("lights": [{"position": [0, 1, 0], "intensity": "bright"}])"),
               "expected a number or [r, g, b] for 'intensity', found string \"bright\"",
               "\"bright\"");
  expect_error(scene_with(R"("lights": [{"position": [0, 1, 0], "falloff": "inverse_sqare"}])"),
               "unknown falloff \"inverse_sqare\" (expected \"inverse_square\" or \"none\")",
               "\"inverse_sqare\"");
  expect_error(scene_with(R"("lights": [{"intensity": 1}])"), "missing key 'position' in light",
               "{\"intensity\"");
  expect_error(scene_with(R"("lights": {"position": [0, 1, 0]})"),
               "expected an array for 'lights', found object", "{\"position\"");
  expect_error(scene_with(R"("render": {"spp": 0})"), "'spp' must be >= 1, found 0", "0}");
  expect_error(scene_with(R"("render": {"max_depth": 0})"), "'max_depth' must be >= 1, found 0",
               "0}");
  expect_error(scene_with(R"("render": {"min_weight": 1})"),
               "'min_weight' must be in [0, 1), found 1", "1}");
  expect_error(scene_with(R"("render": {"background": [0, 0, -1]})"),
               "'background[2]' must be >= 0, found -1", "-1");
  expect_error(scene_with(R"("light_mesh": {"step": 0})"), "'step' must be > 0, found 0", "0}");
  expect_error(scene_with(R"("light_mesh": {"step": -0.1})"), "'step' must be > 0, found -0.1",
               "-0.1");
  expect_error(scene_with(R"("light_mesh": {"radius_factor": 0.8})"),
               "'radius_factor' must be >= sqrt(3)/2 = 0.866 (a sphere of radius kl*h can then "
               "contain no lattice point), found 0.8",
               "0.8");
  EXPECT_EQ(parse(scene_with(R"("light_mesh": {"radius_factor": 0.8660254037844386})"))
                .light_mesh.radius_factor,
            kMinRadiusFactor);
}

TEST(SceneLoader, SphereTransformMustBeASimilarity) {
  const Scene s =
      parse(one_shape(R"({"type": "sphere", "centre": [1, 0, 0], "radius": 1, "material": "white",
      "transform": [{"scale": 2}, {"rotate": {"axis": [0, 0, 1], "degrees": 90}}, {"translate": [0, 0, 5]}]})"));
  ASSERT_EQ(s.spheres.size(), 1u);
  EXPECT_NEAR(s.spheres[0].centre.x, 0.0, 1e-12);
  EXPECT_NEAR(s.spheres[0].centre.y, 2.0, 1e-12);
  EXPECT_NEAR(s.spheres[0].centre.z, 5.0, 1e-12);
  EXPECT_NEAR(s.spheres[0].radius, 2.0, 1e-12);
  const std::string text = one_shape(
      R"({"type": "sphere", "centre": [0, 0, 0], "radius": 1, "material": "white", "transform": [{"scale": [1, 2, 1]}]})");
  expect_error(
      text,
      "the transform of a sphere must be a similarity (rotation, uniform scale, translation): "
      "[{\"scale\": [1, 2, 1]}] would make an ellipsoid",
      "[{\"scale\"");
}

TEST(SceneLoader, TransformStepErrors) {
  const auto box = [](const std::string& transform) {
    return one_shape(
        R"({"type": "box", "min": [0, 0, 0], "max": [1, 1, 1], "material": "white", "transform": )" +
        transform + "}");
  };
  expect_error(box(R"([{"scale": 0}])"), "'scale' must be non-zero on every axis, found 0", "0}");
  expect_error(box(R"([{"scale": "big"}])"),
               "expected a number or an array of 3 numbers for 'scale', found string \"big\"",
               "\"big\"");
  expect_error(box(R"([{"rotate": {"axis": [0, 0, 0], "degrees": 9}}])"),
               "rotation 'axis' must be non-zero", "[0, 0, 0], \"degrees\"");
  expect_error(box(R"([{"rotate": {"axis": [0, 0, 1]}}])"), "missing key 'degrees' in rotate",
               "{\"axis\"");
  expect_error(box(R"([{"translate": [1, 0, 0], "scale": 2}])"),
               "a transform step must have exactly one of", "{\"translate\"");
  expect_error(box(R"([{"shear": 1}])"), "unknown key 'shear' in transform step", "\"shear\"");
  expect_error(
      box(R"([{"matrix": [1,0,0,0, 0,1,0,0, 0,0,1,0, 0,0,1,1]}])"),
      "the last row of 'matrix' must be [0, 0, 0, 1] (an affine transform), found [0, 0, 1, 1]",
      "0,0,1,1]");
  expect_error(box(R"([{"matrix": [1,0,0,0, 0,1,0,0, 0,0,0,0, 0,0,0,1]}])"), "'matrix' is singular",
               "[1,0");
  expect_error(box(R"([{"matrix": [1,0,0]}])"),
               "expected an array of 16 numbers (row-major 4x4) for 'matrix'", "[1,0");
  expect_error(box(R"({"scale": 2})"), "expected an array for 'transform', found object",
               "{\"scale\"");
  const Scene s = parse(box(R"([{"matrix": [1,0,0,5, 0,1,0,6, 0,0,1,7, 0,0,0,1]}])"));
  EXPECT_EQ(s.meshes[0].vertex(7), Vec3(6, 7, 8));
}

Vec3 facet_normal(const TriangleMesh& m, size_t t) {
  const Vec3 a = m.vertex(m.indices[3 * t]), b = m.vertex(m.indices[3 * t + 1]),
             c = m.vertex(m.indices[3 * t + 2]);
  return cross(b - a, c - a);
}

Vec3 centroid(const TriangleMesh& m, size_t t) {
  return (m.vertex(m.indices[3 * t]) + m.vertex(m.indices[3 * t + 1]) +
          m.vertex(m.indices[3 * t + 2])) /
         3.0;
}

void expect_outward(const TriangleMesh& box, const Vec3& centre) {
  for (size_t t = 0; t < box.triangle_count(); ++t)
    EXPECT_GT(dot(facet_normal(box, t), centroid(box, t) - centre), 0.0) << "triangle " << t;
}

TEST(Shapes, BoxIsOutwardCounterClockwise) {
  const TriangleMesh box = make_box({-1, -2, -3}, {1, 2, 3});
  ASSERT_EQ(box.triangle_count(), 12u);
  expect_outward(box, {0, 0, 0});
  // Every face direction appears twice.
  int per_axis[6] = {};
  for (size_t t = 0; t < 12; ++t) {
    const Vec3 n = normalize(facet_normal(box, t));
    for (int a = 0; a < 3; ++a) {
      if (n[a] > 0.99) ++per_axis[2 * a];
      if (n[a] < -0.99) ++per_axis[2 * a + 1];
    }
  }
  for (const int count : per_axis) EXPECT_EQ(count, 2);
}

TEST(Shapes, TransformedBoxMovesAndStaysOutward) {
  const Scene s = parse(scene_with(
      kWhite +
      R"("shapes": [{"type": "box", "min": [0, 0, 0], "max": [2, 1, 1], "material": "white",
      "transform": [{"rotate": {"axis": [0, 1, 0], "degrees": 90}}, {"translate": [10, 0, 0]}]},
    {"type": "box", "min": [0, 0, 0], "max": [1, 1, 1], "material": "white", "transform": [{"scale": [-1, 1, 1]}]}])"));
  const TriangleMesh& box = s.meshes[0];
  Bounds3 b;
  for (uint32_t i = 0; i < box.vertex_count; ++i) b.extend(box.vertex(i));
  // Rotating +90 degrees about y sends x to -z.
  EXPECT_NEAR(b.lo.x, 10.0, 1e-6);
  EXPECT_NEAR(b.hi.x, 11.0, 1e-6);
  EXPECT_NEAR(b.lo.z, -2.0, 1e-6);
  EXPECT_NEAR(b.hi.z, 0.0, 1e-6);
  expect_outward(box, b.centre());
  // A mirror keeps the faces pointing out because the winding is reversed.
  expect_outward(s.meshes[1], {-0.5, 0.5, 0.5});
}

TEST(Shapes, QuadNormalIsEdge1CrossEdge2) {
  const TriangleMesh quad = make_quad({1, 1, 1}, {0, 0, 2}, {3, 0, 0});
  ASSERT_EQ(quad.triangle_count(), 2u);
  for (size_t t = 0; t < 2; ++t) {
    const Vec3 n = normalize(facet_normal(quad, t));
    EXPECT_NEAR(n.y, 1.0, 1e-12);
  }
  Bounds3 b;
  for (uint32_t i = 0; i < 4; ++i) b.extend(quad.vertex(i));
  EXPECT_EQ(b.lo, Vec3(1, 1, 1));
  EXPECT_EQ(b.hi, Vec3(4, 1, 3));
}

TEST(Shapes, NormalsUseTheInverseTranspose) {
  TriangleMesh m = make_quad({0, 0, 0}, {1, -1, 0}, {0, 0, 1});  // normal (-1, -1, 0)
  const float n = static_cast<float>(-1.0 / std::sqrt(2.0));
  m.normals = {n, n, 0, n, n, 0, n, n, 0, n, n, 0};
  transform_mesh(m, Transform::scale({2, 1, 1}));
  // The plane x + y = 0 becomes x/2 + y = 0, whose normal is (1/2, 1, 0) (not (2, 1, 0)).
  const Vec3 expected = normalize(Vec3{-0.5, -1.0, 0.0});
  for (int i = 0; i < 4; ++i) {
    EXPECT_NEAR(m.normals[3 * i], expected.x, 1e-6);
    EXPECT_NEAR(m.normals[3 * i + 1], expected.y, 1e-6);
    EXPECT_NEAR(m.normals[3 * i + 2], 0.0, 1e-6);
  }
  // The transformed facet normal agrees with the transformed vertex normal.
  EXPECT_GT(dot(normalize(facet_normal(m, 0)), expected), 0.999999);
  EXPECT_EQ(m.vertex(1), Vec3(2, -1, 0));
}

TEST(Shapes, TransformAlgebra) {
  const Transform t = Transform::translate({1, 2, 3}) * Transform::rotate({0, 0, 1}, 90) *
                      Transform::scale({2, 2, 2});
  const Vec3 p = t.point({1, 0, 0});
  EXPECT_NEAR(p.x, 1.0, 1e-12);
  EXPECT_NEAR(p.y, 4.0, 1e-12);
  EXPECT_NEAR(p.z, 3.0, 1e-12);
  EXPECT_NEAR(*t.similarity_scale(), 2.0, 1e-12);
  EXPECT_FALSE(Transform::scale({1, 2, 1}).similarity_scale().has_value());
  EXPECT_TRUE(Transform::scale({-1, 1, 1}).flips_orientation());
  EXPECT_TRUE(Transform().is_identity());
}

TEST(Shapes, DegenerateTrianglesAreRemoved) {
  TriangleMesh m = make_quad({0, 0, 0}, {1, 0, 0}, {0, 1, 0});
  m.indices.insert(m.indices.end(), {0, 0, 1, 0, 1, 1});  // two zero-area triangles
  EXPECT_EQ(remove_degenerate_triangles(m), 2u);
  EXPECT_EQ(m.triangle_count(), 2u);
  EXPECT_EQ(m.indices, (std::vector<uint32_t>{0, 1, 2, 0, 2, 3}));
}

std::string small_ply(int faces_line_extra = 0) {
  std::string s =
      "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float "
      "z\n"
      "element face 3\nproperty list uchar int vertex_indices\nend_header\n"
      "0 0 0\n1 0 0\n1 1 0\n0 1 0\n3 0 1 2\n3 0 2 3\n3 0 1 1\n";
  (void)faces_line_extra;
  return s;
}

TEST(SceneLoader, MeshShapesLoadTransformAndDropDegenerateTriangles) {
  TempDir tmp;
  tmp.write("quad.ply", small_ply());
  std::vector<std::string> warnings;
  SceneLoadOptions options;
  options.on_warning = [&](const SourceLocation& where, const std::string& message) {
    warnings.push_back(where.to_string() + ": " + message);
  };
  const std::string text =
      one_shape(R"({"type": "mesh", "file": "quad.ply", "material": "glass", "name": "floor",
      "transform": [{"translate": [0, 0, 7]}]})");
  const Scene s = parse(text, tmp.dir(), options);
  ASSERT_EQ(s.meshes.size(), 1u);
  EXPECT_EQ(s.meshes[0].name, "floor");
  EXPECT_EQ(s.meshes[0].material, 1u);
  EXPECT_EQ(s.meshes[0].triangle_count(), 2u);
  EXPECT_EQ(s.meshes[0].vertex(2), Vec3(1, 1, 7));
  EXPECT_TRUE(s.has_semitransparent_surfaces());
  ASSERT_EQ(warnings.size(), 1u);
  const auto [line, column] = locate(text, "\"quad.ply\"");
  EXPECT_EQ(warnings[0], "test.json:" + std::to_string(line) + ":" + std::to_string(column) +
                             ": dropped 1 zero-area triangles of 3 in mesh \"quad.ply\"");
}

TEST(SceneLoader, MeshFileErrors) {
  TempDir tmp;
  tmp.write("flat.ply",
            "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty "
            "float z\n"
            "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n2 0 "
            "0\n3 0 1 2\n");
  tmp.write("bad.ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty flot x\nend_header\n");
  tmp.write("model.stl", "solid");
  const auto mesh = [](const std::string& rest) {
    return one_shape(R"({"type": "mesh", "file": )" + rest + "}");
  };
  expect_error(mesh(R"("missing.ply", "material": "white")"),
               "mesh file \"missing.ply\" not found (looked for ", "\"missing.ply\"", tmp.dir());
  expect_error(mesh(R"("model.stl", "material": "white")"),
               "unsupported mesh file type '.stl' in \"model.stl\" (expected .obj or .ply)",
               "\"model.stl\"", tmp.dir());
  expect_error(
      mesh(R"("flat.ply", "material": "white")"),
      "mesh \"flat.ply\" has no triangles of non-zero area (1 degenerate triangles dropped)",
      "\"flat.ply\"", tmp.dir());
  expect_error(mesh(R"("flat.ply")"),
               "missing key 'material' in mesh (only OBJ files carry their own materials)",
               "{\"type\": \"mesh\"", tmp.dir());
  expect_error(mesh(R"("flat.ply", "material": "white", "smooth": 1)"),
               "expected true or false for 'smooth', found number 1", "1}", tmp.dir());
  // Errors inside the mesh file name the mesh file and its line, with a note pointing back.
  try {
    parse(mesh(R"("bad.ply", "material": "white")"), tmp.dir());
    FAIL();
  } catch (const SceneError& e) {
    EXPECT_EQ(e.where().file, (fs::path(tmp.dir()) / "bad.ply").string());
    EXPECT_EQ(e.where().line, 4);
    EXPECT_EQ(e.where().column, 10);
    EXPECT_NE(e.message().find("unknown PLY property type 'flot'"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("test.json:3:37: note: mesh file named here"),
              std::string::npos)
        << e.what();
  }
}

TEST(SceneLoader, OverridesApplyBeforeInterpretation) {
  SceneLoadOptions options;
  options.overrides = {"camera.fov=30", "lights.0.intensity=[50,60,70]", "render.spp=16",
                       "camera.resolution=[64,48]", "name=renamed"};
  const Scene s = parse(kPaperScene, ".", options);
  EXPECT_EQ(s.camera.vertical_fov_degrees, 30.0);
  EXPECT_EQ(s.lights[0].intensity, Rgb(50, 60, 70));
  EXPECT_EQ(s.render.samples_per_pixel, 16);
  EXPECT_EQ(s.camera.width, 64);
  EXPECT_EQ(s.camera.height, 48);
  EXPECT_EQ(s.name, "renamed");
}

TEST(SceneLoader, OverrideErrorsNameTheOverride) {
  SceneLoadOptions options;
  options.overrides = {"lights.5.intensity=3"};
  try {
    parse(kPaperScene, ".", options);
    FAIL();
  } catch (const SceneError& e) {
    EXPECT_EQ(e.where().to_string(), "<-D lights.5.intensity=3>:1:8");
    EXPECT_EQ(e.message(), "index 5 is out of range: 'lights' has 2 elements");
  }
  options.overrides = {"camera.fov=abc"};
  try {
    parse(kPaperScene, ".", options);
    FAIL();
  } catch (const SceneError& e) {
    EXPECT_EQ(e.where().to_string(), "<-D camera.fov=abc>:1:12");
    EXPECT_EQ(e.message(), "expected a number for 'fov', found string \"abc\"");
  }
  options.overrides = {"camera.fvo=20"};
  try {
    parse(kPaperScene, ".", options);
    FAIL();
  } catch (const SceneError& e) {
    EXPECT_EQ(e.where().to_string(), "<-D camera.fvo=20>:1:8");
    EXPECT_EQ(e.message(), "unknown key 'fvo' in camera (did you mean 'fov'?)");
  }
  options.overrides = {"camera"};
  EXPECT_THROW(parse(kPaperScene, ".", options), UsageError);
}

TEST(SceneLoader, LoadSceneReadsFilesAndReportsMissingOnes) {
  TempDir tmp;
  tmp.write("quad.ply", small_ply());
  const std::string path = tmp.write(
      "room.json",
      scene_with(kWhite +
                 R"("shapes": [{"type": "mesh", "file": "quad.ply", "material": "white"}])"));
  const Scene s = load_scene(path);
  EXPECT_EQ(s.name, "room");
  EXPECT_EQ(s.source_path, path);
  EXPECT_EQ(s.triangle_count(), 2u);
  EXPECT_THROW(load_scene(tmp.dir() + "/nope.json"), IoError);
  try {
    load_scene(tmp.write("broken.json", "{\n\"format\": 1,,\n}"));
    FAIL();
  } catch (const SceneError& e) {
    EXPECT_EQ(e.where().to_string(), tmp.dir() + "/broken.json:2:13");
  }
}

TEST(ObjScene, DirectObjFramesTheModelAndUsesItsMaterials) {
  TempDir tmp;
  tmp.write("m.mtl", "newmtl red\nKd 0.8 0.2 0.2\n");
  const std::string obj = tmp.write(
      "model.obj", "mtllib m.mtl\nv 0 0 0\nv 2 0 0\nv 2 2 0\nv 0 2 0\nusemtl red\nf 1 2 3 4\n");
  const Scene s = load_scene(obj);
  EXPECT_EQ(s.name, "model");
  ASSERT_EQ(s.meshes.size(), 1u);
  EXPECT_EQ(s.meshes[0].triangle_count(), 2u);
  ASSERT_EQ(s.materials.size(), 1u);
  EXPECT_EQ(s.materials[0].name, "red");
  EXPECT_NEAR(s.materials[0].kd, 0.8, 1e-6);
  const Vec3 centre{1, 1, 0};
  EXPECT_EQ(s.camera.look_at, centre);
  EXPECT_EQ(s.camera.vertical_fov_degrees, 40.0);
  EXPECT_EQ(s.camera.width, 800);
  EXPECT_EQ(s.camera.height, 600);
  EXPECT_LT(s.camera.eye.z, centre.z);  // in front, looking along +z
  EXPECT_GT(s.camera.eye.y, centre.y);  // from above
  // The bounding sphere (radius sqrt(2)) fits the vertical field of view.
  const double distance = length(s.camera.eye - centre);
  EXPECT_GT(std::sqrt(2.0) / distance, 0.0);
  EXPECT_LT(std::sqrt(2.0) / distance, std::sin(radians(20.0)));
  ASSERT_EQ(s.lights.size(), 1u);
  const PointLight& light = s.lights[0];
  EXPECT_GT(light.position.y, s.camera.eye.y);  // above the camera
  EXPECT_LT(light.position.z, s.camera.eye.z);  // behind it
  // Well lit: irradiance 1 at the model's centre.
  EXPECT_NEAR(light.intensity.r / length_squared(light.position - centre), 1.0, 1e-9);
  EXPECT_TRUE(s.spheres.empty());  // no floor or anything else is added

  SceneLoadOptions options;
  options.overrides = {"camera.fov=25", "lights.0.intensity=3"};
  const Scene o = load_scene(obj, options);
  EXPECT_EQ(o.camera.vertical_fov_degrees, 25.0);
  EXPECT_EQ(o.lights[0].intensity, Rgb(3.0));
}

TEST(SceneLoader, ObjMeshShapesUseTheirMtlOrTheGivenMaterial) {
  TempDir tmp;
  tmp.write("m.mtl", "newmtl a\nKd 0.5 0.5 0.5\nnewmtl b\nKd 0.1 0.2 0.4\n");
  tmp.write("two.obj",
            "mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nvn 0 0 1\n"
            "usemtl b\nf 1//1 2//1 3//1\nusemtl a\nf 1//1 2//1 4//1\n");
  const Scene mtl = parse(
      one_shape(R"({"type": "mesh", "file": "two.obj", "transform": [{"scale": [2, 1, 1]}]})"),
      tmp.dir());
  // Scene materials: the scene's two, then the MTL materials in the order the meshes use them.
  ASSERT_EQ(mtl.materials.size(), 4u);
  EXPECT_EQ(mtl.materials[2].name, "a");
  EXPECT_EQ(mtl.materials[3].name, "b");
  EXPECT_NEAR(mtl.materials[3].colour.b, 1.0, 1e-6);
  ASSERT_EQ(mtl.meshes.size(), 2u);
  EXPECT_EQ(mtl.meshes[0].material, 2u);
  EXPECT_EQ(mtl.meshes[1].material, 3u);
  EXPECT_EQ(mtl.meshes[0].vertex(1), Vec3(2, 0, 0));
  EXPECT_TRUE(mtl.meshes[0].has_normals());
  const Scene given = parse(
      one_shape(R"({"type": "mesh", "file": "two.obj", "material": "glass", "smooth": false})"),
      tmp.dir());
  ASSERT_EQ(given.materials.size(), 2u);
  for (const TriangleMesh& m : given.meshes) {
    EXPECT_EQ(m.material, 1u);
    EXPECT_FALSE(m.has_normals());
  }
}

TEST(ObjScene, MissingMtlIsAnErrorOnlyWhenItsMaterialsAreNeeded) {
  TempDir tmp;
  tmp.write("lost.obj", "mtllib gone.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl x\nf 1 2 3\n");
  expect_error(
      one_shape(R"({"type": "mesh", "file": "lost.obj"})"),
      "material library \"gone.mtl\" of \"lost.obj\" not found; give the mesh a 'material'",
      "\"lost.obj\"", tmp.dir());
  const Scene s =
      parse(scene_with(kWhite +
                       R"("shapes": [{"type": "mesh", "file": "lost.obj", "material": "white"}])"),
            tmp.dir());
  EXPECT_EQ(s.meshes.size(), 1u);
  EXPECT_EQ(s.meshes[0].material, 0u);
}

}  // namespace
}  // namespace lmm
