// glTF 2.0 files: node transforms (TRS and matrices, through a hierarchy), meshes used by several
// nodes as instances, the material mapping, KHR_lights_punctual, cameras, and bad files, each
// with its located message. The files are written by the tests (gltf_test_support.h), plus
// Debian's 2CylinderEngine.glb when assimp-testmodels is installed.

#include "core/gltf_loader.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "core/scene_loader.h"
#include "tests/core/gltf_test_support.h"
#include "tests/core/scene_test_support.h"

namespace lmm {
namespace {

using test::GltfFile;
using test::TempDir;

bool has_vertex(const TriangleMesh& mesh, const Vec3& p, const Transform& t = {}) {
  for (uint32_t v = 0; v < mesh.vertex_count(); ++v)
    if (length(t.point(mesh.vertex(v)) - p) < 1e-5) return true;
  return false;
}

std::string joined(const std::vector<std::string>& lines) {
  std::string all;
  for (const std::string& l : lines) all += l + "\n";
  return all;
}

// The what() of load_gltf on `file`, which must fail.
std::string gltf_error(const TempDir& tmp, const GltfFile& file) {
  const std::string path = tmp.write("bad.gltf", file.json());
  try {
    load_gltf(path);
  } catch (const SceneError& e) {
    EXPECT_EQ(e.where().file, path);
    return e.what();
  }
  ADD_FAILURE() << "no error for " << file.json();
  return {};
}

TEST(GltfLoader, NodeHierarchyOfTrsAndMatrixPlacesTheMeshMirroredIntoLmmsFrame) {
  TempDir tmp;
  GltfFile f;
  // The root: translate 10 x, rotate 90 degrees about +y, scale 2; its child: a column-major
  // matrix translating 5 y. A vertex p lands at T R S (p + 5y), then z is mirrored.
  const double h = std::sqrt(0.5);
  f.nodes = "[{\"translation\": [10, 0, 0], \"rotation\": [0, " + std::to_string(h) + ", 0, " +
            std::to_string(h) +
            "], \"scale\": [2, 2, 2], \"children\": [1]},"
            " {\"mesh\": 0, \"matrix\": [1,0,0,0, 0,1,0,0, 0,0,1,0, 0,5,0,1]}]";
  const GltfModel g = load_gltf(tmp.write("tree.gltf", f.json()));
  ASSERT_EQ(g.model.meshes.size(), 1u);
  ASSERT_EQ(g.model.placements.size(), 1u);
  const Transform& t = g.model.placements[0].object_to_world;
  // (1,0,0): child (1,5,0), scaled (2,10,0), rotated about +y (0,10,-2), moved (10,10,-2),
  // mirrored (10,10,2).
  EXPECT_TRUE(has_vertex(g.model.meshes[0], {10, 10, 2}, t));
  EXPECT_TRUE(has_vertex(g.model.meshes[0], {10, 10, 0}, t));  // (0,0,0)
  EXPECT_TRUE(has_vertex(g.model.meshes[0], {10, 12, 2}, t));  // (1,1,0)
  EXPECT_TRUE(t.flips_orientation());                          // the mirror

  // As a scene's mesh: the one placement is transformed into Scene::meshes, facing as before.
  const std::string plain = tmp.write("plain.gltf", GltfFile().json());
  const Scene s = test::parse(
      test::scene_with(
          R"("shapes": [{"type": "mesh", "file": "tree.gltf"}, {"type": "mesh", "file": "plain.gltf"}])"),
      tmp.dir());
  ASSERT_EQ(s.meshes.size(), 2u);
  EXPECT_TRUE(s.instances.empty());
  EXPECT_TRUE(has_vertex(s.meshes[0], {10, 10, 2}));
  // glTF's quad faces +z (counter-clockwise seen from +z); mirrored, it faces lmm's -z, still
  // counter-clockwise seen from the side it faces.
  const TriangleMesh& q = s.meshes[1];
  const Vec3 n = cross(q.vertex(q.indices[1]) - q.vertex(q.indices[0]),
                       q.vertex(q.indices[2]) - q.vertex(q.indices[0]));
  EXPECT_LT(n.z, 0.0);
}

TEST(GltfLoader, AMeshUsedBySeveralNodesBecomesInstances) {
  TempDir tmp;
  GltfFile f;
  f.meshes = R"([{"name": "shared", "primitives": [{"attributes": {"POSITION": 0}, "indices": 1}]},
                 {"name": "once", "primitives": [{"attributes": {"POSITION": 0}, "indices": 1}]}])";
  f.nodes = R"([{"children": [1, 2, 3]}, {"mesh": 0}, {"mesh": 0, "translation": [3, 0, 0]},
               {"mesh": 1, "translation": [0, 4, 0]}])";
  tmp.write("m.gltf", f.json());
  const Scene s =
      test::parse(test::scene_with(R"("shapes": [{"type": "mesh", "file": "m.gltf"}])"), tmp.dir());
  ASSERT_EQ(s.prototypes.size(), 1u);  // stored once
  ASSERT_EQ(s.instances.size(), 2u);
  EXPECT_EQ(s.instances[0].name, "shared");
  EXPECT_TRUE(has_vertex(s.prototypes[0], {3, 0, 0}, s.instances[1].object_to_world));
  EXPECT_TRUE(has_vertex(s.prototypes[0], {4, 0, 0}, s.instances[1].object_to_world));
  ASSERT_EQ(s.meshes.size(), 1u);
  EXPECT_EQ(s.meshes[0].name, "once");
  EXPECT_TRUE(has_vertex(s.meshes[0], {0, 4, 0}));
  EXPECT_EQ(s.triangle_count(), 6u);

  // An "instances" shape places the file's node placements at each of its transforms.
  const Scene i =
      test::parse(test::scene_with(R"("materials": {"white": {}}, "shapes": [{"type": "instances",
        "file": "m.gltf", "material": "white", "transforms": [[], [{"translate": [0, 0, 10]}]]}])"),
                  tmp.dir());
  ASSERT_EQ(i.instances.size(), 6u);
  EXPECT_EQ(i.prototypes.size(), 2u);
  EXPECT_TRUE(has_vertex(i.prototypes[i.instances[4].prototype], {4, 0, 10},
                         i.instances[4].object_to_world));
}

TEST(GltfLoader, MaterialsMapOntoTheWhittedMaterial) {
  TempDir tmp;
  GltfFile f;
  f.more = R"("materials": [
      {"name": "rough", "pbrMetallicRoughness": {"baseColorFactor": [0.8, 0.4, 0.2, 1],
       "metallicFactor": 0, "roughnessFactor": 1}},
      {"name": "polished", "pbrMetallicRoughness": {"baseColorFactor": [0.8, 0.4, 0.2, 1],
       "metallicFactor": 0, "roughnessFactor": 0.3}},
      {"name": "metal", "pbrMetallicRoughness": {"baseColorFactor": [0.9, 0.9, 0.9, 1],
       "metallicFactor": 1, "roughnessFactor": 0.3}},
      {"name": "glass", "extensions": {"KHR_materials_transmission": {"transmissionFactor": 0.9},
       "KHR_materials_ior": {"ior": 1.33}}},
      {"name": "veil", "alphaMode": "BLEND", "pbrMetallicRoughness": {"baseColorFactor": [1, 1, 1, 0.25]}}],)";
  std::string prims;
  for (int m = 0; m <= 5; ++m)  // the sixth has no material
    prims += std::string(m ? ", " : "") + R"({"attributes": {"POSITION": 0}, "indices": 1)" +
             (m < 5 ? ", \"material\": " + std::to_string(m) : std::string()) + "}";
  f.meshes = "[{\"primitives\": [" + prims + "]}]";
  const GltfModel g = load_gltf(tmp.write("m.gltf", f.json()));
  ASSERT_EQ(g.model.materials.size(), 6u);
  const auto& m = g.model.materials;
  EXPECT_EQ(m[0].name, "rough");
  EXPECT_NEAR(m[0].kd, 0.8, 1e-9);  // the base colour's largest component
  EXPECT_NEAR(m[0].colour.g / m[0].colour.r, 0.5, 1e-9);
  EXPECT_NEAR(m[0].colour.b / m[0].colour.r, 0.25, 1e-9);
  EXPECT_EQ(m[0].ks, 0.0);  // fully rough: no highlight
  EXPECT_GT(m[1].ks, 0.0);
  EXPECT_GT(m[1].exponent, m[0].exponent);  // smoother, tighter
  EXPECT_GT(m[2].ks, m[1].ks);              // a metal's highlight is its colour's
  EXPECT_LT(m[2].kd, 0.9);                  // and it gives up diffuse
  EXPECT_NEAR(m[3].kt, 0.9, 1e-9);
  EXPECT_NEAR(m[3].eta, 1.33, 1e-9);
  EXPECT_NEAR(m[4].kt, 0.75, 1e-9);  // blended coverage 0.25
  EXPECT_EQ(m[4].eta, 1.0);          // lets light through without refracting
  EXPECT_EQ(m[0].kt, 0.0);
  EXPECT_TRUE(g.model.uses_fallback_material);
  EXPECT_EQ(m[5].name, "default");
  EXPECT_EQ(m[5].colour, Rgb(1.0));
  EXPECT_EQ(g.model.meshes[5].material, 5u);
  EXPECT_NE(joined(g.model.warnings).find("1 primitives have no material"), std::string::npos);

  // In a scene, the parts take their materials, which join the scene's list.
  tmp.write("m.gltf", f.json());
  const Scene s =
      test::parse(test::scene_with(R"("shapes": [{"type": "mesh", "file": "m.gltf"}])"), tmp.dir());
  ASSERT_EQ(s.materials.size(), 6u);
  EXPECT_EQ(s.materials[s.meshes[3].material].name, "glass");
}

TEST(GltfLoader, TexturesVertexColoursAndLinesAreWarnedOnceEach) {
  TempDir tmp;
  GltfFile f;
  f.more = R"("materials": [{"pbrMetallicRoughness": {"baseColorTexture": {"index": 0}}},
                            {"pbrMetallicRoughness": {"baseColorTexture": {"index": 0}}}],
              "textures": [{"source": 0}], "images": [{"uri": "missing.png"}],)";
  f.meshes = R"([{"primitives": [
      {"attributes": {"POSITION": 0, "COLOR_0": 0}, "indices": 1, "material": 0},
      {"attributes": {"POSITION": 0, "COLOR_0": 0}, "indices": 1, "material": 1},
      {"attributes": {"POSITION": 0}, "indices": 1, "mode": 1}]}])";
  const GltfModel g = load_gltf(tmp.write("t.gltf", f.json()));
  EXPECT_EQ(g.model.meshes.size(), 2u);  // the lines are not rendered
  const std::string w = joined(g.model.warnings);
  auto count = [&](const std::string& s) {
    size_t n = 0;
    for (size_t at = w.find(s); at != std::string::npos; at = w.find(s, at + 1)) ++n;
    return n;
  };
  EXPECT_EQ(count("textures are not supported"), 1u) << w;
  EXPECT_EQ(count("vertex colours (COLOR_0) are not supported"), 1u) << w;
  EXPECT_EQ(count("1 primitives of points or lines skipped"), 1u) << w;
}

TEST(GltfLoader, PointLightsAndTheFirstCameraComeFromTheirNodes) {
  TempDir tmp;
  GltfFile f;
  f.more = R"("extensionsUsed": ["KHR_lights_punctual"],
    "extensions": {"KHR_lights_punctual": {"lights": [
      {"type": "point", "color": [1, 0.5, 0.5], "intensity": 20},
      {"type": "spot", "intensity": 5, "spot": {}}, {"type": "directional"}]}},
    "cameras": [{"type": "perspective", "perspective": {"yfov": 0.5, "aspectRatio": 2, "znear": 0.1}},
                {"type": "perspective", "perspective": {"yfov": 1.0, "znear": 0.1}}],)";
  f.nodes = R"([{"mesh": 0},
    {"translation": [0, 4, -2], "extensions": {"KHR_lights_punctual": {"light": 0}}},
    {"extensions": {"KHR_lights_punctual": {"light": 1}}},
    {"extensions": {"KHR_lights_punctual": {"light": 2}}},
    {"translation": [0.5, 0.5, 10], "camera": 0}, {"camera": 1}])";
  f.scenes = R"([{"nodes": [0, 1, 2, 3, 4, 5]}])";
  const std::string path = tmp.write("lit.gltf", f.json());
  const GltfModel g = load_gltf(path);
  ASSERT_EQ(g.lights.size(), 1u);
  EXPECT_LT(length(g.lights[0].position - Vec3{0, 4, 2}), 1e-12);  // z mirrored
  EXPECT_EQ(g.lights[0].intensity, Rgb(20, 10, 10));
  const std::string w = joined(g.model.warnings);
  EXPECT_NE(w.find("spot lights are not supported"), std::string::npos) << w;
  EXPECT_NE(w.find("directional lights are not supported"), std::string::npos) << w;
  ASSERT_TRUE(g.camera.has_value());
  EXPECT_LT(length(g.camera->eye - Vec3{0.5, 0.5, -10}), 1e-12);
  EXPECT_GT(g.camera->look_at.z, g.camera->eye.z);  // glTF's -z view, mirrored: towards the quad
  EXPECT_NEAR(g.camera->look_at.x, 0.5, 1e-12);
  EXPECT_NEAR(g.camera->vertical_fov_degrees, 0.5 * 180.0 / kPi, 1e-9);
  EXPECT_EQ(g.camera->width, 2 * g.camera->height);

  // Rendered directly, the model keeps its light (no key light) and its camera.
  const Scene s = load_scene(path);
  ASSERT_EQ(s.lights.size(), 1u);
  EXPECT_NEAR(s.lights[0].intensity.g, 10.0, 1e-9);
  EXPECT_NEAR(s.camera.eye.z, -10.0, 1e-6);
  EXPECT_NEAR(s.camera.vertical_fov_degrees, 0.5 * 180.0 / kPi, 1e-5);
}

TEST(GltfLoader, GlbAndExternalBuffersReadTheSameMesh) {
  TempDir tmp;
  GltfFile f;
  const GltfModel embedded = load_gltf(tmp.write("e.gltf", f.json()));
  const GltfModel binary = load_gltf(tmp.write("b.glb", f.glb()));
  tmp.write("quad.bin", f.bin());
  f.bin_uri = "quad.bin";
  const GltfModel external = load_gltf(tmp.write("x.gltf", f.json()));
  for (const GltfModel* g : {&binary, &external}) {
    ASSERT_EQ(g->model.meshes.size(), 1u);
    EXPECT_EQ(g->model.meshes[0].indices, embedded.model.meshes[0].indices);
    for (uint32_t v = 0; v < 4; ++v)
      EXPECT_EQ(g->model.meshes[0].vertex(v), embedded.model.meshes[0].vertex(v));
  }
  f.bin_uri = "gone.bin";
  const std::string path = tmp.write("gone.gltf", f.json());
  try {
    load_gltf(path);
    FAIL();
  } catch (const SceneError& e) {
    EXPECT_NE(std::string(e.what()).find(path + ": error: cannot read glTF: "), std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("gone.bin"), std::string::npos) << e.what();
  }
}

TEST(GltfLoader, BadFilesAreLocatedByFileAndJsonPointer) {
  TempDir tmp;
  const std::string bad = tmp.path("bad.gltf");
  auto expect = [&](const GltfFile& f, const std::string& message) {
    EXPECT_EQ(gltf_error(tmp, f), bad + ": error: " + message);
  };
  GltfFile f;
  f.meshes = R"([{"primitives": [{"attributes": {"POSITION": 0}, "indices": 7}]}])";
  expect(f, "/meshes/0/primitives/0/indices: accessor 7 out of range (the file has 2 accessors)");
  f = GltfFile();
  f.accessors = R"([{"bufferView": 0, "componentType": 5126, "count": 100, "type": "VEC3"},
                    {"bufferView": 1, "componentType": 5123, "count": 6, "type": "SCALAR"}])";
  expect(f,
         "/accessors/0: 100 elements of 12 bytes at offset 0 (stride 12) overrun buffer view "
         "0's 48 bytes");
  f = GltfFile();
  f.buffer_views =
      R"([{"buffer": 0, "byteLength": 48}, {"buffer": 0, "byteOffset": 48, "byteLength": 1200}])";
  expect(f, "/bufferViews/1: bytes [48, 1248) lie beyond buffer 0's 60 bytes");
  f = GltfFile();
  f.accessors = R"([{"bufferView": 0, "componentType": 5126, "count": 4, "type": "VEC3"},
                    {"bufferView": 3, "componentType": 5123, "count": 6, "type": "SCALAR"}])";
  expect(f, "/accessors/1/bufferView: buffer view 3 out of range (the file has 2 buffer views)");
  f = GltfFile();
  f.indices = {0, 1, 9, 0, 2, 3};
  expect(f,
         "/meshes/0/primitives/0/indices: index 9 (element 2 of accessor 1) out of range: 4 "
         "vertices");
  f = GltfFile();
  f.positions[7] = std::nanf("");
  expect(f, "/meshes/0/primitives/0/attributes/POSITION: vertex 2 of accessor 0 is not finite");
  f = GltfFile();
  f.meshes = R"([{"primitives": [{"attributes": {"POSITION": 1}, "indices": 0}]}])";
  expect(f, "/accessors/1/type: expected VEC3 for POSITION");
  f = GltfFile();
  f.nodes = R"([{"children": [1]}, {"mesh": 0, "children": [0]}])";
  expect(f, "/nodes/1/children/0: node 0 is its own ancestor");
  f = GltfFile();
  f.nodes = R"([{"children": [1, 1]}, {"mesh": 0}])";
  expect(f, "/nodes/0/children/1: node 1 has two parents (glTF nodes form trees)");
  f = GltfFile();
  f.nodes = R"([{"mesh": 5}])";
  expect(f, "/nodes/0/mesh: mesh 5 out of range (the file has 1 meshes)");
  f = GltfFile();
  f.nodes = R"([{"mesh": 0, "scale": [1, 2]}])";
  expect(f, "/nodes/0/scale: expected 3 numbers");
  f = GltfFile();
  f.more = R"("materials": [{"pbrMetallicRoughness": {"metallicFactor": 2}}],)";
  f.meshes = R"([{"primitives": [{"attributes": {"POSITION": 0}, "indices": 1, "material": 0}]}])";
  expect(f, "/materials/0/pbrMetallicRoughness/metallicFactor: must be in [0, 1], found 2.000000");
  f = GltfFile();
  f.meshes = R"([{"primitives": [{"attributes": {"POSITION": 0}, "indices": 1, "material": 3}]}])";
  expect(f, "/meshes/0/primitives/0/material: material 3 out of range (the file has 0 materials)");
  f = GltfFile();
  f.nodes = R"([{}])";
  expect(f, "/scenes: the scene places no triangle mesh (no node with a mesh of triangles)");
  // Not JSON at all: tinygltf's message, after the file's name.
  const std::string text = tmp.write("text.gltf", "{\"asset\": ");
  try {
    load_gltf(text);
    FAIL();
  } catch (const SceneError& e) {
    EXPECT_EQ(std::string(e.what()).rfind(text + ": error: cannot read glTF: ", 0), 0u) << e.what();
  }
}

// A chain of 20,000 nodes is walked without recursion: no stack to overflow (recursion overflowed
// at a thousand under AddressSanitizer).
TEST(GltfLoader, ADeepNodeChainLoads) {
  TempDir tmp;
  GltfFile f;
  f.nodes = "[";
  for (int n = 0; n < 20000; ++n)
    f.nodes += "{\"translation\": [0, 1, 0], \"children\": [" + std::to_string(n + 1) + "]}, ";
  f.nodes += "{\"mesh\": 0}]";
  const GltfModel g = load_gltf(tmp.write("deep.gltf", f.json()));
  ASSERT_EQ(g.model.placements.size(), 1u);
  EXPECT_EQ(g.model.placements[0].object_to_world.point({0, 0, 0}), Vec3(0, 20000, 0));
}

TEST(GltfLoader, DegenerateTrianglesAreDroppedAndReportedByTheMeshCode) {
  TempDir tmp;
  GltfFile f;
  f.positions = {0, 0, 0, 1, 0, 0, 1, 1, 0, 2, 2, 0};  // triangle (0, 2, 3) is a line
  tmp.write("m.gltf", f.json());
  std::vector<std::string> warnings;
  SceneLoadOptions options;
  options.on_warning = [&](const SourceLocation&, const std::string& m) { warnings.push_back(m); };
  const std::string text = test::scene_with(R"("shapes": [{"type": "mesh", "file": "m.gltf"}])");
  const Scene s = test::parse(text, tmp.dir(), options);
  EXPECT_EQ(s.triangle_count(), 1u);
  EXPECT_NE(joined(warnings).find("dropped 1 zero-area triangles of 2 in mesh \"m.gltf\""),
            std::string::npos)
      << joined(warnings);
  f.positions = {0, 0, 0, 1, 0, 0, 2, 0, 0, 3, 0, 0};  // all on a line
  tmp.write("m.gltf", f.json());
  test::expect_error(text, "mesh \"m.gltf\" has no triangles of non-zero area", "\"m.gltf\"",
                     tmp.dir());
}

const char* kEngine =
    "/usr/share/assimp/models/glTF2/2CylinderEngine-glTF-Binary/2CylinderEngine.glb";

TEST(GltfLoader, TheTwoCylinderEngineLoadsInstancedWithItsCamera) {
  if (!std::filesystem::exists(kEngine))
    GTEST_SKIP() << kEngine << " is not installed (Debian's assimp-testmodels)";
  const GltfModel g = load_gltf(kEngine);
  EXPECT_GT(g.model.meshes.size(), 20u);
  EXPECT_GT(g.model.placements.size(), g.model.meshes.size());  // meshes used by several nodes
  EXPECT_EQ(g.model.materials.size(), 34u);
  ASSERT_TRUE(g.camera.has_value());
  EXPECT_EQ(g.camera->width, g.camera->height);  // its aspect ratio 1
  const Scene s = load_scene(kEngine);
  EXPECT_GT(s.instances.size(), 0u);
  EXPECT_GT(s.triangle_count(), s.stored_triangle_count());
  ASSERT_FALSE(s.meshes.empty());
  EXPECT_EQ(s.meshes.back().name, "floor");
  const Bounds3 b = g.model.bounds();
  for (uint32_t v = 0; v < s.meshes.back().vertex_count(); ++v)
    EXPECT_LT(s.meshes.back().vertex(v).y, b.lo.y);  // under the engine
}

}  // namespace
}  // namespace lmm

namespace lmm {
namespace {

// Never a crash: bytes of a small GLB and glTF changed at random (a fixed seed) load or fail
// with a SceneError, nothing else.
TEST(GltfLoader, CorruptedFilesLoadOrFailWithASceneError) {
  test::GltfFile f;
  f.nodes = R"([{"mesh": 0, "translation": [1, 2, 3]}, {"mesh": 0, "scale": [2, 2, 2]}])";
  f.scenes = R"([{"nodes": [0, 1]}])";
  uint64_t state = 0x9E3779B97F4A7C15ull;
  auto next = [&] {
    state ^= state << 13, state ^= state >> 7, state ^= state << 17;
    return state;
  };
  size_t loaded = 0, refused = 0;
  for (const std::string& original : {f.glb(), f.json()}) {
    for (int trial = 0; trial < 400; ++trial) {
      std::string data = original;
      const int changes = 1 + int(next() % 4);
      for (int c = 0; c < changes; ++c) {
        const size_t at = next() % data.size();
        // Digits and structural characters as often as random bytes: they reach deeper.
        static const char kChars[] = "0123456789-.e[]{},:\"9";
        data[at] = next() % 2 ? kChars[next() % (sizeof kChars - 1)] : char(next());
      }
      try {
        parse_gltf(data, "fuzz.gltf");
        ++loaded;
      } catch (const SceneError&) {
        ++refused;
      }
    }
  }
  EXPECT_EQ(loaded + refused, 800u);
  EXPECT_GT(refused, 0u);
  EXPECT_GT(loaded, 0u);  // changes that keep the file readable are read
}

}  // namespace
}  // namespace lmm
