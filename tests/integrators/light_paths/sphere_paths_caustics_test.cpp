// Refracted paths through one sphere: flux conservation, the axis ring and fold caustics,
// stiff cases, scale invariance and input checks.

#include "core/stats.h"
#include "sphere_paths_support.h"

namespace lmm {
namespace {

using namespace sphere_test;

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
  const Timer timer;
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
  const double seconds = timer.seconds();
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

}  // namespace
}  // namespace lmm
