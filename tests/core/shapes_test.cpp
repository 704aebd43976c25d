// Shapes, transforms and mesh shapes of the scene format, and direct OBJ scenes.

#include "core/shapes.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/model_stage.h"
#include "core/transform.h"
#include "tests/core/scene_test_support.h"

namespace lmm {
namespace {

using namespace lmm::test;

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
  for (uint32_t i = 0; i < box.vertex_count(); ++i) b.extend(box.vertex(i));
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

// Embree reads one float past the last vertex: whatever adds, drops or moves vertices keeps a
// zero there, and vertex_count() with them.
TEST(TriangleMesh, VertexMethodsKeepTheCountAndThePaddingFloat) {
  TriangleMesh mesh;
  EXPECT_EQ(mesh.vertex_count(), 0u);
  EXPECT_TRUE(mesh.positions().empty());
  EXPECT_EQ(mesh.padded_positions()[0], 0.0f);
  EXPECT_EQ(mesh.add_vertex({1, 2, 3}), 0u);
  EXPECT_EQ(mesh.add_vertex({4, 5, 6}, {0, 0.6, 0.8}), 1u);
  ASSERT_EQ(mesh.vertex_count(), 2u);
  ASSERT_EQ(mesh.positions().size(), 6u);
  EXPECT_EQ(mesh.vertex(1), Vec3(4, 5, 6));
  EXPECT_EQ(mesh.normals, (std::vector<float>{0.0f, 0.6f, 0.8f}));
  EXPECT_EQ(mesh.padded_positions()[6], 0.0f);
  mesh.set_vertex(0, {0.1, -7, 8});
  EXPECT_EQ(mesh.vertex(0), Vec3(double(0.1f), -7, 8));  // rounded to float
  mesh.resize_vertices(1);                               // vertex 1's x is where the padding goes
  ASSERT_EQ(mesh.positions().size(), 3u);
  EXPECT_EQ(mesh.padded_positions()[3], 0.0f);
  mesh.resize_vertices(3);
  EXPECT_EQ(mesh.vertex(1), Vec3());
  EXPECT_EQ(mesh.padded_positions()[9], 0.0f);
  mesh.positions()[7] = 9.0f;  // in place: vertex 2's y
  EXPECT_EQ(mesh.vertex(2), Vec3(0, 9, 0));
  EXPECT_EQ(mesh.padded_positions()[9], 0.0f);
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

TEST(SceneLoader, MeshShapesLoadTransformAndDropDegenerateTriangles) {
  TempDir tmp;
  tmp.write("quad.ply", small_ply());
  std::vector<std::string> warnings;
  const SceneLoadOptions options = collecting_warnings(warnings);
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
  tmp.write("model.3ds", "MM");
  tmp.write("model.stl", "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 zero\n");
  const auto mesh = [](const std::string& rest) {
    return one_shape(R"({"type": "mesh", "file": )" + rest + "}");
  };
  expect_error(mesh(R"("missing.ply", "material": "white")"),
               "mesh file \"missing.ply\" not found (looked for ", "\"missing.ply\"", tmp.dir());
  expect_error(mesh(R"("model.3ds", "material": "white")"),
               "unsupported mesh file type '.3ds' in \"model.3ds\" (expected .obj, .ply, .stl, "
               ".gltf or .glb)",
               "\"model.3ds\"", tmp.dir());
  expect_error(mesh(R"("model.stl")"),
               "missing key 'material' in mesh (only OBJ and glTF files carry their own materials)",
               "{\"type\": \"mesh\"", tmp.dir());
  expect_error(
      mesh(R"("flat.ply", "material": "white")"),
      "mesh \"flat.ply\" has no triangles of non-zero area (1 degenerate triangles dropped)",
      "\"flat.ply\"", tmp.dir());
  expect_error(mesh(R"("flat.ply")"),
               "missing key 'material' in mesh (only OBJ and glTF files carry their own materials)",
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
  try {
    parse(mesh(R"("model.stl", "material": "white")"), tmp.dir());
    FAIL();
  } catch (const SceneError& e) {
    EXPECT_EQ(e.where().file, (fs::path(tmp.dir()) / "model.stl").string());
    EXPECT_EQ(e.where().line, 4);
    EXPECT_EQ(e.where().column, 12);
    EXPECT_NE(e.message().find("ascii STL: expected a number, found 'zero'"), std::string::npos)
        << e.message();
  }
}

TEST(ObjScene, DirectObjStandsOnAFloorInTheKeyLightAndUsesItsMaterials) {
  TempDir tmp;
  tmp.write("m.mtl", "newmtl red\nKd 0.8 0.2 0.2\n");
  const std::string obj = tmp.write(
      "model.obj", "mtllib m.mtl\nv 0 0 0\nv 2 0 0\nv 2 2 0\nv 0 2 0\nusemtl red\nf 1 2 3 4\n");
  SceneLoadOptions bare;
  bare.floor = false;
  const Scene s = load_scene(obj, bare);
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
  EXPECT_LT(std::sqrt(2.0) / distance, std::sin(radians(20.0)));
  ASSERT_EQ(s.lights.size(), 1u);
  const PointLight& light = s.lights[0];
  // From the camera's left, above the model, on the camera's side: not straight behind it.
  EXPECT_LT(light.position.x, centre.x - 1.0);
  EXPECT_GT(light.position.y, centre.y + 2.0);
  EXPECT_LT(light.position.z, centre.z);
  // Well lit: irradiance 1 at the model's centre (7 significant digits in the generated JSON).
  EXPECT_NEAR(light.intensity.r / length_squared(light.position - centre), 1.0, 1e-6);
  EXPECT_TRUE(s.integrator.light_mesh.auto_step);

  // With the floor (the default): a quad just under the lowest point, wide enough for the
  // shadow the light throws from the top corners, and framed with it.
  const Scene f = load_scene(obj);
  ASSERT_EQ(f.meshes.size(), 2u);
  const TriangleMesh& floor = f.meshes[1];
  EXPECT_EQ(floor.name, "floor");
  ASSERT_EQ(f.materials.size(), 2u);
  EXPECT_EQ(f.materials[floor.material].name, "floor");
  Bounds3 fb;
  for (uint32_t v = 0; v < floor.vertex_count(); ++v) fb.extend(floor.vertex(v));
  EXPECT_LT(fb.hi.y, 0.0);
  EXPECT_GT(fb.hi.y, -0.01);
  EXPECT_EQ(fb.lo.y, fb.hi.y);
  for (const Vec3& top : {Vec3{0, 2, 0}, Vec3{2, 2, 0}}) {
    const PointLight& l = f.lights[0];
    const Vec3 shadow = l.position + (top - l.position) * ((l.position.y - fb.hi.y) /
                                                           (l.position.y - top.y));
    EXPECT_GT(shadow.x, fb.lo.x);
    EXPECT_LT(shadow.x, fb.hi.x);
    EXPECT_GT(shadow.z, fb.lo.z);
    EXPECT_LT(shadow.z, fb.hi.z);
    EXPECT_GT(shadow.x, top.x);  // falls to the right, away from the light
  }
  EXPECT_GT(length(f.camera.eye - f.camera.look_at), distance);  // backed off to hold it

  SceneLoadOptions options;
  options.overrides = {"camera.fov=25", "lights.0.intensity=3"};
  const Scene o = load_scene(obj, options);
  EXPECT_EQ(o.camera.vertical_fov_degrees, 25.0);
  EXPECT_EQ(o.lights[0].intensity, Rgb(3.0));
}

// A model 1e10 across would need a key light of intensity 1e20 under inverse-square falloff,
// beyond the bound on radiant values: it gets the same irradiance at the centre without falloff.
TEST(ObjScene, AHugeModelsKeyLightStaysWithinTheIntensityBound) {
  TempDir tmp;
  const std::string obj = tmp.write(
      "huge.obj", "v 0 0 0\nv 2e10 0 0\nv 2e10 2e10 0\nv 0 2e10 0\nf 1 2 3 4\n");
  const Scene s = load_scene(obj);
  ASSERT_EQ(s.lights.size(), 1u);
  EXPECT_EQ(s.lights[0].falloff, Falloff::None);
  EXPECT_EQ(s.lights[0].intensity, Rgb(1.0));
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
