// The light-path finder on cases with a known answer: closed forms for a slab (on and off the
// axis, eta -> 1), flux conservation of the physical weight through a glass sphere (analytic and
// tessellated), paths along mesh edges, and blocking on either segment. Stiff and extreme inputs
// are in light_paths_stiff_test.cpp.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <optional>
#include <vector>

#include "integrators/light_paths/light_path_trace.h"
#include "integrators/light_paths/light_paths.h"
#include "integrators/light_paths/sphere_paths.h"
#include "light_paths_support.h"
#include "tests/accel/test_scenes.h"

namespace lmm {
namespace {

using test::PathQuery;
using test::angle_between;
using test::expect_bounded_work;
using test::expect_sane;
using test::grid;

// ---------------------------------------------------------------------------------------------
// 1. A horizontal slab: x, z in [-50, 50], y in [0, d]. The light is h1 above the top face, the
// receivers h2 below the bottom face. Rays through parallel faces leave in their emission
// direction, displaced sideways; everything has a closed form in the emission angle theta.

struct Slab {
  double d = 2.0, h1 = 3.0, h2 = 1.5, kt = 0.7, eta = 1.5;
  Vec3 light() const { return {0.0, d + h1, 0.0}; }
  Scene scene() const {
    Scene s = test::one_light_scene(light());
    test::add_box(s, {-50, 0, -50}, {50, d, 50}, test::add_glass(s, kt, eta));
    return s;
  }
  // Inside angle theta' from sin(theta) = eta sin(theta').
  double inside(double theta) const { return std::asin(std::sin(theta) / eta); }
  double rho(double theta) const {
    return (h1 + h2) * std::tan(theta) + d * std::tan(inside(theta));
  }
  double drho(double theta) const {
    const double c = std::cos(theta), ci = std::cos(inside(theta));
    return (h1 + h2) / (c * c) + d / (ci * ci) * c / (eta * ci);
  }
  double length(double theta) const {
    return (h1 + h2) / std::cos(theta) + d / std::cos(inside(theta));
  }
  // F = dOmega / dA_perp = sin(theta) dtheta dphi / (rho dphi drho cos(theta)).
  double focusing(double theta) const {
    return std::sin(theta) / (rho(theta) * drho(theta) * std::cos(theta));
  }
  // The box refracts facet by facet: its face diagonals and edges split the wavefront's tubes and
  // are refined cell by cell, which at the default grid takes ~1 s and ~130 MB per slab.
  LightPathOptions options() const { return grid(16); }
  double axial_focusing() const {
    const double r = h1 + d / eta + h2;
    return 1.0 / (r * r);
  }
};

TEST(LightPathCases, SlabOnAxisClosedForm) {
  const Slab slab;
  const Scene scene = slab.scene();
  PathQuery q(scene, slab.options());
  ASSERT_TRUE(q.finder.bends_light());
  const auto paths = q.at({0.0, -slab.h2, 0.0});
  expect_sane(paths);
  ASSERT_EQ(paths.size(), 1u);  // the straight segment crosses the glass: it is not a path
  const LightPath& p = paths[0];
  EXPECT_EQ(p.refractions, 2);
  EXPECT_EQ(p.solver, PathSolver::Wavefront);
  EXPECT_FALSE(p.singular);
  EXPECT_NEAR(p.transmittance, slab.kt * slab.kt, 1e-12);
  EXPECT_LT(length(p.arrival_direction - Vec3{0, -1, 0}), 1e-7);
  EXPECT_LT(length(p.emission_direction - Vec3{0, -1, 0}), 1e-7);
  EXPECT_NEAR(p.length, slab.h1 + slab.d + slab.h2, 1e-6);
  EXPECT_NEAR(p.focusing, slab.axial_focusing(), 1e-6 * slab.axial_focusing());
}

TEST(LightPathCases, SlabOffAxisClosedForm) {
  const Slab slab;
  const Scene scene = slab.scene();
  PathQuery q(scene, slab.options());
  const Vec3 l = slab.light();
  for (double rho : {0.5, 1.7, 4.0, 9.0, 15.0}) {
    for (double azimuth : {0.0, 1.1, 2.5}) {
      SCOPED_TRACE(testing::Message() << "rho " << rho << " azimuth " << azimuth);
      const Vec3 x{rho * std::cos(azimuth), -slab.h2, rho * std::sin(azimuth)};
      const auto paths = q.at(x);
      expect_sane(paths);
      ASSERT_EQ(paths.size(), 1u);
      const LightPath& p = paths[0];
      EXPECT_EQ(p.refractions, 2);
      EXPECT_FALSE(p.singular);
      EXPECT_NEAR(p.transmittance, slab.kt * slab.kt, 1e-12);
      // Parallel faces: the ray leaves in its emission direction.
      EXPECT_LT(length(p.arrival_direction - p.emission_direction), 1e-7);
      // It heads towards x in azimuth...
      const Vec3 horizontal = normalize(Vec3{p.emission_direction.x, 0, p.emission_direction.z});
      EXPECT_LT(length(horizontal - normalize(Vec3{x.x - l.x, 0, x.z - l.z})), 1e-7);
      // ... and its emission angle satisfies the lateral-offset equation.
      const double theta = std::acos(-p.emission_direction.y);
      EXPECT_NEAR(slab.rho(theta), rho, 1e-6 * rho);
      EXPECT_NEAR(p.length, slab.length(theta), 1e-6 * p.length);
      const double f = slab.focusing(theta);
      EXPECT_NEAR(p.focusing, f, 1e-4 * f);
      EXPECT_NEAR(p.weight(CausticWeight::Physical),
                  p.transmittance * p.focusing * p.length * p.length, 1e-12);
      EXPECT_NEAR(p.weight(CausticWeight::Paper), slab.kt * slab.kt, 1e-12);
      // The slab makes the light look nearer than it is: F above 1/length^2.
      EXPECT_GT(p.focusing_gain(), 1.0);
    }
  }
  expect_bounded_work(q.counters, 400.0);
}

// ---------------------------------------------------------------------------------------------
// 2. eta -> 1: the refracted path tends to the straight one, linearly in eta - 1; below the
// tolerance the slab only attenuates.

TEST(LightPathCases, SlabTendsToStraightAsEtaTendsToOne) {
  const std::vector<double> etas = {1.1, 1.01, 1.001};
  std::vector<double> direction_error, focusing_error;
  const Vec3 x{3.0, -1.5, 0.4};
  for (double eta : etas) {
    SCOPED_TRACE(eta);
    Slab slab;
    slab.eta = eta;
    const Scene scene = slab.scene();
    PathQuery q(scene, slab.options());
    ASSERT_TRUE(q.finder.bends_light());
    const auto paths = q.at(x);
    expect_sane(paths);
    ASSERT_EQ(paths.size(), 1u);
    const LightPath& p = paths[0];
    EXPECT_EQ(p.refractions, 2);
    EXPECT_NEAR(p.transmittance, slab.kt * slab.kt, 1e-12);
    const Vec3 to_x = x - slab.light();
    const double r = length(to_x);
    direction_error.push_back(length(p.arrival_direction - to_x / r));
    focusing_error.push_back(std::abs(p.focusing * r * r - 1.0));
    // The closed form still holds.
    const double theta = std::acos(-p.emission_direction.y);
    EXPECT_NEAR(p.focusing, slab.focusing(theta), 1e-4 * slab.focusing(theta));
  }
  for (size_t i = 0; i < etas.size(); ++i) {
    SCOPED_TRACE(etas[i]);
    EXPECT_GT(direction_error[i], 0.0);
    EXPECT_GT(focusing_error[i], 0.0);
    if (i == 0) continue;
    EXPECT_LT(direction_error[i], direction_error[i - 1]);
    EXPECT_LT(focusing_error[i], focusing_error[i - 1]);
    // Linear in eta - 1: the error per unit (eta - 1) stays within a factor 2.
    const double step = (etas[i - 1] - 1.0) / (etas[i] - 1.0);
    EXPECT_GT(direction_error[i - 1] / direction_error[i], step / 2.0);
    EXPECT_LT(direction_error[i - 1] / direction_error[i], step * 2.0);
    EXPECT_GT(focusing_error[i - 1] / focusing_error[i], step / 2.0);
    EXPECT_LT(focusing_error[i - 1] / focusing_error[i], step * 2.0);
  }
  EXPECT_LT(direction_error.back(), 1e-3);
  EXPECT_LT(focusing_error.back(), 1e-3);

  // Below kStraightEtaTolerance: no refractor, the straight segment with both crossings' kt.
  Slab flat;
  flat.eta = 1.00005;
  ASSERT_LT(flat.eta - 1.0, kStraightEtaTolerance);
  const Scene scene = flat.scene();
  PathQuery q(scene);
  EXPECT_FALSE(q.finder.bends_light());
  EXPECT_EQ(q.finder.refractor_count(), 0u);
  const auto paths = q.at(x);
  ASSERT_EQ(paths.size(), 1u);
  expect_sane(paths);
  const double r = length(x - flat.light());
  EXPECT_EQ(paths[0].refractions, 0);
  EXPECT_EQ(paths[0].solver, PathSolver::Straight);
  EXPECT_NEAR(paths[0].transmittance, flat.kt * flat.kt, 1e-12);
  EXPECT_NEAR(paths[0].focusing, 1.0 / (r * r), 1e-12 / (r * r));
  EXPECT_LT(length(paths[0].arrival_direction - (x - flat.light()) / r), 1e-12);
}

// ---------------------------------------------------------------------------------------------
// 3. Flux conservation. With the physical weight, the irradiance summed over a receiver plane is
// the flux the sphere's silhouette intercepts (times kt^2), less what lands outside the plane's
// square. Sphere radius 1 at the origin, light at (0, 6, 0), eta 1.5: the paraxial focus is at
// y = -2, the marginal rays cross the axis near y = -1, and beyond the paraxial focus the rays
// only diverge: the plane y = -4 holds no caustic (one path per receiver, none singular).

constexpr double kFluxLightHeight = 6.0, kFluxPlane = -4.0, kFluxHalfWidth = 4.0;

// The part of a circle of radius r about the origin inside the square [-a, a]^2.
double circle_in_square(double r, double a) {
  if (r <= a) return 1.0;
  if (r >= a * std::sqrt(2.0)) return 0.0;
  return 1.0 - 4.0 * std::acos(a / r) / kPi;
}

// Fraction (by solid angle) of the light entering the sphere that lands in the square, by a fan of
// forward traces in one meridional plane (the set-up is rotationally symmetric about the y axis).
double fraction_in_square(double eta, int samples) {
  const Vec3 light{0, kFluxLightHeight, 0};
  const double max_angle = std::asin(1.0 / kFluxLightHeight);
  double in = 0.0, all = 0.0;
  for (int i = 0; i < samples; ++i) {
    const double a = max_angle * (i + 0.5) / samples;
    const double w = std::sin(a);
    all += w;
    const auto exit = forward_trace_through_sphere(light, {0, 0, 0}, 1.0, eta,
                                                   {std::sin(a), -std::cos(a), 0.0});
    if (!exit || !(exit->direction.y < 0.0)) continue;
    const double t = (kFluxPlane - exit->origin.y) / exit->direction.y;
    const Vec3 hit = exit->at(t);
    in += w * circle_in_square(std::hypot(hit.x, hit.z), kFluxHalfWidth);
  }
  return in / all;
}

struct Flux {
  double total = 0.0;
  double paper = 0.0;  // the same with the paper's weight
  size_t singular = 0, refracted = 0, multiple = 0;
};

// The receivers are the centres of an n x (n + 1) grid of cells over the square: with one count
// even and the other odd, no receiver lies on the diagonals x = +-z, planes that hold edges of
// the UV sphere (see PathsAlongMeshEdgesAreFound).
Flux refracted_flux(PathQuery& q, int n) {
  Flux f;
  const double hx = 2.0 * kFluxHalfWidth / n, hz = 2.0 * kFluxHalfWidth / (n + 1);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j <= n; ++j) {
      const Vec3 x{-kFluxHalfWidth + (i + 0.5) * hx, kFluxPlane,
                   -kFluxHalfWidth + (j + 0.5) * hz};
      size_t here = 0;
      for (const LightPath& p : q.at(x)) {
        if (p.refractions == 0) continue;
        ++here;
        f.singular += p.singular;
        // Irradiance relative to the light's intensity: weight / length^2 = T F, on the plane.
        f.total += p.weight(CausticWeight::Physical) / (p.length * p.length) *
                   std::abs(p.arrival_direction.y) * hx * hz;
        f.paper += p.weight(CausticWeight::Paper) / (p.length * p.length) *
                   std::abs(p.arrival_direction.y) * hx * hz;
      }
      f.refracted += here;
      f.multiple += here > 1;
    }
  return f;
}

TEST(LightPathCases, PhysicalWeightConservesFluxThroughSphere) {
  const double kt = 0.8, eta = 1.5;
  const double sin_max = 1.0 / kFluxLightHeight;
  const double silhouette = 2.0 * kPi * (1.0 - std::sqrt(1.0 - sin_max * sin_max));
  const double fraction = fraction_in_square(eta, 40000);
  // The square must hold most of the light for the test to mean something, but not all of it
  // (the grazing rays leave sideways).
  EXPECT_GT(fraction, 0.8);
  EXPECT_LT(fraction, 0.999);
  const double expected = kt * kt * silhouette * fraction;

  {
    Scene scene = test::one_light_scene({0, kFluxLightHeight, 0});
    test::add_glass_sphere(scene, {0, 0, 0}, 1.0, kt, eta);
    PathQuery q(scene);
    const Flux f = refracted_flux(q, 150);
    SCOPED_TRACE("exact sphere");
    EXPECT_EQ(f.singular, 0u);
    EXPECT_EQ(f.multiple, 0u);  // beyond the caustics: one path per receiver
    EXPECT_GT(f.refracted, 150u * 151u / 2);
    EXPECT_NEAR(f.total / expected, 1.0, 0.01);
    // The paper's weight (kt alone, F taken as 1/length^2) does not conserve the flux.
    EXPECT_GT(std::abs(f.paper / expected - 1.0), 0.1);
    expect_bounded_work(q.counters, 10.0);
  }
  {
    Scene scene = test::one_light_scene({0, kFluxLightHeight, 0});
    test::add_glass_sphere(scene, {0, 0, 0}, 1.0, kt, eta, 128);
    PathQuery q(scene);
    const Flux f = refracted_flux(q, 80);
    SCOPED_TRACE("tessellated sphere");
    EXPECT_EQ(f.singular, 0u);
    EXPECT_GT(f.refracted, 80u * 81u / 2);
    EXPECT_NEAR(f.total / expected, 1.0, 0.02);
    expect_bounded_work(q.counters, 400.0);
  }
}

// Paths that cross a smooth-normal mesh exactly along its edges. UV sphere of 128 slices with
// the light on its polar axis: the planes x = +-z hold meridian edges, and so do the paths to the
// receivers in them. Embree's float test is not watertight, so a ray in such a plane can slip
// between the two triangles of an edge and "escape" from inside the closed mesh; the forward
// trace retries such a ray a hair off the plane (RefractiveTracer::trace), and Newton accepts the
// residual where the interpolated normal's kink at the edge stops its descent.
TEST(LightPathCases, PathsAlongMeshEdgesAreFound) {
  const Vec3 light{0, kFluxLightHeight, 0};
  Scene scene = test::one_light_scene(light);
  test::add_glass_sphere(scene, {0, 0, 0}, 1.0, 0.8, 1.5, 128);
  PathQuery q(scene);
  const int n = 80;
  const double h = 2.0 * kFluxHalfWidth / n;
  int lost = 0;
  for (int i = 0; i < n; ++i)
    for (int j : {i, n - 1 - i}) {
      const Vec3 x{-kFluxHalfWidth + (i + 0.5) * h, kFluxPlane, -kFluxHalfWidth + (j + 0.5) * h};
      const size_t on = test::refracted_count(q.at(x));
      const size_t off = test::refracted_count(q.at(x + Vec3{0, 0, 1e-4}));
      if (on != off) {
        ADD_FAILURE() << "receiver " << x.x << " " << x.y << " " << x.z << ": " << on
                      << " paths, " << off << " just off the plane";
        ++lost;
      }
    }
  EXPECT_EQ(lost, 0);
  // Every ray that enters the closed glass leaves it: two crossings.
  const RefractiveTracer tracer(scene, *q.tracer, 4);
  LightRayTrace trace;
  int entered = 0, leaked = 0;
  for (int i = 1; i <= 500; ++i) {
    const double a = 0.95 * std::asin(1.0 / kFluxLightHeight) * i / 500.0;
    Vec3 d{std::sin(a) * std::sqrt(0.5), -std::cos(a), 0.0};
    d.z = d.x;  // exactly in the plane x = z
    tracer.trace(light, d, trace);
    entered += trace.segments.size() >= 2;
    leaked += trace.segments.size() == 2 && trace.end == TraceEnd::Escaped;
  }
  EXPECT_EQ(entered, 500);
  EXPECT_EQ(leaked, 0);
}

// ---------------------------------------------------------------------------------------------
// 4. Blocking by opaque geometry on the last segment and on the first.

// Does the segment a -> b meet the box [lo, hi]? (Slab method.)
bool segment_hits_box(const Vec3& a, const Vec3& b, const Vec3& lo, const Vec3& hi) {
  double t0 = 0.0, t1 = 1.0;
  for (int k = 0; k < 3; ++k) {
    const double o = a[k], d = b[k] - a[k];
    if (std::abs(d) < 1e-300) {
      if (o < lo[k] || o > hi[k]) return false;
      continue;
    }
    double ta = (lo[k] - o) / d, tb = (hi[k] - o) / d;
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
    if (t0 > t1) return false;
  }
  return true;
}

// The last segment of a path ending at x, between the planes y = y0 and y = y1 (both below the
// sphere, so the segment spans them).
bool last_segment_hits_box(const LightPath& p, const Vec3& x, double y0, double y1,
                           const Vec3& lo, const Vec3& hi) {
  const Vec3 a = x - p.arrival_direction * ((x.y - y0) / p.arrival_direction.y);
  const Vec3 b = x - p.arrival_direction * ((x.y - y1) / p.arrival_direction.y);
  return segment_hits_box(a, b, lo, hi);
}

TEST(LightPathCases, OpaqueBlockersRemoveThePathsThroughThem) {
  const Vec3 light{0, 6, 0};
  const Vec3 lo{-0.3, -3.1, -0.3}, hi{0.3, -2.9, 0.3};  // on the axis behind the sphere
  const Vec3 behind{0.05, -4.0, 0.02}, beside{2.0, -4.0, 0.5};
  for (int slices : {0, 64}) {
    SCOPED_TRACE(slices ? "tessellated sphere" : "exact sphere");
    Scene open = test::one_light_scene(light);
    test::add_glass_sphere(open, {0, 0, 0}, 1.0, 0.8, 1.5, slices);
    Scene blocked = open;
    test::add_box(blocked, lo, hi, test::add_material(blocked, 0.0));
    PathQuery a(open, grid(64)), b(blocked, grid(64));

    const auto open_behind = a.at(behind), open_beside = a.at(beside);
    expect_sane(open_behind);
    expect_sane(open_beside);
    // Without the blocker: the paths to `behind` cross its box, those to `beside` do not.
    ASSERT_GE(test::refracted_count(open_behind), 1u);
    ASSERT_GE(test::refracted_count(open_beside), 1u);
    for (const LightPath& p : open_behind)
      ASSERT_TRUE(last_segment_hits_box(p, behind, lo.y, hi.y, lo, hi));
    for (const LightPath& p : open_beside) {
      ASSERT_FALSE(last_segment_hits_box(p, beside, lo.y, hi.y, lo, hi));
      ASSERT_FALSE(segment_hits_box(light, light + p.emission_direction * 7.0, lo, hi));
    }

    EXPECT_TRUE(b.at(behind).empty());
    const auto kept = b.at(beside);
    ASSERT_EQ(kept.size(), open_beside.size());
    // The same paths. (The blocker enlarges the scene, and Newton's tolerance with it: the
    // wavefront's solutions move within that tolerance.)
    const double same = slices ? 1e-6 : 1e-12;
    for (size_t i = 0; i < kept.size(); ++i) {
      EXPECT_LT(angle_between(kept[i].emission_direction, open_beside[i].emission_direction),
                same);
      EXPECT_NEAR(kept[i].transmittance, open_beside[i].transmittance, 1e-12);
      EXPECT_NEAR(kept[i].focusing, open_beside[i].focusing, same * open_beside[i].focusing);
    }

    // An opaque plate between the light and the sphere covering the sphere's whole cone (half
    // width 1 at y = 3; the cone's radius there is 3 tan(asin(1/6)) ~ 0.51): nothing behind.
    Scene shaded = open;
    test::add_box(shaded, {-1, 3.0, -1}, {1, 3.2, 1}, test::add_material(shaded, 0.0));
    PathQuery c(shaded);
    for (const Vec3& x : {behind, beside, Vec3{0.5, -2, 0.3}, Vec3{0, -1.5, 0},
                          Vec3{0.2, -1.8, -0.1}, Vec3{0.9, -2.5, 0.4}}) {
      SCOPED_TRACE(testing::Message() << x.x << " " << x.y << " " << x.z);
      ASSERT_GE(test::refracted_count(a.at(x)), 1u);  // lit without the plate
      ASSERT_TRUE(segment_hits_box(light, x, {-1, 3.0, -1}, {1, 3.2, 1}));
      EXPECT_TRUE(c.at(x).empty());
    }
  }
}

}  // namespace
}  // namespace lmm
