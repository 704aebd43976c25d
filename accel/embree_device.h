#pragma once
// Private to accel/: the Embree device, the committed scene, and the per-query state that the kt
// filter and the sphere callbacks share. Only accel/*.cpp include this header (it pulls in Embree).

#include <embree3/rtcore.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "accel/ray_tracer.h"
#include "core/scene.h"

namespace lmm::embree {

// An RTCDevice whose errors become lmm::Error. Embree calls the error callback from inside its own
// C-ABI frames, which an exception must not cross, so the callback only records the error for the
// calling thread and check() throws once the API call has returned.
class Device {
 public:
  Device(int threads, size_t memory_limit_bytes, const std::string& extra_config);
  ~Device();
  Device(const Device&) = delete;
  Device& operator=(const Device&) = delete;

  RTCDevice handle() const { return device_; }
  // Throws lmm::Error if Embree reported an error on this thread since the last check.
  void check(const char* operation) const;

 private:
  static void on_error(void* self, RTCError code, const char* message);
  static bool on_memory(void* self, ssize_t bytes, bool post);

  RTCDevice device_ = nullptr;
  size_t memory_limit_ = 0;
  std::atomic<int64_t> allocated_{0};
};

// One crossing already multiplied into a ray's transmittance.
struct Crossing {
  uint32_t geometry;
  uint32_t primitive;
  float t;
};

// Transmittance accumulated along one segment, reached from the filter through ray.id (streams
// re-pack rays, so the ray's address says nothing about which segment it is).
struct RayState {
  // Embree may call the filter twice for one (geometry, primitive) (spatial splits, coherent
  // packets), and a ray through a shared edge hits both triangles. The last kRing crossings are
  // remembered to count each once. A repeat comes from the same neighbourhood of the BVH, so it
  // follows its original closely; one separated from it by more than kRing other crossings would
  // be counted twice.
  static constexpr uint32_t kRing = 8;

  double transmittance = 1.0;
  uint32_t crossings = 0;  // total recorded; the ring holds the last kRing
  Crossing recent[kRing];

  void reset() {
    transmittance = 1.0;
    crossings = 0;
  }
  // Has this exact primitive been counted?
  bool counted(uint32_t geometry, uint32_t primitive) const;
  // Has this primitive, or another triangle of the same mesh at the same t, been counted? A ray
  // through a shared edge or vertex of a closed mesh hits every triangle around it at one point.
  bool counted_mesh_crossing(uint32_t geometry, uint32_t primitive, float t) const;
  void record(uint32_t geometry, uint32_t primitive, float t);
};

// occluded() runs on the same scene as transmittance(), the kt filter seeing AnyHit and accepting
// at once. A second, filter-free scene was measured no faster (short segments 10.5 vs 10.8 M/s,
// shadow segments 5.5 vs 6.0 M/s on the benchmark scene of ray_tracer.h) for twice the memory and
// build time.
enum class QueryMode : uint32_t {
  AnyHit,         // occluded(): every surface stops the ray
  Transmittance,  // transmittance(): semitransparent crossings multiply kt into RayState
};

// The extended intersect context: Embree hands the same pointer back to filters and callbacks.
struct QueryContext : RTCIntersectContext {
  QueryMode mode;
  RayState* states;  // indexed by ray.id; null in AnyHit mode

  QueryContext(QueryMode m, RayState* s, RTCIntersectContextFlags coherence) : mode(m), states(s) {
    rtcInitIntersectContext(this);
    flags = coherence;
  }
};

// Two filter reports of one mesh closer than this in t (t in [0, 1] along a segment) are one
// crossing: the shared-edge double report, with float rounding.
inline constexpr float kSameCrossingT = 1e-6f;

// Largest tfar of a segment ray (direction = to - from): Embree accepts t <= tfar, and a surface
// exactly at `to` must not count.
inline constexpr float kSegmentTfar = 1.0f - 0x1p-24f;

// Geometry user data of a triangle mesh, in the top-level scene or in a prototype's scene.
struct MeshData {
  uint32_t mesh;  // index into Scene::meshes, or into Scene::prototypes
  double kt;      // a scene mesh's
  // A prototype's: kt by top-level geomID (the instance's), since every instance of the
  // prototype shares this geometry and its user data. Null for scene meshes.
  const double* kt_by_geometry = nullptr;
};

// Geometry user data of the single user geometry holding every sphere (primID = sphere index).
struct SphereData {
  struct Entry {
    double cx, cy, cz, radius, kt;
  };
  std::vector<Entry> spheres;
};

struct SphereRoots {
  double t0, t1;  // t0 <= t1
};

// Both roots of |o + t d - c| = r, or false when the line misses. The discriminant is formed from
// the distance between the centre and the ray's line (Ray Tracing Gems, ch. 7), which stays exact
// for small spheres far from the ray origin, where b^2 - 4ac cancels catastrophically.
inline bool sphere_roots(const SphereData::Entry& s, const Vec3& o, const Vec3& d,
                         SphereRoots& out) {
  const Vec3 f = o - Vec3{s.cx, s.cy, s.cz};
  const double a = dot(d, d);
  if (!(a > 0.0)) return false;
  const double b = dot(f, d);  // half the linear coefficient
  const Vec3 l = f - d * (b / a);
  const double r2 = s.radius * s.radius;
  const double discriminant = a * (r2 - dot(l, l));
  if (discriminant < 0.0) return false;
  const double q = -(b + std::copysign(std::sqrt(discriminant), b));
  if (q == 0.0) {
    out = {0.0, 0.0};  // b = 0 on a tangent line: the origin lies on the sphere
    return true;
  }
  const double ta = (dot(f, f) - r2) / q, tb = q / a;
  out = {std::min(ta, tb), std::max(ta, tb)};
  return true;
}

// Which meshes get the kt occlusion filter.
enum class FilterPolicy {
  Semitransparent,  // lmm's rule: exactly the meshes with kt > 0
  None,             // pure occlusion (raw throughput baseline); kt of meshes is ignored
  AllMeshes,        // every mesh, as if semitransparent with kt 0.5 (worst-case cost measurement)
};

struct GeometryRef {
  ShapeKind kind;
  uint32_t shape;  // mesh or instance index; unused for the sphere geometry (primID is the sphere)
};

// The committed RTCScene of a lmm::Scene: meshes share the scene's buffers, spheres are one double
// precision user geometry, and instances are RTC_GEOMETRY_TYPE_INSTANCE geometries over one
// RTCScene per prototype (two where a prototype has both opaque and semitransparent instances:
// the filter stays off the opaque ones), which share the prototype's buffers too.
class SceneBvh {
 public:
  // `progress`: where the top-level build reports ("bvh"); empty: nowhere.
  SceneBvh(const Scene& scene, const Device& device, FilterPolicy policy,
           const ProgressSink& progress = {});
  ~SceneBvh();
  SceneBvh(const SceneBvh&) = delete;
  SceneBvh& operator=(const SceneBvh&) = delete;

  RTCScene handle() const { return scene_; }
  const GeometryRef& geometry(uint32_t geom_id) const { return geometries_[geom_id]; }
  size_t geometry_count() const { return geometries_.size(); }
  const std::vector<uint32_t>& filtered_meshes() const { return filtered_meshes_; }
  const std::vector<uint32_t>& filtered_instances() const { return filtered_instances_; }
  size_t prototype_scene_count() const { return prototype_scenes_.size(); }
  const SphereData::Entry& sphere(uint32_t index) const { return sphere_data_->spheres[index]; }
  double build_seconds() const { return build_seconds_; }
  // The scene's terms for Embree's closest hit (rh.hit.geomID valid): which mesh, instance or
  // sphere, and the triangle's barycentrics. t is Embree's float t.
  SurfaceHit surface_hit(const RTCRayHit& rh) const;

 private:
  RTCScene scene_ = nullptr;
  std::vector<GeometryRef> geometries_;  // by top-level geomID
  std::vector<MeshData> mesh_data_;      // stable addresses: reserved before geometries are made
  std::unique_ptr<SphereData> sphere_data_;
  std::vector<double> kt_by_geometry_;   // kt of each top-level geometry (instances' read it)
  std::vector<RTCScene> prototype_scenes_;  // owned; instances hold their own references
  std::vector<uint32_t> filtered_meshes_;
  std::vector<uint32_t> filtered_instances_;
  double build_seconds_ = 0.0;
};

// The kt occlusion filter of semitransparent meshes (embree_filters.cpp).
void mesh_transmittance_filter(const RTCFilterFunctionNArguments* args);

// Callbacks of the sphere user geometry (embree_filters.cpp).
void sphere_bounds(const RTCBoundsFunctionArguments* args);
void sphere_intersect(const RTCIntersectFunctionNArguments* args);
void sphere_occluded(const RTCOccludedFunctionNArguments* args);

// Embree asserts (and aborts the process, in Debian's build) on a ray whose origin or direction
// exceeds FLT_LARGE (about 1.8e18) or is not finite. The loader keeps scenes within
// kMaxCoordinate; this keeps every ray lmm builds within Embree's range, whatever made it.
inline constexpr double kMaxEmbreeCoordinate = 1e18;
inline bool embree_can_trace(const Vec3& origin, const Vec3& direction) {
  auto in = [](const Vec3& v) {
    return std::abs(v.x) <= kMaxEmbreeCoordinate && std::abs(v.y) <= kMaxEmbreeCoordinate &&
           std::abs(v.z) <= kMaxEmbreeCoordinate;  // false for NaN
  };
  return in(origin) && in(direction);
}

// A ray for the open segment: direction to - from, so t is the fraction of the segment. A segment
// whose float direction vanishes gets an empty interval: Embree skips it, and it reads as
// unoccluded (tfar stays >= 0). A segment Embree cannot take (see above) becomes an empty
// interval at the origin the same way: nothing on it is reported.
inline RTCRay segment_ray(const Segment& s, uint32_t id) {
  RTCRay r;
  const Vec3 direction = s.to - s.from;
  if (!embree_can_trace(s.from, direction)) {
    r = {};
    r.tnear = 1.0f;
    r.mask = std::numeric_limits<uint32_t>::max();
    r.id = id;
    return r;
  }
  r.org_x = float(s.from.x);
  r.org_y = float(s.from.y);
  r.org_z = float(s.from.z);
  r.tnear = 0.0f;
  r.dir_x = float(direction.x);
  r.dir_y = float(direction.y);
  r.dir_z = float(direction.z);
  r.time = 0.0f;
  r.tfar = kSegmentTfar;
  r.mask = std::numeric_limits<uint32_t>::max();
  r.id = id;
  r.flags = 0;
  if (r.dir_x == 0.0f && r.dir_y == 0.0f && r.dir_z == 0.0f) {
    r.tnear = 1.0f;
    r.tfar = 0.0f;
  }
  return r;
}

// rtcOccluded sets tfar to -inf on a hit.
inline bool was_occluded(float tfar) { return tfar < 0.0f; }

}  // namespace lmm::embree
