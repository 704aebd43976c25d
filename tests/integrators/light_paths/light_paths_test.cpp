// The light-path finder: the wavefront + Newton solver against the exact sphere solver, closed
// forms for a slab, eta -> 1, blocking, culling.

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "integrators/light_paths/light_paths.h"
#include "integrators/light_paths/sphere_paths.h"
#include "light_paths_support.h"
#include "tests/accel/test_scenes.h"

namespace lmm {
namespace {

using test::PathQuery;

// Receivers on a meridional grid behind and beside a sphere at the origin, light on +y.
std::vector<Vec3> receivers_behind(double radius, int n) {
  std::vector<Vec3> xs;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const double rho = 2.5 * radius * (i + 0.37) / n;
      const double depth = radius * (0.2 + 5.0 * (j + 0.41) / n);
      xs.push_back({rho * 0.8, -depth, rho * 0.6});
    }
  return xs;
}

TEST(LightPathFinder, NoRefractorsMeansOnlyTheStraightPath) {
  Scene scene = test::one_light_scene({0, 5, 0});
  test::add_box(scene, {-3, -1, -3}, {3, -0.5, 3}, test::add_material(scene, 0.0));
  test::add_box(scene, {-0.5, 1, -0.5}, {0.5, 1.2, 0.5}, test::add_material(scene, 0.5));
  PathQuery q(scene);
  EXPECT_FALSE(q.finder.bends_light());
  const auto under = q.at({0, 0, 0});
  ASSERT_EQ(under.size(), 1u);
  EXPECT_NEAR(under[0].transmittance, 0.25, 1e-12);  // two crossings of the kt 0.5 box
  EXPECT_NEAR(under[0].focusing, 1.0 / 25.0, 1e-12);
  EXPECT_TRUE(q.at({0, -2, 0}).empty());  // under the opaque floor
  EXPECT_EQ(q.counters.newton_solves, 0u);
  EXPECT_EQ(q.counters.traces, 2u);
}

// Compares the general finder on `scene` with the exact solver on the analytic sphere (radius 1 at
// the origin, light at (0, 6, 0)) over receivers behind and beside it. Receivers with a path near
// a caustic (gain > 50, or singular) or near grazing (gain < 0.05: incidence beyond ~88 degrees,
// where the wavefront's resolution ends) are left out of the count comparison, not the energy.
// Receivers within 0.01 R of the surface are left out altogether.
struct Agreement {
  size_t compared = 0, mismatched = 0;
  double worst_arrival = 0.0;  // largest |arrival direction difference| of matched paths
  double energy_ratio = 0.0;   // sum of T * min(gain, 50): general / exact
};

Agreement compare_with_exact(const Scene& general_scene, const LightPathOptions& options) {
  Scene exact_scene = test::one_light_scene({0, 6, 0});
  test::add_glass_sphere(exact_scene, {0, 0, 0}, 1.0, 0.8, 1.5);
  PathQuery exact(exact_scene), general(general_scene, options);
  Agreement result;
  double energy_exact = 0.0, energy_general = 0.0;
  for (const Vec3& x : receivers_behind(1.0, 40)) {
    // Receivers within 1% of R of the surface are the stiff cases' business (light_paths_cases).
    if (std::abs(length(x) - 1.0) < 0.01) continue;
    const auto a = exact.at(x), b = general.at(x);
    for (const LightPath& p : a)
      if (p.refractions) energy_exact += p.transmittance * std::min(p.focusing_gain(), 50.0);
    for (const LightPath& p : b)
      if (p.refractions) energy_general += p.transmittance * std::min(p.focusing_gain(), 50.0);
    bool smooth = true;
    for (const LightPath& p : a)
      smooth = smooth && !p.singular && p.focusing_gain() < 50.0 &&
               (p.refractions == 0 || p.focusing_gain() > 0.05);
    if (!smooth) continue;
    ++result.compared;
    if (test::refracted_count(a) != test::refracted_count(b)) {
      ++result.mismatched;
      continue;
    }
    for (const LightPath& p : a) {
      if (p.refractions == 0) continue;
      double best = 2.0;
      for (const LightPath& o : b)
        if (o.refractions == p.refractions)
          best = std::min(best, length(o.arrival_direction - p.arrival_direction));
      result.worst_arrival = std::max(result.worst_arrival, best);
    }
  }
  result.energy_ratio = energy_general / energy_exact;
  return result;
}

// The vertices of a path through a slab: on its faces, with Snell's law at each.
TEST(LightPathFinder, PathVerticesLieOnTheSurfacesAndObeySnell) {
  Scene scene = test::one_light_scene({0, 5, 0});
  const uint32_t glass = test::add_glass(scene, 0.7, 1.5);
  test::add_box(scene, {-20, 0, -20}, {20, 1, 20}, glass);
  PathQuery q(scene);
  const Vec3 x{2.5, -2.0, 1.0};
  const auto paths = q.at(x);
  ASSERT_EQ(test::refracted_count(paths), 1u);
  const std::vector<Vec3> v = q.finder.vertices(0, paths[0], x);
  ASSERT_EQ(v.size(), 4u);  // light, top face, bottom face, x
  EXPECT_EQ(v[0], Vec3(0, 5, 0));
  EXPECT_NEAR(v[1].y, 1.0, 1e-12);
  EXPECT_NEAR(v[2].y, 0.0, 1e-12);
  EXPECT_EQ(v[3], x);
  auto sine = [](const Vec3& a, const Vec3& b) {  // of the angle from the vertical
    const Vec3 d = normalize(b - a);
    return std::sqrt(d.x * d.x + d.z * d.z);
  };
  EXPECT_NEAR(sine(v[0], v[1]), 1.5 * sine(v[1], v[2]), 1e-9);
  EXPECT_NEAR(sine(v[2], v[3]), 1.5 * sine(v[1], v[2]), 1e-9);
  // Each vertex's incoming and outgoing directions lie in one vertical plane (no twist).
  EXPECT_NEAR(dot(cross(v[1] - v[0], v[2] - v[1]), Vec3(0, 1, 0)), 0.0, 1e-9);
  EXPECT_NEAR(length(v[1] - v[0]) + length(v[2] - v[1]) + length(v[3] - v[2]), paths[0].length,
              1e-9);
}

TEST(LightPathFinder, WavefrontOnAnalyticSphereMatchesExactSolver) {
  Scene scene = test::one_light_scene({0, 6, 0});
  test::add_glass_sphere(scene, {0, 0, 0}, 1.0, 0.8, 1.5);
  LightPathOptions wavefront_only;
  wavefront_only.exact_spheres = false;
  const Agreement a = compare_with_exact(scene, wavefront_only);
  EXPECT_GT(a.compared, 1400u);
  EXPECT_EQ(a.mismatched, 0u);
  EXPECT_LT(a.worst_arrival, 1e-6);  // Newton makes the seeds exact
  EXPECT_NEAR(a.energy_ratio, 1.0, 1e-3);
}

TEST(LightPathFinder, TessellatedSphereConvergesToExactSolver) {
  double previous = 1.0;
  for (int slices : {64, 128, 256}) {
    Scene scene = test::one_light_scene({0, 6, 0});
    test::add_glass_sphere(scene, {0, 0, 0}, 1.0, 0.8, 1.5, slices);
    const Agreement a = compare_with_exact(scene, {});
    SCOPED_TRACE(slices);
    EXPECT_LE(a.mismatched, a.compared / 200);
    EXPECT_NEAR(a.energy_ratio, 1.0, 0.01);
    // Directions approach the exact ones as the facets shrink (error ~ facet size^2 .. size).
    EXPECT_LT(a.worst_arrival, 0.6 * previous);
    previous = a.worst_arrival;
  }
  EXPECT_LT(previous, 2e-3);
}

}  // namespace
}  // namespace lmm
