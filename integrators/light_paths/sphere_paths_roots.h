#pragma once
// One-dimensional root finding for sphere_paths.cpp: every root of a smooth function
// sampled on a grid, including the close pairs next to a fold (a double root), to machine
// precision. Internal to the sphere path solver; templates, so header-only.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <span>
#include <vector>

namespace lmm::sphere_paths_detail {

inline constexpr double kRootEpsilon = std::numeric_limits<double>::epsilon();
// Between two samples with v' of one sign, a dip of v' through zero (two close critical points,
// hence possibly two extra roots of v) is searched for when the cubic Hermite fit of v predicts
// v' falls below this fraction of its smaller end value.
inline constexpr double kDipFraction = 0.5;
// Brent's absolute tolerance floor in the parameter (radians): far below anything meaningful,
// it only stops iterations on a root at exactly s = 0.
inline constexpr double kParameterFloor = 1e-30;
inline constexpr int kMaxIterations = 200;

struct ValueSlope {
  double v = 0.0, dv = 0.0;
};

struct GridPoint {
  double s = 0.0, v = 0.0, dv = 0.0;
};

struct Root {
  double s = 0.0;
  bool fold = false;  // v = v' = 0 to rounding: two roots merged (infinite focusing)
};

struct RootCounts {
  uint64_t critical_points = 0;  // zeros of v' refined
  uint64_t dip_searches = 0;     // minimisations of |v'| between samples
};

// Brent's method (zeroin, as in Numerical Recipes' zbrent) for a root of f in (a, b), where fa and
// fb have strictly opposite signs. Converges to ~2 eps |root|, superlinearly on smooth f.
template <class F>
double brent_root(F&& f, double a, double b, double fa, double fb) {
  double c = b, fc = fb, d = b - a, e = d;
  for (int iteration = 0; iteration < kMaxIterations; ++iteration) {
    if ((fb > 0.0 && fc > 0.0) || (fb < 0.0 && fc < 0.0)) {
      c = a;
      fc = fa;
      d = e = b - a;
    }
    if (std::abs(fc) < std::abs(fb)) {
      a = b;
      b = c;
      c = a;
      fa = fb;
      fb = fc;
      fc = fa;
    }
    const double tol = 2.0 * kRootEpsilon * std::abs(b) + kParameterFloor;
    const double m = 0.5 * (c - b);
    if (std::abs(m) <= tol || fb == 0.0) return b;
    if (std::abs(e) >= tol && std::abs(fa) > std::abs(fb)) {
      // Inverse quadratic interpolation (secant when only two points are distinct).
      const double s = fb / fa;
      double p, q;
      if (a == c) {
        p = 2.0 * m * s;
        q = 1.0 - s;
      } else {
        const double qa = fa / fc, r = fb / fc;
        p = s * (2.0 * m * qa * (qa - r) - (b - a) * (r - 1.0));
        q = (qa - 1.0) * (r - 1.0) * (s - 1.0);
      }
      if (p > 0.0) q = -q;
      p = std::abs(p);
      if (2.0 * p < std::min(3.0 * m * q - std::abs(tol * q), std::abs(e * q))) {
        e = d;
        d = p / q;
      } else {
        d = e = m;  // interpolation would leave the bracket or converge slowly: bisect
      }
    } else {
      d = e = m;
    }
    a = b;
    fa = fb;
    b += std::abs(d) > tol ? d : std::copysign(tol, m);
    fb = f(b);
  }
  return b;
}

// A point of (a, b) where sign * g <= 0, given sign * g > 0 at both ends, or nothing. Probes the
// Hermite fit's guess first, then golden-section minimises sign * g (stopping at the first
// non-positive value).
template <class G>
std::optional<double> find_dip(G&& g, double a, double b, double guess, double sign) {
  if (sign * g(guess) <= 0.0) return guess;
  constexpr double kGolden = 0.3819660112501051;  // (3 - sqrt 5) / 2
  double lo = a, hi = b;
  double x1 = lo + kGolden * (hi - lo), x2 = hi - kGolden * (hi - lo);
  double g1 = sign * g(x1), g2 = sign * g(x2);
  const double stop = 1e-9 * (b - a);
  for (int iteration = 0; iteration < kMaxIterations && (g1 > 0.0 && g2 > 0.0); ++iteration) {
    if (hi - lo <= stop) return std::nullopt;
    if (g1 < g2) {
      hi = x2;
      x2 = x1;
      g2 = g1;
      x1 = lo + kGolden * (hi - lo);
      g1 = sign * g(x1);
    } else {
      lo = x1;
      x1 = x2;
      g1 = g2;
      x2 = hi - kGolden * (hi - lo);
      g2 = sign * g(x2);
    }
  }
  if (g1 <= 0.0) return x1;
  if (g2 <= 0.0) return x2;
  return std::nullopt;
}

// Does v' have a zero pair hidden between two samples where it has one sign? The cubic Hermite
// interpolant of v from (v, dv) at both ends has a quadratic derivative p'; it dips when p' has
// an interior extremum towards zero that comes below kDipFraction of the smaller end value.
// Evaluated for every grid interval, so without branches (NaN and inf compare false).
struct HermiteDip {
  bool dip;
  double tau;  // where p' is extreme, as a fraction of the interval (valid when dip)
};
inline HermiteDip hermite_dip(const GridPoint& p, const GridPoint& q) {
  const double h = q.s - p.s;
  const double sign = p.dv > 0.0 ? 1.0 : -1.0;
  // Oriented so that v' > 0 at both ends: p'(tau) = a tau^2 + b tau + m0 on tau in [0, 1].
  const double m0 = sign * h * p.dv, m1 = sign * h * q.dv, delta = sign * (q.v - p.v);
  const double a = 3.0 * (m0 + m1) - 6.0 * delta;
  const double b = 6.0 * delta - 4.0 * m0 - 2.0 * m1;
  // Interior minimum: a > 0 and 0 < -b / (2a) < 1; its value m0 - b^2 / (4a).
  const bool dip = (a > 0.0) & (-b > 0.0) & (-b < 2.0 * a) &
                   (b * b > 4.0 * a * (m0 - kDipFraction * std::min(m0, m1)));
  return {dip, dip ? -b / (2.0 * a) : 0.0};
}

// All roots of a function v(s) sampled at grid points (s increasing). eval(s) gives the value
// and slope anywhere, near_zero(s, v) whether a value at a critical point is zero to rounding.
// Sign changes of v' (and hidden dips found by the Hermite test) are refined to critical points,
// which with the grid points split the span into pieces where v is monotone; each piece whose
// ends differ in sign holds exactly one root. The grid intervals are independent, and a cheap
// pass finds the few that hold a sign change of v or v', a zero, or a dip.
template <class Eval, class NearZero>
void find_roots(std::span<const GridPoint> grid, Eval&& eval, NearZero&& near_zero,
                bool skip_end_zeros, std::vector<Root>& roots, RootCounts& stats) {
  auto value = [&](double s) { return eval(s).v; };
  auto slope = [&](double s) { return eval(s).dv; };
  // A grid value with v' = 0 exactly is itself a critical point: snap it like one.
  auto snapped = [&](const GridPoint& g, bool& fold) {
    fold = g.dv == 0.0 && near_zero(g.s, g.v);
    return fold ? 0.0 : g.v;
  };
  const size_t last = grid.size() - 1;

  bool fold = false;
  if (snapped(grid[0], fold) == 0.0 && !skip_end_zeros) roots.push_back({grid[0].s, fold});
  for (size_t i = 1; i <= last; ++i) {
    const GridPoint& p = grid[i - 1];
    const GridPoint& q = grid[i];
    const bool slope_turns = !(p.dv * q.dv > 0.0);
    const HermiteDip dip = hermite_dip(p, q);
    if (!(slope_turns | !(p.v * q.v > 0.0) | dip.dip)) continue;

    bool unused;
    double bs = p.s, bv = snapped(p, unused);  // the last breakpoint
    auto add_breakpoint = [&](double s, double v, bool is_fold, bool count_zero) {
      if ((bv < 0.0 && v > 0.0) || (bv > 0.0 && v < 0.0)) {
        roots.push_back({brent_root(value, bs, s, bv, v), false});
      } else if (v == 0.0 && count_zero) {
        roots.push_back({s, is_fold});
      }
      bs = s;
      bv = v;
    };
    auto add_critical = [&](double c) {
      ++stats.critical_points;
      double vc = value(c);
      const bool at_fold = near_zero(c, vc);
      if (at_fold) vc = 0.0;
      add_breakpoint(c, vc, at_fold, true);
    };
    if ((p.dv < 0.0 && q.dv > 0.0) || (p.dv > 0.0 && q.dv < 0.0)) {
      add_critical(brent_root(slope, p.s, q.s, p.dv, q.dv));
    } else if (!slope_turns && dip.dip) {
      ++stats.dip_searches;
      const double sign = p.dv > 0.0 ? 1.0 : -1.0;
      if (const auto m = find_dip(slope, p.s, q.s, p.s + dip.tau * (q.s - p.s), sign)) {
        const double dm = slope(*m);
        if (dm == 0.0) {
          add_critical(*m);  // v' touches zero: one (degenerate) critical point
        } else {
          add_critical(brent_root(slope, p.s, *m, p.dv, dm));
          add_critical(brent_root(slope, *m, q.s, dm, q.dv));
        }
      }
    }
    const double qv = snapped(q, fold);
    add_breakpoint(q.s, qv, fold, !(skip_end_zeros && i == last));
  }
}

}  // namespace lmm::sphere_paths_detail
