// lmm_embree_microbench: Google Benchmark over the raw Embree passes of accel/raw_throughput.h
// (coherent primary rays, point-light shadow rays with and without the kt filter, short
// incoherent light-mesh segments) on a scene file or a generated sphere field: the ceiling that
// `lmm bench` and `lmm report` compare the renderer's ray rates with.
//
//   build/lmm_embree_microbench [--scene FILE | --triangles N] [--lights L] [--res WxH]
//                               [Google Benchmark flags, e.g. --benchmark_format=json]

#include <benchmark/benchmark.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "accel/raw_throughput.h"
#include "core/error.h"
#include "apps/generate/mesh_generator.h"
#include "core/scene_loader.h"

namespace {

struct Args {
  std::string scene;
  size_t triangles = 100000;
  int lights = 16;
  int width = 640, height = 360;
};

// Takes this program's own flags out of argv, leaving Google Benchmark's.
Args take_args(int& argc, char** argv) {
  Args a;
  int out = 1;
  for (int i = 1; i < argc; ++i) {
    const std::string flag = argv[i];
    const bool has_value = i + 1 < argc;
    if (flag == "--scene" && has_value) {
      a.scene = argv[++i];
    } else if (flag == "--triangles" && has_value) {
      a.triangles = std::strtoull(argv[++i], nullptr, 10);
    } else if (flag == "--lights" && has_value) {
      a.lights = std::atoi(argv[++i]);
    } else if (flag == "--res" && has_value) {
      if (std::sscanf(argv[++i], "%dx%d", &a.width, &a.height) != 2)
        throw lmm::UsageError("--res expects WIDTHxHEIGHT");
    } else {
      argv[out++] = argv[i];
    }
  }
  argc = out;
  return a;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const Args args = take_args(argc, argv);
    lmm::Scene scene;
    if (!args.scene.empty()) {
      scene = lmm::load_scene(args.scene);
    } else {
      const lmm::GeneratedScene g = lmm::write_generated_scene(
          "out/microbench", lmm::GeneratedKind::SphereField, args.triangles, args.lights);
      scene = lmm::load_scene(g.scene_path);
    }
    scene.camera.width = args.width;
    scene.camera.height = args.height;
    auto passes = std::make_shared<lmm::RawRayPasses>(scene);
    for (size_t i = 0; i < passes->size(); ++i) {
      const std::string name = passes->kind(i) + "/" + passes->method(i);
      benchmark::RegisterBenchmark(name.c_str(), [passes, i](benchmark::State& state) {
        uint64_t rays = 0;
        for (auto _ : state) rays += passes->run(i);
        state.counters["rays_per_s"] = benchmark::Counter(double(rays), benchmark::Counter::kIsRate);
      })->UseRealTime()->Unit(benchmark::kMillisecond);
    }
    benchmark::Initialize(&argc, argv);
    if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 2;
    std::fprintf(stderr, "scene %s: %zu triangles, %zu lights, %dx%d\n", scene.name.c_str(),
                 scene.triangle_count(), scene.lights.size(), args.width, args.height);
    benchmark::RunSpecifiedBenchmarks();
    benchmark::Shutdown();
  } catch (const lmm::Error& e) {
    std::fprintf(stderr, "lmm_embree_microbench: %s\n", e.what());
    return 1;
  }
  return 0;
}
