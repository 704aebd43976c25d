#include "integrators/shading.h"

#include <cmath>

namespace lmm {

ShadingPoint make_shading_point(const Scene& scene, const Ray& ray, const SurfaceHit& hit) {
  ShadingPoint sp;
  sp.surface = scene.surface_at(ray, hit);
  sp.material = &scene.materials[sp.surface.material];
  sp.to_viewer = normalize(-ray.direction);
  // Both normals are turned to the arriving side together, so an interpolated normal that leans
  // past the silhouette still shades the side the viewer sees.
  const bool from_back = dot(sp.surface.geometric_normal, sp.to_viewer) < 0.0;
  sp.geometric_normal = from_back ? -sp.surface.geometric_normal : sp.surface.geometric_normal;
  sp.normal = from_back ? -sp.surface.shading_normal : sp.surface.shading_normal;
  return sp;
}

double light_falloff(const PointLight& light, double distance) {
  return light.falloff == Falloff::InverseSquare ? 1.0 / (distance * distance) : 1.0;
}

Rgb local_illumination(const ShadingPoint& sp, const PointLight& light, const Vec3& to_light,
                       double distance) {
  const double n_dot_l = dot(sp.normal, to_light);
  if (n_dot_l <= 0.0) return {};
  const Material& m = *sp.material;
  Rgb reflected = m.colour * (m.kd * n_dot_l);
  if (m.ks > 0.0) {
    const double r_dot_v = dot(reflect(-to_light, sp.normal), sp.to_viewer);
    if (r_dot_v > 0.0) reflected += Rgb(m.ks * std::pow(r_dot_v, m.exponent));
  }
  return light.intensity * reflected * light_falloff(light, distance);
}

}  // namespace lmm
