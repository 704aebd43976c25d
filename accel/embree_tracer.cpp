// The Embree implementation of RayTracer: device and error handling and the single and batch
// queries (the BVH over a lmm::Scene is embree_scene.cpp).

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "accel/embree_device.h"
#include "core/error.h"

namespace lmm::embree {

namespace {

const char* error_name(RTCError code) {
  switch (code) {
    case RTC_ERROR_NONE:
      return "no error";
    case RTC_ERROR_UNKNOWN:
      return "unknown error";
    case RTC_ERROR_INVALID_ARGUMENT:
      return "invalid argument";
    case RTC_ERROR_INVALID_OPERATION:
      return "invalid operation";
    case RTC_ERROR_OUT_OF_MEMORY:
      return "out of memory";
    case RTC_ERROR_UNSUPPORTED_CPU:
      return "unsupported CPU";
    case RTC_ERROR_CANCELLED:
      return "cancelled";
  }
  return "unrecognised error";
}

// The first error Embree reported on this thread and not yet thrown. Embree raises device errors
// on the thread that made the API call (build tasks hand theirs back to it), so a thread-local slot
// needs no locking and cannot mix up concurrent callers.
struct PendingError {
  const void* device = nullptr;
  RTCError code = RTC_ERROR_NONE;
  std::string message;
};
thread_local PendingError t_pending;

}  // namespace

Device::Device(int threads, size_t memory_limit_bytes, const std::string& extra_config)
    : memory_limit_(memory_limit_bytes) {
  std::string config;
  if (threads > 0) config = "threads=" + std::to_string(threads);
  if (!extra_config.empty()) config += (config.empty() ? "" : ",") + extra_config;
  device_ = rtcNewDevice(config.empty() ? nullptr : config.c_str());
  if (!device_) {
    const RTCError code = rtcGetDeviceError(nullptr);
    throw Error("Embree: cannot create a device with configuration \"" + config +
                "\": " + error_name(code));
  }
  rtcSetDeviceErrorFunction(device_, &Device::on_error, this);
  if (memory_limit_ > 0) rtcSetDeviceMemoryMonitorFunction(device_, &Device::on_memory, this);
}

Device::~Device() {
  if (device_) rtcReleaseDevice(device_);
  if (t_pending.device == this) t_pending = {};
}

void Device::on_error(void* self, RTCError code, const char* message) {
  if (t_pending.device) return;  // the first error explains the rest
  t_pending = {self, code, message ? message : ""};
}

bool Device::on_memory(void* self, ssize_t bytes, bool post) {
  auto* device = static_cast<Device*>(self);
  const int64_t now = device->allocated_.fetch_add(bytes) + bytes;
  if (bytes <= 0 || now <= int64_t(device->memory_limit_)) return true;
  // A refused allocation that has not happened yet is never freed: do not count it.
  if (!post) device->allocated_.fetch_sub(bytes);
  return false;
}

void Device::check(const char* operation) const {
  const RTCError code = rtcGetDeviceError(device_);  // also clears Embree's per-thread code
  if (t_pending.device != this && code == RTC_ERROR_NONE) return;
  PendingError pending = std::move(t_pending);
  t_pending = {};
  if (pending.device != this) pending = {this, code, ""};
  std::string what = std::string("Embree: ") + operation + " failed: " + error_name(pending.code);
  if (!pending.message.empty()) what += " (" + pending.message + ")";
  throw Error(what);
}

namespace {

// Largest float <= x and smallest float >= x: the float interval never admits a t the double
// interval excludes.
float float_below(double x) {
  float f = float(x);
  if (double(f) > x) f = std::nextafter(f, -std::numeric_limits<float>::infinity());
  return f;
}
float float_above(double x) {
  float f = float(x);
  if (double(f) < x) f = std::nextafter(f, std::numeric_limits<float>::infinity());
  return f;
}

// Embree found the sphere with the float ray and returns a float t; the root of the double ray
// next to it gives the hit to double precision. A root farther than float rounding explains is a
// different crossing (the entry behind a ray starting inside): then the float hit stands.
double refined_sphere_t(const SphereData::Entry& s, const Ray& ray, double t_float) {
  SphereRoots roots;
  if (!sphere_roots(s, ray.origin, ray.direction, roots)) return t_float;
  const double d = length(ray.direction);
  const double tolerance = 1e-5 * (length(ray.origin) + std::abs(t_float) * d + s.radius) / d;
  double best = t_float, best_error = tolerance;
  for (double t : {roots.t0, roots.t1}) {
    const double error = std::abs(t - t_float);
    if (t > ray.tmin && t <= ray.tmax && error <= best_error) {
      best = t;
      best_error = error;
    }
  }
  return best;
}

void set_lane(RTCRay16& p, unsigned j, const RTCRay& r) {
  p.org_x[j] = r.org_x;
  p.org_y[j] = r.org_y;
  p.org_z[j] = r.org_z;
  p.tnear[j] = r.tnear;
  p.dir_x[j] = r.dir_x;
  p.dir_y[j] = r.dir_y;
  p.dir_z[j] = r.dir_z;
  p.time[j] = r.time;
  p.tfar[j] = r.tfar;
  p.mask[j] = r.mask;
  p.id[j] = r.id;
  p.flags[j] = r.flags;
}

void set_lane(RTCRayHit16& p, unsigned j, const RTCRayHit& r) {
  p.ray.org_x[j] = r.ray.org_x;
  p.ray.org_y[j] = r.ray.org_y;
  p.ray.org_z[j] = r.ray.org_z;
  p.ray.tnear[j] = r.ray.tnear;
  p.ray.dir_x[j] = r.ray.dir_x;
  p.ray.dir_y[j] = r.ray.dir_y;
  p.ray.dir_z[j] = r.ray.dir_z;
  p.ray.time[j] = r.ray.time;
  p.ray.tfar[j] = r.ray.tfar;
  p.ray.mask[j] = r.ray.mask;
  p.ray.id[j] = r.ray.id;
  p.ray.flags[j] = r.ray.flags;
  p.hit.geomID[j] = r.hit.geomID;
  p.hit.instID[0][j] = r.hit.instID[0];
}

// What surface_hit() reads of lane j.
RTCRayHit lane(const RTCRayHit16& p, unsigned j) {
  RTCRayHit r;
  r.ray.tfar = p.ray.tfar[j];
  r.hit.Ng_x = p.hit.Ng_x[j];
  r.hit.Ng_y = p.hit.Ng_y[j];
  r.hit.Ng_z = p.hit.Ng_z[j];
  r.hit.u = p.hit.u[j];
  r.hit.v = p.hit.v[j];
  r.hit.primID = p.hit.primID[j];
  r.hit.geomID = p.hit.geomID[j];
  r.hit.instID[0] = p.hit.instID[0][j];
  return r;
}

// Rays per rtcOccluded1M call. Measured on the 1M-triangle scene: 16 is about 20 % slower than
// 64-1024, which agree within noise; 256 keeps a chunk's ray states (28 KiB) on the stack.
constexpr size_t kStreamChunk = 256;
constexpr size_t kSmallBatch = 8;

class EmbreeTracer final : public RayTracer {
 public:
  EmbreeTracer(const Scene& scene, const AccelOptions& options)
      : device_(options.threads, options.memory_limit_bytes, options.embree_config),
        bvh_(scene, device_, FilterPolicy::Semitransparent, options.progress),
        batch_(options.batch) {}

  SurfaceHit intersect(const Ray& ray) const override {
    RTCRayHit rh;
    if (!closest_hit_query(ray, rh)) return {};
    RTCIntersectContext context;  // closest hit: no filter or callback reads lmm's context
    rtcInitIntersectContext(&context);
    rtcIntersect1(bvh_.handle(), &context, &rh);
    return closest_hit_result(ray, rh);
  }

  void intersect_coherent(std::span<const Ray> rays, std::span<SurfaceHit> hits) const override {
    if (rays.size() != hits.size())
      throw Error("RayTracer::intersect_coherent: span sizes differ");
    alignas(64) RTCRayHit16 packet;
    alignas(64) int valid[16];
    for (size_t base = 0; base < rays.size(); base += 16) {
      const size_t m = std::min<size_t>(16, rays.size() - base);
      for (unsigned j = 0; j < 16; ++j) {
        RTCRayHit rh;
        valid[j] = j < m && closest_hit_query(rays[base + j], rh) ? -1 : 0;
        if (valid[j]) set_lane(packet, j, rh);
      }
      RTCIntersectContext context;
      rtcInitIntersectContext(&context);
      context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
      rtcIntersect16(valid, bvh_.handle(), &context, &packet);
      for (unsigned j = 0; j < m; ++j)
        hits[base + j] = valid[j] ? closest_hit_result(rays[base + j], lane(packet, j))
                                  : SurfaceHit{};
    }
  }

  bool occluded(const Segment& segment) const override {
    RTCRay ray = segment_ray(segment, 0);
    QueryContext context(QueryMode::AnyHit, nullptr, RTC_INTERSECT_CONTEXT_FLAG_INCOHERENT);
    rtcOccluded1(bvh_.handle(), &context, &ray);
    return was_occluded(ray.tfar);
  }

  double transmittance(const Segment& segment) const override {
    RTCRay ray = segment_ray(segment, 0);
    RayState state;
    QueryContext context(QueryMode::Transmittance, &state, RTC_INTERSECT_CONTEXT_FLAG_INCOHERENT);
    rtcOccluded1(bvh_.handle(), &context, &ray);
    return was_occluded(ray.tfar) ? 0.0 : state.transmittance;
  }

  void occluded(std::span<const Segment> segments, std::span<uint8_t> out) const override {
    if (segments.size() != out.size()) throw Error("RayTracer::occluded: span sizes differ");
    run_batch(QueryMode::AnyHit, segments,
              [&](size_t i, bool hit, const RayState&) { out[i] = hit ? 1 : 0; });
  }

  void transmittance(std::span<const Segment> segments, std::span<float> out) const override {
    if (segments.size() != out.size()) throw Error("RayTracer::transmittance: span sizes differ");
    run_batch(QueryMode::Transmittance, segments, [&](size_t i, bool hit, const RayState& state) {
      out[i] = hit ? 0.0f : float(state.transmittance);
    });
  }

  std::string name() const override { return "embree"; }

  Stats stats() const override {
    return {bvh_.geometry_count(), bvh_.filtered_meshes(), bvh_.filtered_instances(),
            bvh_.prototype_scene_count()};
  }

 private:
  // The float query of a closest-hit ray; false for a ray that cannot hit anything (non-finite
  // or beyond Embree's range, no direction, empty interval).
  static bool closest_hit_query(const Ray& ray, RTCRayHit& rh) {
    if (!embree_can_trace(ray.origin, ray.direction) || ray.direction == Vec3{}) return false;
    rh.ray.org_x = float(ray.origin.x);
    rh.ray.org_y = float(ray.origin.y);
    rh.ray.org_z = float(ray.origin.z);
    rh.ray.tnear = std::max(0.0f, float_above(ray.tmin));
    rh.ray.dir_x = float(ray.direction.x);
    rh.ray.dir_y = float(ray.direction.y);
    rh.ray.dir_z = float(ray.direction.z);
    rh.ray.time = 0.0f;
    rh.ray.tfar = float_below(ray.tmax);
    rh.ray.mask = std::numeric_limits<uint32_t>::max();
    rh.ray.id = 0;
    rh.ray.flags = 0;
    rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
    rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
    return rh.ray.tnear <= rh.ray.tfar;
  }

  SurfaceHit closest_hit_result(const Ray& ray, const RTCRayHit& rh) const {
    if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return {};
    SurfaceHit result = bvh_.surface_hit(rh);
    if (result.kind == ShapeKind::Sphere)
      result.t = refined_sphere_t(bvh_.sphere(result.shape), ray, result.t);
    return result;
  }

  // Runs the segments through the configured batch method; emit(i, occluded, state) per segment.
  template <class Emit>
  void run_batch(QueryMode mode, std::span<const Segment> segments, Emit&& emit) const {
    const bool need_state = mode == QueryMode::Transmittance;
    // A handful of rays (a Psi query's segments) costs less as single rays than as a stream.
    const BatchMethod method =
        batch_ == BatchMethod::Stream && segments.size() < kSmallBatch ? BatchMethod::Single : batch_;
    switch (method) {
      case BatchMethod::Stream: {
        RTCRay rays[kStreamChunk];
        RayState states[kStreamChunk];
        for (size_t base = 0; base < segments.size(); base += kStreamChunk) {
          const size_t m = std::min(kStreamChunk, segments.size() - base);
          for (size_t j = 0; j < m; ++j) {
            rays[j] = segment_ray(segments[base + j], uint32_t(j));
            if (need_state) states[j].reset();
          }
          // Filtered rays must be INCOHERENT: coherent streams repeat filter calls.
          QueryContext context(mode, need_state ? states : nullptr,
                               RTC_INTERSECT_CONTEXT_FLAG_INCOHERENT);
          rtcOccluded1M(bvh_.handle(), &context, rays, unsigned(m), sizeof(RTCRay));
          for (size_t j = 0; j < m; ++j) emit(base + j, was_occluded(rays[j].tfar), states[j]);
        }
        return;
      }
      case BatchMethod::Packet16: {
        alignas(64) RTCRay16 packet;
        alignas(64) int valid[16];
        RayState states[16];
        for (size_t base = 0; base < segments.size(); base += 16) {
          const size_t m = std::min<size_t>(16, segments.size() - base);
          for (unsigned j = 0; j < 16; ++j) {
            valid[j] = j < m ? -1 : 0;
            if (j < m) set_lane(packet, j, segment_ray(segments[base + j], j));
            if (need_state) states[j].reset();
          }
          QueryContext context(mode, need_state ? states : nullptr,
                               RTC_INTERSECT_CONTEXT_FLAG_INCOHERENT);
          rtcOccluded16(valid, bvh_.handle(), &context, &packet);
          for (size_t j = 0; j < m; ++j) emit(base + j, was_occluded(packet.tfar[j]), states[j]);
        }
        return;
      }
      case BatchMethod::Single: {
        RayState state;
        for (size_t i = 0; i < segments.size(); ++i) {
          RTCRay ray = segment_ray(segments[i], 0);
          state.reset();
          QueryContext context(mode, need_state ? &state : nullptr,
                               RTC_INTERSECT_CONTEXT_FLAG_INCOHERENT);
          rtcOccluded1(bvh_.handle(), &context, &ray);
          emit(i, was_occluded(ray.tfar), state);
        }
        return;
      }
    }
  }

  Device device_;  // declared first: destroyed after the BVH that uses it
  SceneBvh bvh_;
  BatchMethod batch_;
};

}  // namespace

}  // namespace lmm::embree

namespace lmm {

std::unique_ptr<RayTracer> make_embree_tracer(const Scene& scene, const AccelOptions& options) {
  return std::make_unique<embree::EmbreeTracer>(scene, options);
}

}  // namespace lmm
