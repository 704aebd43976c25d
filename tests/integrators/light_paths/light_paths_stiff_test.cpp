// The light-path finder on stiff and extreme inputs, checked against a brute-force fan of rays
// and the exact solver: grazing incidence, total internal reflection, eta near 1 and eta 4,
// receivers on the surface and on the axis, lights inside the glass, very small and very large
// scenes.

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
  const Scene exact_scene = test::one_light_glass_ball(light, eta);
  const Scene mesh_scene = test::one_light_glass_ball(light, eta, 64);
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
  const Scene scene = test::one_light_glass_ball(light, eta);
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
    const Scene scene = test::one_light_glass_ball(light, eta);
    const Scene mesh_scene = test::one_light_glass_ball(light, eta, 64);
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
  const Scene scene = test::one_light_glass_ball(light, eta);
  const Scene mesh_scene = test::one_light_glass_ball(light, eta, 64);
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
    const Scene scene = test::one_light_glass_ball(light, eta);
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
  const Scene mesh_scene = test::one_light_glass_ball(light, eta, 64);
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
