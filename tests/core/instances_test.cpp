// The "instances" shape: loading, its errors, and instance geometry against transformed copies.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "apps/generate/mesh_generator.h"
#include "core/shapes.h"
#include "core/transform.h"
#include "tests/core/scene_test_support.h"

namespace lmm {
namespace {

using namespace lmm::test;

std::string instances_shape(const std::string& rest) {
  return one_shape(R"({"type": "instances", "file": "quad.ply", )" + rest + "}");
}

TEST(Instances, ParseIntoOnePrototypeAndOneInstancePerTransform) {
  TempDir tmp;
  tmp.write("quad.ply", small_ply());
  std::vector<std::string> warnings;
  const SceneLoadOptions options = collecting_warnings(warnings);
  const std::string text = instances_shape(R"("material": "glass", "name": "tiles",
      "transforms": [[{"translate": [0, 0, 7]}],
                     [{"scale": [-1, 1, 1]}, {"translate": [3, 0, 0]}],
                     []],
      "transform": [{"translate": [0, 1, 0]}])");
  const Scene s = parse(text, tmp.dir(), options);
  EXPECT_TRUE(s.meshes.empty());
  ASSERT_EQ(s.prototypes.size(), 1u);
  ASSERT_EQ(s.instances.size(), 3u);
  EXPECT_EQ(s.prototypes[0].triangle_count(), 2u);  // the zero-area triangle is dropped once
  EXPECT_EQ(s.stored_triangle_count(), 2u);
  EXPECT_EQ(s.triangle_count(), 6u);
  EXPECT_TRUE(s.has_semitransparent_surfaces());
  for (const MeshInstance& instance : s.instances) {
    EXPECT_EQ(instance.name, "tiles");
    EXPECT_EQ(instance.material, 1u);
    EXPECT_EQ(instance.prototype, 0u);
  }
  // Each placement's steps, then the shape's "transform".
  EXPECT_EQ(s.instances[0].object_to_world.point({1, 1, 0}), Vec3(1, 2, 7));
  EXPECT_EQ(s.instances[1].object_to_world.point({1, 1, 0}), Vec3(2, 2, 0));
  EXPECT_TRUE(s.instances[1].object_to_world.flips_orientation());
  EXPECT_EQ(s.instances[2].object_to_world.point({1, 1, 0}), Vec3(1, 2, 0));
  const Bounds3 b = s.bounds();
  EXPECT_EQ(b.lo, Vec3(0, 1, 0));
  EXPECT_EQ(b.hi, Vec3(3, 2, 7));
  // An instance's place in the file is its own transform list.
  const auto [line, column] = locate(text, "[{\"scale\"");
  EXPECT_EQ(s.instances[1].where.line, line);
  EXPECT_EQ(s.instances[1].where.column, column);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("dropped 1 zero-area triangles of 3 in mesh \"quad.ply\""),
            std::string::npos);
}

TEST(Instances, ShapesNamingOneFileShareItsPrototype) {
  TempDir tmp;
  tmp.write("quad.ply", small_ply());
  const std::string one =
      R"({"type": "instances", "file": "quad.ply", "material": "white", "transforms": [[]]})";
  const std::string other =
      R"({"type": "instances", "file": "./quad.ply", "material": "glass", "transforms": [[], []]})";
  const std::string flat =
      R"({"type": "instances", "file": "quad.ply", "material": "glass", "smooth": false, "transforms": [[]]})";
  const Scene s = parse(scene_with(kWhite + "\n\"shapes\": [" + one + ", " + other + ", " + flat +
                                   "]"),
                        tmp.dir());
  // "smooth": false is other geometry (no vertex normals), so it is a prototype of its own.
  EXPECT_EQ(s.prototypes.size(), 2u);
  ASSERT_EQ(s.instances.size(), 4u);
  EXPECT_EQ(s.instances[0].material, 0u);
  EXPECT_EQ(s.instances[1].material, 1u);
  EXPECT_EQ(s.instances[1].prototype, 0u);
  EXPECT_EQ(s.instances[3].prototype, 1u);
  EXPECT_EQ(s.stored_triangle_count(), 4u);
  EXPECT_EQ(s.triangle_count(), 8u);
}

// A prototype's NaN or infinite vertex is the same located error as a mesh's: the triangles
// touching it have no finite area, and were dropped as degenerate before the check (a file whose
// every triangle touches one was then "a mesh with no triangles of non-zero area").
TEST(Instances, NonFinitePrototypeVerticesAreLocatedErrors) {
  TempDir tmp;
  const std::string header =
      "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
      "property float z\nelement face 2\nproperty list uchar int vertex_indices\nend_header\n";
  for (const char* bad : {"nan", "inf", "-inf"}) {
    tmp.write("quad.ply", header + "0 0 0\n1 0 0\n1 " + bad + " 0\n0 1 0\n3 0 1 2\n3 0 2 3\n");
    for (const std::string& shape :
         {std::string(R"("type": "instances", "transforms": [[]])"), std::string(R"("type": "mesh")")})
      expect_error(one_shape("{" + shape + R"(, "file": "quad.ply", "material": "white"})"),
                   "mesh \"quad.ply\" has a non-finite vertex position (vertex 2", "\"quad.ply\"",
                   tmp.dir());
  }
}

TEST(Instances, ErrorsPointAtTheOffendingValue) {
  TempDir tmp;
  tmp.write("quad.ply", small_ply());
  auto error = [&](const std::string& rest, const std::string& message, const std::string& at) {
    expect_error(instances_shape(rest), message, at, tmp.dir());
  };
  error(R"("material": "white", "transfroms": [[]])",
        "unknown key 'transfroms' in instances (did you mean 'transforms'?)", "\"transfroms\"");
  error(R"("material": "white", "transforms": [])", "'transforms' must list at least one placement",
        "[]}");
  error(R"("material": "white")", "missing key 'transforms' in instances",
        "{\"type\": \"instances\"");
  error(R"("transforms": [[]])", "missing key 'material' in instances", "{\"type\": \"instances\"");
  error(R"("material": "white", "transforms": [[], [{"scale": [1, 0, 1]}]])",
        "'scale' must be non-zero on every axis", "[1, 0, 1]");
  error(R"("material": "white", "transforms": [[{"matrix": [1,0,0,0, 0,1,0,0, 1,0,0,0, 0,0,0,1]}]])",
        "'matrix' is singular", "[1,0,0,0,");
  // Each step is invertible in double, the whole placement is singular in float.
  error(R"("material": "white", "transforms": [[{"scale": 1e-15}, {"scale": 1e-1}]])",
        "the transform is singular or not finite", "[{\"scale\": 1e-15}");
  error(R"("material": "white", "transforms": [[], [{"translate": [0, 1e39, 0]}]])",
        "the transform is not finite in single precision", "[{\"translate\"");
  error(R"("material": "white", "transforms": [[{"scale": [3e38, 1e-38, 1]}, {"translate": [2e38, 0, 0]}]])",
        "moves the mesh beyond the tracer's range |x| <= 1e15", "[{\"scale\": [3e38");
  error(R"("material": "white", "transforms": [{"translate": [1, 0, 0]}])",
        "expected an array for 'transform'", "{\"translate\"");
  expect_error(one_shape(R"({"type": "instances", "file": "none.ply", "material": "white",
                         "transforms": [[]]})"),
               "mesh file \"none.ply\" not found", "\"none.ply\"", tmp.dir());
}

// Written once with instances and once as mesh shapes with the same transforms, the scene loads
// to the same triangles, bit for bit, once the instances are flattened.
TEST(Instances, FlattenedTheyAreTheMeshShapesWithTheSameTransforms) {
  TempDir tmp;
  tmp.write("quad.ply", small_ply());
  const std::string a = R"([{"rotate": {"axis": [1, 2, 3], "degrees": 33}}, {"translate": [0, 1, 0]}])";
  const std::string b = R"([{"scale": [-2, 1, 0.5]}])";
  const Scene instanced = parse(
      scene_with(kWhite + "\n\"shapes\": [{\"type\": \"instances\", \"file\": \"quad.ply\", "
                          "\"material\": \"glass\", \"name\": \"q\", \"transforms\": [" +
                 a + ", " + b + "]}]"),
      tmp.dir());
  auto mesh = [](const std::string& t) {
    return R"({"type": "mesh", "file": "quad.ply", "material": "glass", "name": "q", "transform": )" +
           t + "}";
  };
  const Scene meshes =
      parse(scene_with(kWhite + "\n\"shapes\": [" + mesh(a) + ", " + mesh(b) + "]"), tmp.dir());
  Scene flat = instanced;
  flatten_instances(flat);
  ASSERT_EQ(flat.meshes.size(), meshes.meshes.size());
  EXPECT_TRUE(flat.prototypes.empty() && flat.instances.empty());
  for (size_t i = 0; i < meshes.meshes.size(); ++i) {
    EXPECT_TRUE(std::ranges::equal(flat.meshes[i].positions(), meshes.meshes[i].positions()));
    EXPECT_EQ(flat.meshes[i].indices, meshes.meshes[i].indices);  // the mirror re-winds both
    EXPECT_EQ(flat.meshes[i].material, meshes.meshes[i].material);
    EXPECT_EQ(flat.meshes[i].name, "q");
  }
  EXPECT_EQ(instanced.triangle_count(), meshes.triangle_count());
  // Instances transform in double, copies hold floats.
  EXPECT_LT(length(instanced.bounds().lo - meshes.bounds().lo), 1e-6);
  EXPECT_LT(length(instanced.bounds().hi - meshes.bounds().hi), 1e-6);
}

// `lmm generate spheres --instanced` is the generated sphere field, stored as one sphere.
TEST(Instances, GeneratedInstancedSphereFieldIsTheSphereField) {
  TempDir tmp;
  const GeneratedScene plain =
      write_generated_scene(tmp.dir(), GeneratedKind::SphereField, 20000, 2);
  const GeneratedScene instanced =
      write_generated_scene(tmp.dir(), GeneratedKind::SphereField, 20000, 2, "", true);
  EXPECT_EQ(instanced.triangles, plain.triangles);
  const Scene a = load_scene(plain.scene_path), b = load_scene(instanced.scene_path);
  EXPECT_EQ(b.name, "spheres_20000_instanced");
  ASSERT_EQ(a.meshes.size(), 1u);
  ASSERT_EQ(b.prototypes.size(), 1u);
  EXPECT_EQ(b.instances.size(), 16u);  // 4 x 4 spheres of about 1250 triangles
  EXPECT_EQ(b.triangle_count(), a.triangle_count());
  EXPECT_EQ(b.stored_triangle_count(), b.prototypes[0].triangle_count() + 2);
  EXPECT_EQ(b.camera.eye, a.camera.eye);
  EXPECT_EQ(b.lights[1].position, a.lights[1].position);
  EXPECT_EQ(b.integrator.light_mesh.step, a.integrator.light_mesh.step);
  // Sphere k of the field is instance k; the field's last four vertices are the floor's.
  const TriangleMesh& field = a.meshes[0];
  const TriangleMesh& sphere = b.prototypes[0];
  double worst = 0.0;
  for (uint32_t k = 0; k < b.instances.size(); ++k)
    for (uint32_t v = 0; v < sphere.vertex_count(); ++v)
      worst = std::max(worst, length(field.vertex(uint32_t(k * sphere.vertex_count() + v)) -
                                     b.instances[k].object_to_world.point(sphere.vertex(v))));
  EXPECT_LT(worst, 1e-5);  // float rounding of coordinates up to ~30
  ASSERT_EQ(b.meshes.size(), 1u);
  for (uint32_t v = 0; v < 4; ++v)
    EXPECT_EQ(b.meshes[0].vertex(v), field.vertex(uint32_t(field.vertex_count() - 4 + v)));
  EXPECT_THROW(write_generated_scene(tmp.dir(), GeneratedKind::Terrain, 20000, 1, "", true),
               UsageError);
}

// A transform with rotation, non-uniform scale and (optionally) a mirror.
Transform placement(bool mirrored) {
  return Transform::translate({0.3, -1.2, 4}) * Transform::rotate({1, 2, 0.5}, 37) *
         Transform::scale({mirrored ? -1.7 : 1.7, 0.6, 1.1});
}

// An instance's surface points are those of the mesh transformed into a copy (transform_mesh,
// which re-winds mirrored copies), at the same hit point.
TEST(Instances, SurfacePointsMatchTheTransformedCopy) {
  for (const bool smooth : {true, false}) {
    for (const bool mirrored : {false, true}) {
      Scene scene;
      scene.materials.push_back(Material{});
      TriangleMesh mesh = make_uv_sphere({0.2, 0.1, -0.3}, 0.8, 9, 5);
      if (!smooth) mesh.normals.clear();
      scene.prototypes.push_back(mesh);
      scene.instances.push_back({"i", 0, 0, placement(mirrored), {}});
      transform_mesh(mesh, placement(mirrored));
      scene.meshes.push_back(mesh);
      std::mt19937_64 rng(7);
      std::uniform_real_distribution<double> unit(0.0, 1.0);
      for (uint32_t t = 0; t < mesh.triangle_count(); ++t) {
        double u = unit(rng), v = unit(rng);
        if (u + v > 1.0) u = 1.0 - u, v = 1.0 - v;
        const SurfaceHit instance_hit{true, 1.0, ShapeKind::Instance, 0, t, u, v};
        // The copy's triangle has corners 1 and 2 swapped when mirrored.
        const SurfaceHit copy_hit{true, 1.0, ShapeKind::Mesh, 0, t, mirrored ? v : u,
                                  mirrored ? u : v};
        const Ray ray{{0, 0, -10}, {0, 0, 1}};
        const SurfacePoint a = scene.surface_at(ray, instance_hit);
        const SurfacePoint b = scene.surface_at(ray, copy_hit);
        ASSERT_LT(length(a.position - b.position), 1e-6) << t;
        ASSERT_GT(dot(a.geometric_normal, b.geometric_normal), 1.0 - 1e-9) << t;
        ASSERT_GT(dot(a.shading_normal, b.shading_normal), 1.0 - 1e-9) << t;
        ASSERT_NEAR(a.error_scale, b.error_scale, 1e-6);
        // Outward: away from the sphere's centre.
        const Vec3 centre = placement(mirrored).point({0.2, 0.1, -0.3});
        ASSERT_GT(dot(a.geometric_normal, a.position - centre), 0.0) << t;
      }
    }
  }
}

TEST(Instances, SceneTrianglesListMeshesThenInstancesInWorldSpace) {
  Scene scene;
  scene.materials.push_back(Material{});
  scene.meshes.push_back(make_quad({0, 0, 0}, {1, 0, 0}, {0, 1, 0}));
  scene.prototypes.push_back(make_box({0, 0, 0}, {1, 1, 1}));
  for (int i = 0; i < 3; ++i)
    scene.instances.push_back({"box", 0, 0, Transform::translate({10.0 * (i + 1), 0, 0}), {}});
  const SceneTriangles triangles(scene);
  ASSERT_EQ(triangles.size(), 2u + 3u * 12u);
  EXPECT_EQ(triangles.size(), scene.triangle_count());
  Vec3 v[3];
  triangles.corners(1, v);
  EXPECT_EQ(v[2], Vec3(0, 1, 0));
  for (int i = 0; i < 3; ++i) {
    triangles.corners(2 + 12 * size_t(i) + 5, v);
    Vec3 w[3];
    scene.triangle_corners({true, 0, ShapeKind::Instance, uint32_t(i), 5, 0, 0}, w);
    for (int k = 0; k < 3; ++k) {
      EXPECT_EQ(v[k], w[k]);
      EXPECT_GE(v[k].x, 10.0 * (i + 1));
      EXPECT_LE(v[k].x, 10.0 * (i + 1) + 1);
    }
  }
}

}  // namespace
}  // namespace lmm
