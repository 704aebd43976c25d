#include "accel/raw_throughput.h"

#include <gtest/gtest.h>

#include "core/error.h"
#include "tests/accel/test_scenes.h"

namespace lmm {
namespace {

TEST(RawThroughput, MeasuresEveryRayKind) {
  Scene scene = test::large_scene(20000, 0.3);
  scene.camera.width = 64;
  scene.camera.height = 48;
  RawThroughputOptions options;
  options.seconds_per_kind = 0.01;
  options.threads = 2;
  const RawThroughputReport report = measure_raw_throughput(scene, options);
  EXPECT_EQ(report.threads, 2);
  EXPECT_EQ(report.lights, 2u);
  EXPECT_GT(report.filtered_meshes, 0u);
  EXPECT_GT(report.primary_hits, size_t(64 * 48 / 2));
  ASSERT_EQ(report.results.size(), 9u);
  for (const RawThroughputResult& r : report.results) {
    EXPECT_GT(r.mrays_per_second(), 0.0) << r.kind << " " << r.method;
    EXPECT_GE(r.seconds, options.seconds_per_kind);
    if (r.kind == "primary") {
      EXPECT_EQ(r.rays % (64 * 48), 0u);  // whole passes over the image
      EXPECT_EQ(r.hit_fraction,
                report.results[0].hit_fraction);  // packets hit what single rays hit
    }
  }
  // The same workload through different APIs finds the same occluders.
  EXPECT_DOUBLE_EQ(report.results[2].hit_fraction, report.results[3].hit_fraction);
  EXPECT_DOUBLE_EQ(report.results[6].hit_fraction, report.results[7].hit_fraction);
  EXPECT_DOUBLE_EQ(report.results[6].hit_fraction, report.results[8].hit_fraction);
  // Terrain under lights: some shadow rays are blocked, most are not.
  EXPECT_GT(report.results[2].hit_fraction, 0.01);
  EXPECT_LT(report.results[2].hit_fraction, 0.9);
}

TEST(RawThroughput, RejectsACameraThatSeesNothing) {
  Scene scene = test::large_scene(2000, 0.0);
  scene.camera.width = 8;
  scene.camera.height = 8;
  scene.camera.look_at = scene.camera.eye + Vec3{0, 1, 0.001};  // straight up into the sky
  RawThroughputOptions options;
  options.seconds_per_kind = 0.0;
  EXPECT_THROW(measure_raw_throughput(scene, options), Error);
}

}  // namespace
}  // namespace lmm
