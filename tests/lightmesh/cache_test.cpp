#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <limits>

#include "accel/ray_tracer.h"
#include "core/shapes.h"
#include "lightmesh/hash.h"
#include "lightmesh/light_mesh_cache.h"
#include "tests/lightmesh/multi_channel_source.h"
#include "tests/lightmesh/test_scenes.h"

namespace lmm {
namespace {

namespace fs = std::filesystem;

using lmtest::MultiChannelSource;

LightMeshSettings coarse_settings() {
  LightMeshSettings settings;
  settings.step = 0.2;
  return settings;
}

class Cache : public ::testing::Test {
 protected:
  void SetUp() override {
    dir = fs::path(LMM_BINARY_DIR) / "lightmesh_cache_test" /
          ::testing::UnitTest::GetInstance()->current_test_info()->name();
    fs::remove_all(dir);
    fs::create_directories(dir);
    path = (dir / "mesh.lmc").string();
  }
  void TearDown() override { fs::remove_all(dir); }

  LightMesh build() const {
    StraightTransmittanceSource source(scene, *tracer);
    return LightMesh::build(scene, Lattice::for_scene(settings, scene.bounds()), source);
  }
  uint64_t key() const { return light_mesh_key(scene, settings, "straight"); }

  std::vector<char> file_bytes() const {
    std::ifstream in(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  }
  void write_bytes(const std::vector<char>& bytes) const {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(bytes.data(), std::streamsize(bytes.size()));
  }

  fs::path dir;
  std::string path;
  Scene scene = lmtest::floor_and_two_spheres(2);
  LightMeshSettings settings = coarse_settings();
  std::unique_ptr<RayTracer> tracer = make_brute_force_tracer(scene);
};

TEST_F(Cache, RoundTripIsIdentical) {
  const LightMesh mesh = build();
  write_light_mesh_cache(path, mesh, key());
  std::string why;
  const std::optional<LightMesh> back = read_light_mesh_cache(path, key(), &why);
  ASSERT_TRUE(back) << why;
  const LightMeshData& a = mesh.data();
  const LightMeshData& b = back->data();
  EXPECT_EQ(a.lattice.step(), b.lattice.step());
  EXPECT_EQ(a.lattice.radius_factor(), b.lattice.radius_factor());
  EXPECT_EQ(a.lattice.origin(), b.lattice.origin());
  EXPECT_EQ(a.light_count, b.light_count);
  EXPECT_EQ(a.near_distance, b.near_distance);
  EXPECT_TRUE(a.scale == b.scale);
  EXPECT_TRUE(a.values == b.values);
  EXPECT_TRUE(a.sole == b.sole);
  ASSERT_EQ(a.surfaces.size(), b.surfaces.size());
  for (size_t i = 0; i < a.surfaces.size(); ++i) {
    EXPECT_EQ(a.surfaces[i].kind, b.surfaces[i].kind);
    EXPECT_EQ(a.surfaces[i].normal, b.surfaces[i].normal);
    EXPECT_EQ(a.surfaces[i].offset, b.surfaces[i].offset);
    EXPECT_EQ(a.surfaces[i].tolerance, b.surfaces[i].tolerance);
    EXPECT_EQ(a.surfaces[i].centre, b.surfaces[i].centre);
    EXPECT_EQ(a.surfaces[i].radius, b.surfaces[i].radius);
  }
  ASSERT_EQ(a.points.brick_count(), b.points.brick_count());
  for (size_t i = 0; i < a.points.brick_count(); ++i) {
    EXPECT_EQ(a.points.bricks()[i].key, b.points.bricks()[i].key);
    EXPECT_EQ(a.points.bricks()[i].occupancy, b.points.bricks()[i].occupancy);
    EXPECT_EQ(a.points.bricks()[i].first, b.points.bricks()[i].first);
  }
  EXPECT_EQ(a.stats.needed_points, b.stats.needed_points);
  EXPECT_EQ(a.stats.dense_points, b.stats.dense_points);
  EXPECT_EQ(a.stats.bytes, b.stats.bytes);
  EXPECT_EQ(a.stats.preprocessing_segments, b.stats.preprocessing_segments);
  EXPECT_EQ(a.stats.preprocessing_seconds, b.stats.preprocessing_seconds);
  // And it answers queries identically.
  SurfacePoint sp;
  sp.position = {2.0, 1.0, 0.0};
  sp.geometric_normal = sp.shading_normal = {0, 0, 1};
  sp.error_scale = 4.0;
  std::vector<double> ma(2), mb(2);
  EXPECT_EQ(mesh.interpolate(sp, {0, 0, 1}, *tracer, ma).m,
            back->interpolate(sp, {0, 0, 1}, *tracer, mb).m);
  EXPECT_TRUE(ma == mb);
}

// A mesh with several channels per light (refracted mode's arrival directions) comes back whole.
TEST_F(Cache, RoundTripKeepsChannels) {
  const MultiChannelSource source;
  const LightMesh mesh = LightMesh::build(scene, Lattice::for_scene(settings, scene.bounds()), source);
  ASSERT_EQ(mesh.channels(), kRefractedChannels);
  const uint64_t k = light_mesh_key(scene, settings, source.mode());
  write_light_mesh_cache(path, mesh, k);
  std::string why;
  const std::optional<LightMesh> back = read_light_mesh_cache(path, k, &why);
  ASSERT_TRUE(back) << why;
  EXPECT_EQ(back->channels(), kRefractedChannels);
  EXPECT_EQ(back->light_count(), 2u);
  EXPECT_TRUE(mesh.data().values == back->data().values);
  EXPECT_TRUE(mesh.data().scale == back->data().scale);
  // The straight and refracted sources do not share a key.
  EXPECT_NE(k, key());
}

// Refracted values also depend on each light's falloff (the physical weight's focusing is
// relative to it) and on a smooth mesh's normals: a cache made before either changed is stale.
TEST_F(Cache, RefractedKeyCoversFalloffAndNormals) {
  scene.meshes.push_back(make_uv_sphere({0, 3, 0}, 0.5, 8, 4));
  const std::string refracted = "refracted/physical";
  const uint64_t base = light_mesh_key(scene, settings, refracted);
  const uint64_t straight = key();
  scene.lights[0].falloff = Falloff::None;
  EXPECT_NE(light_mesh_key(scene, settings, refracted), base);
  EXPECT_EQ(key(), straight);  // transmittance does not depend on it
  scene.lights[0].falloff = Falloff::InverseSquare;
  ASSERT_EQ(light_mesh_key(scene, settings, refracted), base);
  scene.meshes.back().normals[4] += 1e-3f;
  EXPECT_NE(light_mesh_key(scene, settings, refracted), base);
  EXPECT_EQ(key(), straight);
}

TEST_F(Cache, KeyCoversEverythingTheValuesDependOn) {
  const uint64_t base = key();
  EXPECT_EQ(base, key());  // deterministic
  auto changed = [&](auto&& edit) {
    Scene saved = scene;
    LightMeshSettings saved_settings = settings;
    edit();
    const uint64_t k = key();
    scene = saved;
    settings = saved_settings;
    return k != base;
  };
  EXPECT_TRUE(changed([&] { settings.step = 0.21; }));
  EXPECT_TRUE(changed([&] { settings.radius_factor = 1.6; }));
  EXPECT_TRUE(changed([&] { scene.lights[1].position.z += 1e-9; }));
  EXPECT_TRUE(changed([&] { scene.lights.pop_back(); }));
  EXPECT_TRUE(changed([&] { scene.meshes[0].positions()[4] += 1e-3f; }));
  EXPECT_TRUE(changed([&] { std::swap(scene.meshes[0].indices[0], scene.meshes[0].indices[1]); }));
  EXPECT_TRUE(changed([&] { scene.spheres[0].radius *= 1.01; }));
  EXPECT_TRUE(changed([&] { scene.spheres[1].centre.x += 0.1; }));
  EXPECT_TRUE(changed([&] { scene.materials[1].kt = 0.55; }));
  EXPECT_TRUE(changed([&] { scene.spheres[0].material = 1; }));
  EXPECT_NE(light_mesh_key(scene, settings, "refracted"), base);
  // Things the values do not depend on leave the key (and a valid cache) alone.
  EXPECT_FALSE(changed([&] { scene.lights[0].intensity = Rgb(5.0); }));
  EXPECT_FALSE(changed([&] { scene.materials[0].kd = 0.1; }));
  EXPECT_FALSE(changed([&] { scene.camera.width = 17; }));
  // eta matters only where refraction does.
  EXPECT_FALSE(changed([&] { scene.materials[1].eta = 1.33; }));
  const uint64_t refracted = light_mesh_key(scene, settings, "refracted");
  scene.materials[1].eta = 1.33;
  EXPECT_NE(light_mesh_key(scene, settings, "refracted"), refracted);
}

TEST_F(Cache, RejectedWhenStepLightOrGeometryChanged) {
  write_light_mesh_cache(path, build(), key());
  std::string why;
  ASSERT_TRUE(read_light_mesh_cache(path, key(), &why)) << why;

  settings.step = 0.25;
  EXPECT_FALSE(read_light_mesh_cache(path, key(), &why));
  EXPECT_NE(why.find("key mismatch"), std::string::npos) << why;
  settings.step = 0.2;

  scene.lights[0].position.x += 0.5;
  EXPECT_FALSE(read_light_mesh_cache(path, key(), &why));
  EXPECT_NE(why.find("key mismatch"), std::string::npos) << why;
  scene.lights[0].position.x -= 0.5;

  scene.spheres[0].centre.y += 0.01;
  EXPECT_FALSE(read_light_mesh_cache(path, key(), &why));
  EXPECT_NE(why.find("key mismatch"), std::string::npos) << why;
  scene.spheres[0].centre.y -= 0.01;

  EXPECT_TRUE(read_light_mesh_cache(path, key(), &why)) << why;
}

TEST_F(Cache, RejectedWhenTruncated) {
  write_light_mesh_cache(path, build(), key());
  const std::vector<char> bytes = file_bytes();
  std::string why;
  for (size_t size : {size_t(0), size_t(10), size_t(40), bytes.size() / 2, bytes.size() - 1}) {
    write_bytes(std::vector<char>(bytes.begin(), bytes.begin() + std::ptrdiff_t(size)));
    EXPECT_FALSE(read_light_mesh_cache(path, key(), &why)) << size;
    EXPECT_TRUE(why.find("truncated") != std::string::npos) << why;
  }
  std::vector<char> longer = bytes;
  longer.push_back(0);
  write_bytes(longer);
  EXPECT_FALSE(read_light_mesh_cache(path, key(), &why));
  EXPECT_NE(why.find("size mismatch"), std::string::npos) << why;
}

TEST_F(Cache, RejectedWhenAnyByteIsFlipped) {
  write_light_mesh_cache(path, build(), key());
  const std::vector<char> bytes = file_bytes();
  ASSERT_GT(bytes.size(), 1000u);
  std::string why;
  // Every header byte (magic, version, key, size, checksum) and a spread of payload bytes.
  std::vector<size_t> positions;
  for (size_t i = 0; i < 40; ++i) positions.push_back(i);
  for (size_t i = 40; i < bytes.size(); i += bytes.size() / 97) positions.push_back(i);
  positions.push_back(bytes.size() - 1);
  for (size_t pos : positions) {
    std::vector<char> damaged = bytes;
    damaged[pos] = char(damaged[pos] ^ 0x10);
    write_bytes(damaged);
    EXPECT_FALSE(read_light_mesh_cache(path, key(), &why)) << "byte " << pos;
    EXPECT_FALSE(why.empty());
  }
  write_bytes(bytes);
  EXPECT_TRUE(read_light_mesh_cache(path, key(), &why)) << why;
  // The payload's damage is reported as such.
  std::vector<char> damaged = bytes;
  damaged[bytes.size() / 2] ^= 1;
  write_bytes(damaged);
  EXPECT_FALSE(read_light_mesh_cache(path, key(), &why));
  EXPECT_NE(why.find("checksum"), std::string::npos) << why;
}

TEST_F(Cache, MissingOrForeignFileIsRejectedWithAReason) {
  std::string why;
  EXPECT_FALSE(read_light_mesh_cache((dir / "absent.lmc").string(), key(), &why));
  EXPECT_NE(why.find("cannot open"), std::string::npos) << why;
  write_bytes(std::vector<char>(100, 'x'));
  EXPECT_FALSE(read_light_mesh_cache(path, key(), &why));
  EXPECT_NE(why.find("magic"), std::string::npos) << why;
  EXPECT_FALSE(read_light_mesh_cache(path, key()));  // the reason is optional
  EXPECT_THROW(write_light_mesh_cache((dir / "no" / "such" / "dir.lmc").string(), build(), key()),
               IoError);
}

TEST_F(Cache, LoadOrBuildUsesAValidCacheAndRebuildsOtherwise) {
  StraightTransmittanceSource source(scene, *tracer);
  const Lattice lattice = Lattice::for_scene(settings, scene.bounds());
  LightMeshLoad first = load_or_build_light_mesh(scene, lattice, source, path);
  EXPECT_FALSE(first.from_cache);
  EXPECT_NE(first.note.find("cannot open"), std::string::npos) << first.note;  // no file yet
  ASSERT_TRUE(fs::exists(path));
  LightMeshLoad second = load_or_build_light_mesh(scene, lattice, source, path);
  EXPECT_TRUE(second.from_cache);
  EXPECT_TRUE(second.note.empty()) << second.note;
  EXPECT_TRUE(second.mesh.data().values == first.mesh.data().values);
  // Another light position: the cache is stale, rebuilt and replaced.
  scene.lights[0].position.y += 0.3;
  LightMeshLoad third = load_or_build_light_mesh(scene, lattice, source, path);
  EXPECT_FALSE(third.from_cache);
  EXPECT_NE(third.note.find("key mismatch"), std::string::npos) << third.note;
  EXPECT_FALSE(third.mesh.data().values == first.mesh.data().values);
  EXPECT_TRUE(load_or_build_light_mesh(scene, lattice, source, path).from_cache);
  // No path: no cache at all.
  EXPECT_FALSE(load_or_build_light_mesh(scene, lattice, source, "").from_cache);
  // An unwritable path still gives the mesh, with the reason apart from the reading's (the
  // integrator warns of it even where no cache existed before).
  const LightMeshLoad unwritable =
      load_or_build_light_mesh(scene, lattice, source, (dir / "no" / "x.lmc").string());
  EXPECT_EQ(unwritable.mesh.point_count(), first.mesh.point_count());
  EXPECT_NE(unwritable.write_error.find("cannot write"), std::string::npos)
      << unwritable.write_error;
}

// Byte offsets of the payload's fields in a cache file (layout in light_mesh_cache.h), for
// crafting contents.
struct PayloadLayout {
  static constexpr size_t kChecksum = 32, kStep = 40, kOrigin = 56, kAnchor = 80, kColumns = 120,
                          kScales = 128;
  size_t columns = 0, palette_count = 0, palette = 0, palette_size = 0;
  size_t brick_count = 0, bricks = 0, bricks_size = 0, value_count = 0, values = 0;
};

template <class T>
T peek(const std::vector<char>& bytes, size_t at) {
  T v;
  std::memcpy(&v, bytes.data() + at, sizeof(T));
  return v;
}
template <class T>
void poke(std::vector<char>& bytes, size_t at, T v) {
  std::memcpy(bytes.data() + at, &v, sizeof(T));
}

PayloadLayout layout_of(const std::vector<char>& bytes) {
  PayloadLayout l;
  l.columns = peek<uint64_t>(bytes, PayloadLayout::kColumns);
  l.palette_count = PayloadLayout::kScales + 8 * l.columns;
  l.palette_size = peek<uint64_t>(bytes, l.palette_count);
  l.palette = l.palette_count + 8;
  l.brick_count = l.palette + 4 * l.palette_size;
  l.bricks_size = peek<uint64_t>(bytes, l.brick_count);
  l.bricks = l.brick_count + 8;
  l.value_count = l.bricks + 16 * l.bricks_size;
  l.values = l.value_count + 8;
  return l;
}

// Rewrites the header's checksum the way write_light_mesh_cache computes it (Hasher64 of the
// payload), so that crafted contents pass every header check.
void reseal(std::vector<char>& bytes) {
  Hasher64 h;
  h.bytes(bytes.data() + 40, bytes.size() - 40);
  poke<uint64_t>(bytes, PayloadLayout::kChecksum, h.digest());
}

// A cache is input: crafted contents under a recomputed checksum (NaN or negative palette
// entries, a lattice other than the scene's, codes past the palette, counts past the file,
// points far from every surface) are rejected with the file and the reason, then recomputed and
// rewritten, never used.
TEST_F(Cache, CraftedContentsUnderAValidChecksumAreRejectedAndRecomputed) {
  StraightTransmittanceSource source(scene, *tracer);
  const Lattice lattice = Lattice::for_scene(settings, scene.bounds());
  const LightMeshLoad built = load_or_build_light_mesh(scene, lattice, source, path);
  const std::vector<char> bytes = file_bytes();
  const PayloadLayout at = layout_of(bytes);
  ASSERT_GE(at.palette_size, 2u);  // straight values: 0, 1 and the kt products
  ASSERT_GE(at.bricks_size, 2u);
  ASSERT_EQ(peek<uint64_t>(bytes, at.value_count), built.mesh.point_count() * at.columns);
  const LightMeshCacheExpectation expect = light_mesh_cache_expectation(scene, lattice, source);
  {
    std::string why;
    ASSERT_TRUE(read_light_mesh_cache(path, key(), &why, &expect)) << why;  // the layout is right
  }
  const double nan = std::numeric_limits<double>::quiet_NaN();
  struct Case {
    const char* reason;
    std::function<void(std::vector<char>&)> craft;
  };
  const std::vector<Case> cases = {
      {"palette entry 1 is not finite", [&](auto& b) { poke(b, at.palette + 4, float(nan)); }},
      {"palette entry 0 is not finite and >= 0", [&](auto& b) { poke(b, at.palette, -1.0f); }},
      {"exceeds the values' bound",
       [&](auto& b) { poke(b, at.palette + 4 * (at.palette_size - 1), 2.0f); }},
      {"value scale", [&](auto& b) { poke(b, PayloadLayout::kScales, double(INFINITY)); }},
      {"lattice origin",
       [&](auto& b) {
         poke(b, PayloadLayout::kOrigin,
              peek<double>(b, PayloadLayout::kOrigin) + 0.5 * settings.step);
       }},
      {"lattice origin is not finite", [&](auto& b) { poke(b, PayloadLayout::kOrigin + 8, nan); }},
      {"lattice step", [&](auto& b) { poke(b, PayloadLayout::kStep, 0.5 * settings.step); }},
      {"lattice key anchor",
       [&](auto& b) { poke(b, PayloadLayout::kAnchor, peek<int64_t>(b, PayloadLayout::kAnchor) + 4); }},
      {"outside its palette", [&](auto& b) { poke(b, at.values, uint16_t(at.palette_size)); }},
      {"inconsistent with size",
       [&](auto& b) { poke(b, at.value_count, uint64_t(1) << 40); }},
      {"outside the scene",
       [&](auto& b) {
         // The last brick moved to the far end of the lattice (still sorted, still packable).
         const size_t last = at.bricks + 16 * (at.bricks_size - 1);
         const uint64_t far_x = ((uint64_t(1) << kBrickBits) - 2) << (2 * kBrickBits);
         const uint64_t key = peek<uint64_t>(b, last);
         poke(b, last, (key & ((uint64_t(1) << (2 * kBrickBits)) - 1)) | far_x);
       }},
  };
  for (const Case& c : cases) {
    std::vector<char> crafted = bytes;
    c.craft(crafted);
    reseal(crafted);
    write_bytes(crafted);
    std::string why;
    EXPECT_FALSE(read_light_mesh_cache(path, key(), &why, &expect)) << c.reason;
    EXPECT_NE(why.find(c.reason), std::string::npos) << why;
    const LightMeshLoad load = load_or_build_light_mesh(scene, lattice, source, path);
    EXPECT_FALSE(load.from_cache) << c.reason;
    EXPECT_NE(load.note.find(path), std::string::npos) << load.note;
    EXPECT_NE(load.note.find(c.reason), std::string::npos) << load.note;
    EXPECT_TRUE(load.mesh.data().values == built.mesh.data().values) << c.reason;
    // Rewritten: the file is a valid cache again.
    EXPECT_TRUE(read_light_mesh_cache(path, key(), &why, &expect)) << c.reason << ": " << why;
  }
  // Values that are wrong for any scene are refused even without the scene to compare with.
  std::vector<char> crafted = bytes;
  poke(crafted, at.palette, float(nan));
  reseal(crafted);
  write_bytes(crafted);
  EXPECT_FALSE(read_light_mesh_cache(path, key()));
}

}  // namespace
}  // namespace lmm
