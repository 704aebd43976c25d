// Raw Embree throughput for lmm's ray kinds. Setup (camera rays, primary hits, shadow rays and
// short segments) happens untimed; each measurement then runs whole passes over TBB until its time
// budget is spent.

#include "accel/raw_throughput.h"

#include <tbb/blocked_range.h>
#include <tbb/blocked_range2d.h>
#include <tbb/combinable.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <cmath>
#include <ctime>
#include <functional>
#include <random>

#include "accel/embree_device.h"
#include "core/camera.h"
#include "core/error.h"
#include "core/stats.h"

namespace lmm {

namespace {

using embree::FilterPolicy;
using embree::QueryContext;
using embree::QueryMode;
using embree::RayState;
using embree::SceneBvh;
// The renderer's camera rays (core/camera.h) through pixel centres, stored in float before timing:
// at packet rates of ~20 ns per ray, generating them would be a visible part of the cost.
struct CameraRays {
  float eye[3];
  int width, height;
  std::vector<float> directions;  // xyz per pixel, row-major, y down

  explicit CameraRays(const Camera& c) : width(c.width), height(c.height) {
    const PinholeCamera camera(c);
    for (int k = 0; k < 3; ++k) eye[k] = float(c.eye[k]);
    directions.resize(size_t(width) * size_t(height) * 3);
    tbb::parallel_for(0, height, [&](int y) {
      for (int x = 0; x < width; ++x) {
        const Ray r = camera.ray(x + 0.5, y + 0.5);
        float* d = &directions[3 * (size_t(y) * width + x)];
        d[0] = float(r.direction.x);
        d[1] = float(r.direction.y);
        d[2] = float(r.direction.z);
      }
    });
  }

  const float* direction(int x, int y) const { return &directions[3 * (size_t(y) * width + x)]; }

  RTCRayHit ray(int x, int y) const {
    RTCRayHit rh;
    const float* d = direction(x, y);
    rh.ray.org_x = eye[0];
    rh.ray.org_y = eye[1];
    rh.ray.org_z = eye[2];
    rh.ray.tnear = 0.0f;
    rh.ray.dir_x = d[0];
    rh.ray.dir_y = d[1];
    rh.ray.dir_z = d[2];
    rh.ray.time = 0.0f;
    rh.ray.tfar = std::numeric_limits<float>::infinity();
    rh.ray.mask = ~0u;
    rh.ray.id = 0;
    rh.ray.flags = 0;
    rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
    rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
    return rh;
  }
};

constexpr int kTile = 8;  // primary rays are traced in 8 x 8 pixel tiles, 16-wide as 4 x 4 blocks

// Runs `pass` (which returns rays traced and rays that hit) once untimed, then repeatedly for at
// least `budget` seconds.
RawThroughputResult measure(const std::string& kind, const std::string& method, double budget,
                            const std::function<std::pair<uint64_t, uint64_t>()>& pass) {
  pass();  // warm-up: page in the BVH and the ray buffers
  RawThroughputResult r{kind, method};
  uint64_t hits = 0;
  const Timer timer;
  const std::clock_t cpu_start = std::clock();
  do {
    const auto [rays, hit] = pass();
    r.rays += rays;
    hits += hit;
    r.seconds = timer.seconds();
  } while (r.seconds < budget);
  r.cpu_seconds = double(std::clock() - cpu_start) / CLOCKS_PER_SEC;
  r.hit_fraction = r.rays ? double(hits) / double(r.rays) : 0.0;
  return r;
}

// Sums per-thread counters of a parallel pass.
struct Counter {
  tbb::combinable<uint64_t> rays{[] { return uint64_t(0); }}, hits{[] { return uint64_t(0); }};
  std::pair<uint64_t, uint64_t> total() {
    return {rays.combine(std::plus<>()), hits.combine(std::plus<>())};
  }
};

class Harness {
 public:
  Harness(const Scene& scene, const RawThroughputOptions& options, RawThroughputReport& report)
      : scene_(scene),
        options_(options),
        report_(report),
        device_(options.threads, 0, ""),
        filtered_(
            scene, device_,
            options.filter_all_meshes ? FilterPolicy::AllMeshes : FilterPolicy::Semitransparent),
        plain_(scene, device_, FilterPolicy::None),
        camera_(scene.camera) {
    report_.build_seconds = filtered_.build_seconds();
    report_.filtered_meshes = filtered_.filtered_meshes().size();
    prepare_rays();
  }

  struct Pass {
    std::string kind, method;
    std::function<std::pair<uint64_t, uint64_t>()> run;  // rays traced, rays that hit
  };

  // Every measurement, in report order.
  std::vector<Pass> passes() {
    std::vector<Pass> p;
    p.push_back({"primary", "rtcIntersect1", [this] { return primary(false); }});
    p.push_back({"primary", "rtcIntersect16 coherent, 4x4 pixel blocks",
                 [this] { return primary(true); }});
    if (!shadow_.empty()) {  // a scene without lights has no shadow rays
      p.push_back({"shadow", "rtcOccluded1",
                   [this] { return single(plain_, QueryMode::AnyHit, shadow_); }});
      p.push_back({"shadow", stream_name(),
                   [this] { return stream(plain_, QueryMode::AnyHit, shadow_); }});
      p.push_back({"shadow+kt", "rtcOccluded1, kt filter",
                   [this] { return single(filtered_, QueryMode::Transmittance, shadow_); }});
      p.push_back({"shadow+kt", stream_name() + ", kt filter",
                   [this] { return stream(filtered_, QueryMode::Transmittance, shadow_); }});
    }
    p.push_back({"segment", "rtcOccluded1",
                 [this] { return single(plain_, QueryMode::AnyHit, segments_); }});
    p.push_back({"segment", "rtcOccluded16 incoherent", [this] { return packet16(plain_, segments_); }});
    p.push_back({"segment", stream_name(),
                 [this] { return stream(plain_, QueryMode::AnyHit, segments_); }});
    return p;
  }

  void run() {
    for (const Pass& p : passes())
      report_.results.push_back(measure(p.kind, p.method, options_.seconds_per_kind, p.run));
  }

 private:
  std::string stream_name() const {
    return "rtcOccluded1M incoherent, M=" + std::to_string(options_.stream_size);
  }

  // Primary hits become the origins of shadow rays (to every light) and short segments (random
  // directions on the side the camera sees, as light-mesh interpolation queries are).
  void prepare_rays() {
    const int w = camera_.width, h = camera_.height;
    std::vector<SurfaceHit> hits(size_t(w) * size_t(h));
    tbb::parallel_for(tbb::blocked_range<int>(0, h), [&](const tbb::blocked_range<int>& rows) {
      RTCIntersectContext context;
      rtcInitIntersectContext(&context);
      for (int y = rows.begin(); y < rows.end(); ++y)
        for (int x = 0; x < w; ++x) {
          RTCRayHit rh = camera_.ray(x, y);
          rtcIntersect1(plain_.handle(), &context, &rh);
          if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) continue;
          hits[size_t(y) * w + x] = plain_.surface_hit(rh);
        }
    });
    device_.check("tracing primary rays");

    const double length = options_.segment_fraction * scene_.bounds().extent();
    report_.segment_length = length;
    std::mt19937_64 rng(options_.seed);
    std::normal_distribution<double> normal;
    const Vec3 eye = scene_.camera.eye;
    uint64_t seen_hits = 0;
    for (const SurfaceHit& hit : hits) seen_hits += hit.hit;
    const uint64_t pairs = seen_hits * scene_.lights.size();
    const uint64_t stride = std::max<uint64_t>(
        1, (pairs + options_.max_shadow_rays - 1) / std::max<uint64_t>(1, options_.max_shadow_rays));
    report_.shadow_ray_stride = stride;
    uint64_t pair = 0;
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        const SurfaceHit& hit = hits[size_t(y) * w + x];
        if (!hit.hit) continue;
        const float* d = camera_.direction(x, y);
        const Ray ray{eye, {d[0], d[1], d[2]}};
        const SurfacePoint p = scene_.surface_at(ray, hit);
        for (const PointLight& light : scene_.lights)
          if (pair++ % stride == 0)
            shadow_.push_back(
              embree::segment_ray({p.spawn_point(light.position - p.position), light.position}, 0));
        const Vec3 seen =
            dot(p.geometric_normal, ray.direction) < 0.0 ? p.geometric_normal : -p.geometric_normal;
        Vec3 dir{normal(rng), normal(rng), normal(rng)};
        if (dot(dir, seen) < 0.0) dir = -dir;
        dir = normalize(dir) * length;
        const Vec3 from = p.spawn_point(dir);
        segments_.push_back(embree::segment_ray({from, from + dir}, 0));
        ++report_.primary_hits;
      }
    if (report_.primary_hits == 0) throw Error("embree-limit: the camera sees no surface");
  }

  std::pair<uint64_t, uint64_t> primary(bool packets) {
    Counter counter;
    const int w = camera_.width, h = camera_.height;
    const tbb::blocked_range2d<int> tiles(0, (h + kTile - 1) / kTile, 1, 0, (w + kTile - 1) / kTile,
                                          1);
    tbb::parallel_for(tiles, [&](const tbb::blocked_range2d<int>& r) {
      uint64_t rays = 0, hits = 0;
      RTCIntersectContext context;
      rtcInitIntersectContext(&context);
      context.flags =
          packets ? RTC_INTERSECT_CONTEXT_FLAG_COHERENT : RTC_INTERSECT_CONTEXT_FLAG_INCOHERENT;
      for (int ty = r.rows().begin(); ty < r.rows().end(); ++ty)
        for (int tx = r.cols().begin(); tx < r.cols().end(); ++tx)
          for (int by = ty * kTile; by < std::min(h, (ty + 1) * kTile); by += packets ? 4 : 1)
            for (int bx = tx * kTile; bx < std::min(w, (tx + 1) * kTile); bx += packets ? 4 : 1) {
              if (!packets) {
                RTCRayHit rh = camera_.ray(bx, by);
                rtcIntersect1(plain_.handle(), &context, &rh);
                ++rays;
                hits += rh.hit.geomID != RTC_INVALID_GEOMETRY_ID;
                continue;
              }
              alignas(64) RTCRayHit16 p;
              alignas(64) int valid[16];
              for (int j = 0; j < 16; ++j) {
                const int x = bx + j % 4, y = by + j / 4;
                valid[j] = x < w && y < h ? -1 : 0;
                const RTCRayHit one = camera_.ray(std::min(x, w - 1), std::min(y, h - 1));
                p.ray.org_x[j] = one.ray.org_x;
                p.ray.org_y[j] = one.ray.org_y;
                p.ray.org_z[j] = one.ray.org_z;
                p.ray.dir_x[j] = one.ray.dir_x;
                p.ray.dir_y[j] = one.ray.dir_y;
                p.ray.dir_z[j] = one.ray.dir_z;
                p.ray.tnear[j] = 0.0f;
                p.ray.tfar[j] = one.ray.tfar;
                p.ray.time[j] = 0.0f;
                p.ray.mask[j] = ~0u;
                p.ray.id[j] = unsigned(j);
                p.ray.flags[j] = 0;
                p.hit.geomID[j] = RTC_INVALID_GEOMETRY_ID;
                p.hit.instID[0][j] = RTC_INVALID_GEOMETRY_ID;
              }
              rtcIntersect16(valid, plain_.handle(), &context, &p);
              for (int j = 0; j < 16; ++j) {
                rays += valid[j] != 0;
                hits += valid[j] != 0 && p.hit.geomID[j] != RTC_INVALID_GEOMETRY_ID;
              }
            }
      counter.rays.local() += rays;
      counter.hits.local() += hits;
    });
    return counter.total();
  }

  std::pair<uint64_t, uint64_t> single(const SceneBvh& bvh, QueryMode mode,
                                       const std::vector<RTCRay>& rays) {
    Counter counter;
    tbb::parallel_for(tbb::blocked_range<size_t>(0, rays.size(), 256),
                      [&](const tbb::blocked_range<size_t>& r) {
                        uint64_t hits = 0;
                        RayState state;
                        QueryContext context(mode, &state, RTC_INTERSECT_CONTEXT_FLAG_INCOHERENT);
                        for (size_t i = r.begin(); i < r.end(); ++i) {
                          RTCRay ray = rays[i];
                          state.reset();
                          rtcOccluded1(bvh.handle(), &context, &ray);
                          hits += embree::was_occluded(ray.tfar);
                        }
                        counter.rays.local() += r.size();
                        counter.hits.local() += hits;
                      });
    return counter.total();
  }

  std::pair<uint64_t, uint64_t> stream(const SceneBvh& bvh, QueryMode mode,
                                       const std::vector<RTCRay>& rays) {
    Counter counter;
    const size_t m = size_t(std::max(1, options_.stream_size));
    tbb::parallel_for(
        tbb::blocked_range<size_t>(0, rays.size(), m), [&](const tbb::blocked_range<size_t>& r) {
          thread_local std::vector<RTCRay> buffer;
          thread_local std::vector<RayState> states;
          uint64_t hits = 0;
          for (size_t base = r.begin(); base < r.end(); base += m) {
            const size_t n = std::min(m, r.end() - base);
            buffer.assign(rays.begin() + ptrdiff_t(base), rays.begin() + ptrdiff_t(base + n));
            states.resize(n);
            for (size_t j = 0; j < n; ++j) {
              buffer[j].id = unsigned(j);
              states[j].reset();
            }
            QueryContext context(mode, states.data(), RTC_INTERSECT_CONTEXT_FLAG_INCOHERENT);
            rtcOccluded1M(bvh.handle(), &context, buffer.data(), unsigned(n), sizeof(RTCRay));
            for (size_t j = 0; j < n; ++j) hits += embree::was_occluded(buffer[j].tfar);
          }
          counter.rays.local() += r.size();
          counter.hits.local() += hits;
        });
    return counter.total();
  }

  std::pair<uint64_t, uint64_t> packet16(const SceneBvh& bvh, const std::vector<RTCRay>& rays) {
    Counter counter;
    tbb::parallel_for(
        tbb::blocked_range<size_t>(0, rays.size(), 256), [&](const tbb::blocked_range<size_t>& r) {
          uint64_t hits = 0;
          QueryContext context(QueryMode::AnyHit, nullptr, RTC_INTERSECT_CONTEXT_FLAG_INCOHERENT);
          for (size_t base = r.begin(); base < r.end(); base += 16) {
            alignas(64) RTCRay16 p;
            alignas(64) int valid[16];
            for (size_t j = 0; j < 16; ++j) {
              const bool active = base + j < r.end();
              valid[j] = active ? -1 : 0;
              const RTCRay& one = rays[active ? base + j : r.begin()];
              p.org_x[j] = one.org_x;
              p.org_y[j] = one.org_y;
              p.org_z[j] = one.org_z;
              p.dir_x[j] = one.dir_x;
              p.dir_y[j] = one.dir_y;
              p.dir_z[j] = one.dir_z;
              p.tnear[j] = one.tnear;
              p.tfar[j] = one.tfar;
              p.time[j] = 0.0f;
              p.mask[j] = one.mask;
              p.id[j] = unsigned(j);
              p.flags[j] = 0;
            }
            rtcOccluded16(valid, bvh.handle(), &context, &p);
            for (size_t j = 0; j < 16; ++j)
              hits += valid[j] != 0 && embree::was_occluded(p.tfar[j]);
          }
          counter.rays.local() += r.size();
          counter.hits.local() += hits;
        });
    return counter.total();
  }

  const Scene& scene_;
  const RawThroughputOptions& options_;
  RawThroughputReport& report_;
  embree::Device device_;
  SceneBvh filtered_;  // the scene as lmm traces it: kt filter on semitransparent meshes
  SceneBvh plain_;     // no filters: the pure occlusion baseline
  CameraRays camera_;
  std::vector<RTCRay> shadow_;
  std::vector<RTCRay> segments_;
};

}  // namespace

RawThroughputReport measure_raw_throughput(const Scene& scene,
                                           const RawThroughputOptions& options) {
  if (scene.camera.width <= 0 || scene.camera.height <= 0)
    throw Error("embree-limit: the camera resolution must be positive");
  const Timer timer;
  RawThroughputReport report;
  report.scene = scene.name;
  report.triangles = scene.triangle_count();
  report.spheres = scene.spheres.size();
  report.lights = scene.lights.size();
  report.width = scene.camera.width;
  report.height = scene.camera.height;
  tbb::task_arena arena(options.threads > 0 ? options.threads : tbb::task_arena::automatic);
  report.threads = arena.max_concurrency();
  arena.execute([&] {
    Harness harness(scene, options, report);
    harness.run();
  });
  report.total_seconds = timer.seconds();
  return report;
}

struct RawRayPasses::Impl {
  Impl(const Scene& scene, const RawThroughputOptions& options)
      : harness(scene, options, report), passes(harness.passes()) {}
  RawThroughputReport report;
  Harness harness;
  std::vector<Harness::Pass> passes;
};

RawRayPasses::RawRayPasses(const Scene& scene, const RawThroughputOptions& options)
    : impl_(std::make_unique<Impl>(scene, options)) {}
RawRayPasses::~RawRayPasses() = default;
size_t RawRayPasses::size() const { return impl_->passes.size(); }
const std::string& RawRayPasses::kind(size_t i) const { return impl_->passes.at(i).kind; }
const std::string& RawRayPasses::method(size_t i) const { return impl_->passes.at(i).method; }
uint64_t RawRayPasses::run(size_t i) { return impl_->passes.at(i).run().first; }

}  // namespace lmm
