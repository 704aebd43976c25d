#include "integrators/shading.h"

#include <algorithm>
#include <cmath>

#include "core/simd.h"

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

double phong_highlight(const ShadingPoint& sp, const Vec3& to_light) {
  const Material& m = *sp.material;
  if (!(m.ks > 0.0)) return 0.0;
  const double r_dot_v = dot(reflect(-to_light, sp.normal), sp.to_viewer);
  return r_dot_v > 0.0 ? m.ks * phong_power(r_dot_v, m.exponent) : 0.0;
}

Rgb local_illumination(const ShadingPoint& sp, const PointLight& light, const Vec3& to_light,
                       double distance) {
  const double n_dot_l = dot(sp.normal, to_light);
  if (n_dot_l <= 0.0) return {};
  const Material& m = *sp.material;
  Rgb reflected = m.colour * (m.kd * n_dot_l);
  if (const double highlight = phong_highlight(sp, to_light); highlight > 0.0)
    reflected += Rgb(highlight);
  return light.intensity * reflected * light_falloff(light, distance);
}

LightTable::LightTable(const std::vector<PointLight>& lights) {
  for (const PointLight& light : lights) {
    x.push_back(float(light.position.x));
    y.push_back(float(light.position.y));
    z.push_back(float(light.position.z));
    r.push_back(float(light.intensity.r));
    g.push_back(float(light.intensity.g));
    b.push_back(float(light.intensity.b));
    inverse_square.push_back(light.falloff == Falloff::InverseSquare ? 1.0f : 0.0f);
  }
}

bool reflects_no_direct_light(const Material& m) {
  return (m.kd == 0.0 || m.colour.is_black()) && m.ks == 0.0;
}

double phong_power(double x, double exponent) {
  // Phong exponents are nearly always whole numbers: square-and-multiply is exact to rounding
  // and several times faster than std::pow, which dominated the many-light shading loop.
  if (exponent >= 1.0 && exponent <= 4096.0 && exponent == std::floor(exponent)) {
    unsigned e = unsigned(exponent);
    double result = 1.0, base = x;
    while (e) {
      if (e & 1u) result *= base;
      base *= base;
      e >>= 1;
    }
    return result;
  }
  return std::pow(x, exponent);
}

Rgb weighted_local_illumination(const ShadingPoint& sp, const LightTable& lights,
                                std::span<const double> weights) {
  thread_local std::vector<float> lane_weight;
  lane_weight.resize(lights.size());
  for (size_t i = 0; i < lights.size(); ++i) lane_weight[i] = float(weights[i]);
  return weighted_local_illumination(sp, lights, std::span<const float>(lane_weight));
}

LMM_VECTOR_CLONES Rgb weighted_local_illumination(const ShadingPoint& sp, const LightTable& lights,
                                                  std::span<const float> weights) {
  const Material& m = *sp.material;
  const size_t count = lights.size();
  thread_local std::vector<float> lane_n_dot_l, lane_inv_d;
  lane_n_dot_l.resize(count);
  lane_inv_d.resize(count);
  const float px = float(sp.surface.position.x), py = float(sp.surface.position.y),
              pz = float(sp.surface.position.z);
  const float nx = float(sp.normal.x), ny = float(sp.normal.y), nz = float(sp.normal.z);

  // Diffuse term of every light at once, branch-free so that it vectorises: a light with weight
  // 0 or behind the surface contributes an exact 0. The reduction order is fixed at compile time,
  // so results do not depend on threads.
  float dr = 0, dg = 0, db = 0;
  const float* __restrict X = lights.x.data();
  const float* __restrict Y = lights.y.data();
  const float* __restrict Z = lights.z.data();
  const float* __restrict R = lights.r.data();
  const float* __restrict G = lights.g.data();
  const float* __restrict B = lights.b.data();
  const float* __restrict square = lights.inverse_square.data();
  const float* __restrict w = weights.data();
  float* __restrict ndl_out = lane_n_dot_l.data();
  float* __restrict inv_d_out = lane_inv_d.data();
#pragma omp simd reduction(+ : dr, dg, db)
  for (size_t i = 0; i < count; ++i) {
    const float dx = X[i] - px, dy = Y[i] - py, dz = Z[i] - pz;
    const float inv_d = 1.0f / std::sqrt(dx * dx + dy * dy + dz * dz);
    const float n_dot_l = std::max(0.0f, (nx * dx + ny * dy + nz * dz) * inv_d);
    const float falloff = square[i] * (inv_d * inv_d) + (1.0f - square[i]);
    const float s = w[i] * falloff * n_dot_l;
    dr += s * R[i];
    dg += s * G[i];
    db += s * B[i];
    ndl_out[i] = n_dot_l;
    inv_d_out[i] = inv_d;
  }
  Rgb result = Rgb(dr, dg, db) * m.colour * m.kd;
  if (m.ks <= 0.0) return result;

  // Specular term, branch-free in float like the diffuse one: r.v with r = reflect(-l, n) =
  // 2 (n.l) n - l, clamped at 0, so a light with weight 0, behind the surface or reflecting away
  // contributes an exact 0.
  thread_local std::vector<float> lane_power;
  lane_power.resize(count);
  float* __restrict power = lane_power.data();
  const float vx = float(sp.to_viewer.x), vy = float(sp.to_viewer.y), vz = float(sp.to_viewer.z);
  const float n_dot_v = nx * vx + ny * vy + nz * vz;
#pragma omp simd
  for (size_t i = 0; i < count; ++i) {
    const float l_dot_v = ((X[i] - px) * vx + (Y[i] - py) * vy + (Z[i] - pz) * vz) * inv_d_out[i];
    const float r_dot_v = 2.0f * ndl_out[i] * n_dot_v - l_dot_v;
    power[i] = ndl_out[i] > 0.0f ? std::max(0.0f, r_dot_v) : 0.0f;
  }
  phong_power_in_place(std::span<float>(power, count), m.exponent);
  float sr = 0, sg = 0, sb = 0;
#pragma omp simd reduction(+ : sr, sg, sb)
  for (size_t i = 0; i < count; ++i) {
    const float inv_d = inv_d_out[i];
    const float falloff = square[i] * (inv_d * inv_d) + (1.0f - square[i]);
    const float specular = w[i] * falloff * power[i];
    sr += specular * R[i];
    sg += specular * G[i];
    sb += specular * B[i];
  }
  return result + Rgb(sr, sg, sb) * m.ks;
}

LMM_VECTOR_CLONES void phong_power_in_place(std::span<float> x, double exponent) {
  float* __restrict v = x.data();
  const size_t n = x.size();
  if (!(exponent >= 1.0 && exponent <= 4096.0 && exponent == std::floor(exponent))) {
    for (size_t i = 0; i < n; ++i) v[i] = float(std::pow(double(v[i]), exponent));
    return;
  }
  // Square-and-multiply with the exponent's bits outside and the lanes inside, so each step is a
  // loop that vectorises. Uses x^1 = x: the first set bit starts the product.
  unsigned e = unsigned(exponent);
  thread_local std::vector<float> base_storage;
  base_storage.assign(v, v + n);
  float* __restrict base = base_storage.data();
  while (!(e & 1u)) {
#pragma omp simd
    for (size_t i = 0; i < n; ++i) base[i] *= base[i];
    e >>= 1;
  }
#pragma omp simd
  for (size_t i = 0; i < n; ++i) v[i] = base[i];
  for (e >>= 1; e; e >>= 1) {
#pragma omp simd
    for (size_t i = 0; i < n; ++i) base[i] *= base[i];
    if (e & 1u) {
#pragma omp simd
      for (size_t i = 0; i < n; ++i) v[i] *= base[i];
    }
  }
}

}  // namespace lmm
