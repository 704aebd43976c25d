// Exact refracted light paths through one sphere (accel/sphere_paths.h), checked against the
// independent forward tracer: re-tracing and Snell's law, a dense forward fan (no path missed),
// finite-difference focusing, flux conservation, the eta -> 1 limit, caustics, stiff cases and
// scale invariance.

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <optional>
#include <random>
#include <vector>

#include "accel/sphere_paths.h"
#include "core/error.h"

namespace lmm {
namespace {

struct Lens {
  Vec3 light;
  Vec3 centre;
  double radius = 1.0;
  double eta = 1.5;
};

bool light_inside(const Lens& s) { return length(s.light - s.centre) < s.radius; }

double scene_size(const Lens& s, const Vec3& x) {
  return std::max({s.radius, length(s.light - s.centre), length(x - s.centre)});
}

std::vector<RefractedPath> solve(const Lens& s, const Vec3& x) {
  std::vector<RefractedPath> out;
  sphere_refracted_paths(s.light, s.centre, s.radius, s.eta, x, out);
  return out;
}

// The re-traced last segment of a path from its emission direction alone: the exit ray, or the
// ray inside the glass when the path ends inside (tmax = chord length).
std::optional<Ray> retraced_last_segment(const Lens& s, const RefractedPath& p) {
  Ray inside;
  inside.tmax = -1.0;
  const auto exit =
      forward_trace_through_sphere(s.light, s.centre, s.radius, s.eta, p.emission_direction, &inside);
  if (p.crossings == 1 && !light_inside(s)) {
    if (inside.tmax < 0.0) return std::nullopt;
    return inside;
  }
  return exit;
}

struct Miss {
  double distance;  // of x from the ray's line
  double along;     // signed distance of x's foot point from the origin
};
Miss miss(const Ray& ray, const Vec3& x) {
  const Vec3 w = x - ray.origin;
  const double along = dot(w, ray.direction);
  return {length(w - ray.direction * along), along};
}

Vec3 tangential(const Vec3& w, const Vec3& n) { return w - n * dot(w, n); }

// Everything a path must satisfy; returns the re-trace miss relative to the scene size.
double check_path(const Lens& s, const Vec3& x, const RefractedPath& p) {
  const double scale = scene_size(s, x);
  EXPECT_TRUE(is_finite(p.entry) && is_finite(p.emission_direction) &&
              is_finite(p.arrival_direction) && std::isfinite(p.length));
  EXPECT_FALSE(std::isnan(p.focusing));
  EXPECT_GT(p.focusing, 0.0);
  EXPECT_EQ(p.singular, std::isinf(p.focusing));
  EXPECT_NEAR(length(p.emission_direction), 1.0, 1e-12);
  EXPECT_NEAR(length(p.arrival_direction), 1.0, 1e-12);
  EXPECT_NEAR(length(p.entry - s.centre), s.radius, 1e-12 * s.radius);
  if (p.has_exit) {
    EXPECT_NEAR(length(p.exit - s.centre), s.radius, 1e-12 * s.radius);
    EXPECT_EQ(p.crossings, 2);
  } else {
    EXPECT_EQ(p.crossings, 1);
  }
  const Vec3 last = p.has_exit ? p.exit : p.entry;

  // Re-trace from the light with the emission direction alone.
  const auto segment = retraced_last_segment(s, p);
  EXPECT_TRUE(segment.has_value());
  if (!segment) return 1.0;
  const Miss m = miss(*segment, x);
  EXPECT_LE(m.distance, 1e-6 * scale);
  EXPECT_GE(m.along, -1e-6 * scale);
  EXPECT_LE(length(segment->origin - last), 1e-6 * scale);

  // Snell at every vertex, vector form: the tangential components satisfy t_out = eta t_in (which
  // also says they point the same way), and both directions cross the surface (transmission).
  const double eta = s.eta;
  if (!light_inside(s)) {
    const Vec3 n1 = normalize(p.entry - s.centre);
    const Vec3 wi = p.emission_direction;
    const bool chord = p.has_exit && length(p.exit - p.entry) > 1e-6 * s.radius;
    if (chord || !p.has_exit) {
      const Vec3 wt = p.has_exit ? normalize(p.exit - p.entry) : p.arrival_direction;
      EXPECT_LE(dot(wi, n1), 1e-12);
      EXPECT_LE(dot(wt, n1), 1e-12);
      EXPECT_LE(length(tangential(wi, n1) - tangential(wt, n1) * eta), 1e-9);
      if (p.has_exit) {
        const Vec3 n2 = normalize(p.exit - s.centre);
        const Vec3 wo = p.arrival_direction;
        EXPECT_GE(dot(wt, n2), -1e-12);
        EXPECT_GE(dot(wo, n2), -1e-12);
        EXPECT_LE(length(tangential(wt, n2) * eta - tangential(wo, n2)), 1e-9);
      }
    }
  } else {
    const Vec3 n = normalize(p.entry - s.centre);
    const Vec3 wt = p.emission_direction, wo = p.arrival_direction;
    EXPECT_GE(dot(wt, n), -1e-12);
    EXPECT_GE(dot(wo, n), -1e-12);
    EXPECT_LE(length(tangential(wt, n) * eta - tangential(wo, n)), 1e-9);
  }

  // Length and arrival direction agree with the vertices.
  double sum = length(p.entry - s.light) + length(x - last);
  if (p.has_exit) sum += length(p.exit - p.entry);
  EXPECT_NEAR(p.length, sum, 1e-9 * scale);
  if (length(x - last) > 1e-6 * scale) {
    EXPECT_LE(length(normalize(x - last) - p.arrival_direction), 1e-6);
  }
  return m.distance / scale;
}

Vec3 random_unit(std::mt19937_64& rng) {
  std::normal_distribution<double> n;
  return normalize(Vec3{n(rng), n(rng), n(rng)});
}

// A sphere somewhere in [-1, 1]^3 with radius 0.5-1 and a light outside it at 1.02-20 radii.
Lens random_lens(std::mt19937_64& rng, double eta) {
  std::uniform_real_distribution<double> u(-1.0, 1.0), r(0.5, 1.0), d(1.02, 20.0);
  Lens s;
  s.centre = {u(rng), u(rng), u(rng)};
  s.radius = r(rng);
  s.light = s.centre + random_unit(rng) * (s.radius * d(rng));
  s.eta = eta;
  return s;
}

// A receiver within 5 radii of the centre; one in five inside the glass.
Vec3 random_receiver(std::mt19937_64& rng, const Lens& s) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const bool inside = u(rng) < 0.2;
  const double r = inside ? s.radius * std::cbrt(u(rng)) : s.radius * (1.0 + 4.0 * u(rng));
  return s.centre + random_unit(rng) * r;
}

const double kEtas[] = {1.5, 1.33, 2.4, 4.0, 0.75, 0.5};

TEST(SpherePaths, ForwardTraceOracleBendsLikeSnell) {
  const Vec3 light{5, 0, 0}, centre{0, 0, 0};
  // The axial ray goes straight through.
  const auto axial = forward_trace_through_sphere(light, centre, 1.0, 1.5, {-1, 0, 0});
  ASSERT_TRUE(axial);
  EXPECT_NEAR(length(axial->origin - Vec3{-1, 0, 0}), 0.0, 1e-15);
  EXPECT_NEAR(length(axial->direction - Vec3{-1, 0, 0}), 0.0, 1e-15);
  // eta = 1: no bending at all.
  const Vec3 dir = normalize(Vec3{-5, 0.3, 0.1});
  const auto straight = forward_trace_through_sphere(light, centre, 1.0, 1.0, dir);
  ASSERT_TRUE(straight);
  EXPECT_NEAR(length(straight->direction - dir), 0.0, 1e-14);
  // Misses, and a bubble reflecting near-grazing rays.
  EXPECT_FALSE(forward_trace_through_sphere(light, centre, 1.0, 1.5, {0, 1, 0}));
  EXPECT_FALSE(forward_trace_through_sphere(light, centre, 1.0, 1.5, {1, 0, 0}));
  const Vec3 grazing = normalize(Vec3{-std::sqrt(24.0), 0.999, 0});
  EXPECT_FALSE(forward_trace_through_sphere(light, centre, 1.0, 0.75, grazing));
  EXPECT_TRUE(forward_trace_through_sphere(light, centre, 1.0, 1.5, grazing));
  // A light inside glass: rays beyond the critical angle stay in.
  EXPECT_FALSE(forward_trace_through_sphere({0.9, 0, 0}, centre, 1.0, 1.5, {0, 1, 0}));
  EXPECT_TRUE(forward_trace_through_sphere({0.9, 0, 0}, centre, 1.0, 1.5, {1, 0.2, 0}));
}

TEST(SpherePaths, RandomPathsRetraceThroughXAndObeySnell) {
  std::mt19937_64 rng(7);
  double worst = 0.0;
  size_t paths = 0, multiple = 0;
  for (double eta : kEtas) {
    for (int k = 0; k < 1200; ++k) {
      const Lens s = random_lens(rng, eta);
      const Vec3 x = random_receiver(rng, s);
      const auto found = solve(s, x);
      multiple += found.size() > 1;
      for (const auto& p : found) {
        worst = std::max(worst, check_path(s, x, p));
        ++paths;
      }
    }
  }
  std::printf("[ retrace  ] %zu paths, %zu receivers with several, worst miss %.2e of the scene\n",
              paths, multiple, worst);
  EXPECT_GT(paths, 4000u);
  EXPECT_GT(multiple, 10u);
  EXPECT_LT(worst, 1e-8);
}

TEST(SpherePaths, LightInsideTheGlassRetracesAndObeysSnell) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  double worst = 0.0;
  size_t paths = 0;
  for (double eta : {1.5, 2.4, 0.75}) {
    for (int k = 0; k < 800; ++k) {
      Lens s{{}, {0.3, -0.2, 0.1}, 0.8, eta};
      s.light = s.centre + random_unit(rng) * (s.radius * 0.98 * u(rng));
      const Vec3 x = s.centre + random_unit(rng) * (s.radius * (1.0 + 4.0 * u(rng)));
      const auto found = solve(s, x);
      for (const auto& p : found) {
        worst = std::max(worst, check_path(s, x, p));
        EXPECT_FALSE(p.has_exit);
        ++paths;
      }
      // Both inside: nothing is crossed, so this is not a refracted path.
      EXPECT_TRUE(solve(s, s.centre + random_unit(rng) * (0.9 * s.radius)).empty());
    }
  }
  std::printf("[ inside   ] %zu paths, worst miss %.2e\n", paths, worst);
  EXPECT_GT(paths, 1500u);
  EXPECT_LT(worst, 1e-8);
}

// Roots of the signed distance of x from the fan's exit rays, between neighbouring rays that
// both reach x's side: every one is a path the solver must have found.
struct Fan {
  std::vector<double> angle;  // in-plane emission angle from the direction light -> centre
  std::vector<Ray> last;      // exit ray (or ray inside the glass), origin < 0 tmax when lost
};

Fan forward_fan(const Lens& s, const Vec3& a, const Vec3& e, int count, bool inside_rays) {
  Fan fan;
  const double d = length(s.light - s.centre);
  for (int k = 0; k <= count; ++k) {
    // Uniform in the incidence angle (dense near grazing) or, for a light inside, all around.
    const double q = -kPi / 2 + kPi * (k + 0.5) / (count + 1);
    const double angle = light_inside(s) ? 2.0 * q : std::asin(s.radius * std::sin(q) / d);
    const Vec3 w = -a * std::cos(angle) + e * std::sin(angle);
    Ray inside;
    inside.tmax = -1.0;
    const auto exit = forward_trace_through_sphere(s.light, s.centre, s.radius, s.eta, w, &inside);
    Ray last;
    last.tmax = -1.0;
    if (inside_rays && inside.tmax >= 0.0) last = inside;
    if (!inside_rays && exit) {
      last = *exit;
      last.tmax = 1.0;
    }
    fan.angle.push_back(angle);
    fan.last.push_back(last);
  }
  return fan;
}

struct FanComparison {
  size_t fan_roots = 0, missed = 0, solver_paths = 0, solver_only = 0;
};

void compare_with_fan(const Lens& s, const Fan& fan, const Vec3& a, const Vec3& e, const Vec3& x,
                      FanComparison& result) {
  const Vec3 normal = cross(a, e);
  const auto found = solve(s, x);
  result.solver_paths += found.size();
  std::vector<double> solver_angles;
  for (const auto& p : found) {
    const Vec3 w = p.emission_direction;
    solver_angles.push_back(std::atan2(dot(w, e), -dot(w, a)));
  }
  std::vector<bool> matched(found.size(), false);
  for (size_t k = 0; k + 1 < fan.angle.size(); ++k) {
    const Ray& r0 = fan.last[k];
    const Ray& r1 = fan.last[k + 1];
    if (r0.tmax < 0.0 || r1.tmax < 0.0) continue;
    const double d0 = dot(cross(r0.direction, x - r0.origin), normal);
    const double d1 = dot(cross(r1.direction, x - r1.origin), normal);
    if (!((d0 < 0.0 && d1 > 0.0) || (d0 > 0.0 && d1 < 0.0))) continue;
    if (dot(r0.direction, x - r0.origin) <= 0.0 || dot(r1.direction, x - r1.origin) <= 0.0)
      continue;
    ++result.fan_roots;
    const double lo = std::min(fan.angle[k], fan.angle[k + 1]);
    const double hi = std::max(fan.angle[k], fan.angle[k + 1]);
    bool hit = false;
    for (size_t j = 0; j < found.size() && !hit; ++j) {
      if (!matched[j] && solver_angles[j] >= lo - 1e-12 && solver_angles[j] <= hi + 1e-12) {
        matched[j] = hit = true;
      }
    }
    if (!hit) {
      ++result.missed;
      std::printf("  missed: x = (%.6f %.6f %.6f), fan angle %.9f\n", x.x, x.y, x.z, lo);
    }
  }
  // Paths the fan did not resolve (a root pair closer than the fan's spacing, next to a fold)
  // must still be genuine.
  for (size_t j = 0; j < found.size(); ++j) {
    if (matched[j]) continue;
    ++result.solver_only;
    check_path(s, x, found[j]);
    std::printf("  not in the fan: x = (%.6f %.6f %.6f), emission angle %.9f, F %.3g\n", x.x, x.y,
                x.z, solver_angles[j], found[j].focusing);
  }
}

TEST(SpherePaths, NoPathMissedAgainstADenseForwardFan) {
  struct Case {
    Lens setup;
    const char* name;
  };
  const Case cases[] = {
      {{{1000, 0, 0}, {0, 0, 0}, 1.0, 1.5}, "glass, distant light"},
      {{{2.5, 0, 0}, {0, 0, 0}, 1.0, 1.5}, "glass, near light"},
      {{{1.05, 0, 0}, {0, 0, 0}, 1.0, 1.33}, "water, light at the surface"},
      {{{6, 0, 0}, {0, 0, 0}, 1.0, 2.4}, "diamond"},
      {{{6, 0, 0}, {0, 0, 0}, 1.0, 4.0}, "eta 4"},
      {{{4, 0, 0}, {0, 0, 0}, 1.0, 0.75}, "bubble"},
      {{{0.6, 0, 0}, {0, 0, 0}, 1.0, 1.5}, "light inside glass"},
  };
  FanComparison total;
  for (const Case& c : cases) {
    const Lens& s = c.setup;
    const Vec3 a = normalize(s.light - s.centre), e{0, 1, 0};
    const Fan exit_fan = forward_fan(s, a, e, 40000, false);
    const Fan inside_fan = forward_fan(s, a, e, 40000, true);
    FanComparison result;
    // A meridional grid around the sphere, with a finer patch over the focal region behind it.
    std::vector<Vec3> receivers;
    for (int i = 0; i <= 36; ++i)
      for (int j = 0; j <= 20; ++j)
        receivers.push_back(s.centre + a * (3.0 - 0.25 * i) + e * (0.013 + 0.2 * j));
    for (int i = 0; i <= 40; ++i)
      for (int j = 0; j <= 10; ++j)
        receivers.push_back(s.centre - a * (0.8 + 0.05 * i) + e * (0.0007 + 0.012 * j));
    for (const Vec3& x : receivers) {
      const bool inside = length(x - s.centre) < s.radius;
      compare_with_fan(s, inside && !light_inside(s) ? inside_fan : exit_fan, a, e, x, result);
    }
    std::printf("[ fan      ] %-28s %5zu fan roots, %zu missed; %5zu paths, %zu not in the fan\n",
                c.name, result.fan_roots, result.missed, result.solver_paths, result.solver_only);
    EXPECT_EQ(result.missed, 0u) << c.name;
    EXPECT_GT(result.fan_roots, 500u) << c.name;
    total.fan_roots += result.fan_roots;
    total.missed += result.missed;
  }
  EXPECT_EQ(total.missed, 0u);
}

TEST(SpherePaths, PathCountsAroundAGlassBall) {
  // Distant light on +x: paraxial focus at n R / (2 (n - 1)) = 1.5 R behind the centre, the
  // marginal focus at the rear surface; the aberration cusp lies between them near the axis.
  const Lens s{{1000, 0, 0}, {0, 0, 0}, 1.0, 1.5};
  const double paraxial = s.eta * s.radius / (2.0 * (s.eta - 1.0));
  for (double xa : {-1.05, -1.15, -1.25, -1.35, -1.45})
    EXPECT_EQ(solve(s, {xa, 1e-3, 0}).size(), 3u) << xa;
  EXPECT_EQ(solve(s, {-paraxial - 0.1, 1e-3, 0}).size(), 1u);  // beyond the paraxial focus
  for (const Vec3& x : {Vec3{-4, 0.3, 0}, Vec3{-3, -0.5, 0.5}, Vec3{-2, 0, 0.9}, Vec3{-10, 1, 2}})
    EXPECT_EQ(solve(s, x).size(), 1u);  // typical behind
  for (const Vec3& x : {Vec3{0, 3, 0}, Vec3{0.5, 0, 2}, Vec3{-0.3, 2.5, 0}})
    EXPECT_EQ(solve(s, x).size(), 0u);  // beside, outside the refracted light
  for (const Vec3& x : {Vec3{3, 0.2, 0}, Vec3{1.5, 0, 0}, Vec3{1.2, 0.5, 0.5}})
    EXPECT_EQ(solve(s, x).size(), 0u);  // in front
  // In the glass next to the rear surface, off the cusp, two internal rays cross; just outside,
  // the same two paths (a thin two-path layer on the rear surface).
  const Vec3 rear = normalize(Vec3{-std::sqrt(1.0 - 0.17 * 0.17), 0.17, 0});
  const auto in = solve(s, rear * (1.0 - 1e-4));
  const auto out = solve(s, rear * (1.0 + 1e-4));
  ASSERT_EQ(in.size(), 2u);
  ASSERT_EQ(out.size(), 2u);
  for (size_t k = 0; k < 2; ++k) {
    EXPECT_EQ(in[k].crossings, 1);
    EXPECT_EQ(out[k].crossings, 2);
    EXPECT_LE(length(in[k].emission_direction - out[k].emission_direction), 1e-3);
  }
}

TEST(SpherePaths, BubbleHasAtMostOnePath) {
  std::mt19937_64 rng(3);
  size_t one = 0;
  for (double eta : {0.75, 0.5, 0.9}) {
    for (int k = 0; k < 1500; ++k) {
      const Lens s = random_lens(rng, eta);
      const Vec3 x = random_receiver(rng, s);
      const auto found = solve(s, x);
      EXPECT_LE(found.size(), 1u);
      one += found.size();
    }
  }
  EXPECT_GT(one, 1500u);
}

TEST(SpherePaths, EtaWithin1e4OfOneIsTheStraightSegment) {
  const Vec3 light{4, 0.2, 0.1}, centre{0, 0, 0};
  for (double eta : {1.0001, 1.0 + 1e-9, 1.0 - 1e-9, 0.9999}) {
    for (const Vec3& x : {Vec3{-3, 0.3, -0.2}, Vec3{0.2, 0.1, 0.3}}) {
      std::vector<RefractedPath> out;
      sphere_refracted_paths(light, centre, 1.0, eta, x, out);
      ASSERT_EQ(out.size(), 1u) << eta;
      const RefractedPath& p = out[0];
      const double r = length(x - light);
      EXPECT_LE(length(p.arrival_direction - (x - light) / r), 1e-12);
      EXPECT_NEAR(p.length, r, 1e-12 * r);
      EXPECT_NEAR(p.focusing, 1.0 / (r * r), 1e-12 / (r * r));
      EXPECT_EQ(p.crossings, length(x - centre) < 1.0 ? 1 : 2);
      EXPECT_NEAR(length(p.entry - centre), 1.0, 1e-12);
    }
  }
}

TEST(SpherePaths, EtaJustAboveTheThresholdIsNearlyStraight) {
  // 1.0002 goes through the solver: the result must join the straight segment continuously.
  const Lens s{{4, 0.2, 0.1}, {0, 0, 0}, 1.0, 1.0002};
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int k = 0; k < 200; ++k) {
    // Behind the sphere within 0.5 R of the axis (away from the near-grazing family at the
    // shadow edge), or inside it.
    const Vec3 a = normalize(s.light - s.centre);
    Vec3 e, b;
    orthonormal_basis(a, e, b);
    const bool inside = k % 2 == 0;
    const Vec3 x = inside ? s.centre + (a * u(rng) + e * u(rng) + b * u(rng)) * 0.55
                          : s.centre - a * (2.0 + u(rng)) + (e * u(rng) + b * u(rng)) * 0.35;
    const auto found = solve(s, x);
    ASSERT_EQ(found.size(), 1u);
    const RefractedPath& p = found[0];
    const double r = length(x - s.light);
    EXPECT_LE(length(p.arrival_direction - (x - s.light) / r), 1e-3);
    EXPECT_NEAR(p.length, r, 1e-3 * r);
    EXPECT_NEAR(p.focusing * r * r, 1.0, 0.01);
    check_path(s, x, p);
  }
  // F -> 1/r^2 as eta -> 1, linearly in eta - 1 (the formula's eta = 1 limit), behind and inside.
  for (const Vec3& x : {Vec3{-3, 0.3, 0.2}, Vec3{-0.5, 0.2, 0}}) {
    std::vector<double> deviation;
    for (double step : {2e-4, 2e-3, 2e-2}) {
      const auto found = solve({s.light, s.centre, s.radius, 1.0 + step}, x);
      ASSERT_EQ(found.size(), 1u);
      const double r = length(x - s.light);
      deviation.push_back(std::abs(found[0].focusing * r * r - 1.0));
    }
    EXPECT_NEAR(deviation[1] / deviation[0], 10.0, 1.0);
    EXPECT_NEAR(deviation[2] / deviation[1], 10.0, 2.0);
  }
}

// F by finite differences: perturb the emission direction in two directions, trace forward, and
// measure the area the rays spread over on the plane through x perpendicular to the arriving ray.
double finite_difference_focusing(const Lens& s, const RefractedPath& p, const Vec3& x,
                                  double step) {
  Vec3 t1, t2;
  orthonormal_basis(p.emission_direction, t1, t2);
  const Vec3 a = p.arrival_direction;
  auto hit = [&](const Vec3& w) -> std::optional<Vec3> {
    RefractedPath q = p;
    q.emission_direction = normalize(w);
    const auto seg = retraced_last_segment(s, q);
    if (!seg) return std::nullopt;
    const double denom = dot(seg->direction, a);
    return seg->origin + seg->direction * (dot(x - seg->origin, a) / denom);
  };
  const Vec3 w = p.emission_direction;
  const auto p1 = hit(w + t1 * step), m1 = hit(w - t1 * step);
  const auto p2 = hit(w + t2 * step), m2 = hit(w - t2 * step);
  if (!p1 || !m1 || !p2 || !m2) return -1.0;
  // Angular step atan(step) per side; the Jacobian columns are per radian.
  const double angle = 2.0 * std::atan(step);
  const Vec3 j1 = (*p1 - *m1) / angle, j2 = (*p2 - *m2) / angle;
  return 1.0 / length(cross(j1, j2));
}

TEST(SpherePaths, FocusingMatchesFiniteDifferences) {
  std::mt19937_64 rng(13);
  size_t compared = 0;
  double worst = 0.0;
  for (double eta : {1.5, 1.33, 2.4, 4.0, 0.75}) {
    for (int k = 0; k < 400; ++k) {
      Lens s = random_lens(rng, eta);
      if (k % 5 == 0) {  // some lights inside the glass
        std::uniform_real_distribution<double> u(0.0, 0.95);
        s.light = s.centre + random_unit(rng) * (s.radius * u(rng));
      }
      const Vec3 x = random_receiver(rng, s);
      for (const auto& p : solve(s, x)) {
        if (p.singular) continue;
        const double f1 = finite_difference_focusing(s, p, x, 1e-6);
        const double f2 = finite_difference_focusing(s, p, x, 2e-6);
        // Skip where the difference quotient itself is unreliable (next to a fold or grazing).
        if (!(f1 > 0.0 && f2 > 0.0) || std::abs(f1 - f2) > 1e-3 * f1) continue;
        const double rel = std::abs(p.focusing - f1) / f1;
        worst = std::max(worst, rel);
        EXPECT_LT(rel, 0.01) << "eta " << eta << " F " << p.focusing << " fd " << f1;
        ++compared;
      }
    }
  }
  std::printf("[ focusing ] %zu paths, worst relative difference from finite differences %.2e\n",
              compared, worst);
  EXPECT_GT(compared, 1000u);
}

// The integral over [a, b] of g(q) = sum over the paths at receiver q of F |cos| dA/dq. At folds
// the path count changes and F diverges like 1/sqrt(distance): integrable, but sampling g on a
// grid converges slowly and erratically there (a sample next to a fold weighs a near-infinite F).
// So the folds are located by bisection on the count between coarse samples, and each piece
// between them is integrated in u, q = lo + (hi - lo) (1 - cos(pi u)) / 2, which absorbs the
// square-root end singularities, with the midpoint rule: the exact average over each cell.
struct Sampled {
  size_t count;
  double value;
};
template <class G>
double integrate_across_folds(G&& g, double a, double b, int coarse, int per_piece) {
  std::vector<double> cuts{a};
  double previous_q = a + (b - a) * 0.5 / coarse;
  size_t previous = g(previous_q).count;
  for (int i = 1; i < coarse; ++i) {
    const double q = a + (b - a) * (i + 0.5) / coarse;
    const size_t count = g(q).count;
    if (count != previous) {
      double lo = previous_q, hi = q;
      for (int k = 0; k < 60; ++k) {
        const double mid = 0.5 * (lo + hi);
        (g(mid).count == previous ? lo : hi) = mid;
      }
      cuts.push_back(0.5 * (lo + hi));
    }
    previous = count;
    previous_q = q;
  }
  cuts.push_back(b);
  double sum = 0.0;
  for (size_t k = 0; k + 1 < cuts.size(); ++k) {
    const double lo = cuts[k], hi = cuts[k + 1];
    for (int j = 0; j < per_piece; ++j) {
      const double u = (j + 0.5) / per_piece;
      const double q = lo + (hi - lo) * 0.5 * (1.0 - std::cos(kPi * u));
      const double dq_du = (hi - lo) * 0.5 * kPi * std::sin(kPi * u);
      sum += g(q).value * dq_du / per_piece;
    }
  }
  return sum;
}

// Sum of F |cos| dA over a receiver sphere of radius rr around the centre, which every
// transmitted ray crosses exactly once. The set-up is symmetric about the axis, so the sphere is
// integrated over the polar angle, in bands of 2 pi rr^2 sin(theta) d theta.
double flux_through_receiver_sphere(const Lens& s, double rr) {
  const SphereLightPaths solver(s.light, s.centre, s.radius, s.eta);
  const Vec3 a = normalize(s.light - s.centre), e{0, 0, 1};
  std::vector<RefractedPath> out;
  auto g = [&](double theta) {
    const Vec3 normal = a * std::cos(theta) + e * std::sin(theta);
    out.clear();
    solver.paths(s.centre + normal * rr, out);
    double value = 0.0;
    // Singular (infinite F) only where the bisection lands on a fold, whose value is not used.
    for (const auto& p : out)
      if (!p.singular) value += p.focusing * std::abs(dot(p.arrival_direction, normal));
    return Sampled{out.size(), value * 2.0 * kPi * rr * rr * std::sin(theta)};
  };
  return integrate_across_folds(g, 0.0, kPi, 3000, 1000);
}

TEST(SpherePaths, FluxThroughAReceiverSphereIsTheTransmittedSolidAngle) {
  for (double eta : {1.5, 2.4, 4.0}) {
    for (double d : {1.5, 4.0, 50.0}) {
      const Lens s{{d, 0, 0}, {0, 0, 0}, 1.0, eta};
      const double expected = 2.0 * kPi * (1.0 - std::sqrt(1.0 - 1.0 / (d * d)));
      const double flux = flux_through_receiver_sphere(s, 20.0);
      EXPECT_NEAR(flux / expected, 1.0, 0.01) << "eta " << eta << " d " << d;
      std::printf("[ flux     ] eta %.2f d %5.1f: %.6f of the subtended solid angle\n", eta, d,
                  flux / expected);
    }
  }
  // A bubble transmits only the rays inside the critical angle: sin t < eta, sin gamma = sin t / d.
  {
    const double eta = 0.75, d = 3.0;
    const Lens s{{d, 0, 0}, {0, 0, 0}, 1.0, eta};
    const double expected = 2.0 * kPi * (1.0 - std::sqrt(1.0 - eta * eta / (d * d)));
    const double flux = flux_through_receiver_sphere(s, 20.0);
    EXPECT_NEAR(flux / expected, 1.0, 0.01);
    std::printf("[ flux     ] bubble: %.6f of the transmitted solid angle\n", flux / expected);
  }
  // A light inside glass: beyond the critical angle |sin omega| > 1 / (eta d) nothing leaves.
  for (double d : {0.5, 0.9}) {
    const double eta = 1.5;
    const Lens s{{d, 0, 0}, {0, 0, 0}, 1.0, eta};
    const double sin_c = std::min(1.0, 1.0 / (eta * d));
    const double expected = 2.0 * 2.0 * kPi * (1.0 - std::sqrt(1.0 - sin_c * sin_c));
    const double flux = flux_through_receiver_sphere(s, 20.0);
    EXPECT_NEAR(flux / expected, 1.0, 0.01);
    std::printf("[ flux     ] light inside at %.1f R: %.6f of the transmitted solid angle\n", d,
                flux / expected);
  }
}

TEST(SpherePaths, FluxThroughAPlaneBehindTheBallIsTheSubtendedSolidAngle) {
  // Light at 2 R: every transmitted ray leaves at most 66 degrees off the axis and crosses the
  // plane 3 R behind the centre within 8 R of the axis (checked with the forward tracer). The
  // plane cuts the fold caustic of the focal cusp (paraxial image 6 R behind the centre). A polar
  // grid on the plane: 8 azimuths (8 meridional planes) times the radial integral across folds.
  const Lens s{{2, 0, 0}, {0, 0, 0}, 1.0, 1.5};
  const double plane = -3.0, half_width = 8.0;
  for (int k = 0; k <= 2000; ++k) {
    const double t = kPi / 2 * k / 2000.0;
    const double g = std::asin(std::sin(t) / 2.0);
    const auto ray = forward_trace_through_sphere(s.light, s.centre, s.radius, s.eta,
                                                  {-std::cos(g), std::sin(g), 0});
    ASSERT_TRUE(ray);
    ASSERT_LT(ray->direction.x, 0.0);
    const double reach = (plane - ray->origin.x) / ray->direction.x;
    ASSERT_LT(std::abs(ray->origin.y + ray->direction.y * reach), half_width);
  }
  const SphereLightPaths solver(s.light, s.centre, s.radius, s.eta);
  const int azimuths = 8;
  std::vector<RefractedPath> out;
  double flux = 0.0;
  size_t folds_seen = 0;
  for (int j = 0; j < azimuths; ++j) {
    const double phi = 2.0 * kPi * (j + 0.5) / azimuths;
    auto g = [&](double r) {
      out.clear();
      solver.paths({plane, r * std::cos(phi), r * std::sin(phi)}, out);
      double value = 0.0;
      for (const auto& p : out)
        if (!p.singular) value += p.focusing * std::abs(p.arrival_direction.x);
      folds_seen += out.size() == 3;
      return Sampled{out.size(), value * r};
    };
    flux += integrate_across_folds(g, 0.0, half_width, 2000, 1000) * 2.0 * kPi / azimuths;
  }
  const double expected = 2.0 * kPi * (1.0 - std::sqrt(1.0 - 0.25));
  std::printf("[ flux     ] plane behind the ball: %.6f of the subtended solid angle\n",
              flux / expected);
  EXPECT_GT(folds_seen, 100u);  // the grid did cross the three-path region
  EXPECT_NEAR(flux / expected, 1.0, 0.01);
}

TEST(SpherePaths, OnTheAxisARingOfPathsIsOneSingularPath) {
  const Lens s{{1000, 0, 0}, {0, 0, 0}, 1.0, 1.5};
  // Inside the cusp: the axial path (finite F) and the ring.
  const Vec3 x{-1.2, 0, 0};
  const auto found = solve(s, x);
  ASSERT_EQ(found.size(), 2u);
  const RefractedPath* axial = nullptr;
  const RefractedPath* ring = nullptr;
  for (const auto& p : found) (p.singular ? ring : axial) = &p;
  ASSERT_TRUE(axial && ring);
  EXPECT_TRUE(std::isinf(ring->focusing));
  check_path(s, x, *axial);
  check_path(s, x, *ring);
  EXPECT_LE(length(axial->arrival_direction - Vec3{-1, 0, 0}), 1e-15);
  // The axial F is the limit of the off-axis one; the two ring paths off the axis have F ~ 1/rho.
  for (double rho : {1e-6, 1e-9}) {
    const auto near = solve(s, {-1.2, rho, 0});
    ASSERT_EQ(near.size(), 3u);
    int large = 0;
    for (const auto& p : near) {
      EXPECT_FALSE(p.singular);
      if (std::abs(p.focusing / axial->focusing - 1.0) < 1e-4) continue;
      EXPECT_GT(p.focusing, 1e3 * axial->focusing);
      ++large;
    }
    EXPECT_EQ(large, 2);
  }
  // Beyond the paraxial focus only the axial path; in front of the sphere none.
  const auto beyond = solve(s, {-3, 0, 0});
  ASSERT_EQ(beyond.size(), 1u);
  EXPECT_FALSE(beyond[0].singular);
  EXPECT_TRUE(solve(s, {3, 0, 0}).empty());
  // Inside the glass on the axis, and at the centre.
  for (const Vec3& xi : {Vec3{-0.5, 0, 0}, Vec3{0, 0, 0}}) {
    const auto in = solve(s, xi);
    ASSERT_GE(in.size(), 1u);
    for (const auto& p : in) check_path(s, xi, p);
  }
}

TEST(SpherePaths, FoldCausticFocusingDivergesIntegrably) {
  // Along rho = 0.1 behind a glass ball the cusp's fold is crossed: 1 path on one side, 3 on the
  // other, two of which merge at the fold with F ~ 1/sqrt(distance).
  const Lens s{{1000, 0, 0}, {0, 0, 0}, 1.0, 1.5};
  auto count = [&](double xa) { return solve(s, {xa, 0.1, 0}).size(); };
  double three = -1.1, one = -1.6;
  ASSERT_EQ(count(three), 3u);
  ASSERT_EQ(count(one), 1u);
  for (int i = 0; i < 200 && std::abs(three - one) > 1e-15 * std::abs(one); ++i) {
    const double mid = 0.5 * (three + one);
    const size_t c = count(mid);
    (c >= 2 ? three : one) = mid;
  }
  // Approaching the fold: the merging pair's F times sqrt(distance) tends to a constant.
  std::vector<double> scaled;
  for (double delta : {1e-4, 1e-6, 1e-8}) {
    const auto found = solve(s, {three + (three < one ? -delta : delta), 0.1, 0});
    ASSERT_EQ(found.size(), 3u);
    double largest = 0.0;
    for (const auto& p : found) {
      check_path(s, {three + (three < one ? -delta : delta), 0.1, 0}, p);
      largest = std::max(largest, p.focusing);
    }
    scaled.push_back(largest * std::sqrt(delta));
  }
  EXPECT_NEAR(scaled[1] / scaled[0], 1.0, 0.05);
  EXPECT_NEAR(scaled[2] / scaled[1], 1.0, 0.05);
  // At the fold itself: finite or flagged, never NaN.
  for (double xa : {three, one}) {
    for (const auto& p : solve(s, {xa, 0.1, 0})) {
      EXPECT_FALSE(std::isnan(p.focusing));
      EXPECT_EQ(p.singular, std::isinf(p.focusing));
    }
  }
}

TEST(SpherePaths, StiffCasesStayFiniteAndFast) {
  const auto start = std::chrono::steady_clock::now();
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  size_t paths = 0;
  auto run = [&](const Lens& s, const Vec3& x) {
    char where[256];
    std::snprintf(where, sizeof where, "light (%.17g %.17g %.17g) R %.17g eta %.17g x (%.17g %.17g %.17g)",
                  s.light.x, s.light.y, s.light.z, s.radius, s.eta, x.x, x.y, x.z);
    SCOPED_TRACE(where);
    const auto found = solve(s, x);
    EXPECT_LE(found.size(), 6u);
    for (const auto& p : found) {
      EXPECT_TRUE(is_finite(p.entry) && is_finite(p.exit) && is_finite(p.arrival_direction) &&
                  is_finite(p.emission_direction) && std::isfinite(p.length));
      EXPECT_FALSE(std::isnan(p.focusing));
      EXPECT_EQ(p.singular, std::isinf(p.focusing));
      // The straight segment (eta within 1e-4 of 1) obeys Snell only to O(eta - 1).
      if (!p.singular && std::abs(s.eta - 1.0) > kStraightEtaTolerance) check_path(s, x, p);
      ++paths;
    }
  };
  const Vec3 c{0, 0, 0};
  for (double eta : {1.5, 1.0001, 1.0002, 4.0, 0.75, 0.999, 2.4}) {
    const Lens s{{5, 0, 0}, c, 1.0, eta};
    // Grazing: receivers along the shadow edge of the limb, behind and beside.
    for (double xa : {-0.5, -1.0, -3.0, 0.0})
      for (double dr : {0.0, 1e-12, 1e-6, -1e-6, 1e-3}) run(s, {xa, 1.0 + dr, 0});
    // On the surface (and just off it), everywhere around.
    for (int k = 0; k < 50; ++k) {
      const Vec3 n = random_unit(rng);
      for (double r : {1.0, 1.0 + 1e-11, 1.0 - 1e-11, 1.0 + 1e-7, 1.0 - 1e-7}) run(s, n * r);
    }
    // On the axis, behind, inside, in front; at the centre; at the light; very far away.
    for (double xa : {-1.0, -1.2, -2.0, -100.0, -0.5, 0.0, 0.5, 1.0, 3.0, 5.0}) run(s, {xa, 0, 0});
    run(s, {-1e8, 3e7, 0});
    // The light on the surface, just inside and just outside it; receivers inside and outside.
    for (double d : {1.0, 1.0 - 1e-13, 1.0 + 1e-13, 1.0 + 1e-6}) {
      for (int k = 0; k < 20; ++k) {
        run({{d, 0, 0}, c, 1.0, eta}, random_unit(rng) * 3.0);
        run({{d, 0, 0}, c, 1.0, eta}, random_unit(rng) * 0.7);
      }
    }
    // A very distant light.
    for (int k = 0; k < 20; ++k) run({{1e9, 0, 0}, c, 1.0, eta}, random_unit(rng) * 3.0);
    // The light inside the glass: near the centre, at it, near the surface.
    for (double d : {0.0, 1e-14, 0.3, 0.999999})
      for (int k = 0; k < 20; ++k)
        run({{d, 0, 0}, c, 1.0, eta}, random_unit(rng) * (1.0 + 2.0 * std::abs(u(rng))));
  }
  // A bubble right at its critical angle: the receivers behind the shadow edge of the TIR cone.
  {
    const Lens s{{5, 0, 0}, c, 1.0, 0.75};
    for (int k = 0; k < 200; ++k) run(s, {-2.0 + u(rng), 1.5 + u(rng), 0});
  }
  // Tiny and huge spheres in a scene of size ~10.
  for (double radius : {1e-4, 1e4}) {
    for (int k = 0; k < 100; ++k) {
      const Vec3 centre{u(rng), u(rng), u(rng)};
      const Lens s{centre + random_unit(rng) * (radius * (1.5 + 3 * std::abs(u(rng)))), centre,
                    radius, 1.5};
      run(s, centre + random_unit(rng) * (radius * 3 * std::abs(u(rng))));
    }
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf("[ stiff    ] %zu paths in %.3f s\n", paths, seconds);
  EXPECT_GT(paths, 1000u);
  EXPECT_LT(seconds, 5.0);
}

TEST(SpherePaths, ScaledInputsGiveScaledOutputs) {
  std::mt19937_64 rng(19);
  size_t compared = 0;
  for (double k : {1e-4, 1e4}) {
    const Vec3 shift{0.3 * k, -1.7 * k, 2.1 * k};
    for (double eta : kEtas) {
      for (int i = 0; i < 150; ++i) {
        const Lens s = random_lens(rng, eta);
        const Vec3 x = random_receiver(rng, s);
        const Lens t{s.light * k + shift, s.centre * k + shift, s.radius * k, eta};
        const auto a = solve(s, x);
        const auto b = solve(t, x * k + shift);
        ASSERT_EQ(a.size(), b.size());
        const double scale = scene_size(s, x);
        for (size_t j = 0; j < a.size(); ++j) {
          EXPECT_LE(length(b[j].entry - (a[j].entry * k + shift)), 1e-9 * k * scale);
          ASSERT_EQ(b[j].has_exit, a[j].has_exit);
          if (a[j].has_exit) {
            EXPECT_LE(length(b[j].exit - (a[j].exit * k + shift)), 1e-9 * k * scale);
          }
          EXPECT_LE(length(b[j].arrival_direction - a[j].arrival_direction), 1e-9);
          EXPECT_NEAR(b[j].length, a[j].length * k, 1e-9 * k * scale);
          ASSERT_EQ(b[j].singular, a[j].singular);
          if (!a[j].singular) {
            EXPECT_NEAR(b[j].focusing * k * k, a[j].focusing, 1e-7 * a[j].focusing);
          }
          ++compared;
        }
      }
    }
  }
  EXPECT_GT(compared, 500u);
}

TEST(SpherePaths, GridRefinementFindsTheSamePaths) {
  std::mt19937_64 rng(23);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  size_t compared = 0;
  for (double eta : kEtas) {
    for (int i = 0; i < 20; ++i) {
      const Lens s = random_lens(rng, eta);
      const SphereLightPaths coarse(s.light, s.centre, s.radius, eta);
      const SphereLightPaths fine(s.light, s.centre, s.radius, eta, 16 * kDefaultSpherePathSamples);
      const Vec3 a = normalize(s.light - s.centre);
      for (int j = 0; j < 100; ++j) {
        // Half the receivers close behind the sphere, where the folds are.
        Vec3 x = random_receiver(rng, s);
        if (j % 2) x = s.centre + (random_unit(rng) * (0.3 + u(rng)) - a * 1.2) * s.radius;
        std::vector<RefractedPath> pc, pf;
        coarse.paths(x, pc);
        fine.paths(x, pf);
        ASSERT_EQ(pc.size(), pf.size()) << "eta " << eta;
        for (size_t k = 0; k < pc.size(); ++k) {
          EXPECT_LE(length(pc[k].emission_direction - pf[k].emission_direction), 1e-9);
          ++compared;
        }
      }
    }
  }
  EXPECT_GT(compared, 3000u);
}

TEST(SpherePaths, LightAtTheCentreShinesRadially) {
  const Lens s{{0.5, -0.5, 1}, {0.5, -0.5, 1}, 2.0, 1.5};
  std::mt19937_64 rng(29);
  for (int k = 0; k < 50; ++k) {
    const Vec3 x = s.centre + random_unit(rng) * 5.0;
    const auto found = solve(s, x);
    ASSERT_EQ(found.size(), 1u);
    EXPECT_NEAR(found[0].focusing, 1.0 / 25.0, 1e-14);
    EXPECT_NEAR(found[0].length, 5.0, 1e-14);
    EXPECT_FALSE(found[0].singular);
  }
}

TEST(SpherePaths, StraightModeCountsCrossings) {
  const Vec3 c{0, 0, 0};
  auto count = [&](const Vec3& light, const Vec3& x) {
    std::vector<RefractedPath> out;
    sphere_refracted_paths(light, c, 1.0, 1.0 + 1e-6, x, out);
    return out.empty() ? 0 : out[0].crossings;
  };
  EXPECT_EQ(count({3, 0, 0}, {-3, 0.5, 0}), 2);   // through
  EXPECT_EQ(count({3, 0, 0}, {0.2, 0.1, 0}), 1);  // ends inside
  EXPECT_EQ(count({3, 0, 0}, {-3, 3, 0}), 0);     // misses
  EXPECT_EQ(count({3, 0, 0}, {2, 0, 0}), 0);      // in front
  EXPECT_EQ(count({-3, 0, 0}, {3, 0, 0}), 2);
  EXPECT_EQ(count({0.5, 0, 0}, {3, 0, 0}), 1);    // light inside
  EXPECT_EQ(count({0.5, 0, 0}, {0, 0.2, 0}), 0);  // both inside: nothing crossed
}

TEST(SpherePaths, RejectsInvalidInput) {
  const Vec3 l{3, 0, 0}, c{0, 0, 0};
  EXPECT_THROW(SphereLightPaths(l, c, 0.0, 1.5), Error);
  EXPECT_THROW(SphereLightPaths(l, c, -1.0, 1.5), Error);
  EXPECT_THROW(SphereLightPaths(l, c, 1.0, 0.0), Error);
  EXPECT_THROW(SphereLightPaths(l, c, 1.0, std::nan("")), Error);
  EXPECT_THROW(SphereLightPaths(l, c, 1.0, 1.5, 7), Error);
  std::vector<RefractedPath> out;
  SphereLightPaths(l, c, 1.0, 1.5).paths({std::nan(""), 0, 0}, out);
  EXPECT_TRUE(out.empty());
}

TEST(SpherePaths, Throughput) {
  const Lens s{{3, 1, 0.5}, {0, 0, 0}, 1.0, 1.5};
  std::mt19937_64 rng(31);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<Vec3> receivers;
  for (int k = 0; k < 100000; ++k) receivers.push_back(Vec3{u(rng), u(rng), u(rng)} * 4.0);
  const SphereLightPaths solver(s.light, s.centre, s.radius, s.eta);
  SpherePathStats stats;
  std::vector<RefractedPath> out;
  auto start = std::chrono::steady_clock::now();
  for (const Vec3& x : receivers) {
    out.clear();
    solver.paths(x, out, &stats);
  }
  const double t_class =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  start = std::chrono::steady_clock::now();
  const size_t one_shot = 10000;
  for (size_t k = 0; k < one_shot; ++k) {
    out.clear();
    sphere_refracted_paths(s.light, s.centre, s.radius, s.eta, receivers[k], out);
  }
  const double t_free =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf(
      "[ speed    ] SphereLightPaths: %.0f receivers/s (%.0f paths/s); one-shot function: %.0f "
      "receivers/s\n"
      "[ speed    ] per receiver: %.1f evaluations, %.3f critical points, %.3f dip searches, "
      "%.2f roots, %.2f paths\n",
      receivers.size() / t_class, stats.paths / t_class, one_shot / t_free,
      double(stats.evaluations) / stats.queries, double(stats.critical_points) / stats.queries,
      double(stats.dip_searches) / stats.queries, double(stats.roots) / stats.queries,
      double(stats.paths) / stats.queries);
  EXPECT_EQ(stats.queries, receivers.size());
  EXPECT_GT(stats.paths, 10000u);
}

}  // namespace
}  // namespace lmm
