// Writes light-mesh cache files for light_mesh_cache_fuzzer's seed corpus into the folder given
// as the argument: a one-channel mesh (straight transmittance) and a five-channel one (the
// layout of refracted mode's arrival directions), each of a small scene with every kind of sole
// surface the lattice can record (a plane, a sphere, a convex mesh and pairs where they meet).

#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <string>

#include "accel/ray_tracer.h"
#include "core/shapes.h"
#include "lightmesh/light_mesh_cache.h"
#include "lightmesh/value_source.h"
#include "tests/lightmesh/multi_channel_source.h"

namespace {

using namespace lmm;


Scene seed_scene() {
  Scene scene;
  Material opaque, glass;
  opaque.name = "opaque";
  glass.name = "glass";
  glass.kt = 0.5;
  glass.eta = 1.5;
  scene.materials = {opaque, glass};
  TriangleMesh floor = make_quad({-2, -2, 0}, {4, 0, 0}, {0, 4, 0});
  floor.name = "floor";
  TriangleMesh box = make_box({0.2, -0.5, 0}, {1.2, 0.5, 1});
  box.name = "box";
  box.material = 1;
  scene.meshes = {floor, box};
  Sphere ball;
  ball.centre = {-0.8, 0, 0.6};
  ball.radius = 0.6;
  ball.material = 1;
  scene.spheres = {ball};
  PointLight light;
  light.position = {0.5, 0.5, 4};
  scene.lights = {light, light};
  scene.lights[1].position = {-2, 1, 3};
  return scene;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: make_cache_seeds FOLDER\n");
    return 2;
  }
  try {
    const std::filesystem::path folder = argv[1];
    std::filesystem::create_directories(folder);
    const Scene scene = seed_scene();
    const auto tracer = make_brute_force_tracer(scene);
    LightMeshSettings settings;
    settings.step = 0.4;
    const Lattice lattice = Lattice::for_scene(settings, scene.bounds());
    const StraightTransmittanceSource straight(scene, *tracer);
    const lmtest::MultiChannelSource five;
    for (const LatticeValueSource* source : {static_cast<const LatticeValueSource*>(&straight),
                                             static_cast<const LatticeValueSource*>(&five)}) {
      const std::string name = source->channels() == 1 ? "straight.lmc" : "five_channels.lmc";
      write_light_mesh_cache((folder / name).string(), LightMesh::build(scene, lattice, *source),
                             light_mesh_key(scene, lattice, source->mode()));
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "make_cache_seeds: %s\n", e.what());
    return 1;
  }
  return 0;
}
