// SceneBvh: the committed Embree scene of a lmm::Scene. Meshes and prototypes share the scene's
// buffers; instances are a two-level BVH (an RTCScene per prototype, placed by instance
// geometries in the top-level scene), so a repeated mesh is stored and built once.

#include <algorithm>
#include <array>
#include <atomic>
#include <cfloat>
#include <cmath>
#include <limits>
#include <string>

#include "accel/embree_device.h"
#include "core/error.h"
#include "core/progress.h"
#include "core/stats.h"

namespace lmm::embree {

namespace {

// Watertight traversal: without it a ray through a shared edge or vertex of a closed mesh slips
// through about once per hundred such rays (tests/accel/watertight_test.cpp), and a camera ray
// that does so shades the mesh's inside: black pixels on the close-up bench scene's finely
// tessellated spheres (5 per 518k pixels). It costs 10-20 % of the rays' time here, on RRTA and
// LMM alike, and the raw Embree limit is measured on the same scenes.
constexpr RTCSceneFlags kSceneFlags = RTC_SCENE_FLAG_ROBUST;

void validate_mesh(const TriangleMesh& mesh, const std::string& name) {
  if (mesh.indices.size() % 3 != 0)
    throw SceneError(mesh.where, name + "index count is not a multiple of 3");
  if (mesh.vertex_count() > std::numeric_limits<uint32_t>::max() ||
      mesh.triangle_count() > std::numeric_limits<uint32_t>::max())
    throw SceneError(mesh.where, name + "more than 2^32 vertices or triangles");
  // Embree reads whatever an index points at: check here rather than crash in traversal.
  for (uint32_t index : mesh.indices)
    if (index >= mesh.vertex_count())
      throw SceneError(mesh.where, name + "vertex index out of range");
}

void validate(const Scene& scene) {
  const size_t materials = scene.materials.size();
  for (const TriangleMesh& mesh : scene.meshes) {
    const std::string name = "mesh \"" + mesh.name + "\": ";
    if (mesh.material >= materials)
      throw SceneError(mesh.where, name + "material index out of range");
    validate_mesh(mesh, name);
  }
  for (const TriangleMesh& mesh : scene.prototypes)
    validate_mesh(mesh, "instanced mesh \"" + mesh.name + "\": ");
  for (const MeshInstance& instance : scene.instances) {
    const std::string name = "instance of \"" + instance.name + "\": ";
    if (instance.prototype >= scene.prototypes.size())
      throw SceneError(instance.where, name + "prototype index out of range");
    if (instance.material >= materials)
      throw SceneError(instance.where, name + "material index out of range");
    // Embree keeps the transform, and inverts it, in float.
    const Transform& t = instance.object_to_world;
    auto in_float_range = [](double x) { return std::abs(x) <= FLT_MAX; };  // false for NaN
    bool ok = std::abs(t.determinant()) >= FLT_MIN && in_float_range(t.determinant());
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 4; ++c) ok = ok && in_float_range(t.m(r, c));
    if (!ok)
      throw SceneError(instance.where, name + "transform not finite and invertible in float");
  }
  for (const Sphere& s : scene.spheres) {
    if (s.material >= materials) throw SceneError(s.where, "sphere: material index out of range");
    if (!is_finite(s.centre) || !(s.radius > 0.0) || !std::isfinite(s.radius))
      throw SceneError(s.where, "sphere: centre must be finite and radius positive");
  }
}

// Releases an Embree handle unless ownership was passed on.
template <class Handle, void (*Release)(Handle)>
struct Owned {
  Handle handle;
  ~Owned() {
    if (handle) Release(handle);
  }
};

// Whether a surface of material kt carries the kt filter under `policy`, and the kt it applies.
struct FilterChoice {
  bool filtered;
  double kt;
};
FilterChoice filter_choice(FilterPolicy policy, double material_kt) {
  switch (policy) {
    case FilterPolicy::Semitransparent: return {material_kt > 0.0, material_kt};
    case FilterPolicy::None: return {false, material_kt};
    case FilterPolicy::AllMeshes: break;
  }
  return {true, material_kt > 0.0 ? material_kt : 0.5};
}

}  // namespace

SceneBvh::SceneBvh(const Scene& scene, const Device& device, FilterPolicy policy,
                   const ProgressSink& progress) {
  validate(scene);
  const Timer timer;
  const RTCDevice dev = device.handle();
  Owned<RTCScene, rtcReleaseScene> owned_scene{rtcNewScene(dev)};
  device.check("rtcNewScene");
  RTCScene rtc_scene = owned_scene.handle;
  rtcSetSceneBuildQuality(rtc_scene,
                          RTC_BUILD_QUALITY_MEDIUM);  // HIGH: 3.5x the build, <6 % faster
  rtcSetSceneFlags(rtc_scene, kSceneFlags);

  // Top-level geomIDs are given, not taken from Embree, so that kt_by_geometry_ can be sized
  // (and its address handed to prototypes' filters) before any geometry exists.
  const size_t top_level = scene.meshes.size() + 1 + scene.instances.size();
  kt_by_geometry_.assign(top_level, 0.0);
  geometries_.reserve(top_level);
  auto attach = [&](RTCGeometry geometry, GeometryRef ref, double kt) {
    rtcCommitGeometry(geometry);
    const unsigned id = unsigned(geometries_.size());
    rtcAttachGeometryByID(rtc_scene, geometry, id);
    device.check("attaching a geometry");
    geometries_.push_back(ref);
    kt_by_geometry_[id] = kt;
  };

  // A triangle geometry over the mesh's own buffers (the caller releases it).
  auto triangles = [&](const TriangleMesh& mesh, MeshData& data, bool filtered) {
    RTCGeometry geometry = rtcNewGeometry(dev, RTC_GEOMETRY_TYPE_TRIANGLE);
    device.check("rtcNewGeometry");
    // TriangleMesh keeps the padding float Embree's 16-byte load of the last vertex reads.
    rtcSetSharedGeometryBuffer(geometry, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                               mesh.padded_positions(), 0, 3 * sizeof(float), mesh.vertex_count());
    rtcSetSharedGeometryBuffer(geometry, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                               mesh.indices.data(), 0, 3 * sizeof(uint32_t), mesh.triangle_count());
    rtcSetGeometryUserData(geometry, &data);
    // Occlusion only: closest-hit queries never need kt, and a filter there would slow them.
    if (filtered) rtcSetGeometryOccludedFilterFunction(geometry, &mesh_transmittance_filter);
    return geometry;
  };

  // Geometry user pointers point into mesh_data_: no reallocation once the first is made.
  mesh_data_.reserve(scene.meshes.size() + 2 * scene.prototypes.size());
  for (uint32_t m = 0; m < scene.meshes.size(); ++m) {
    const TriangleMesh& mesh = scene.meshes[m];
    if (mesh.triangle_count() == 0 || mesh.vertex_count() == 0) continue;
    const FilterChoice choice = filter_choice(policy, scene.materials[mesh.material].kt);
    MeshData& data = mesh_data_.emplace_back(MeshData{m, choice.kt});
    Owned<RTCGeometry, rtcReleaseGeometry> geometry{triangles(mesh, data, choice.filtered)};
    if (choice.filtered) filtered_meshes_.push_back(m);
    attach(geometry.handle, {ShapeKind::Mesh, m}, choice.kt);
  }

  if (!scene.spheres.empty()) {
    sphere_data_ = std::make_unique<SphereData>();
    for (const Sphere& s : scene.spheres)
      sphere_data_->spheres.push_back(
          {s.centre.x, s.centre.y, s.centre.z, s.radius, scene.materials[s.material].kt});
    Owned<RTCGeometry, rtcReleaseGeometry> geometry{rtcNewGeometry(dev, RTC_GEOMETRY_TYPE_USER)};
    device.check("rtcNewGeometry");
    rtcSetGeometryUserPrimitiveCount(geometry.handle, unsigned(scene.spheres.size()));
    rtcSetGeometryUserData(geometry.handle, sphere_data_.get());
    rtcSetGeometryBoundsFunction(geometry.handle, &sphere_bounds, nullptr);
    rtcSetGeometryIntersectFunction(geometry.handle, &sphere_intersect);
    rtcSetGeometryOccludedFunction(geometry.handle, &sphere_occluded);
    attach(geometry.handle, {ShapeKind::Sphere, 0}, 0.0);
  }

  // [prototype][filtered]: built on first use, so a prototype only some instances use with the
  // filter gets a second BVH only then.
  std::vector<std::array<RTCScene, 2>> by_prototype(scene.prototypes.size(), {nullptr, nullptr});
  auto prototype_scene = [&](uint32_t p, bool filtered) {
    RTCScene& slot = by_prototype[p][filtered ? 1 : 0];
    if (slot) return slot;
    Owned<RTCScene, rtcReleaseScene> owned{rtcNewScene(dev)};
    device.check("rtcNewScene");
    rtcSetSceneBuildQuality(owned.handle, RTC_BUILD_QUALITY_MEDIUM);
    rtcSetSceneFlags(owned.handle, kSceneFlags);
    MeshData& data = mesh_data_.emplace_back(
        MeshData{p, 0.0, filtered ? kt_by_geometry_.data() : nullptr});
    Owned<RTCGeometry, rtcReleaseGeometry> geometry{
        triangles(scene.prototypes[p], data, filtered)};
    rtcCommitGeometry(geometry.handle);
    rtcAttachGeometry(owned.handle, geometry.handle);
    device.check("attaching a prototype's geometry");
    rtcCommitScene(owned.handle);
    device.check("building a prototype's BVH (rtcCommitScene)");
    prototype_scenes_.push_back(owned.handle);
    owned.handle = nullptr;
    return slot = prototype_scenes_.back();
  };

  for (uint32_t i = 0; i < scene.instances.size(); ++i) {
    const MeshInstance& instance = scene.instances[i];
    const TriangleMesh& mesh = scene.prototypes[instance.prototype];
    if (mesh.triangle_count() == 0 || mesh.vertex_count() == 0) continue;
    const FilterChoice choice = filter_choice(policy, scene.materials[instance.material].kt);
    Owned<RTCGeometry, rtcReleaseGeometry> geometry{
        rtcNewGeometry(dev, RTC_GEOMETRY_TYPE_INSTANCE)};
    device.check("rtcNewGeometry");
    rtcSetGeometryInstancedScene(geometry.handle,
                                 prototype_scene(instance.prototype, choice.filtered));
    float rows[12];
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 4; ++c) rows[4 * r + c] = float(instance.object_to_world.m(r, c));
    rtcSetGeometryTransform(geometry.handle, 0, RTC_FORMAT_FLOAT3X4_ROW_MAJOR, rows);
    device.check("setting an instance's transform");
    if (choice.filtered) filtered_instances_.push_back(i);
    attach(geometry.handle, {ShapeKind::Instance, i}, choice.kt);
  }

  // Embree reports the top-level build's completed fraction, from its build threads, in any
  // order: the reporter is fed the increase of the highest fraction seen.
  constexpr double kBuildUnits = 1000.0;
  struct BuildMonitor {
    ProgressReporter reporter;
    std::atomic<std::uint64_t> reported{0};
  } monitor{ProgressReporter("bvh", std::uint64_t(kBuildUnits), progress), {}};
  if (progress)
    rtcSetSceneProgressMonitorFunction(
        rtc_scene,
        [](void* user, double fraction) {
          auto& m = *static_cast<BuildMonitor*>(user);
          const auto units = std::uint64_t(std::clamp(fraction, 0.0, 1.0) * kBuildUnits);
          std::uint64_t seen = m.reported.load(std::memory_order_relaxed);
          while (units > seen && !m.reported.compare_exchange_weak(seen, units)) {
          }
          if (units > seen) m.reporter.update(units - seen);
          return true;  // never cancel
        },
        &monitor);
  rtcCommitScene(rtc_scene);
  device.check("building the BVH (rtcCommitScene)");
  if (progress) rtcSetSceneProgressMonitorFunction(rtc_scene, nullptr, nullptr);
  monitor.reporter.done();
  scene_ = owned_scene.handle;
  owned_scene.handle = nullptr;
  build_seconds_ = timer.seconds();
}

SceneBvh::~SceneBvh() {
  if (scene_) rtcReleaseScene(scene_);
  for (RTCScene s : prototype_scenes_) rtcReleaseScene(s);
}

SurfaceHit SceneBvh::surface_hit(const RTCRayHit& rh) const {
  const bool instanced = rh.hit.instID[0] != RTC_INVALID_GEOMETRY_ID;
  const GeometryRef& ref = geometries_[instanced ? rh.hit.instID[0] : rh.hit.geomID];
  SurfaceHit out;
  out.hit = true;
  out.t = rh.ray.tfar;
  out.kind = ref.kind;
  if (ref.kind == ShapeKind::Sphere) {
    out.shape = rh.hit.primID;
    return out;
  }
  // An instance hit's barycentrics are those of its prototype's triangle, and an affine map
  // keeps barycentrics: they hold for the world-space triangle too.
  out.shape = ref.shape;
  out.primitive = rh.hit.primID;
  out.u = rh.hit.u;
  out.v = rh.hit.v;
  return out;
}

}  // namespace lmm::embree
