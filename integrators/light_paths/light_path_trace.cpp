#include "integrators/light_paths/light_path_trace.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/hash.h"
#include "integrators/light_paths/sphere_paths.h"

namespace lmm {

namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();
// A ray that keeps re-hitting surfaces it has already crossed (a ray in the plane of a triangle)
// gives up after this many hits instead of looping.
constexpr int kMaxHitsPerRay = 4096;
// Up to this many refracting analytic spheres are also intersected in double precision here: the
// tracer's float ray misses a sphere it grazes within ~0.01 degrees.
constexpr size_t kMaxDoubleCheckedSpheres = 32;

// The roots of |o + t d - c| = r for unit d, in double, from the distance of the centre to the
// line (no cancellation for small spheres far away).
bool sphere_line_roots(const Vec3& o, const Vec3& d, const Vec3& c, double r, double& t0,
                       double& t1) {
  const Vec3 f = o - c;
  const double b = dot(f, d);
  const Vec3 l = f - d * b;
  const double disc = r * r - dot(l, l);
  if (disc < 0.0) return false;
  const double q = -(b + std::copysign(std::sqrt(disc), b));
  if (q == 0.0) {
    t0 = t1 = 0.0;
    return true;
  }
  const double ta = (dot(f, f) - r * r) / q, tb = q;
  t0 = std::min(ta, tb);
  t1 = std::max(ta, tb);
  return true;
}

}  // namespace

bool refracts(const Material& m) {
  return m.kt > 0.0 && std::abs(m.eta - 1.0) > kStraightEtaTolerance;
}

struct RefractiveTracer::Crossing {
  double t = 0.0;
  Vec3 position;
  Vec3 geometric_normal;  // outward
  Vec3 shading_normal;    // same side as geometric_normal
  uint32_t material = 0;
  double error_scale = 0.0;
  bool faceted = false;  // a mesh without vertex normals
};

RefractiveTracer::RefractiveTracer(const Scene& scene, const RayTracer& tracer, int max_crossings)
    : scene_(scene), tracer_(tracer), max_crossings_(std::max(0, max_crossings)) {
  Bounds3 b = scene.bounds();
  for (const PointLight& light : scene.lights) b.extend(light.position);
  scale_ = b.empty() ? 1.0 : std::max(b.extent(), 1e-300);
  for (uint32_t i = 0; i < scene.spheres.size(); ++i)
    if (refracts(scene.materials[scene.spheres[i].material])) grazed_spheres_.push_back(i);
  if (grazed_spheres_.size() > kMaxDoubleCheckedSpheres) grazed_spheres_.clear();
}

void RefractiveTracer::closer_sphere(const Ray& ray, int skip, SurfaceHit& hit) const {
  for (const uint32_t i : grazed_spheres_) {
    if (int(i) == skip) continue;
    const Sphere& s = scene_.spheres[i];
    double t0 = 0, t1 = 0;
    if (!sphere_line_roots(ray.origin, ray.direction, s.centre, s.radius, t0, t1)) continue;
    const double t = t0 > ray.tmin ? t0 : t1;
    if (!(t > ray.tmin) || (hit.hit && !(t < hit.t))) continue;
    hit = SurfaceHit{};
    hit.hit = true;
    hit.t = t;
    hit.kind = ShapeKind::Sphere;
    hit.shape = i;
  }
}

bool RefractiveTracer::locate(const Ray& ray, const SurfaceHit& hit, Crossing& c) const {
  const Vec3& o = ray.origin;
  const Vec3& d = ray.direction;
  // The tracer's float hit only picked the primitive: t and the barycentrics are recomputed in
  // double, then the scene builds the frame (normals, their orientation, the error scale).
  SurfaceHit exact = hit;
  if (hit.kind == ShapeKind::Sphere) {
    const Sphere& s = scene_.spheres[hit.shape];
    double t0 = 0, t1 = 0;
    if (sphere_line_roots(o, d, s.centre, s.radius, t0, t1)) {
      if (t0 > ray.tmin)
        exact.t = t0;
      else if (t1 > ray.tmin)
        exact.t = t1;
    }
  } else {
    Vec3 corners[3];  // an instance's in world space, in the winding its barycentrics refer to
    scene_.triangle_corners(hit, corners);
    const Vec3 p0 = corners[0], p1 = corners[1], p2 = corners[2];
    const Vec3 e1 = p1 - p0, e2 = p2 - p0;
    const Vec3 n = cross(e1, e2);
    const double denom = dot(d, n);
    exact.t = denom != 0.0 ? dot(p0 - o, n) / denom : hit.t;
    if (!std::isfinite(exact.t)) exact.t = hit.t;
    // Barycentrics of the plane point, clamped into the triangle: a float hit on an edge may
    // lie a rounding error outside the triangle it reported.
    const Vec3 w = o + d * exact.t - p0;
    const double d00 = dot(e1, e1), d01 = dot(e1, e2), d11 = dot(e2, e2);
    const double d20 = dot(w, e1), d21 = dot(w, e2);
    const double det = d00 * d11 - d01 * d01;
    if (det > 0.0) {
      exact.u = (d11 * d20 - d01 * d21) / det;
      exact.v = (d00 * d21 - d01 * d20) / det;
    }
    exact.u = std::clamp(exact.u, 0.0, 1.0);
    exact.v = std::clamp(exact.v, 0.0, 1.0 - exact.u);
    c.faceted = !scene_.mesh_of(hit).has_normals();
  }
  const SurfacePoint sp = scene_.surface_at(ray, exact);
  c.t = exact.t;
  // On a triangle the point stays on the ray (smooth in the emission direction, for Newton's
  // finite differences), not at the clamped barycentrics; a sphere point is projected on it.
  c.position = hit.kind == ShapeKind::Sphere ? sp.position : o + d * exact.t;
  c.geometric_normal = sp.geometric_normal;
  c.shading_normal = sp.shading_normal;
  c.material = sp.material;
  c.error_scale = sp.error_scale;
  return std::isfinite(c.position.x + c.position.y + c.position.z);
}

void RefractiveTracer::trace(const Vec3& origin, const Vec3& direction, LightRayTrace& out) const {
  out.clear();
  TracedSegment segment;
  segment.origin = origin;
  segment.direction = direction;
  segment.key = 0x243f6a8885a308d3ull;
  // Surfaces within the spawn offset of the light do not count, as for straight shadow segments
  // (shadow_segment_end): a light lying exactly on a floor was blocked by the floor at t = 0.
  const double start = kRelativeSpawnOffset * std::max(max_abs_component(origin), scale_);
  Ray ray{origin, direction, start, kInfinity};
  int refracting = 0;
  bool have_last = false;
  SurfaceHit last;  // the surface the ray last crossed: a plane is never hit twice by a line
  auto finish = [&](double length, TraceEnd end) {
    segment.length = length;
    segment.passes_end = uint32_t(out.passes.size());
    out.segments.push_back(segment);
    out.end = end;
  };
  int inside = 0;  // refracting surfaces entered and not yet left
  bool left_sphere = false;  // the last crossing left the sphere `last`
  int leak_retries = 0;
  for (int hits = 0; hits < kMaxHitsPerRay; ++hits) {
    SurfaceHit hit = tracer_.intersect(ray);
    if (!hit.hit && inside > 0 && leak_retries < 2) {
      // Inside a closed object every ray meets its surface again. The float intersection is not
      // watertight: a ray exactly in the plane of a shared edge can pass between the two
      // triangles. A copy moved off that plane by a hair finds the triangle; the hit point is
      // then recomputed on the original ray.
      ++leak_retries;
      Vec3 side = cross(ray.direction, leak_retries == 1 ? Vec3{0.5773, 0.5774, 0.5775}
                                                         : Vec3{0.8, -0.6, 0.1});
      side = normalize(side) * (64.0 * kRelativeSpawnOffset * scale_ * 1e-3);
      Ray moved = ray;
      moved.origin = ray.origin + side;
      hit = tracer_.intersect(moved);
      if (!hit.hit) continue;
    }
    closer_sphere(ray, left_sphere ? int(last.shape) : -1, hit);
    if (!hit.hit) return finish(kInfinity, TraceEnd::Escaped);
    if (have_last && hit.kind != ShapeKind::Sphere && hit.kind == last.kind &&
        hit.shape == last.shape && hit.primitive == last.primitive) {
      ray.tmin = std::nextafter(std::max(hit.t, ray.tmin), kInfinity);
      continue;
    }
    // A line that has left a sphere never meets it again; the tracer, intersecting a float
    // copy of a ray that leaves at a grazing angle, may still report it.
    if (left_sphere && hit.kind == ShapeKind::Sphere && hit.shape == last.shape) {
      ray.tmin = std::nextafter(std::max(hit.t, ray.tmin), kInfinity);
      continue;
    }
    Crossing c;
    if (!locate(ray, hit, c)) return finish(hit.t, TraceEnd::Blocked);
    const Material& m = scene_.materials[c.material];
    if (!(m.kt > 0.0)) return finish(c.t, TraceEnd::Blocked);
    const double offset = kRelativeSpawnOffset * c.error_scale;
    last = hit;
    have_last = true;
    if (!refracts(m)) {
      out.passes.push_back({c.t, m.kt});
      ray.tmin = std::max(c.t, ray.tmin) + offset;
      continue;
    }
    const double length_here = c.t;
    if (refracting == max_crossings_) return finish(length_here, TraceEnd::CrossingLimit);
    const Vec3 d = ray.direction;
    const bool entering = dot(d, c.geometric_normal) < 0.0;
    const Vec3 facing = entering ? c.shading_normal : -c.shading_normal;
    if (dot(d, facing) >= 0.0) return finish(length_here, TraceEnd::GrazingNormal);
    Vec3 bent;
    if (!refract(d, facing, entering ? 1.0 / m.eta : m.eta, bent))
      return finish(length_here, TraceEnd::TotalInternalReflection);
    bent = normalize(bent);
    // The interpolated normal may send the ray back to the side it came from.
    if ((dot(bent, c.geometric_normal) < 0.0) != entering)
      return finish(length_here, TraceEnd::GrazingNormal);

    double through = segment.transmittance * m.kt;
    for (size_t p = segment.passes_begin; p < out.passes.size(); ++p) through *= out.passes[p].kt;
    const RefractorId id{hit.kind, hit.shape};
    segment.length = length_here;
    segment.passes_end = uint32_t(out.passes.size());
    out.segments.push_back(segment);

    TracedSegment next;
    next.origin = c.position;
    next.direction = bent;
    next.transmittance = through;
    next.passes_begin = next.passes_end = uint32_t(out.passes.size());
    const uint64_t tag = (uint64_t(hit.kind) << 62) ^ (uint64_t(hit.shape) << 31) ^
                         (uint64_t(entering) << 30) ^ (c.faceted ? hit.primitive : 0u);
    next.key = hash_combine(segment.key, tag);
    next.first_refractor = refracting == 0 ? id : segment.first_refractor;
    next.one_refractor = refracting == 0 || (segment.one_refractor && segment.first_refractor == id);
    next.path_length = segment.path_length + length_here;
    segment = next;
    ++refracting;
    inside += entering ? 1 : -1;
    leak_retries = 0;
    left_sphere = hit.kind == ShapeKind::Sphere && !entering;
    ray = Ray{c.position, bent, offset, kInfinity};
  }
  finish(ray.tmin, TraceEnd::Blocked);
}

double RefractiveTracer::transmittance_at(const LightRayTrace& trace, size_t k, double t) const {
  const TracedSegment& s = trace.segments[k];
  double value = s.transmittance;
  for (uint32_t p = s.passes_begin; p < s.passes_end; ++p)
    if (trace.passes[p].t < t - end_tolerance()) value *= trace.passes[p].kt;
  return value;
}

}  // namespace lmm
