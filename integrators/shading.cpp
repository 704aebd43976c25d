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

LightTable::LightTable(const std::vector<PointLight>& lights) {
  for (const PointLight& light : lights) {
    x.push_back(light.position.x);
    y.push_back(light.position.y);
    z.push_back(light.position.z);
    r.push_back(light.intensity.r);
    g.push_back(light.intensity.g);
    b.push_back(light.intensity.b);
    inverse_square.push_back(light.falloff == Falloff::InverseSquare ? 1 : 0);
  }
}

bool reflects_no_direct_light(const Material& m) {
  return (m.kd == 0.0 || m.colour.is_black()) && m.ks == 0.0;
}

Rgb weighted_local_illumination(const ShadingPoint& sp, const LightTable& lights,
                                std::span<const double> weights) {
  const Material& m = *sp.material;
  const Vec3 p = sp.surface.position, n = sp.normal, v = sp.to_viewer;
  const double n_dot_v = dot(n, v);
  // Diffuse and specular sums kept apart so that the material's factors multiply once.
  double dr = 0, dg = 0, db = 0, sr = 0, sg = 0, sb = 0;
  for (size_t i = 0; i < lights.size(); ++i) {
    const double w = weights[i];
    if (w <= 0.0) continue;
    const double dx = lights.x[i] - p.x, dy = lights.y[i] - p.y, dz = lights.z[i] - p.z;
    const double d2 = dx * dx + dy * dy + dz * dz;
    const double inv_d = 1.0 / std::sqrt(d2);
    const double n_dot_l = (n.x * dx + n.y * dy + n.z * dz) * inv_d;
    if (n_dot_l <= 0.0) continue;
    const double scale = w * (lights.inverse_square[i] ? inv_d * inv_d : 1.0);
    const double diffuse = scale * n_dot_l;
    dr += diffuse * lights.r[i];
    dg += diffuse * lights.g[i];
    db += diffuse * lights.b[i];
    if (m.ks > 0.0) {
      // r.v with r = reflect(-l, n) = 2 (n.l) n - l.
      const double l_dot_v = (dx * v.x + dy * v.y + dz * v.z) * inv_d;
      const double r_dot_v = 2.0 * n_dot_l * n_dot_v - l_dot_v;
      if (r_dot_v > 0.0) {
        const double specular = scale * std::pow(r_dot_v, m.exponent);
        sr += specular * lights.r[i];
        sg += specular * lights.g[i];
        sb += specular * lights.b[i];
      }
    }
  }
  return Rgb(dr, dg, db) * m.colour * m.kd + Rgb(sr, sg, sb) * m.ks;
}

}  // namespace lmm
