#pragma once
// Shared helpers of the sphere-path tests: lens set-ups, random receivers, and the independent
// checks of a path (re-trace through x, Snell at each vertex).

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>
#include <random>
#include <vector>

#include "integrators/light_paths/sphere_paths.h"
#include "core/error.h"

namespace lmm::sphere_test {

struct Lens {
  Vec3 light;
  Vec3 centre;
  double radius = 1.0;
  double eta = 1.5;
};

inline bool light_inside(const Lens& s) { return length(s.light - s.centre) < s.radius; }

inline double scene_size(const Lens& s, const Vec3& x) {
  return std::max({s.radius, length(s.light - s.centre), length(x - s.centre)});
}

inline std::vector<RefractedPath> solve(const Lens& s, const Vec3& x) {
  std::vector<RefractedPath> out;
  sphere_refracted_paths(s.light, s.centre, s.radius, s.eta, x, out);
  return out;
}

// The re-traced last segment of a path from its emission direction alone: the exit ray, or the
// ray inside the glass when the path ends inside (tmax = chord length).
inline std::optional<Ray> retraced_last_segment(const Lens& s, const RefractedPath& p) {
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
inline Miss miss(const Ray& ray, const Vec3& x) {
  const Vec3 w = x - ray.origin;
  const double along = dot(w, ray.direction);
  return {length(w - ray.direction * along), along};
}

inline Vec3 tangential(const Vec3& w, const Vec3& n) { return w - n * dot(w, n); }

// Everything a path must satisfy; returns the re-trace miss relative to the scene size.
inline double check_path(const Lens& s, const Vec3& x, const RefractedPath& p) {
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

inline Vec3 random_unit(std::mt19937_64& rng) {
  std::normal_distribution<double> n;
  return normalize(Vec3{n(rng), n(rng), n(rng)});
}

// A sphere somewhere in [-1, 1]^3 with radius 0.5-1 and a light outside it at 1.02-20 radii.
inline Lens random_lens(std::mt19937_64& rng, double eta) {
  std::uniform_real_distribution<double> u(-1.0, 1.0), r(0.5, 1.0), d(1.02, 20.0);
  Lens s;
  s.centre = {u(rng), u(rng), u(rng)};
  s.radius = r(rng);
  s.light = s.centre + random_unit(rng) * (s.radius * d(rng));
  s.eta = eta;
  return s;
}

// A receiver within 5 radii of the centre; one in five inside the glass.
inline Vec3 random_receiver(std::mt19937_64& rng, const Lens& s) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const bool inside = u(rng) < 0.2;
  const double r = inside ? s.radius * std::cbrt(u(rng)) : s.radius * (1.0 + 4.0 * u(rng));
  return s.centre + random_unit(rng) * r;
}

const double kEtas[] = {1.5, 1.33, 2.4, 4.0, 0.75, 0.5};


}  // namespace lmm::sphere_test
