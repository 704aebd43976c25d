// PLY and OBJ loading, the PLY writer, and the procedural mesh generator.

#include <gtest/gtest.h>

#include <algorithm>

#include "apps/generate/mesh_generator.h"
#include "core/mesh_io.h"
#include "core/scene_loader.h"
#include "core/stats.h"
#include "tests/core/scene_test_support.h"

namespace lmm {
namespace {

using namespace lmm::test;

void expect_load_error(const std::string& path, const std::string& message, int line, int column) {
  try {
    load_ply(path);
    ADD_FAILURE() << "no error loading " << path;
  } catch (const SceneError& e) {
    EXPECT_NE(e.message().find(message), std::string::npos) << e.what() << "\nwanted: " << message;
    EXPECT_EQ(e.where().file, path);
    EXPECT_EQ(e.where().line, line) << e.what();
    EXPECT_EQ(e.where().column, column) << e.what();
  }
}

// Everything a renderer sees of a mesh, for exact comparisons.
void expect_same_mesh(const TriangleMesh& a, const TriangleMesh& b) {
  EXPECT_EQ(a.vertex_count(), b.vertex_count());
  EXPECT_TRUE(std::ranges::equal(a.positions(), b.positions()));
  EXPECT_EQ(a.normals, b.normals);
  EXPECT_EQ(a.indices, b.indices);
}

TEST(PlyLoader, AsciiWithNormalsExtraPropertiesAndPolygons) {
  TempDir tmp;
  const std::string path =
      tmp.write("a.ply",
                "ply\r\nformat ascii 1.0\ncomment made by hand\nobj_info nothing\n"
                "element vertex 5\nproperty double x\nproperty float y\nproperty float z\n"
                "property uchar red\nproperty float nx\nproperty float ny\nproperty float nz\n"
                "property list uchar float extra\n"
                "element face 2\nproperty uchar flags\nproperty list uchar uint "
                "vertex_indices\nproperty float weight\n"
                "element edge 1\nproperty int vertex1\nproperty int vertex2\n"
                "end_header\n"
                "0 0 0 255 0 0 1 2 0.5 0.5\n1 0 0 0 0 0 1 0\n1 1 0 0 0 0 1 1 7\n0 1 0 0 0 0 1 "
                "0\n0.5 2 0 0 0 0 1 0\n"
                "9 4 0 1 2 3 0.5\n7 3 2 4 3 1.0\n0 1\n");
  const TriangleMesh m = load_ply(path);
  EXPECT_EQ(m.name, "a");
  EXPECT_EQ(m.vertex_count(), 5u);
  ASSERT_EQ(m.positions().size(), 15u);
  EXPECT_EQ(m.vertex(4), Vec3(0.5, 2, 0));
  ASSERT_TRUE(m.has_normals());
  EXPECT_EQ(m.normals.size(), 15u);
  EXPECT_EQ(m.normals[2], 1.0f);
  // The quad is a fan from its first corner.
  EXPECT_EQ(m.indices, (std::vector<uint32_t>{0, 1, 2, 0, 2, 3, 2, 4, 3}));
}

TEST(PlyLoader, BinaryRoundTripWithWritePlyBinary) {
  TempDir tmp;
  TriangleMesh mesh = make_uv_sphere({1, 2, 3}, 0.5, 12, 6);
  write_ply_binary(tmp.path("s.ply"), mesh);
  const TriangleMesh back = load_ply(tmp.path("s.ply"));
  expect_same_mesh(back, mesh);
  EXPECT_EQ(back.name, "s");

  mesh.normals.clear();
  write_ply_binary(tmp.path("flat.ply"), mesh);
  const TriangleMesh flat = load_ply(tmp.path("flat.ply"));
  EXPECT_FALSE(flat.has_normals());
  expect_same_mesh(flat, mesh);
}

// A big-endian file with an int face count, short indices, and a double coordinate.
TEST(PlyLoader, BinaryBigEndianAndOtherTypes) {
  TempDir tmp;
  std::string data =
      "ply\nformat binary_big_endian 1.0\nelement vertex 3\nproperty double x\nproperty float y\n"
      "property int16 z\nelement face 1\nproperty list int ushort vertex_indices\nend_header\n";
  auto put = [&](const void* p, size_t n) {
    const char* c = static_cast<const char*>(p);
    for (size_t i = 0; i < n; ++i) data += c[n - 1 - i];  // this machine is little-endian
  };
  const double xs[3] = {0.25, 1.5, 0};
  const float ys[3] = {0, 0, 2};
  const int16_t zs[3] = {-1, 3, 7};
  for (int i = 0; i < 3; ++i) {
    put(&xs[i], 8);
    put(&ys[i], 4);
    put(&zs[i], 2);
  }
  const int32_t count = 3;
  put(&count, 4);
  for (const uint16_t index : {uint16_t{2}, uint16_t{1}, uint16_t{0}}) put(&index, 2);
  const TriangleMesh m = load_ply(tmp.write("be.ply", data));
  EXPECT_EQ(m.vertex(0), Vec3(0.25, 0, -1));
  EXPECT_EQ(m.vertex(1), Vec3(1.5, 0, 3));
  EXPECT_EQ(m.vertex(2), Vec3(0, 2, 7));
  EXPECT_EQ(m.indices, (std::vector<uint32_t>{2, 1, 0}));
}

TEST(PlyLoader, HeaderErrorsNameTheLineAndWord) {
  TempDir tmp;
  const std::string head = "ply\nformat ascii 1.0\n";
  expect_load_error(tmp.write("1.ply", "solid cube\n"),
                    "not a PLY file: the first line must be 'ply'", 1, 1);
  expect_load_error(tmp.write("2.ply", "ply\nformat binary 1.0\n"), "unknown PLY format 'binary'",
                    2, 8);
  expect_load_error(tmp.write("3.ply", head + "element vertex 3\nproperty float x\n"),
                    "PLY header has no 'end_header' line", 4, 0);
  expect_load_error(tmp.write("4.ply", head + "element vertex 3\nproperty flot x\nend_header\n"),
                    "unknown PLY property type 'flot'", 4, 10);
  expect_load_error(tmp.write("5.ply", head + "element vertex many\nend_header\n"),
                    "element count must be a non-negative integer, found 'many'", 3, 16);
  expect_load_error(tmp.write("6.ply", head + "element vertex 1\nproperty float x\nproperty float "
                                              "y\nproperty float z\nend_header\n0 0 0\n"),
                    "PLY file has no 'face' element", 0, 0);
  expect_load_error(
      tmp.write("7.ply",
                head + "element vertex 1\nproperty float x\nproperty float y\n"
                       "element face 0\nproperty list uchar int vertex_indices\nend_header\n"),
      "PLY vertex element has no 'z' property", 3, 1);
  expect_load_error(tmp.write("8.ply", head + "elemnt vertex 3\nend_header\n"),
                    "unknown 'elemnt' in PLY header (did you mean 'element'?)", 3, 1);
  // Free text that is no misspelt keyword is taken as a comment, as old Blender exporters wrote.
  const TriangleMesh m = load_ply(
      tmp.write("9.ply", head + "Created by Blender3D 247\nelement vertex 3\n"
                                "property float x\nproperty float y\nproperty float z\nelement "
                                "face 1\nproperty list uchar int vertex_indices\n"
                                "end_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n"));
  EXPECT_EQ(m.triangle_count(), 1u);
}

TEST(PlyLoader, BodyErrors) {
  TempDir tmp;
  const std::string head =
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float "
      "z\n"
      "element face 1\nproperty list uchar int vertex_indices\nend_header\n";
  expect_load_error(tmp.write("1.ply", head + "0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n"),
                    "face 0 refers to vertex 3, but the file has 3 vertices", 13, 1);
  expect_load_error(tmp.write("2.ply", head + "0 0 0\n1 zero 0\n0 1 0\n3 0 1 2\n"),
                    "expected a number for property 'y' of vertex 1, found 'zero'", 11, 3);
  // Long enough for the header's counts (at least 2 bytes a value), yet one vertex short.
  expect_load_error(tmp.write("3.ply", head + "0.00000 0.00000 0.00000\n1.00000 0.00000 0.00000\n"),
                    "PLY file ends inside element 'vertex' (item 2 of 3)", 12, 0);
  // Binary: a file cut short names the element and item.
  TriangleMesh mesh = make_uv_sphere({0, 0, 0}, 1, 8, 4);
  write_ply_binary(tmp.path("full.ply"), mesh);
  std::ifstream in(tmp.path("full.ply"), std::ios::binary);
  std::string data((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  data.resize(data.size() - 20);
  expect_load_error(tmp.write("cut.ply", data), "PLY file ends inside element 'face'", 0, 0);
}

// A header whose counts the file cannot hold is refused at the count, before the loader sizes
// its arrays from it (a 1 KB file claiming 1e8 vertices used to allocate 2.4 GB first).
TEST(PlyLoader, CountsLargerThanTheFileAreRefusedAtTheHeader) {
  TempDir tmp;
  const std::string props =
      "property float x\nproperty float y\nproperty float z\n"
      "element face 1\nproperty list uchar int vertex_indices\nend_header\n";
  const std::string body(1000, ' ');
  expect_load_error(
      tmp.write("big.ply", "ply\nformat binary_little_endian 1.0\nelement vertex 100000000\n" +
                               props + body),
      "PLY element 'vertex' declares 100000000 items of at least 12 bytes each, but only 1000 "
      "bytes",
      3, 16);
  expect_load_error(
      tmp.write("huge.ply",
                "ply\nformat binary_big_endian 1.0\nelement vertex 4000000000\n" + props + body),
      "declares 4000000000 items", 3, 16);
  // ASCII: at least two bytes a value. 3 vertices x 3 values need 18 bytes, the face (an empty list at least) 2 more.
  const std::string ascii = "ply\nformat ascii 1.0\nelement vertex 3\n" + props;
  expect_load_error(tmp.write("a.ply", ascii + "0 0 0\n1 0 0\n0 1 0\n"),
                    "PLY element 'face' declares 1 items of at least 2 bytes each, but only 1", 7,
                    14);
  // The smallest body that fits the counts still loads.
  EXPECT_EQ(load_ply(tmp.write("b.ply", ascii + "0 0 0\n1 0 0\n0 1 0\n3 0 1 2")).triangle_count(),
            1u);
  // A count for an element with no properties would loop without reading a byte.
  expect_load_error(tmp.write("c.ply", "ply\nformat ascii 1.0\nelement junk 1000000000000\n"
                                       "element vertex 3\n" + props + "0 0 0\n1 0 0\n0 1 0\n3 0 1 2"),
                    "PLY element 'junk' has no properties but a count of 1000000000000", 3, 14);
}

TEST(ObjLoader, MtlMaterialsMapToWhittedMaterials) {
  TempDir tmp;
  tmp.write("m.mtl",
            "newmtl red\nKd 0.8 0.4 0.2\nKs 0.1 0.3 0.2\nNs 50\n"
            "newmtl glass\nKd 0 0 0\nKs 0.5 0.5 0.5\nNi 1.5\nd 0.25\nillum 7\n"
            "newmtl filter\nKd 0.5 0.5 0.5\nTf 0.2 0.6 0.4\nillum 4\n"
            "newmtl opaque_tf\nKd 0.5 0.5 0.5\nTf 1 1 1\nillum 2\n"
            "newmtl mirror\nKd 0.1 0.1 0.1\nKs 0.9 0.9 0.9\nillum 3\n");
  const std::string obj = tmp.write("m.obj",
                                    "mtllib m.mtl\n"
                                    "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\n"
                                    "vn 0 0 1\nvn 1 0 0\n"
                                    "f 1 2 5\n"  // before any usemtl: the default material
                                    "usemtl red\nf 1//1 2//1 3//1 4//1\n"
                                    "usemtl glass\nf 1 2 3\n"
                                    "usemtl red\nf 1//2 3//1 5//1\n"
                                    "usemtl mirror\nf 3 4 5\n"
                                    "usemtl filter\nf 2 3 4\n"
                                    "usemtl opaque_tf\nf 1 3 4\n");
  const MeshModel model = load_obj(obj);
  ASSERT_EQ(model.materials.size(), 6u);
  const Material& red = model.materials[0];
  EXPECT_EQ(red.name, "red");
  EXPECT_NEAR(red.kd, 0.8, 1e-6);
  EXPECT_NEAR(red.colour.r, 1.0, 1e-6);
  EXPECT_NEAR(red.colour.g, 0.5, 1e-6);
  EXPECT_NEAR(red.colour.b, 0.25, 1e-6);
  EXPECT_NEAR(red.ks, 0.3, 1e-6);
  EXPECT_NEAR(red.exponent, 50.0, 1e-6);
  EXPECT_EQ(red.kt, 0.0);
  EXPECT_EQ(red.kr, 0.0);
  const Material& glass = model.materials[1];
  EXPECT_EQ(glass.kd, 0.0);
  EXPECT_EQ(glass.colour, Rgb(1.0));
  EXPECT_NEAR(glass.kt, 0.75, 1e-6);
  EXPECT_NEAR(glass.eta, 1.5, 1e-6);
  EXPECT_NEAR(glass.kr, 0.5, 1e-6);               // illum 7 reflects
  EXPECT_NEAR(model.materials[2].kt, 0.6, 1e-6);  // Tf under a transparent illum model
  EXPECT_EQ(model.materials[3].kt, 0.0);          // "Tf 1 1 1" on an opaque model means nothing
  EXPECT_NEAR(model.materials[4].kr, 0.9, 1e-6);
  EXPECT_EQ(model.materials[5].name, "default");
  EXPECT_EQ(model.materials[5].kd, Material().kd);

  // One mesh per material used, in material order.
  ASSERT_EQ(model.meshes.size(), 6u);
  const TriangleMesh& red_mesh = model.meshes[0];
  EXPECT_EQ(red_mesh.material, 0u);
  EXPECT_EQ(red_mesh.name, "m/red");
  EXPECT_EQ(red_mesh.triangle_count(), 3u);  // a fanned quad and a triangle
  ASSERT_TRUE(red_mesh.has_normals());
  // Position 1 appears with two different normals, so it becomes two vertices.
  EXPECT_EQ(red_mesh.vertex_count(), 6u);
  EXPECT_EQ(red_mesh.positions().size(), 3 * red_mesh.vertex_count());
  EXPECT_FALSE(model.meshes[1].has_normals());
  EXPECT_EQ(model.meshes.back().material, 5u);
  EXPECT_EQ(model.meshes.back().vertex(2), Vec3(0, 0, 1));
  EXPECT_TRUE(model.missing_material_libraries.empty());
  EXPECT_EQ(model.bounds().hi, Vec3(1, 1, 1));
}

// MTL coefficients multiply into radiance like a scene's: Kd or Ks beyond the bound on
// reflectances is an error naming the OBJ file and the material; an illum-3 mirror's Ks becomes
// at most kr = 1.
TEST(ObjLoader, MtlCoefficientsBeyondTheReflectanceBoundAreErrors) {
  TempDir tmp;
  const std::string faces = "mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl hot\nf 1 2 3\n";
  for (const char* line : {"Kd 1 1e30 1", "Ks 2e3 0 0", "Ks 1 1 3e38"}) {
    tmp.write("m.mtl", std::string("newmtl hot\n") + line + "\n");
    const std::string obj = tmp.write("m.obj", faces);
    try {
      load_obj(obj);
      ADD_FAILURE() << "no error for " << line;
    } catch (const SceneError& e) {
      EXPECT_EQ(e.where().file, obj);
      EXPECT_NE(e.message().find("material \"hot\" of its MTL has " + std::string(line, 2)),
                std::string::npos)
          << e.message();
    }
  }
  tmp.write("m.mtl", "newmtl hot\nKs 5 5 5\nillum 3\n");
  const MeshModel model = load_obj(tmp.write("m.obj", faces));
  EXPECT_EQ(model.materials.at(0).ks, 5.0);
  EXPECT_EQ(model.materials.at(0).kr, 1.0);
}

TEST(ObjLoader, ErrorsNameTheObjFile) {
  TempDir tmp;
  const std::string bad = tmp.write("bad.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf 1 2 9\n");
  try {
    load_obj(bad);
    FAIL();
  } catch (const SceneError& e) {
    EXPECT_EQ(e.where().file, bad);
    EXPECT_EQ(e.where().line, 5);
    EXPECT_NE(
        e.message().find("face refers to a vertex that does not exist (the file has 3 vertices)"),
        std::string::npos);
  }
  const std::string zero = tmp.write("zero.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n");
  try {
    load_obj(zero);
    FAIL();
  } catch (const SceneError& e) {
    EXPECT_EQ(e.where().line, 4) << e.what();
    EXPECT_NE(e.message().find("cannot parse OBJ"), std::string::npos);
  }
  EXPECT_THROW(load_obj(tmp.path("absent.obj")), SceneError);
  const MeshModel lost =
      load_obj(tmp.write("lost.obj", "mtllib nowhere.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n"));
  EXPECT_EQ(lost.missing_material_libraries, std::vector<std::string>{"nowhere.mtl"});
}

// tinyobjloader reads these as 0; lmm names them at their place, as the PLY reader does.
TEST(ObjLoader, NonFiniteCoordinatesAreLocatedErrors) {
  TempDir tmp;
  for (const char* bad : {"nan", "inf", "-Infinity"}) {
    const std::string text = std::string("v 0 0 0\nv 1 0 0\nvn 0 0 1\nv 0 ") + bad + " 0\nf 1 2 3\n";
    try {
      load_obj(tmp.write("bad.obj", text));
      ADD_FAILURE() << bad << " was accepted";
    } catch (const SceneError& e) {
      EXPECT_EQ(e.where().line, 4) << e.what();
      EXPECT_EQ(e.where().column, 5) << e.what();
      EXPECT_NE(e.message().find(std::string("'") + bad + "' is not a finite number"),
                std::string::npos)
          << e.what();
    }
  }
  const std::string normal = "v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 nan 1\nf 1 2 3\n";
  EXPECT_THROW(load_obj(tmp.write("bad_normal.obj", normal)), SceneError);
  // Texture coordinates and names are not coordinates of the shape.
  EXPECT_NO_THROW(load_obj(tmp.write("fine.obj", "o info\nv 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nf 1 2 3\n")));
}

const char* kWusonPly = "/usr/share/assimp/models/PLY/Wuson.ply";
const char* kWusonObj = "/usr/share/assimp/models/OBJ/WusonOBJ.obj";

TEST(RealModels, WusonPlyLoads) {
  if (!fs::exists(kWusonPly))
    GTEST_SKIP() << kWusonPly << " is not installed (Debian assimp-testmodels)";
  const TriangleMesh m = load_ply(kWusonPly);
  EXPECT_EQ(m.triangle_count(), 3732u);
  EXPECT_EQ(m.vertex_count(), 11184u);
  EXPECT_TRUE(m.has_normals());
  for (const uint32_t i : m.indices) ASSERT_LT(i, m.vertex_count());
}

TEST(RealModels, WusonObjLoadsAndRendersDirectly) {
  if (!fs::exists(kWusonObj))
    GTEST_SKIP() << kWusonObj << " is not installed (Debian assimp-testmodels)";
  const MeshModel model = load_obj(kWusonObj);
  size_t triangles = 0;
  for (const TriangleMesh& m : model.meshes) triangles += m.triangle_count();
  EXPECT_EQ(triangles, 3732u);
  SceneLoadOptions no_floor;
  no_floor.floor = false;
  const Scene scene = load_scene(kWusonObj, no_floor);
  EXPECT_EQ(scene.triangle_count(), 3732u);
  EXPECT_EQ(scene.name, "WusonOBJ");
  EXPECT_EQ(scene.lights.size(), 1u);
  for (int axis = 0; axis < 3; ++axis)  // 7 significant digits in the generated JSON
    EXPECT_NEAR(scene.camera.look_at[axis], scene.bounds().centre()[axis], 1e-6);
  EXPECT_EQ(load_scene(kWusonObj).triangle_count(), 3734u);  // and the floor's two
}

TEST(PlyLoader, MillionTriangleBinaryLoadsFast) {
  TempDir tmp;
  const TriangleMesh mesh = generate_terrain(1'000'000);
  write_ply_binary(tmp.path("big.ply"), mesh);
  const Timer timer;
  const TriangleMesh back = load_ply(tmp.path("big.ply"));
  const double seconds = timer.seconds();
  EXPECT_EQ(back.triangle_count(), mesh.triangle_count());
  EXPECT_EQ(back.indices, mesh.indices);
  // Generous against a loaded machine: the loader needs a few tens of milliseconds.
  EXPECT_LT(seconds, 2.0);
}

double relative_error(size_t got, size_t target) {
  return std::abs(static_cast<double>(got) - static_cast<double>(target)) /
         static_cast<double>(target);
}

TEST(MeshGenerator, SphereFieldHitsTheTargetAndIsDeterministic) {
  for (const size_t target : {size_t{1000}, size_t{5000}, size_t{30000}, size_t{200000}}) {
    const TriangleMesh m = generate_sphere_field(target);
    EXPECT_LT(relative_error(m.triangle_count(), target), 0.10)
        << target << " -> " << m.triangle_count();
    ASSERT_TRUE(m.has_normals());
    EXPECT_EQ(m.normals.size(), 3 * m.vertex_count());
    EXPECT_EQ(m.positions().size(), 3 * m.vertex_count());
    for (const uint32_t i : m.indices) ASSERT_LT(i, m.vertex_count());
  }
  expect_same_mesh(generate_sphere_field(20000), generate_sphere_field(20000));
  // The spheres stand above the floor.
  const TriangleMesh m = generate_sphere_field(10000);
  Bounds3 b;
  for (uint32_t i = 0; i < m.vertex_count(); ++i) b.extend(m.vertex(i));
  EXPECT_EQ(b.lo.y, 0.0f);
  EXPECT_NEAR(b.hi.y, 2.25, 1e-6);
}

TEST(MeshGenerator, UvSphereIsOutwardWithUnitNormals) {
  const Vec3 centre{1, -2, 3};
  const TriangleMesh s = make_uv_sphere(centre, 2.0, 16, 8);
  EXPECT_EQ(s.triangle_count(), 2u * 16 * 7);
  for (size_t t = 0; t < s.triangle_count(); ++t) {
    const Vec3 a = s.vertex(s.indices[3 * t]), b = s.vertex(s.indices[3 * t + 1]),
               c = s.vertex(s.indices[3 * t + 2]);
    EXPECT_GT(dot(cross(b - a, c - a), (a + b + c) / 3.0 - centre), 0.0) << "triangle " << t;
  }
  for (uint32_t i = 0; i < s.vertex_count(); ++i) {
    const Vec3 n{s.normals[3 * i], s.normals[3 * i + 1], s.normals[3 * i + 2]};
    EXPECT_NEAR(length(n), 1.0, 1e-6);
    EXPECT_NEAR(length(s.vertex(i) - centre), 2.0, 1e-5);
  }
}

TEST(MeshGenerator, TerrainHitsTheTargetAndIsDeterministic) {
  for (const size_t target : {size_t{1000}, size_t{12345}, size_t{100000}}) {
    const TriangleMesh m = generate_terrain(target);
    EXPECT_LT(relative_error(m.triangle_count(), target), 0.10)
        << target << " -> " << m.triangle_count();
    // Every triangle faces up: a heightfield seen from above.
    for (size_t t = 0; t < m.triangle_count(); ++t) {
      const Vec3 a = m.vertex(m.indices[3 * t]), b = m.vertex(m.indices[3 * t + 1]),
                 c = m.vertex(m.indices[3 * t + 2]);
      ASSERT_GT(cross(b - a, c - a).y, 0.0);
    }
  }
  const TriangleMesh a = generate_terrain(5000), b = generate_terrain(5000);
  expect_same_mesh(a, b);
  Bounds3 bounds;
  for (uint32_t i = 0; i < a.vertex_count(); ++i) bounds.extend(a.vertex(i));
  EXPECT_GT(bounds.diagonal().y, 1.0);  // not flat
  EXPECT_LT(bounds.diagonal().y, 20.0);
  EXPECT_THROW(generate_terrain(10), UsageError);
  EXPECT_THROW(generate_sphere_field(kMaxGeneratedTriangles + 1), UsageError);
}

TEST(MeshGenerator, WritesARenderableSceneDirectory) {
  TempDir tmp;
  const GeneratedScene out =
      write_generated_scene(tmp.path("bench"), GeneratedKind::SphereField, 4000, 3);
  EXPECT_EQ(out.scene_path, tmp.path("bench/spheres_4000.json"));
  const Scene scene = load_scene(out.scene_path);
  EXPECT_EQ(scene.name, "spheres_4000");
  EXPECT_EQ(scene.triangle_count(), out.triangles);
  ASSERT_EQ(scene.lights.size(), 3u);
  ASSERT_EQ(scene.materials.size(), 1u);
  EXPECT_TRUE(scene.meshes[0].has_normals());
  // The lights are equally far from the centre and together light it like one key light.
  const Vec3 centre = scene.bounds().centre();
  double irradiance = 0.0;
  for (const PointLight& l : scene.lights) {
    EXPECT_NEAR(length(l.position - centre), length(scene.lights[0].position - centre), 1e-4);
    irradiance += l.intensity.r / length_squared(l.position - centre);
  }
  EXPECT_NEAR(irradiance, 1.0, 1e-4);
  // Deterministic files.
  write_generated_scene(tmp.path("again"), GeneratedKind::SphereField, 4000, 3);
  for (const char* name : {"spheres_4000.json", "spheres_4000.ply"}) {
    std::ifstream x(tmp.path(std::string("bench/") + name), std::ios::binary),
        y(tmp.path(std::string("again/") + name), std::ios::binary);
    const std::string a((std::istreambuf_iterator<char>(x)), {}),
        b((std::istreambuf_iterator<char>(y)), {});
    EXPECT_FALSE(a.empty());
    EXPECT_EQ(a, b) << name;
  }
  EXPECT_EQ(parse_generated_kind("terrain"), GeneratedKind::Terrain);
  EXPECT_THROW(parse_generated_kind("teapot"), UsageError);
}

}  // namespace
}  // namespace lmm
