// Exact refracted light paths through one sphere (integrators/light_paths/sphere_paths.h), checked against the
// independent forward tracer: re-tracing and Snell's law, a dense forward fan (no path missed),
// path counts, the eta -> 1 limit and finite-difference focusing.

#include "sphere_paths_support.h"

namespace lmm {
namespace {

using namespace sphere_test;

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

}  // namespace
}  // namespace lmm
