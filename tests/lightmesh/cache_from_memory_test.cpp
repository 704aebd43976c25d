// parse_light_mesh_cache, the cache reader over bytes in memory (the fuzzer's entry point),
// accepts and rejects exactly what read_light_mesh_cache does for the same bytes in a file.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>

#include "accel/ray_tracer.h"
#include "lightmesh/light_mesh_cache.h"
#include "lightmesh/value_source.h"
#include "tests/lightmesh/test_scenes.h"

namespace lmm {
namespace {

namespace fs = std::filesystem;

TEST(CacheFromMemory, BytesAreAcceptedAndRejectedAsTheFileIs) {
  const fs::path dir = fs::path(LMM_BINARY_DIR) / "cache_from_memory_test";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string path = (dir / "mesh.lmc").string();

  const Scene scene = lmtest::floor_and_two_spheres(2);
  const auto tracer = make_brute_force_tracer(scene);
  LightMeshSettings settings;
  settings.step = 0.3;
  const StraightTransmittanceSource source(scene, *tracer);
  const LightMesh mesh = LightMesh::build(scene, Lattice::for_scene(settings, scene.bounds()), source);
  const uint64_t key = light_mesh_key(scene, settings, source.mode());
  write_light_mesh_cache(path, mesh, key);
  std::ifstream in(path, std::ios::binary);
  std::vector<unsigned char> bytes{std::istreambuf_iterator<char>(in),
                                   std::istreambuf_iterator<char>()};
  in.close();

  std::string why;
  const std::optional<LightMesh> back = parse_light_mesh_cache(bytes, path, key, &why);
  ASSERT_TRUE(back) << why;
  EXPECT_TRUE(back->data().values == mesh.data().values);
  EXPECT_TRUE(back->data().scale == mesh.data().scale);
  EXPECT_EQ(back->data().points.brick_count(), mesh.data().points.brick_count());

  // Another key, one byte short, one payload byte changed: the same verdict and reason either way.
  auto same_verdict = [&](const std::vector<unsigned char>& damaged, uint64_t expected_key) {
    {
      std::ofstream out(path, std::ios::binary | std::ios::trunc);
      out.write(reinterpret_cast<const char*>(damaged.data()), std::streamsize(damaged.size()));
    }
    std::string from_file, from_memory;
    EXPECT_FALSE(read_light_mesh_cache(path, expected_key, &from_file));
    EXPECT_FALSE(parse_light_mesh_cache(damaged, path, expected_key, &from_memory));
    EXPECT_EQ(from_memory, from_file);
    EXPECT_FALSE(from_memory.empty());
  };
  same_verdict(bytes, key + 1);
  same_verdict({bytes.begin(), bytes.end() - 1}, key);
  std::vector<unsigned char> flipped = bytes;
  flipped[flipped.size() / 2] ^= 0x10;
  same_verdict(flipped, key);
  same_verdict({bytes.begin(), bytes.begin() + 10}, key);
  fs::remove_all(dir);
}

// A mesh with empty arrays (no lights: no scales, no values) reads back: an empty array's read
// once passed memcpy a null pointer, undefined behaviour that the sanitizer build aborts on.
TEST(CacheFromMemory, EmptyArraysReadBack) {
  Scene scene = lmtest::floor_and_two_spheres(1);
  scene.lights.clear();
  const auto tracer = make_brute_force_tracer(scene);
  LightMeshSettings settings;
  settings.step = 0.5;
  const StraightTransmittanceSource source(scene, *tracer);
  const LightMesh mesh = LightMesh::build(scene, Lattice::for_scene(settings, scene.bounds()), source);
  ASSERT_TRUE(mesh.data().scale.empty());
  const fs::path dir = fs::path(LMM_BINARY_DIR) / "cache_from_memory_test_empty";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string path = (dir / "mesh.lmc").string();
  const uint64_t key = light_mesh_key(scene, settings, source.mode());
  write_light_mesh_cache(path, mesh, key);
  std::string why;
  const std::optional<LightMesh> back = read_light_mesh_cache(path, key, &why);
  ASSERT_TRUE(back) << why;
  EXPECT_EQ(back->data().light_count, 0u);
  EXPECT_EQ(back->data().points.brick_count(), mesh.data().points.brick_count());
  fs::remove_all(dir);
}

}  // namespace
}  // namespace lmm
