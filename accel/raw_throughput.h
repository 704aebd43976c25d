#pragma once
// The ray rates Embree itself reaches on this machine for the kinds of rays lmm traces: the limit a
// renderer built on accel/ can approach, for judging how close it gets. Rays are prepared in
// Embree's float layout before timing; the timed loops contain nothing but Embree calls (and the
// kt filter and sphere callbacks lmm installs). No Embree type appears here.

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "core/scene.h"

namespace lmm {

struct RawThroughputOptions {
  int threads = 0;                 // TBB worker threads; 0 = all hardware threads
  double seconds_per_kind = 1.0;   // each measurement repeats whole passes for at least this long
  double segment_fraction = 0.05;  // short segments: length as a fraction of the scene's extent
  int stream_size = 256;           // rays per rtcOccluded1M call
  // At most this many shadow rays are stored (48 bytes each): beyond, every k-th (pixel, light)
  // pair in pixel-then-light order is kept, so 256 lights at 1080p do not need 25 GB.
  uint64_t max_shadow_rays = uint64_t(1) << 23;
  // Put the kt filter on every mesh (kt 0.5 where opaque) for the filtered shadow rays: the worst
  // case, and a filter measurement for scenes without semitransparent meshes.
  bool filter_all_meshes = false;
  uint64_t seed = 1;
};

struct RawThroughputResult {
  std::string kind;    // "primary", "shadow", "shadow+kt", "segment"
  std::string method;  // the Embree call and its flags
  uint64_t rays = 0;   // rays traced in the timed passes
  double seconds = 0.0;
  // Process CPU time over the same passes. On a shared machine wall-clock rates fall with other
  // load; rays per CPU-second times the thread count estimates the rate on idle cores.
  double cpu_seconds = 0.0;
  double hit_fraction = 0.0;  // rays that hit or were occluded: a sanity check on the workload
  double mrays_per_second() const { return seconds > 0.0 ? double(rays) / seconds * 1e-6 : 0.0; }
  double mrays_per_cpu_second() const {
    return cpu_seconds > 0.0 ? double(rays) / cpu_seconds * 1e-6 : 0.0;
  }
};

struct RawThroughputReport {
  std::string scene;
  size_t triangles = 0;
  size_t spheres = 0;
  size_t lights = 0;
  int width = 0, height = 0;  // camera resolution: one primary ray per pixel
  int threads = 0;
  size_t filtered_meshes = 0;   // meshes carrying the kt filter in the "shadow+kt" measurements
  double build_seconds = 0.0;   // BVH build (rtcCommitScene, quality MEDIUM) of the scene
  size_t primary_hits = 0;      // shadow rays and segments start at these hit points
  double segment_length = 0.0;  // absolute length of the short segments
  uint64_t shadow_ray_stride = 1;  // every k-th (pixel, light) pair became a stored shadow ray
  std::vector<RawThroughputResult> results;
  double total_seconds = 0.0;
};

// Throws lmm::Error on Embree errors and when the camera sees nothing (no hits to start from).
RawThroughputReport measure_raw_throughput(const Scene& scene,
                                           const RawThroughputOptions& options = {});

// The same measurements one pass at a time, for a harness that does its own timing (the Google
// Benchmark micro-benchmark): the rays are prepared once, run(i) traces every ray of pass i.
class RawRayPasses {
 public:
  RawRayPasses(const Scene& scene, const RawThroughputOptions& options = {});
  ~RawRayPasses();
  size_t size() const;
  const std::string& kind(size_t i) const;    // "primary", "shadow", "shadow+kt", "segment"
  const std::string& method(size_t i) const;  // the Embree call
  uint64_t run(size_t i);                     // rays traced
 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace lmm
