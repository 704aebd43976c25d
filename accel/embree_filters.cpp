// The per-hit code Embree calls back into: the kt occlusion filter of semitransparent meshes
// (instanced or not) and the double-precision sphere user geometry. Both run inside traversal,
// for every candidate hit, so they touch only the ray, the context and their geometry's user data.

#include <algorithm>
#include <cmath>
#include <limits>

#include "accel/embree_device.h"

namespace lmm::embree {

bool RayState::counted(uint32_t geometry, uint32_t primitive) const {
  const uint32_t n = std::min(crossings, kRing);
  for (uint32_t k = 0; k < n; ++k)
    if (recent[k].geometry == geometry && recent[k].primitive == primitive) return true;
  return false;
}

bool RayState::counted_mesh_crossing(uint32_t geometry, uint32_t primitive, float t) const {
  const uint32_t n = std::min(crossings, kRing);
  for (uint32_t k = 0; k < n; ++k) {
    const Crossing& c = recent[k];
    if (c.geometry == geometry && (c.primitive == primitive || std::abs(c.t - t) <= kSameCrossingT))
      return true;
  }
  return false;
}

void RayState::record(uint32_t geometry, uint32_t primitive, float t) {
  recent[crossings % kRing] = {geometry, primitive, t};
  ++crossings;
}

void mesh_transmittance_filter(const RTCFilterFunctionNArguments* args) {
  const auto* context = static_cast<const QueryContext*>(args->context);
  // occluded(): any surface ends the query, and leaving valid set accepts the hit.
  if (context->mode == QueryMode::AnyHit) return;

  const auto* data = static_cast<const MeshData*>(args->geometryUserPtr);
  const unsigned n = args->N;
  RTCRayN* ray = args->ray;
  RTCHitN* hit = args->hit;
  for (unsigned i = 0; i < n; ++i) {
    if (args->valid[i] != -1) continue;
    RayState& state = context->states[RTCRayN_id(ray, n, i)];
    // A prototype's geometry is shared by its instances: the instance (its top-level geomID)
    // names the crossing and has the material. Top-level geomIDs are unique across meshes and
    // instances, so one ring serves both.
    const uint32_t instance = RTCHitN_instID(hit, n, i, 0);
    const bool instanced = instance != RTC_INVALID_GEOMETRY_ID && data->kt_by_geometry;
    const uint32_t geometry = instanced ? instance : RTCHitN_geomID(hit, n, i);
    const double kt = instanced ? data->kt_by_geometry[instance] : data->kt;
    const uint32_t primitive = RTCHitN_primID(hit, n, i);
    const float t = RTCRayN_tfar(ray, n, i);  // Embree puts the candidate's distance in tfar
    if (!state.counted_mesh_crossing(geometry, primitive, t)) {
      state.record(geometry, primitive, t);
      state.transmittance *= kt;
    }
    // Rejecting keeps the ray going through the surface; once nothing gets through, accepting
    // ends traversal early.
    if (state.transmittance > 0.0) args->valid[i] = 0;
  }
}

namespace {

// The float ray of lane i, widened: the test itself runs in double.
bool lane_roots(const SphereData::Entry& s, RTCRayN* ray, unsigned n, unsigned i,
                SphereRoots& out) {
  const Vec3 o{RTCRayN_org_x(ray, n, i), RTCRayN_org_y(ray, n, i), RTCRayN_org_z(ray, n, i)};
  const Vec3 d{RTCRayN_dir_x(ray, n, i), RTCRayN_dir_y(ray, n, i), RTCRayN_dir_z(ray, n, i)};
  return sphere_roots(s, o, d, out);
}

// Embree's interval is (tnear, tfar], as for its triangles.
bool in_range(double t, double tnear, double tfar) { return t > tnear && t <= tfar; }

}  // namespace

void sphere_bounds(const RTCBoundsFunctionArguments* args) {
  const auto* data = static_cast<const SphereData*>(args->geometryUserPtr);
  const SphereData::Entry& s = data->spheres[args->primID];
  // Rounded outwards so float rays near the silhouette still reach the double test.
  auto down = [](double v) {
    return std::nextafter(float(v), -std::numeric_limits<float>::infinity());
  };
  auto up = [](double v) {
    return std::nextafter(float(v), std::numeric_limits<float>::infinity());
  };
  RTCBounds* b = args->bounds_o;
  b->lower_x = down(s.cx - s.radius);
  b->lower_y = down(s.cy - s.radius);
  b->lower_z = down(s.cz - s.radius);
  b->upper_x = up(s.cx + s.radius);
  b->upper_y = up(s.cy + s.radius);
  b->upper_z = up(s.cz + s.radius);
}

void sphere_intersect(const RTCIntersectFunctionNArguments* args) {
  const auto* data = static_cast<const SphereData*>(args->geometryUserPtr);
  const SphereData::Entry& s = data->spheres[args->primID];
  const unsigned n = args->N;
  RTCRayN* ray = RTCRayHitN_RayN(args->rayhit, n);
  RTCHitN* hit = RTCRayHitN_HitN(args->rayhit, n);
  for (unsigned i = 0; i < n; ++i) {
    if (args->valid[i] != -1) continue;
    SphereRoots roots;
    if (!lane_roots(s, ray, n, i, roots)) continue;
    const double tnear = RTCRayN_tnear(ray, n, i), tfar = RTCRayN_tfar(ray, n, i);
    // A ray starting inside (t0 <= tnear) gets the exit hit.
    double t;
    if (in_range(roots.t0, tnear, tfar))
      t = roots.t0;
    else if (in_range(roots.t1, tnear, tfar))
      t = roots.t1;
    else
      continue;
    RTCRayN_tfar(ray, n, i) = float(t);
    // Outward, length r (Embree's own spheres do the same).
    RTCHitN_Ng_x(hit, n, i) = float(RTCRayN_org_x(ray, n, i) + t * RTCRayN_dir_x(ray, n, i) - s.cx);
    RTCHitN_Ng_y(hit, n, i) = float(RTCRayN_org_y(ray, n, i) + t * RTCRayN_dir_y(ray, n, i) - s.cy);
    RTCHitN_Ng_z(hit, n, i) = float(RTCRayN_org_z(ray, n, i) + t * RTCRayN_dir_z(ray, n, i) - s.cz);
    RTCHitN_u(hit, n, i) = 0.0f;
    RTCHitN_v(hit, n, i) = 0.0f;
    RTCHitN_primID(hit, n, i) = args->primID;
    RTCHitN_geomID(hit, n, i) = args->geomID;
    RTCHitN_instID(hit, n, i, 0) = args->context->instID[0];
  }
}

void sphere_occluded(const RTCOccludedFunctionNArguments* args) {
  const auto* data = static_cast<const SphereData*>(args->geometryUserPtr);
  const auto* context = static_cast<const QueryContext*>(args->context);
  const SphereData::Entry& s = data->spheres[args->primID];
  const bool any_hit = context->mode == QueryMode::AnyHit || !(s.kt > 0.0);
  const unsigned n = args->N;
  RTCRayN* ray = args->ray;
  constexpr float kOccluded = -std::numeric_limits<float>::infinity();
  for (unsigned i = 0; i < n; ++i) {
    if (args->valid[i] != -1) continue;
    SphereRoots roots;
    if (!lane_roots(s, ray, n, i, roots)) continue;
    const double tnear = RTCRayN_tnear(ray, n, i), tfar = RTCRayN_tfar(ray, n, i);
    const int count = int(in_range(roots.t0, tnear, tfar)) + int(in_range(roots.t1, tnear, tfar));
    if (count == 0) continue;
    if (any_hit) {
      RTCRayN_tfar(ray, n, i) = kOccluded;
      continue;
    }
    // One call handles both crossings, so only a repeated call for this sphere is a duplicate.
    RayState& state = context->states[RTCRayN_id(ray, n, i)];
    if (state.counted(args->geomID, args->primID)) continue;
    state.record(args->geomID, args->primID, float(roots.t0));
    state.transmittance *= count == 2 ? s.kt * s.kt : s.kt;
    if (!(state.transmittance > 0.0)) RTCRayN_tfar(ray, n, i) = kOccluded;
  }
}

}  // namespace lmm::embree
