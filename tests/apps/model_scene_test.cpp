// The real model: scenes/models/wuson.json (Wuson from Debian's assimp-testmodels) loads with
// the triangles its PLY declares and renders with both methods, and the bench's `model` sweep
// runs it, or is skipped with a note when the model is not installed.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <unistd.h>

#include "apps/bench/bench_runner.h"
#include "core/scene_loader.h"
#include "integrators/render_job.h"

namespace lmm {
namespace {

namespace fs = std::filesystem;

const char* kWusonPly = "/usr/share/assimp/models/PLY/Wuson.ply";
const std::string kWusonScene = std::string(LMM_SOURCE_DIR) + "/scenes/models/wuson.json";

fs::path fresh_dir(const std::string& name) {
  const fs::path dir = fs::path(LMM_BINARY_DIR) / "model_test" /
                       (name + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

// The face count of a PLY's header ("element face N"), read independently of the loader.
size_t declared_faces(const std::string& path) {
  std::ifstream in(path);
  for (std::string line; std::getline(in, line) && line.rfind("end_header", 0) != 0;)
    if (line.rfind("element face ", 0) == 0) return std::stoul(line.substr(13));
  return 0;
}

double max_luminance(const Image& image) {
  double best = 0.0;
  for (int y = 0; y < image.height(); ++y)
    for (int x = 0; x < image.width(); ++x) {
      const Rgb c = image.rgb(x, y);
      best = std::max(best, 0.2126 * c.r + 0.7152 * c.g + 0.0722 * c.b);
    }
  return best;
}

TEST(ModelScene, WusonLoadsWithItsDeclaredTrianglesAndRendersWithBothMethods) {
  if (!fs::exists(kWusonPly))
    GTEST_SKIP() << kWusonPly << " is not installed (Debian's assimp-testmodels)";
  Scene scene = load_scene(kWusonScene);
  const size_t faces = declared_faces(kWusonPly);
  ASSERT_EQ(faces, 3732u);  // what Debian 12's package ships; the loader must keep them all
  const TriangleMesh* model = nullptr;
  for (const TriangleMesh& m : scene.meshes)
    if (m.name == "Wuson") model = &m;
  ASSERT_NE(model, nullptr) << "no mesh named after Wuson.ply";
  EXPECT_EQ(model->triangle_count(), faces);
  EXPECT_TRUE(model->has_normals());
  EXPECT_EQ(scene.lights.size(), 16u);
  scene.camera.width = 32;
  scene.camera.height = 24;
  IntegratorSettings job = scene.integrator;
  job.method = RenderMethod::Rrta;
  const Image rrta = run_render_job(scene, job).image;
  job.method = RenderMethod::Lmm;
  const Image lmm = run_render_job(scene, job).image;
  // Lit: the floor under the lights reaches most of white, in both.
  EXPECT_GT(max_luminance(rrta), 0.3);
  EXPECT_GT(max_luminance(lmm), 0.3);
  // The model is in the frame: the centre pixel is the glass body, darker than the open floor
  // and brighter than the black background.
  const Rgb centre = rrta.rgb(16, 12);
  EXPECT_GT(centre.g, 0.02);
  EXPECT_LT(centre.g, 0.9 * max_luminance(rrta));
}

TEST(ModelScene, TheModelSweepRunsTheSceneAndWritesItsSheet) {
  if (!fs::exists(kWusonPly))
    GTEST_SKIP() << kWusonPly << " is not installed (Debian's assimp-testmodels)";
  const fs::path dir = fresh_dir("sweep");
  BenchOptions o;
  o.preset = BenchPreset::Quick;
  o.sweeps = {"model"};
  o.repeats = 1;
  o.limits = false;
  o.scenes_dir = std::string(LMM_SOURCE_DIR) + "/scenes/paper";
  o.model_scene = kWusonScene;
  o.work_dir = dir.string();
  const BenchResult r = run_bench(o);
  EXPECT_TRUE(r.notes.empty());
  ASSERT_EQ(r.rows.size(), 2u);
  const Scene scene = load_scene(kWusonScene);
  for (const BenchRow& row : r.rows) {
    EXPECT_EQ(row.sweep, "model");
    EXPECT_EQ(row.scene, "wuson");
    EXPECT_EQ(row.triangles, scene.triangle_count());
    EXPECT_EQ(row.lights, 16u);
    EXPECT_EQ(row.width, 640);  // the quick preset's base resolution
  }
  EXPECT_EQ(r.rows[1].step, scene.integrator.light_mesh.step);  // the scene's own step, not the spheres'
  EXPECT_GT(r.rows[1].rmse, 0.0);
  ASSERT_EQ(r.sheets.size(), 1u);
  EXPECT_GT(fs::file_size(r.sheets[0]), 10'000u);
  fs::remove_all(dir);
}

TEST(ModelScene, TheModelSweepIsSkippedWithANoteWhenTheMeshIsMissing) {
  const fs::path dir = fresh_dir("missing");
  const std::string scene = (dir / "gone.json").string();
  std::ofstream(scene) << R"({"format": 1, "camera": {"eye": [0, 0, -5], "look_at": [0, 0, 0]},
    "materials": {"m": {}},
    "shapes": [{"type": "mesh", "file": "/nonexistent/assimp/Wuson.ply", "material": "m"}]})";
  BenchOptions o;
  o.preset = BenchPreset::Quick;
  o.sweeps = {"model"};
  o.limits = false;
  o.scenes_dir = std::string(LMM_SOURCE_DIR) + "/scenes/paper";
  o.work_dir = dir.string();
  for (const std::string& path : {scene, (dir / "absent.json").string()}) {
    o.model_scene = path;
    const BenchResult r = run_bench(o);
    EXPECT_TRUE(r.rows.empty());
    ASSERT_EQ(r.notes.size(), 1u);
    EXPECT_NE(r.notes[0].find("model sweep skipped"), std::string::npos) << r.notes[0];
    EXPECT_NE(r.notes[0].find(path == scene ? "/nonexistent/assimp/Wuson.ply" : path),
              std::string::npos)
        << r.notes[0];
    EXPECT_EQ(r.notes[0].find('\n'), std::string::npos);  // one line
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace lmm
