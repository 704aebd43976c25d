// Models rendered directly: STL files (binary and ascii), the stage's default material and its
// one warning for models without materials (PLY, STL, an OBJ whose MTL is missing), the
// generated JSON reading back to the same scene, and light_mesh.step "auto".

#include "core/model_stage.h"

#include <gtest/gtest.h>

#include <cstring>
#include <string>
#include <vector>

#include "core/mesh_io.h"
#include "core/scene_loader.h"
#include "tests/core/scene_test_support.h"

namespace lmm {
namespace {

using test::TempDir;

// A binary STL of the given triangles (9 floats each); `header` starts the 80-byte header.
std::string binary_stl(const std::vector<float>& corners, const std::string& header) {
  std::string out = header;
  out.resize(80, ' ');
  const uint32_t n = uint32_t(corners.size() / 9);
  out.append(reinterpret_cast<const char*>(&n), 4);
  for (uint32_t t = 0; t < n; ++t) {
    const float normal[3] = {0, 0, 0};
    out.append(reinterpret_cast<const char*>(normal), 12);
    out.append(reinterpret_cast<const char*>(&corners[9 * t]), 36);
    out.append(2, '\0');
  }
  return out;
}

const std::vector<float> kTwoTriangles = {0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0};

TEST(StlLoader, BinaryAndAsciiReadTheSameTriangles) {
  TempDir tmp;
  // A binary file whose header starts with "solid", as many exporters write: its size decides.
  const TriangleMesh binary = load_stl(tmp.write("b.stl", binary_stl(kTwoTriangles, "solid x")));
  std::string ascii = "solid two\n";
  for (size_t t = 0; t < 2; ++t) {
    ascii += "  facet normal 0 0 1\n    outer loop\n";
    for (size_t c = 0; c < 3; ++c)
      ascii += "      vertex " + std::to_string(kTwoTriangles[9 * t + 3 * c]) + " " +
               std::to_string(kTwoTriangles[9 * t + 3 * c + 1]) + " " +
               std::to_string(kTwoTriangles[9 * t + 3 * c + 2]) + "\n";
    ascii += "    endloop\n  endfacet\n";
  }
  ascii += "endsolid two\n";
  const TriangleMesh text = load_stl(tmp.write("a.stl", ascii));
  for (const TriangleMesh* m : {&binary, &text}) {
    ASSERT_EQ(m->triangle_count(), 2u);
    EXPECT_EQ(m->vertex_count(), 6u);  // STL shares no corners
    for (uint32_t v = 0; v < 6; ++v)
      EXPECT_EQ(m->vertex(v),
                Vec3(kTwoTriangles[3 * v], kTwoTriangles[3 * v + 1], kTwoTriangles[3 * v + 2]));
    EXPECT_FALSE(m->has_normals());
  }
  EXPECT_EQ(binary.name, "b");
}

TEST(StlLoader, BadFilesAreErrorsAtTheirPlace) {
  TempDir tmp;
  std::string truncated = binary_stl(kTwoTriangles, "bin");
  truncated.resize(truncated.size() - 10);
  const std::string t = tmp.write("t.stl", truncated);
  try {
    load_stl(t);
    FAIL();
  } catch (const SceneError& e) {
    EXPECT_EQ(e.where().file, t);
    EXPECT_NE(e.message().find("not an STL file"), std::string::npos) << e.message();
  }
  std::vector<float> nan = kTwoTriangles;
  nan[4] = std::nanf("");
  EXPECT_THROW(load_stl(tmp.write("n.stl", binary_stl(nan, "x"))), SceneError);
  const std::string a =
      tmp.write("a.stl", "solid s\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0\n");
  try {
    load_stl(a);
    FAIL();
  } catch (const SceneError& e) {
    EXPECT_EQ(e.where().line, 6);  // the end of the file, where the third coordinate should be
    EXPECT_NE(e.message().find("expected a number, found the end of the file"), std::string::npos)
        << e.message();
  }
  const std::string nf =
      tmp.write("nf.stl", "solid s\nfacet normal 0 0 1\nouter loop\nvertex 0 0 nan\n");
  try {
    load_stl(nf);
    FAIL();
  } catch (const SceneError& e) {
    EXPECT_EQ(e.where().line, 4);
    EXPECT_EQ(e.where().column, 12);
  }
}

TEST(ModelStage, ModelsWithoutMaterialsGetTheStagesOneWithOneWarning) {
  TempDir tmp;
  tmp.write("two.stl", binary_stl(kTwoTriangles, "two"));
  tmp.write("lost.obj", "mtllib gone.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl x\nf 1 2 3\n");
  tmp.write("bare.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  for (const char* name : {"two.stl", "lost.obj", "bare.obj"}) {
    std::vector<std::string> warnings;
    SceneLoadOptions options;
    options.on_warning = [&](const SourceLocation&, const std::string& m) {
      warnings.push_back(m);
    };
    const Scene s = load_scene(tmp.path(name), options);
    ASSERT_EQ(s.meshes.size(), 2u) << name;  // the model and the floor
    EXPECT_EQ(s.materials[s.meshes[0].material].name, "model") << name;
    EXPECT_EQ(s.materials[s.meshes[1].material].name, "floor") << name;
    ASSERT_EQ(warnings.size(), 1u) << name << ": " << (warnings.empty() ? "" : warnings.back());
    EXPECT_NE(warnings[0].find(std::string(name) == "lost.obj" ? "material library 'gone.mtl'"
                                                               : "the model has no materials"),
              std::string::npos)
        << warnings[0];
  }
}

TEST(ModelStage, TheGeneratedJsonReadsBackToTheSameScene) {
  TempDir tmp;
  const std::string stl = tmp.write("two.stl", binary_stl(kTwoTriangles, "two"));
  const JsonValue json = model_scene_json(stl, true, {}, stl);
  const Scene direct = load_scene(stl);
  const Scene written = parse_scene(json.dump(2), tmp.path("two.json"), tmp.dir());
  EXPECT_EQ(written.camera.eye, direct.camera.eye);
  EXPECT_EQ(written.camera.look_at, direct.camera.look_at);
  ASSERT_EQ(written.lights.size(), 1u);
  EXPECT_EQ(written.lights[0].position, direct.lights[0].position);
  EXPECT_EQ(written.lights[0].intensity, direct.lights[0].intensity);
  ASSERT_EQ(written.meshes.size(), direct.meshes.size());
  for (size_t m = 0; m < written.meshes.size(); ++m)
    EXPECT_TRUE(std::equal(written.meshes[m].positions().begin(),
                           written.meshes[m].positions().end(),
                           direct.meshes[m].positions().begin()));
  EXPECT_TRUE(written.integrator.light_mesh.auto_step);
  EXPECT_EQ(written.render.ambient, direct.render.ambient);
}

TEST(SceneLoader, LightMeshStepTakesANumberOrAuto) {
  const std::string with = [] {
    return test::scene_with(R"("integrator": {"light_mesh": {"step": "auto"}})");
  }();
  EXPECT_TRUE(test::parse(with).integrator.light_mesh.auto_step);
  EXPECT_FALSE(test::parse(test::scene_with(R"("integrator": {"light_mesh": {"step": 0.5}})"))
                   .integrator.light_mesh.auto_step);
  test::expect_error(test::scene_with(R"("integrator": {"light_mesh": {"step": "big"}})"),
                     "expected a number > 0 or \"auto\" for 'step', found string \"big\"",
                     "\"big\"");
  // A number from the command line replaces "auto".
  SceneLoadOptions options;
  options.overrides = {"integrator.light_mesh.step=0.25"};
  const Scene s = test::parse(with, ".", options);
  EXPECT_FALSE(s.integrator.light_mesh.auto_step);
  EXPECT_EQ(s.integrator.light_mesh.step, 0.25);
}

}  // namespace
}  // namespace lmm
