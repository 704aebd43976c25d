// The light-path finder on cases with a known answer: closed forms for a slab (on and off the
// axis, eta -> 1), flux conservation of the physical weight through a glass sphere (analytic and
// tessellated), blocking on either segment, and stiff or extreme inputs (grazing incidence, total
// internal reflection, eta near 1 and eta 4, receivers on the surface and on the axis, lights
// inside the glass, very small and very large scenes).

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <optional>
#include <vector>

#include "accel/light_path_trace.h"
#include "accel/light_paths.h"
#include "accel/sphere_paths.h"
#include "light_paths_support.h"
#include "test_scenes.h"

namespace lmm {
namespace {

using test::PathQuery;

// Every field of a path is usable: finite, unit directions, F finite and positive, T in [0, 1].
void expect_sane(const LightPath& p) {
  EXPECT_TRUE(is_finite(p.emission_direction));
  EXPECT_TRUE(is_finite(p.arrival_direction));
  EXPECT_NEAR(length(p.emission_direction), 1.0, 1e-9);
  EXPECT_NEAR(length(p.arrival_direction), 1.0, 1e-9);
  EXPECT_TRUE(std::isfinite(p.length));
  EXPECT_GT(p.length, 0.0);
  EXPECT_TRUE(std::isfinite(p.focusing));
  EXPECT_GT(p.focusing, 0.0);
  EXPECT_TRUE(std::isfinite(p.focusing_gain()));
  EXPECT_GE(p.transmittance, 0.0);
  EXPECT_LE(p.transmittance, 1.0);
  EXPECT_TRUE(std::isfinite(p.weight(CausticWeight::Physical)));
}

void expect_sane(const std::vector<LightPath>& paths) {
  for (const LightPath& p : paths) expect_sane(p);
}

// The work a query did stays bounded (no runaway Newton or re-tracing loop).
void expect_bounded_work(const LightPathCounters& c, double max_traces_per_query) {
  ASSERT_GT(c.queries, 0u);
  EXPECT_LE(double(c.traces) / double(c.queries), max_traces_per_query);
}

// A coarser wavefront grid than the default 128: the build (most of it the refinement along
// silhouettes and facet edges) dominates these tests' run time, and Newton makes the paths exact
// whatever the grid.
LightPathOptions grid(int resolution) {
  LightPathOptions o;
  o.wavefront_resolution = resolution;
  return o;
}

double angle_between(const Vec3& a, const Vec3& b) {
  return std::atan2(length(cross(a, b)), dot(a, b));
}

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

// ---------------------------------------------------------------------------------------------
// 5. Stiff and extreme cases.

// Independent count of the paths light -> sphere -> x (x outside the glass, not on the axis):
// sign changes of the signed miss of x by the exit ray over a dense fan of emission directions in
// the meridional plane through the light, the centre and x, each exit ray traced by
// forward_trace_through_sphere. Roots with x behind the exit point do not count. A light outside
// is sampled uniformly in the incidence angle (which resolves the grazing rays), one inside
// uniformly in the emission angle.
int brute_force_path_count(const Vec3& light, const Vec3& centre, double radius, double eta,
                           const Vec3& x, int samples = 40000) {
  const Vec3 to_c = centre - light;
  const double dc = length(to_c);
  const bool inside = dc < radius;
  const Vec3 a = dc > 0.0 ? to_c / dc : normalize(x - light);
  const Vec3 w = x - light;
  const Vec3 e = normalize(w - a * dot(w, a));
  const Vec3 n = cross(a, e);
  const double range = inside ? kPi : 0.5 * kPi;
  int count = 0;
  bool have_previous = false;
  double previous = 0.0;
  for (int i = 0; i <= samples; ++i) {
    const double u = -range + 2.0 * range * i / samples;
    const double s = inside ? u : std::asin(std::sin(u) * radius / dc);
    const auto exit =
        forward_trace_through_sphere(light, centre, radius, eta, a * std::cos(s) + e * std::sin(s));
    const bool valid = exit && dot(x - exit->origin, exit->direction) > 0.0;
    if (!valid) {
      have_previous = false;
      continue;
    }
    const double f = dot(cross(exit->direction, x - exit->origin), n);
    if (have_previous && ((f > 0.0) != (previous > 0.0))) ++count;
    previous = f;
    have_previous = true;
  }
  return count;
}

// A refracted path through an analytic sphere, checked by re-tracing its emission direction: the
// exit ray passes through x in the path's arrival direction.
void expect_on_exit_ray(const Vec3& light, const Vec3& centre, double radius, double eta,
                        const Vec3& x, const LightPath& p, double tolerance) {
  const auto exit = forward_trace_through_sphere(light, centre, radius, eta, p.emission_direction);
  ASSERT_TRUE(exit.has_value());
  const Vec3 w = x - exit->origin;
  const double along = dot(w, exit->direction);
  EXPECT_GE(along, -tolerance);
  EXPECT_LE(length(w - exit->direction * along), tolerance);
  EXPECT_LT(length(exit->direction - p.arrival_direction), 1e-6);
}

// Light at (0, 6, 0), sphere radius 1 at the origin, eta 1.5: the receiver 2.5 beyond the exit of
// the ray that enters at `incidence_degrees`, and that ray's emission direction.
struct GrazingCase {
  Vec3 x, emission;
};
GrazingCase grazing_case(double incidence_degrees) {
  const Vec3 light{0, 6, 0};
  const Vec3 axis{0, -1, 0}, side = normalize(Vec3{std::cos(0.3), 0, std::sin(0.3)});
  // sin(alpha) = (R / D) sin(incidence) for the emission angle alpha from the axis.
  const double alpha = std::asin(std::sin(radians(incidence_degrees)) / 6.0);
  const Vec3 dir = axis * std::cos(alpha) + side * std::sin(alpha);
  const auto exit = forward_trace_through_sphere(light, {0, 0, 0}, 1.0, 1.5, dir);
  EXPECT_TRUE(exit.has_value());
  return {exit ? exit->at(2.5) : Vec3{}, dir};
}

// The exact finder returns the grazing path (and only the paths the brute force finds).
void expect_grazing_path_found(PathQuery& exact, double incidence_degrees) {
  SCOPED_TRACE(incidence_degrees);
  const Vec3 light{0, 6, 0};
  const GrazingCase c = grazing_case(incidence_degrees);
  const auto paths = exact.at(c.x);
  expect_sane(paths);
  bool found = false;
  for (const LightPath& p : paths) {
    if (p.refractions == 0) continue;
    expect_on_exit_ray(light, {0, 0, 0}, 1.0, 1.5, c.x, p, 1e-6);
    if (angle_between(p.emission_direction, c.emission) < 1e-6) {
      found = true;
      // Entering that steeply spreads the light: the gain is small.
      EXPECT_LT(p.focusing_gain(), 0.2);
    }
  }
  EXPECT_TRUE(found);
  EXPECT_EQ(int(test::refracted_count(paths)), brute_force_path_count(light, {}, 1.0, 1.5, c.x));
}

TEST(LightPathCases, GrazingIncidenceAndShadowEdge) {
  const Vec3 light{0, 6, 0};
  const double eta = 1.5;
  Scene exact_scene = test::one_light_scene(light);
  test::add_glass_sphere(exact_scene, {0, 0, 0}, 1.0, 0.8, eta);
  Scene mesh_scene = test::one_light_scene(light);
  test::add_glass_sphere(mesh_scene, {0, 0, 0}, 1.0, 0.8, eta, 64);
  PathQuery exact(exact_scene), mesh(mesh_scene, grid(32));
  for (double incidence : {89.0, 89.5, 89.9, 89.95}) expect_grazing_path_found(exact, incidence);
  // Closer to grazing (see GrazingPathsCloserThan0_05Degrees), and on the tessellated
  // sphere, whose facets end the family earlier: sane results only.
  for (double incidence : {89.0, 89.5, 89.9, 89.95, 89.98, 89.99, 89.999}) {
    SCOPED_TRACE(incidence);
    const Vec3 x = grazing_case(incidence).x;
    expect_sane(exact.at(x));
    expect_sane(mesh.at(x));
  }
  // Receivers on the shadow boundary (the tangent line from the light) and a hair either side.
  const Vec3 axis{0, -1, 0}, side = normalize(Vec3{std::cos(0.3), 0, std::sin(0.3)});
  const double edge = std::asin(1.0 / 6.0);
  for (double alpha : {edge, edge * (1.0 - 1e-12), edge * (1.0 - 1e-8), edge * (1.0 + 1e-12)}) {
    for (double distance : {std::sqrt(35.0), 8.0, 12.0}) {  // the tangent point, and beyond
      const Vec3 x = light + (axis * std::cos(alpha) + side * std::sin(alpha)) * distance;
      expect_sane(exact.at(x));
      expect_sane(mesh.at(x));
    }
  }
  expect_bounded_work(exact.counters, 20.0);
  expect_bounded_work(mesh.counters, 1000.0);
}

// Within 0.05 degrees of grazing the exit ray, leaving the sphere almost tangentially, used to
// re-hit the same sphere (the tracer intersects a float copy of the ray), and at 0.01 degrees the
// float intersection missed the sphere altogether. The forward trace now skips a sphere it has
// just left and re-checks refracting spheres in double precision.
TEST(LightPathCases, GrazingPathsCloserThan0_05Degrees) {
  Scene scene = test::one_light_scene({0, 6, 0});
  test::add_glass_sphere(scene, {0, 0, 0}, 1.0, 0.8, 1.5);
  PathQuery exact(scene);
  for (double incidence : {89.98, 89.99, 89.995}) expect_grazing_path_found(exact, incidence);
}

TEST(LightPathCases, TotalInternalReflectionWithLightInsideSphere) {
  // Light inside the glass at 0.8 R: the surface points whose incidence exceeds the critical
  // angle asin(1/1.5) ~ 41.8 degrees send nothing out (a band around 45-80 degrees from the pole
  // nearest the light; at 60 degrees the incidence is ~49 degrees).
  const Vec3 light{0, 0.8, 0};
  const double eta = 1.5;
  Scene scene = test::one_light_scene(light);
  test::add_glass_sphere(scene, {0, 0, 0}, 1.0, 0.8, eta);
  LightPathOptions wavefront_only = grid(64);
  wavefront_only.exact_spheres = false;
  PathQuery exact(scene), wavefront(scene, wavefront_only);

  // Just outside the surface in the middle of the band: no exit ray comes near.
  const double psi = radians(60.0);
  const Vec3 dark = Vec3{std::sin(psi), std::cos(psi), 0} * 1.001;
  ASSERT_EQ(brute_force_path_count(light, {}, 1.0, eta, dark), 0);
  EXPECT_TRUE(exact.at(dark).empty());  // and the straight segment crosses the surface
  EXPECT_TRUE(wavefront.at(dark).empty());

  for (const Vec3& x : {Vec3{0, 3, 0.001}, Vec3{0.5, 3, 0.2}, Vec3{0.3, -3, -0.1},
                        Vec3{2.0, -1.0, 0.5}, Vec3{1.5, 0.3, 0}, Vec3{-0.2, 1.2, 0.1}}) {
    SCOPED_TRACE(testing::Message() << x.x << " " << x.y << " " << x.z);
    const int expected = brute_force_path_count(light, {}, 1.0, eta, x);
    const auto a = exact.at(x), b = wavefront.at(x);
    expect_sane(a);
    expect_sane(b);
    EXPECT_EQ(int(test::refracted_count(a)), expected);
    EXPECT_EQ(int(test::refracted_count(b)), expected);
    for (const LightPath& p : a) {
      EXPECT_EQ(p.refractions, 1);
      EXPECT_NEAR(p.transmittance, 0.8, 1e-12);
      expect_on_exit_ray(light, {}, 1.0, eta, x, p, 1e-6);
      // The exit point's internal incidence is within the critical angle.
      Ray inside;
      forward_trace_through_sphere(light, {}, 1.0, eta, p.emission_direction, &inside);
      const Vec3 exit = inside.at(inside.tmax);
      EXPECT_LT(length(cross(inside.direction, normalize(exit))), 1.0 / eta);
    }
  }
  // A receiver inside the glass sees the light straight, unattenuated.
  const Vec3 in_glass{0.1, -0.5, 0.2};
  const auto inner = exact.at(in_glass);
  ASSERT_EQ(inner.size(), 1u);
  EXPECT_EQ(inner[0].refractions, 0);
  EXPECT_NEAR(inner[0].transmittance, 1.0, 1e-12);
  EXPECT_NEAR(inner[0].focusing * length_squared(in_glass - light), 1.0, 1e-12);
  expect_bounded_work(exact.counters, 20.0);
  expect_bounded_work(wavefront.counters, 1000.0);
}

TEST(LightPathCases, EtaAtToleranceAndEtaFour) {
  const Vec3 light{0, 6, 0};
  const std::vector<Vec3> receivers = {{0.3, -2, 0.1}, {1.5, -1, 0},    {2, -4, 1},
                                       {0.05, -0.9, 1.2}, {0.7, -1.3, -0.4}, {3, -6, 0.2}};
  {
    // 1.0001 is within kStraightEtaTolerance (decimal round-off included): no bending, the
    // straight segment through both crossings.
    Scene scene = test::one_light_scene(light);
    test::add_glass_sphere(scene, {0, 0, 0}, 1.0, 0.8, 1.0001);
    PathQuery q(scene);
    EXPECT_FALSE(q.finder.bends_light());
    const Vec3 x{0.3, -2, 0.1};
    const auto paths = q.at(x);
    ASSERT_EQ(paths.size(), 1u);
    expect_sane(paths);
    EXPECT_EQ(paths[0].refractions, 0);
    EXPECT_NEAR(paths[0].transmittance, 0.64, 1e-12);
    EXPECT_NEAR(paths[0].focusing * length_squared(x - light), 1.0, 1e-12);
  }
  {
    // Just above the tolerance: it bends, barely. The path near the straight one has gain ~1.
    Scene scene = test::one_light_scene(light);
    test::add_glass_sphere(scene, {0, 0, 0}, 1.0, 0.8, 1.0003);
    PathQuery q(scene);
    EXPECT_TRUE(q.finder.bends_light());
    for (const Vec3& x : receivers) {
      SCOPED_TRACE(testing::Message() << x.x << " " << x.y << " " << x.z);
      const auto paths = q.at(x);
      expect_sane(paths);
      const Vec3 straight = normalize(x - light);
      bool near_straight = false;
      for (const LightPath& p : paths) {
        if (p.refractions == 0 || angle_between(p.arrival_direction, straight) > 1e-3) continue;
        near_straight = true;
        EXPECT_NEAR(p.focusing_gain(), 1.0, 0.02);
        EXPECT_NEAR(p.transmittance, 0.64, 1e-12);
      }
      // Receivers in the sphere's shadow get one; grazing rays, bent by up to ~0.05 rad in all,
      // reach further: the count is the brute force's.
      const double miss = length(cross(straight, -light));  // distance of the line from C
      if (miss < 0.9) {
        EXPECT_TRUE(near_straight);
      }
      EXPECT_EQ(int(test::refracted_count(paths)),
                brute_force_path_count(light, {}, 1.0, 1.0003, x));
    }
  }
  {
    // eta 4: the focus lies inside the glass, the exit rays fan out widely.
    const double eta = 4.0;
    Scene scene = test::one_light_scene(light);
    test::add_glass_sphere(scene, {0, 0, 0}, 1.0, 0.8, eta);
    Scene mesh_scene = test::one_light_scene(light);
    test::add_glass_sphere(mesh_scene, {0, 0, 0}, 1.0, 0.8, eta, 64);
    PathQuery q(scene), mesh(mesh_scene, grid(32));
    size_t lit = 0;
    for (const Vec3& x : receivers) {
      SCOPED_TRACE(testing::Message() << x.x << " " << x.y << " " << x.z);
      const auto paths = q.at(x);
      expect_sane(paths);
      EXPECT_EQ(int(test::refracted_count(paths)), brute_force_path_count(light, {}, 1.0, eta, x));
      for (const LightPath& p : paths)
        if (p.refractions) expect_on_exit_ray(light, {}, 1.0, eta, x, p, 1e-6);
      lit += test::refracted_count(paths) > 0;
      expect_sane(mesh.at(x));
    }
    EXPECT_GE(lit, 3u);
    expect_bounded_work(q.counters, 20.0);
    expect_bounded_work(mesh.counters, 1000.0);
  }
}

TEST(LightPathCases, ReceiverOnTheSphereSurface) {
  // Light at 6 R, eta 1.5: the lit cap faces the light out to ~80.4 degrees from its pole, and the
  // rays leave the back within ~19 degrees of the far pole. A receiver on the surface can only
  // be reached by a ray leaving at x itself (a ray that has left a convex body never returns).
  const Vec3 light{0, 6, 0};
  const double eta = 1.5;
  Scene scene = test::one_light_scene(light);
  test::add_glass_sphere(scene, {0, 0, 0}, 1.0, 0.8, eta);
  Scene mesh_scene = test::one_light_scene(light);
  test::add_glass_sphere(mesh_scene, {0, 0, 0}, 1.0, 0.8, eta, 64);
  PathQuery q(scene), mesh(mesh_scene, grid(32));
  for (double psi : {0.0, 0.15, 0.3, 1.0, 1.3}) {
    SCOPED_TRACE(psi);
    // Lit side, facing the light: the straight segment ends on the surface, unattenuated.
    const Vec3 front{std::sin(psi) * 0.6, std::cos(psi), std::sin(psi) * 0.8};
    const auto lit = q.at(front);
    expect_sane(lit);
    ASSERT_EQ(lit.size(), 1u);
    EXPECT_EQ(lit[0].refractions, 0);
    EXPECT_NEAR(lit[0].transmittance, 1.0, 1e-12);
    EXPECT_NEAR(lit[0].focusing * length_squared(front - light), 1.0, 1e-9);
    // Far side: reached through the glass, the exit vertex at x itself.
    const Vec3 back{std::sin(psi) * 0.6, -std::cos(psi), std::sin(psi) * 0.8};
    const auto through = q.at(back);
    expect_sane(through);
    if (psi <= 0.3) {
      EXPECT_GE(test::refracted_count(through), 1u);
    } else {
      EXPECT_TRUE(through.empty());
    }
    for (const LightPath& p : through) {
      EXPECT_EQ(p.refractions, 2);
      EXPECT_NEAR(p.transmittance, 0.64, 1e-12);
      expect_on_exit_ray(light, {}, 1.0, eta, back, p, 1e-6);
      const auto exit =
          forward_trace_through_sphere(light, {}, 1.0, eta, p.emission_direction);
      EXPECT_LT(length(exit->origin - back), 1e-6);
    }
    expect_sane(mesh.at(front));
    expect_sane(mesh.at(back));
  }
}

TEST(LightPathCases, OnAxisReceiverInTheCausticIsSingularAndCapped) {
  const Vec3 light{0, 6, 0};
  const double eta = 1.5, max_angle = std::asin(1.0 / 6.0);
  // Where the ray at 0.6 of the maximum emission angle crosses the axis (between the marginal
  // and the paraxial focus): a ring of paths meets there.
  const double alpha = 0.6 * max_angle;
  const auto exit =
      forward_trace_through_sphere(light, {}, 1.0, eta, {std::sin(alpha), -std::cos(alpha), 0});
  ASSERT_TRUE(exit.has_value());
  const double t = -exit->origin.x / exit->direction.x;
  const Vec3 x{0.0, exit->at(t).y, 0.0};
  ASSERT_LT(x.y, -1.0);
  ASSERT_GT(x.y, -2.0);
  // The axial path's F from the paraxial magnification: rho ~ k alpha on the plane through x.
  const double tiny = 1e-6;
  const auto near_axis =
      forward_trace_through_sphere(light, {}, 1.0, eta, {std::sin(tiny), -std::cos(tiny), 0});
  const double k = std::abs(near_axis->at((x.y - near_axis->origin.y) / near_axis->direction.y).x) /
                   tiny;
  for (double cap : {1000.0, 250.0}) {
    SCOPED_TRACE(cap);
    Scene scene = test::one_light_scene(light);
    test::add_glass_sphere(scene, {0, 0, 0}, 1.0, 0.8, eta);
    LightPathOptions options;
    options.max_focusing_gain = cap;
    PathQuery q(scene, options);
    const auto paths = q.at(x);
    expect_sane(paths);
    size_t singular = 0, axial = 0;
    for (const LightPath& p : paths) {
      ASSERT_EQ(p.refractions, 2);
      expect_on_exit_ray(light, {}, 1.0, eta, x, p, 1e-6);
      if (p.singular) {
        ++singular;
        EXPECT_NEAR(p.focusing, cap / (p.length * p.length), 1e-12 * p.focusing);
        EXPECT_NEAR(p.focusing_gain(), cap, 1e-9 * cap);
        EXPECT_NEAR(angle_between(p.emission_direction, {0, -1, 0}), alpha, 1e-6);
      } else {
        ++axial;
        EXPECT_LT(angle_between(p.emission_direction, {0, -1, 0}), 1e-9);
        EXPECT_NEAR(p.focusing, 1.0 / (k * k), 1e-4 / (k * k));
      }
    }
    EXPECT_EQ(singular, 1u);
    EXPECT_EQ(axial, 1u);
    EXPECT_EQ(q.counters.singular_paths, 1u);
  }
  // The tessellated sphere cannot be exactly singular: finite, capped at most.
  Scene mesh_scene = test::one_light_scene(light);
  test::add_glass_sphere(mesh_scene, {0, 0, 0}, 1.0, 0.8, eta, 64);
  PathQuery mesh(mesh_scene, grid(32));
  const auto paths = mesh.at(x);
  expect_sane(paths);
  for (const LightPath& p : paths) EXPECT_LE(p.focusing_gain(), 1000.0 * (1.0 + 1e-12));
  expect_bounded_work(mesh.counters, 20000.0);  // a ring of seeds meets on the axis
}

TEST(LightPathCases, LightInsideGlassBox) {
  // Light inside a faceted glass cube [-1, 1]^3 (eta 1.5, kt 0.7): one refraction at a flat face,
  // sin(outside angle) = eta sin(inside angle) about the face normal, in one plane.
  const Vec3 light{-0.6, 0.2, 0.1};
  const double eta = 1.5, kt = 0.7;
  Scene scene = test::one_light_scene(light);
  test::add_box(scene, {-1, -1, -1}, {1, 1, 1}, test::add_glass(scene, kt, eta));
  PathQuery q(scene, grid(32));
  ASSERT_TRUE(q.finder.bends_light());
  const Vec3 up{0, 1, 0};
  for (const Vec3& x : {Vec3{0.4, 2, 0.3}, Vec3{-0.6, 3, 0.1}, Vec3{-0.9, 1.8, -0.7},
                        Vec3{0.2, 1.3, 0.9}}) {
    SCOPED_TRACE(testing::Message() << x.x << " " << x.y << " " << x.z);
    const auto paths = q.at(x);
    expect_sane(paths);
    ASSERT_EQ(paths.size(), 1u);
    const LightPath& p = paths[0];
    EXPECT_EQ(p.refractions, 1);
    EXPECT_NEAR(p.transmittance, kt, 1e-12);
    // Snell about the top face.
    const double sin_in = length(cross(p.emission_direction, up));
    const double sin_out = length(cross(p.arrival_direction, up));
    EXPECT_NEAR(sin_out, eta * sin_in, 1e-7);
    EXPECT_LT(std::abs(dot(cross(p.emission_direction, up), p.arrival_direction)), 1e-7);
    // The exit point on the top face, and x on the arrival ray from it.
    const Vec3 exit = light + p.emission_direction * ((1.0 - light.y) / p.emission_direction.y);
    const Vec3 w = x - exit;
    EXPECT_LT(length(w - p.arrival_direction * dot(w, p.arrival_direction)), 1e-6);
    EXPECT_NEAR(p.length, length(exit - light) + length(w), 1e-6);
  }
  // Just above the top face, 1.55 sideways from the light and 0.8 above it: reaching it would
  // need an inside angle of ~63 degrees, beyond the critical ~41.8; no other face can send light
  // back over the top. Nothing reaches it (the straight segment crosses the face too).
  EXPECT_TRUE(q.at({0.95, 1.001, 0.1}).empty());
  // A receiver inside the glass: the straight segment alone.
  const auto inner = q.at({0.5, -0.5, 0.3});
  ASSERT_EQ(inner.size(), 1u);
  EXPECT_EQ(inner[0].refractions, 0);
  EXPECT_NEAR(inner[0].transmittance, 1.0, 1e-12);
  expect_bounded_work(q.counters, 1000.0);
}

// Paths of a sphere of radius s at the origin with the light at (0, 6 s, 0), at s * receivers.
std::vector<std::vector<LightPath>> scaled_paths(double s, int slices,
                                                 const std::vector<Vec3>& receivers) {
  Scene scene = test::one_light_scene({0, 6 * s, 0});
  test::add_glass_sphere(scene, {0, 0, 0}, s, 0.8, 1.5, slices);
  PathQuery q(scene, grid(32));
  std::vector<std::vector<LightPath>> out;
  for (const Vec3& x : receivers) {
    auto paths = q.at(x * s);
    expect_sane(paths);
    std::sort(paths.begin(), paths.end(), [](const LightPath& a, const LightPath& b) {
      return a.focusing_gain() < b.focusing_gain();
    });
    out.push_back(std::move(paths));
  }
  return out;
}

TEST(LightPathCases, ScaleInvariance) {
  // Behind, beside, inside, in front of, and on the surface of the sphere; near and on the axis in
  // the caustic (a singular ring path at (0, -1.5, 0)).
  const std::vector<Vec3> receivers = {{0.3, -2, 0.1},  {1.5, -1, 0},     {2, -4, 1},
                                       {0.05, -1.5, 0.02}, {0.1, -0.3, 0.2}, {0.6, 2, -0.3},
                                       {0, -1, 0},       {0.8, -0.6, 0},  {3, -6, 0.2},
                                       {0.02, -1.7, 0.0},  {0, -1.5, 0},    {0.4, -3, -0.2}};
  for (int slices : {0, 64}) {
    SCOPED_TRACE(slices ? "tessellated sphere" : "exact sphere");
    const auto unit = scaled_paths(1.0, slices, receivers);
    size_t total = 0, singular = 0;
    for (const auto& paths : unit)
      for (const LightPath& p : paths) {
        ++total;
        singular += p.singular;
      }
    EXPECT_GE(total, receivers.size());
    if (!slices) {
      EXPECT_GE(singular, 1u);
    }
    // The mesh's float vertices scale exactly only by powers of two.
    const std::vector<double> scales =
        slices ? std::vector<double>{std::ldexp(1.0, -13), std::ldexp(1.0, 13)}
               : std::vector<double>{1e-4, 1e4};
    for (double s : scales) {
      SCOPED_TRACE(s);
      const auto scaled = scaled_paths(s, slices, receivers);
      for (size_t i = 0; i < receivers.size(); ++i) {
        SCOPED_TRACE(i);
        ASSERT_EQ(scaled[i].size(), unit[i].size());
        for (size_t j = 0; j < unit[i].size(); ++j) {
          const LightPath &a = unit[i][j], &b = scaled[i][j];
          EXPECT_EQ(a.refractions, b.refractions);
          EXPECT_EQ(a.singular, b.singular);
          EXPECT_NEAR(b.focusing_gain(), a.focusing_gain(), 1e-6 * a.focusing_gain());
          EXPECT_NEAR(b.focusing * s * s, a.focusing, 1e-6 * a.focusing);
          EXPECT_NEAR(b.length, a.length * s, 1e-9 * a.length * s);
          EXPECT_NEAR(b.transmittance, a.transmittance, 1e-12);
          EXPECT_LT(length(b.arrival_direction - a.arrival_direction), 1e-7);
        }
      }
    }
  }
}

}  // namespace
}  // namespace lmm
