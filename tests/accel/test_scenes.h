#pragma once
// Scenes for the accel tests, built by filling lmm::Scene directly (no loader involved), and the
// random rays and segments fired at them.

#include <cstdint>
#include <random>
#include <span>
#include <string>
#include <vector>

#include "accel/ray_tracer.h"
#include "core/scene.h"

namespace lmm::test {

uint32_t add_material(Scene& scene, double kt, const std::string& name = "");

// Appends a mesh of these vertices (rounded to float) and triangles.
uint32_t add_mesh(Scene& scene, const std::vector<Vec3>& vertices,
                  const std::vector<uint32_t>& indices, uint32_t material,
                  const std::string& name = "");

// core's make_quad: the parallelogram corner, corner+u, corner+u+v, corner+v as two triangles
// sharing the diagonal from corner to corner+u+v.
uint32_t add_quad(Scene& scene, const Vec3& corner, const Vec3& u, const Vec3& v,
                  uint32_t material);

// Closed axis-aligned box of make_box's corners, 12 triangles, outward winding, each face split
// along the diagonal that misses its corners nearest lo and hi (make_box takes the other one).
uint32_t add_box(Scene& scene, const Vec3& lo, const Vec3& hi, uint32_t material);

uint32_t add_sphere(Scene& scene, const Vec3& centre, double radius, uint32_t material);

// Random triangles (edge ~0.05-0.4) and spheres (radius 0.05-0.3) in [-1, 1]^3. A fraction of
// the shapes is semitransparent with kt in [0.2, 0.9].
Scene random_scene(uint64_t seed, int triangles, int spheres, double semitransparent_fraction);

// random_scene(seed, prototype_triangles, spheres, ...) with its meshes turned into prototypes,
// each placed `placements` times by a random transform (rotation, non-uniform scale 0.3-0.7,
// translation in [-1, 1]^3; every other placement mirrored), each instance with a material
// picked as random_scene picks them. One more mesh stays a plain mesh.
Scene random_instanced_scene(uint64_t seed, int prototype_triangles, int placements, int spheres,
                             double semitransparent_fraction);

// Every coordinate and radius multiplied by s.
Scene scaled(const Scene& scene, double s);

// A large scene for throughput measurements: a tessellated heightfield terrain plus a grid of
// tessellated spheres and a few analytic ones, about `triangles` triangles in all, with a camera
// and two lights. `semitransparent_fraction` of the sphere meshes get kt = 0.5.
Scene large_scene(size_t triangles, double semitransparent_fraction);

Vec3 random_unit(std::mt19937_64& rng);
Vec3 random_in_box(std::mt19937_64& rng, const Vec3& lo, const Vec3& hi);

// Random rays from [-1.5, 1.5]^3 with non-unit directions (t must stay in units of |direction|).
std::vector<Ray> random_rays(uint64_t seed, int count, double scale = 1.0);

// Random segments inside `bounds`, of length in [min_length, max_length].
std::vector<Segment> random_segments(uint64_t seed, int count, const Bounds3& bounds,
                                     double min_length, double max_length);

// How often a tracer disagrees with the brute-force oracle on segments: transmittance beyond
// 1e-12 or the occlusion bit (`differ`), and how many segments the oracle sees partly
// transmitted (`partial`, so that a test can tell it exercised the kt filter).
struct OracleAgreement {
  int differ = 0, partial = 0;
};
OracleAgreement agreement_with_oracle(const RayTracer& tracer, const RayTracer& oracle,
                                      std::span<const Segment> segments);

}  // namespace lmm::test
