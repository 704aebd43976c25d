// Preprocessing that cannot fit is refused before it starts, with the estimate and --force in
// the message; the estimates follow what the preprocessing then really builds.

#include <gtest/gtest.h>

#include <chrono>

#include "accel/ray_tracer.h"
#include "core/error.h"
#include "integrators/integrator.h"
#include "integrators/resource_limits.h"
#include "lightmesh/needed_points.h"
#include "test_scenes.h"

namespace lmm {
namespace {

// prepare()'s UsageError message, or "" if it prepared.
std::string prepare_error(const Scene& scene, const IntegratorSettings& settings) {
  const auto tracer = make_embree_tracer(scene);
  const auto integrator = make_integrator(scene, *tracer, settings);
  Stats stats;
  try {
    integrator->prepare(stats);
  } catch (const UsageError& e) {
    return e.what();
  }
  return "";
}

// The paper scene at h = 1e-4 would need ~1.1e11 lattice points over all its surfaces
// (terabytes): refused at once, instead of growing until the machine runs out of memory.
TEST(ResourceLimits, LightMeshFarAboveMemoryIsRefusedAtOnce) {
  const Scene scene = test::paper_scene(1.0, 32, 24);
  IntegratorSettings settings;
  settings.method = RenderMethod::Lmm;
  settings.light_mesh.step = 1e-4;
  settings.light_mesh.lattice_points = LatticePoints::All;
  const auto start = std::chrono::steady_clock::now();
  const std::string error = prepare_error(scene, settings);
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 5.0);
  EXPECT_NE(error.find("the light mesh would hold about 1.12e+11 lattice points"),
            std::string::npos)
      << error;
  EXPECT_NE(error.find("--force"), std::string::npos) << error;
  // A frame's own points are few at any step (a view pass records them and the search walks
  // only their bricks): the same step renders this 32x24 view, and auto picks it.
  for (LatticePoints points : {LatticePoints::View, LatticePoints::Auto}) {
    settings.light_mesh.lattice_points = points;
    EXPECT_EQ(prepare_error(scene, settings), "") << to_string(points);
  }
  // The default step is far below the limit.
  settings.light_mesh.step = 0.15;
  settings.light_mesh.lattice_points = LatticePoints::All;
  EXPECT_EQ(prepare_error(scene, settings), "");
}

// The estimate follows the needed-point count: a slab of 2r per unit of area, which counts a
// thin part's overlapping slabs twice (the 0.5-thick floor at h = 0.3: 1.37 times the count).
TEST(ResourceLimits, LightMeshEstimateFollowsTheBuiltMesh) {
  const Scene scene = test::paper_scene(1.0, 32, 24);
  for (double step : {0.3, 0.1}) {
    const Lattice lattice(step, 1.5);
    const LightMeshEstimate e = estimate_light_mesh(scene, lattice, 1);
    const double needed = double(find_needed_points(scene, lattice).keys.size());
    EXPECT_GT(e.points / needed, 0.95) << step;
    EXPECT_LT(e.points / needed, 1.5) << step;
    EXPECT_EQ(e.segments, e.points * double(scene.lights.size()));
    EXPECT_GT(e.bytes, needed * 4.0);
  }
}

// A path grid of 4096 for many lights onto a refracting mesh would take terabytes of wavefronts
// (16.8M grid rays each): refused before any is traced. Analytic spheres solved exactly need
// none, so the paper scene itself is not refused at that grid.
TEST(ResourceLimits, WavefrontsFarAboveMemoryAreRefused) {
  Scene scene = test::paper_scene(1.0, 16, 12);
  const uint32_t glass = scene.spheres[1].material;
  test::add_quad(scene, {-1, 3, -1}, {2, 0, 0}, {0, 0, 2}, glass);
  for (int i = 0; i < 1023; ++i) scene.lights.push_back(scene.lights[0]);
  IntegratorSettings settings;
  settings.shadows = ShadowMode::Refracted;
  settings.paths.path_grid = 4096;
  EXPECT_GT(estimate_wavefront_bytes(scene, settings.paths), 1e12);
  const std::string error = prepare_error(scene, settings);
  EXPECT_NE(error.find("the refracted-path wavefronts at --path-grid 4096 would take at least"),
            std::string::npos)
      << error;
  EXPECT_NE(error.find("--force"), std::string::npos) << error;

  Scene spheres = test::paper_scene(1.0, 16, 12);
  EXPECT_EQ(estimate_wavefront_bytes(spheres, settings.paths), 0.0);
}

}  // namespace
}  // namespace lmm
