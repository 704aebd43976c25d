#include "integrators/whitted_walker.h"

#include <cmath>

#include "core/random.h"

namespace lmm {
namespace {

// Where the neighbouring sample cells' rays meet the hit's tangent plane, as offsets from the hit.
ReceiverFootprint footprint_at(const Ray& ray, const RayDifferentials& d, const Vec3& p,
                               const Vec3& n) {
  const auto offset = [&](const Vec3& direction) {
    const double across = dot(n, direction);
    if (!(std::abs(across) > 1e-6 * length(direction))) return Vec3{};  // grazing: unknown
    return ray.origin + direction * (dot(n, p - ray.origin) / across) - p;
  };
  ReceiverFootprint f{offset(ray.direction + d.dx), offset(ray.direction + d.dy)};
  if (f.empty()) return {};
  return f;
}

// A branch's key from its parent's: mixed, so that keys of different paths are unrelated.
uint64_t branch_key(uint64_t parent, uint64_t branch) {
  const uint64_t x = mix64(mix64(parent) ^ (branch + 1));
  return x == 0 ? 1 : x;
}

}  // namespace

uint64_t camera_sample_key(uint64_t pixel, uint32_t sample) {
  return branch_key(pixel, uint64_t(sample) << 40);
}

WhittedWalker::WhittedWalker(const Scene& scene, const RayTracer& tracer,
                             const DirectLighting& lighting, TraceObserver* observer)
    : scene_(scene), tracer_(tracer), lighting_(lighting), observer_(observer) {}

Rgb WhittedWalker::trace_camera_ray(const Ray& ray, RenderCounters& counters,
                                    PrimaryHitInfo* info) const {
  ++counters.primary_rays;
  return trace(ray, RayKind::Camera, 1, 1.0, counters, info);
}

Rgb WhittedWalker::trace_camera_ray(const Ray& ray, const SurfaceHit& hit, RenderCounters& counters,
                                    PrimaryHitInfo* info, const RayDifferentials* differentials,
                                    uint64_t sample_key, HitTape::Track* track) const {
  ++counters.primary_rays;
  return shade_hit(ray, hit, RayKind::Camera, 1, 1.0, counters, info, differentials, sample_key,
                   track);
}

Rgb WhittedWalker::trace(const Ray& ray, RayKind kind, int depth, double weight,
                         RenderCounters& counters, PrimaryHitInfo* info, uint64_t sample_key,
                         HitTape::Track* track) const {
  SurfaceHit hit;
  if (track && track->replaying()) {
    hit = track->next();
  } else {
    hit = tracer_.intersect(ray);
    if (track) track->record(hit);
  }
  return shade_hit(ray, hit, kind, depth, weight, counters, info, nullptr, sample_key, track);
}

void WhittedWalker::report_hit(const Ray& ray, const ShadingPoint& sp, RayKind kind, int depth,
                               double weight, const Rgb& ambient, const Rgb& direct) const {
  TraceHit event;
  event.depth = depth;
  event.kind = kind;
  event.weight = weight;
  event.origin = ray.origin;
  event.direction = normalize(ray.direction);
  event.point = &sp;
  event.material = sp.material->name;
  event.ambient = ambient;
  event.direct = direct;
  lighting_.explain(sp, event.explanation);
  observer_->on_hit(event);
}

Rgb WhittedWalker::shade_hit(const Ray& ray, const SurfaceHit& hit, RayKind kind, int depth,
                             double weight, RenderCounters& counters, PrimaryHitInfo* info,
                             const RayDifferentials* differentials, uint64_t sample_key,
                             HitTape::Track* track) const {
  if (!hit.hit) {
    if (observer_)
      observer_->on_miss(
          {depth, kind, weight, ray.origin, normalize(ray.direction), scene_.render.background});
    return scene_.render.background;
  }

  ShadingPoint sp = make_shading_point(scene_, ray, hit);
  if (differentials)
    sp.footprint = footprint_at(ray, *differentials, sp.surface.position, sp.geometric_normal);
  sp.sample_key = sample_key;
  const Material& m = *sp.material;
  if (info) {
    info->hit = true;
    info->distance = hit.t * length(ray.direction);
    info->normal = sp.normal;
  }
  ++counters.shading_points;
  const Rgb ambient = scene_.render.ambient * m.colour * m.kd;
  const Rgb direct = lighting_.shade(sp, counters);
  if (observer_) report_hit(ray, sp, kind, depth, weight, ambient, direct);
  Rgb radiance = ambient + direct;
  if (depth >= scene_.render.max_depth) return radiance;

  const Vec3 d = normalize(ray.direction);
  double reflect_weight = m.kr;
  if (m.kt > 0.0) {
    // Entering when the ray meets the outward normal head-on; eta is inside over outside.
    const bool entering = dot(d, sp.surface.geometric_normal) < 0.0;
    const double eta = entering ? 1.0 / m.eta : m.eta;
    Vec3 refracted;
    if (refract(d, sp.normal, eta, refracted)) {
      if (weight * m.kt >= scene_.render.min_weight) {
        ++counters.refraction_rays;
        Ray next{sp.surface.spawn_point(refracted), refracted};
        radiance += m.kt * trace(next, RayKind::Refraction, depth + 1, weight * m.kt, counters,
                                 nullptr, sample_key ? branch_key(sample_key, 1) : 0, track);
      }
    } else {
      reflect_weight += m.kt;  // total internal reflection: the transmitted share is reflected
    }
  }
  if (reflect_weight > 0.0 && weight * reflect_weight >= scene_.render.min_weight) {
    const Vec3 reflected = reflect(d, sp.normal);
    ++counters.reflection_rays;
    Ray next{sp.surface.spawn_point(reflected), reflected};
    radiance += reflect_weight * trace(next, RayKind::Reflection, depth + 1,
                                       weight * reflect_weight, counters, nullptr,
                                       sample_key ? branch_key(sample_key, 0) : 0, track);
  }
  return radiance;
}

}  // namespace lmm
