// The readers' from-memory entry points (parse_ply, parse_obj, used by the fuzzers and by callers
// that hold the bytes already) read exactly what the file readers read, and locate their errors
// in the text they were given under the name they were given.

#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <iterator>

#include "core/mesh_io.h"

namespace lmm {
namespace {

std::string file_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void expect_same_mesh(const TriangleMesh& a, const TriangleMesh& b) {
  EXPECT_EQ(a.name, b.name);
  EXPECT_EQ(a.vertex_count(), b.vertex_count());
  EXPECT_TRUE(std::ranges::equal(a.positions(), b.positions()));
  EXPECT_EQ(a.normals, b.normals);
  EXPECT_EQ(a.indices, b.indices);
}

TEST(ReadersFromMemory, PlyBytesReadAsTheFile) {
  for (const std::string& path :
       {std::string(LMM_SOURCE_DIR) + "/scenes/instancing/sphere.ply",
        std::string(LMM_SOURCE_DIR) + "/tests/fuzz/corpus/ply/tetrahedron_ascii.ply",
        std::string(LMM_SOURCE_DIR) + "/tests/fuzz/corpus/ply/doubles_binary_be.ply"}) {
    SCOPED_TRACE(path);
    const TriangleMesh from_file = load_ply(path);
    ASSERT_GT(from_file.indices.size(), 0u);
    expect_same_mesh(parse_ply(file_text(path), path), from_file);
  }
}

TEST(ReadersFromMemory, PlyErrorsNameTheGivenPathAndLine) {
  try {
    parse_ply("ply\nformat ascii 1.0\nelement vertex many\n", "memory/mesh.ply");
    ADD_FAILURE() << "no error";
  } catch (const SceneError& e) {
    EXPECT_EQ(e.where().file, "memory/mesh.ply");
    EXPECT_EQ(e.where().line, 3) << e.what();
    EXPECT_EQ(e.where().column, 16) << e.what();
  }
}

TEST(ReadersFromMemory, ObjTextReadsAsTheFileWithItsMaterialLibrary) {
  const std::string path =
      std::string(LMM_SOURCE_DIR) + "/tests/fuzz/corpus/obj/box_with_materials.obj";
  const MeshModel from_file = load_obj(path);
  const MeshModel from_text = parse_obj(file_text(path), path);
  ASSERT_EQ(from_text.meshes.size(), from_file.meshes.size());
  for (size_t i = 0; i < from_file.meshes.size(); ++i)
    expect_same_mesh(from_text.meshes[i], from_file.meshes[i]);
  ASSERT_EQ(from_text.materials.size(), from_file.materials.size());
  for (size_t i = 0; i < from_file.materials.size(); ++i) {
    EXPECT_EQ(from_text.materials[i].name, from_file.materials[i].name);
    EXPECT_EQ(from_text.materials[i].kt, from_file.materials[i].kt);
  }
  // The MTL next to the OBJ was found: both of its materials, and the fallback for the face whose
  // material it does not define.
  EXPECT_TRUE(from_text.missing_material_libraries.empty());
  EXPECT_EQ(from_text.materials.size(), 3u);
}

// The line of a face naming a vertex that does not exist comes from the text given, not from a
// file at `path` (there is none).
TEST(ReadersFromMemory, ObjBadFaceIsLocatedInTheTextGiven) {
  try {
    parse_obj("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf 1 2 9\n", "no/such/folder/model.obj");
    ADD_FAILURE() << "no error";
  } catch (const SceneError& e) {
    EXPECT_EQ(e.where().file, "no/such/folder/model.obj");
    EXPECT_EQ(e.where().line, 5) << e.what();
  }
}

}  // namespace
}  // namespace lmm
