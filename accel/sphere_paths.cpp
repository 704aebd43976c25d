// Exact refracted light paths through one sphere. The method is described in sphere_paths.h; the
// geometry (angles of the meridional construction) in docs/refracted-paths-notes.md.
//
// Units inside: lengths are in units of R, the centre is the origin, the light is at (d, 0) and
// the receiver at (xa, rho), rho >= 0, in the meridional plane spanned by the axis (C -> L) and
// e (towards x). Every polar angle that is pi at s = 0 is written as pi + offset, so that the
// axial ray is exactly on the axis (sin(pi) in double is 1.2e-16, which would bias f by that much
// of |x| and break the odd symmetry the on-axis case relies on).

#include "accel/sphere_paths.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#include "core/error.h"

namespace lmm {

namespace {

constexpr double kEpsilon = std::numeric_limits<double>::epsilon();
constexpr double kInfinity = std::numeric_limits<double>::infinity();
// A receiver or light this close to the surface (relative to R) counts as on it, i.e. outside.
constexpr double kSurfaceTolerance = 1e-10;
// x this close to the axis LC (relative to max(R, |x - C|)) is on it. Far above the rounding of
// the residual (~1e-16 of the scene), which would otherwise choose the meridional plane.
constexpr double kAxisTolerance = 1e-12;
// A root with x this far behind the last vertex (relative to R) still counts: x on the surface.
// Roots with x really behind the vertex (the line through x, not the ray) are at -|x - vertex|.
constexpr double kBehindTolerance = 1e-9;
// Cosines of grazing angles are kept at least this, so that a derivative that is infinite at a
// total-internal-reflection edge stays finite (inf * 0 would be NaN).
constexpr double kMinCosine = 1e-150;
// Between two samples with f' of one sign, a dip of f' through zero (two close folds, hence two
// extra roots of f) is searched for when the cubic Hermite fit of f predicts f' falls below this
// fraction of its smaller end value.
constexpr double kDipFraction = 0.5;
// Brent's absolute tolerance floor in the parameter (radians): far below anything meaningful,
// it only stops iterations on a root at exactly s = 0.
constexpr double kParameterFloor = 1e-30;
constexpr int kMaxIterations = 200;

struct ValueSlope {
  double v = 0.0, dv = 0.0;
};

struct GridPoint {
  double s = 0.0, v = 0.0, dv = 0.0;
};

struct Root {
  double s = 0.0;
  bool fold = false;  // f = f' = 0 to rounding: two roots merged, infinite focusing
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
    const double tol = 2.0 * kEpsilon * std::abs(b) + kParameterFloor;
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

// Does f' have a zero pair hidden between two samples where it has one sign? The cubic Hermite
// interpolant of f from (v, dv) at both ends has a quadratic derivative; returns its interior
// extremum when that comes close to zero, relative to the end values.
std::optional<double> hermite_dip_guess(const GridPoint& p, const GridPoint& q) {
  const double h = q.s - p.s;
  const double m0 = h * p.dv, m1 = h * q.dv, delta = q.v - p.v;
  const double a = 3.0 * (m0 + m1) - 6.0 * delta;  // p'(tau) = a tau^2 + b tau + m0, tau in [0,1]
  const double b = 6.0 * delta - 4.0 * m0 - 2.0 * m1;
  if (!(a != 0.0) || !std::isfinite(a) || !std::isfinite(b)) return std::nullopt;
  const double tau = -b / (2.0 * a);
  if (!(tau > 0.0 && tau < 1.0)) return std::nullopt;
  const double extremum = m0 + tau * (b + tau * a);
  const double sign = p.dv > 0.0 ? 1.0 : -1.0;
  if (!(sign * extremum < kDipFraction * std::min(std::abs(m0), std::abs(m1))))
    return std::nullopt;
  return p.s + tau * h;
}

// All roots of a function v(s) on the grid's span. grid(i) gives sampled values and slopes for
// i = first..last (s increasing), eval(s) the same anywhere, near_zero(s, v) whether a value at a
// critical point is zero to rounding. Sign changes of v' (and hidden dips found by the Hermite
// test) are refined to critical points, which with the grid points split the span into pieces
// where v is monotone; each piece whose ends differ in sign holds exactly one root.
template <class Grid, class Eval, class NearZero>
void find_roots(int first, int last, Grid&& grid, Eval&& eval, NearZero&& near_zero,
                bool skip_end_zeros, std::vector<Root>& roots, SpherePathStats& stats) {
  auto value = [&](double s) { return eval(s).v; };
  auto slope = [&](double s) { return eval(s).dv; };

  GridPoint previous = grid(first);
  double bs = previous.s, bv = previous.v;  // the last breakpoint
  auto add_breakpoint = [&](double s, double v, bool fold, bool count_zero) {
    if ((bv < 0.0 && v > 0.0) || (bv > 0.0 && v < 0.0)) {
      roots.push_back({brent_root(value, bs, s, bv, v), false});
    } else if (v == 0.0 && count_zero) {
      roots.push_back({s, fold});
    }
    bs = s;
    bv = v;
  };
  auto add_critical = [&](double c) {
    ++stats.critical_points;
    double vc = value(c);
    const bool fold = near_zero(c, vc);
    if (fold) vc = 0.0;
    add_breakpoint(c, vc, fold, true);
  };

  if (previous.v == 0.0 && !skip_end_zeros)
    roots.push_back({previous.s, previous.dv == 0.0});
  for (int i = first + 1; i <= last; ++i) {
    const GridPoint current = grid(i);
    if ((previous.dv < 0.0 && current.dv > 0.0) || (previous.dv > 0.0 && current.dv < 0.0)) {
      add_critical(brent_root(slope, previous.s, current.s, previous.dv, current.dv));
    } else if (previous.dv * current.dv > 0.0) {
      if (const auto guess = hermite_dip_guess(previous, current)) {
        ++stats.dip_searches;
        const double sign = previous.dv > 0.0 ? 1.0 : -1.0;
        if (const auto m = find_dip(slope, previous.s, current.s, *guess, sign)) {
          const double dm = slope(*m);
          if (dm == 0.0) {
            add_critical(*m);  // f' touches zero: one (degenerate) critical point
          } else {
            add_critical(brent_root(slope, previous.s, *m, previous.dv, dm));
            add_critical(brent_root(slope, *m, current.s, dm, current.dv));
          }
        }
      }
    }
    double v = current.v;
    bool fold = false;
    if (current.dv == 0.0 && near_zero(current.s, v)) {
      v = 0.0;
      fold = true;
    }
    add_breakpoint(current.s, v, fold, !(skip_end_zeros && i == last));
    previous = current;
  }
}

}  // namespace

SpherePathStats& SpherePathStats::operator+=(const SpherePathStats& o) {
  queries += o.queries;
  samples += o.samples;
  evaluations += o.evaluations;
  critical_points += o.critical_points;
  dip_searches += o.dip_searches;
  roots += o.roots;
  rejected_behind += o.rejected_behind;
  paths += o.paths;
  singular_paths += o.singular_paths;
  straight += o.straight;
  return *this;
}

// One member of a ray family in the meridional plane, with the derivatives the residual needs.
struct SphereLightPaths::State {
  double s = 0.0;
  double ox = 0.0, oy = 0.0;  // last vertex (on the unit circle)
  double ux = 0.0, uy = 0.0;  // unit direction of the last segment
  double dphi = 0.0;          // d/ds of the last vertex's polar angle
  double dbeta = 0.0;         // d/ds of the last direction's polar angle
  double fx = 0.0, fy = 0.0;  // first vertex (the last one unless the path crosses twice)
  double ex = 0.0, ey = 0.0;  // unit emission direction at the light
  double sin_emission = 0.0;  // sine of the emission angle from the axis
  double demission = 0.0;     // its derivative d gamma / ds
  double lead = 0.0;          // path length from the light to the last vertex

  Sample sample() const {
    return {s, ux, uy, ux * oy - uy * ox, ux * ox + uy * oy, dbeta, dphi};
  }
};

namespace {

// f, f' and the distance along the last segment for receiver (xa, rho) from a tabulated sample.
struct Residual {
  double f, df, along;
};
template <class S>
Residual residual(const S& q, double xa, double rho) {
  const double along = q.ux * xa + q.uy * rho - q.dot_uo;
  return {q.ux * rho - q.uy * xa - q.cross_uo, -q.dbeta * along - q.dphi * q.dot_uo, along};
}

}  // namespace

SphereLightPaths::State SphereLightPaths::evaluate(const Family& family, double s) const {
  const double n = eta_, d = d_;
  State st;
  st.s = s;
  if (family.kind != Kind::OutOf) {
    // s is the angle on the optically thinner side: the incidence angle t for glass, the internal
    // angle t' for a bubble. The other angle is then asin(sin s * min(n, 1/n)), smooth on all of
    // [-pi/2, pi/2], and the bubble's total internal reflection is outside the interval.
    double t, tp, dt, dtp;
    if (n > 1.0) {
      t = s;
      tp = std::asin(std::sin(s) / n);
      dt = 1.0;
      dtp = std::cos(s) / (n * std::max(std::cos(tp), kMinCosine));
    } else {
      tp = s;
      t = std::asin(n * std::sin(s));
      dtp = 1.0;
      dt = n * std::cos(s) / std::max(std::cos(t), kMinCosine);
    }
    const double sin_t = std::sin(t), cos_t = std::cos(t);
    // Emission angle gamma from the axis: d sin gamma = sin t (the impact parameter).
    const double sg = sin_t / d;
    const double g = std::asin(std::clamp(sg, -1.0, 1.0));
    const double dcg = std::sqrt(std::max(0.0, (d - sin_t) * (d + sin_t)));  // d cos gamma
    // dgamma/dt = cos t / (d cos gamma); its limit is 1 for a light on the surface at grazing.
    const double dg = dcg > 0.0 ? cos_t * dt / dcg : dt;
    // |L - P1| = d cos gamma - cos t, without the cancellation for a light near the surface.
    const double to_entry = dcg + cos_t > 0.0 ? (d - 1.0) * ((d + 1.0) / (dcg + cos_t)) : 0.0;
    st.ex = -dcg / d;
    st.ey = sg;
    st.sin_emission = sg;
    st.demission = dg;
    const double phi1 = t - g;  // polar angle of the entry point
    st.fx = std::cos(phi1);
    st.fy = std::sin(phi1);
    if (family.kind == Kind::Through) {
      // The chord subtends pi - 2t': exit at pi + (t - gamma - 2t'); each crossing turns the ray
      // by t - t': direction pi + 2(t - t') - gamma.
      const double exit_offset = t - g - 2.0 * tp;
      const double dir_offset = 2.0 * (t - tp) - g;
      st.ox = -std::cos(exit_offset);
      st.oy = -std::sin(exit_offset);
      st.ux = -std::cos(dir_offset);
      st.uy = -std::sin(dir_offset);
      st.dphi = dt - dg - 2.0 * dtp;
      st.dbeta = 2.0 * (dt - dtp) - dg;
      st.lead = to_entry + 2.0 * std::cos(tp);
    } else {
      const double dir_offset = t - tp - g;
      st.ox = st.fx;
      st.oy = st.fy;
      st.ux = -std::cos(dir_offset);
      st.uy = -std::sin(dir_offset);
      st.dphi = dt - dg;
      st.dbeta = dt - dtp - dg;
      st.lead = to_entry;
    }
  } else {
    // Light inside at (d, 0), d < 1; s is the emission angle measured from the axis direction
    // +branch (pointing away from C for the forward branch). The internal angle at the exit is
    // tau = asin(d sin s) (impact parameter), the outgoing angle asin(n sin tau).
    const double sig = family.branch;
    const double sw = std::sin(s), cw = std::cos(s);
    const double st1 = d * sw;
    const double tau = std::asin(st1);
    const double ct = std::sqrt((1.0 - st1) * (1.0 + st1));
    const double so = std::clamp(n * st1, -1.0, 1.0);
    const double tauo = std::asin(so);
    const double co = std::sqrt(std::max(0.0, (1.0 - so) * (1.0 + so)));
    const double dtau = d * cw / ct;
    const double dtauo = n * d * cw / std::max(co, kMinCosine);
    // Polar angles: exit point branch_base + s - sig tau, outgoing direction that + sig tauo,
    // where branch_base is 0 or pi (cos(base + a) = sig cos a).
    const double exit_offset = s - sig * tau;
    const double dir_offset = s - sig * (tau - tauo);
    st.ox = sig * std::cos(exit_offset);
    st.oy = sig * std::sin(exit_offset);
    st.ux = sig * std::cos(dir_offset);
    st.uy = sig * std::sin(dir_offset);
    st.dphi = 1.0 - sig * dtau;
    st.dbeta = 1.0 - sig * (dtau - dtauo);
    st.fx = st.ox;
    st.fy = st.oy;
    st.ex = sig * cw;
    st.ey = sig * sw;
    st.sin_emission = sig * sw;
    st.demission = 1.0;
    // Distance to the exit: cos tau - sig d cos s, without cancellation when both are positive.
    const double toward = sig * d * cw;
    st.lead = toward > 0.0 ? (1.0 - d) * (1.0 + d) / (ct + toward) : ct - toward;
  }
  return st;
}

SphereLightPaths::SphereLightPaths(const Vec3& light, const Vec3& centre, double radius,
                                   double eta, int samples)
    : SphereLightPaths(light, centre, radius, eta, samples, nullptr) {}

SphereLightPaths::SphereLightPaths(const Vec3& light, const Vec3& centre, double radius,
                                   double eta, int samples, const Vec3* only_for)
    : light_(light), centre_(centre), radius_(radius), eta_(eta), samples_(samples) {
  if (!(radius > 0.0) || !std::isfinite(radius))
    throw Error("sphere_paths: the radius must be positive and finite");
  if (!(eta > 0.0) || !std::isfinite(eta))
    throw Error("sphere_paths: eta must be positive and finite");
  if (!is_finite(light) || !is_finite(centre))
    throw Error("sphere_paths: the light and the centre must be finite");
  if (samples < 16 || samples % 2 != 0 || samples > (1 << 20))
    throw Error("sphere_paths: samples must be even, in [16, 2^20]");

  straight_ = std::abs(eta - 1.0) <= kStraightEtaTolerance;
  const Vec3 lc = light - centre;
  const double dist = length(lc);
  d_ = dist / radius;
  axis_ = dist > 0.0 ? lc / dist : Vec3{1, 0, 0};
  light_inside_ = d_ < 1.0 - kSurfaceTolerance;
  if (!light_inside_) d_ = std::max(d_, 1.0);  // a light on the surface is projected onto it
  if (straight_) return;

  if (light_inside_) {
    if (only_for && length(*only_for - centre) < radius * (1.0 - kSurfaceTolerance)) return;
    build(Kind::OutOf, 1);
    build(Kind::OutOf, -1);
  } else {
    const bool x_inside =
        only_for && length(*only_for - centre) < radius * (1.0 - kSurfaceTolerance);
    if (!only_for || !x_inside) build(Kind::Through, 1);
    if (!only_for || x_inside) build(Kind::Into, 1);
  }
}

void SphereLightPaths::build(Kind kind, int branch) {
  Family family;
  family.kind = kind;
  family.branch = branch;
  double half = kPi / 2;
  if (kind == Kind::OutOf && eta_ * d_ > 1.0) {
    half = std::asin(1.0 / (eta_ * d_));  // beyond: total internal reflection at the exit
  }
  // The backward branch shares its ends (emission at +-90 degrees) with the forward one.
  family.skip_end_zeros = kind == Kind::OutOf && branch < 0 && half == kPi / 2;
  // Chebyshev spacing: dense near the ends, where the family has square-root behaviour (total
  // internal reflection edges, grazing entry for a light near the surface) and where the
  // near-grazing rays that reach the rear surface live; s = 0 (the axial ray) is a sample.
  const int n = samples_;
  family.samples.reserve(n + 1);
  for (int i = 0; i <= n; ++i) {
    double s;
    if (i == 0) s = -half;
    else if (i == n) s = half;
    else s = half * std::sin(kPi * double(i - n / 2) / double(n));
    family.samples.push_back(evaluate(family, s).sample());
  }
  families_.push_back(std::move(family));
}

void SphereLightPaths::paths(const Vec3& x, std::vector<RefractedPath>& out,
                             SpherePathStats* stats) const {
  SpherePathStats local;
  local.queries = 1;
  if (is_finite(x)) {
    const Vec3 xc = (x - centre_) / radius_;
    const double xr = length(xc);
    const bool x_inside = xr < 1.0 - kSurfaceTolerance;
    if (straight_) {
      straight_path(x, x_inside, out, local);
    } else if (!(light_inside_ && x_inside)) {
      // A light at the centre has no axis of its own: every direction is one.
      const Vec3 axis = d_ > 0.0 ? axis_ : (xr > 0.0 ? xc / xr : axis_);
      const double xa = dot(xc, axis);
      const Vec3 perp = xc - axis * xa;
      double rho = length(perp);
      const bool on_axis = rho <= kAxisTolerance * std::max(1.0, xr);
      Vec3 e, unused;
      if (on_axis) {
        orthonormal_basis(axis, e, unused);
        rho = 0.0;
      } else {
        e = perp / rho;
      }
      for (const Family& family : families_) {
        const bool wanted = light_inside_ || (family.kind == Kind::Into) == x_inside;
        if (wanted) solve(family, xa, rho, on_axis, axis, e, out, local);
      }
    }
  }
  if (stats) *stats += local;
}

void SphereLightPaths::solve(const Family& family, double xa, double rho, bool on_axis,
                             const Vec3& axis, const Vec3& e, std::vector<RefractedPath>& out,
                             SpherePathStats& stats) const {
  const auto& samples = family.samples;
  const int n = int(samples.size()) - 1;
  // Rounding of f: products of unit vectors with coordinates up to |x| (and 1 for the vertex).
  const double tolerance = 32.0 * kEpsilon * (1.0 + std::hypot(xa, rho));

  auto full = [&](double s) {
    ++stats.evaluations;
    return residual(evaluate(family, s).sample(), xa, rho);
  };

  std::vector<Root> roots;
  if (!on_axis) {
    stats.samples += uint64_t(n + 1);
    find_roots(
        0, n,
        [&](int i) {
          const Residual r = residual(samples[i], xa, rho);
          return GridPoint{samples[i].s, r.f, r.df};
        },
        [&](double s) {
          const Residual r = full(s);
          return ValueSlope{r.f, r.df};
        },
        [&](double, double v) { return std::abs(v) <= tolerance; }, family.skip_end_zeros,
        roots, stats);
  } else {
    // On the axis f is odd in s: f(0) = 0 is the axial path, and each other root s stands for a
    // ring (s and -s, all meridional planes). Roots of h = f / sin s on s >= 0 find the rings,
    // also those that shrink onto the axis near the paraxial focus.
    auto h = [](double s, double f, double df) {
      const double sn = std::sin(s), cs = std::cos(s);
      if (sn == 0.0) return ValueSlope{df / cs, 0.0};  // h is even: h'(0) = 0
      return ValueSlope{f / sn, (df * sn - f * cs) / (sn * sn)};
    };
    stats.samples += uint64_t(n / 2 + 1);
    find_roots(
        n / 2, n,
        [&](int i) {
          const Residual r = residual(samples[i], xa, 0.0);
          const ValueSlope vs = h(samples[i].s, r.f, r.df);
          return GridPoint{samples[i].s, vs.v, vs.dv};
        },
        [&](double s) {
          const Residual r = full(s);
          return h(s, r.f, r.df);
        },
        [&](double s, double v) { return std::abs(v * std::sin(s)) <= tolerance; },
        family.skip_end_zeros, roots, stats);
  }

  auto emit = [&](const State& st, const Residual& r, double focusing, bool singular) {
    if (r.along < -kBehindTolerance) {
      ++stats.rejected_behind;
      return;
    }
    auto point = [&](double px, double py) { return centre_ + (axis * px + e * py) * radius_; };
    auto direction = [&](double px, double py) { return normalize(axis * px + e * py); };
    RefractedPath path;
    if (family.kind == Kind::Through) {
      path.entry = point(st.fx, st.fy);
      path.exit = point(st.ox, st.oy);
      path.has_exit = true;
      path.crossings = 2;
    } else {
      path.entry = point(st.ox, st.oy);
      path.crossings = 1;
    }
    path.emission_direction = direction(st.ex, st.ey);
    path.arrival_direction = direction(st.ux, st.uy);
    path.length = (st.lead + std::max(0.0, r.along)) * radius_;
    if (!std::isfinite(focusing)) singular = true;
    path.singular = singular;
    path.focusing = singular ? kInfinity : focusing / (radius_ * radius_);
    ++stats.paths;
    if (singular) ++stats.singular_paths;
    out.push_back(path);
  };

  if (on_axis) {
    // The axial ray: F is the limit of the off-axis formula, (dgamma/ds / f'(0))^2.
    const State st = evaluate(family, 0.0);
    const Residual r = residual(st.sample(), xa, 0.0);
    ++stats.roots;
    const double ratio = st.demission / r.df;
    emit(st, r, ratio * ratio, r.df == 0.0);
  }
  for (const Root& root : roots) {
    if (on_axis && std::sin(root.s) == 0.0) continue;  // the axial path, done above
    ++stats.roots;
    const State st = evaluate(family, root.s);
    const Residual r = residual(st.sample(), xa, rho);
    if (on_axis || root.fold) {
      emit(st, r, kInfinity, true);
    } else {
      // F = |sin gamma| |dgamma/ds| / (rho |f'|): solid angle sin(gamma) dgamma dpsi over the
      // area |f'| ds (in the plane) times rho dpsi (around the axis) at x.
      emit(st, r, std::abs(st.sin_emission * st.demission) / (rho * std::abs(r.df)), false);
    }
  }
}

void SphereLightPaths::straight_path(const Vec3& x, bool x_inside, std::vector<RefractedPath>& out,
                                     SpherePathStats& stats) const {
  ++stats.straight;
  if (light_inside_ && x_inside) return;  // crosses nothing: the caller's unrefracted term
  const Vec3 dir = x - light_;
  const double len = length(dir);
  if (!(len > 0.0)) return;
  const Vec3 w = dir / len;
  const Vec3 oc = light_ - centre_;
  const double b = dot(oc, w);
  const double oc_len = length(oc);
  const double disc = b * b - (oc_len - radius_) * (oc_len + radius_);
  if (!(disc > 0.0)) return;  // misses or touches the sphere
  const double root = std::sqrt(disc);
  const double t_in = -b - root, t_out = -b + root;
  RefractedPath path;
  path.emission_direction = path.arrival_direction = w;
  path.length = len;
  path.focusing = 1.0 / (len * len);
  if (light_inside_) {
    path.entry = light_ + w * t_out;  // x is outside: the segment leaves the glass once
    path.crossings = 1;
  } else {
    if (!(-b > 0.0)) return;  // the sphere is behind the light
    if (x_inside) {
      path.entry = light_ + w * std::max(0.0, t_in);
      path.crossings = 1;
    } else {
      if (len < -b) return;  // x outside and before the chord's middle: in front of the sphere
      path.entry = light_ + w * std::max(0.0, t_in);
      path.exit = light_ + w * t_out;
      path.has_exit = true;
      path.crossings = 2;
    }
  }
  ++stats.paths;
  out.push_back(path);
}

void sphere_refracted_paths(const Vec3& light, const Vec3& centre, double radius, double eta,
                            const Vec3& x, std::vector<RefractedPath>& out,
                            SpherePathStats* stats) {
  const SphereLightPaths solver(light, centre, radius, eta, kDefaultSpherePathSamples, &x);
  solver.paths(x, out, stats);
}

std::optional<Ray> forward_trace_through_sphere(const Vec3& light, const Vec3& centre,
                                                double radius, double eta, const Vec3& direction,
                                                Ray* inside) {
  const Vec3 d = normalize(direction);
  const Vec3 oc = light - centre;
  const double oc_len = length(oc);
  const double b = dot(oc, d);
  const double disc = b * b - (oc_len - radius) * (oc_len + radius);
  if (!(disc >= 0.0)) return std::nullopt;
  Vec3 start, w;
  double chord;
  if (oc_len >= radius) {
    if (!(-b > 0.0)) return std::nullopt;
    start = light + d * (-b - std::sqrt(disc));
    const Vec3 normal = (start - centre) / radius;
    if (!refract(d, normal, 1.0 / eta, w)) return std::nullopt;  // bubble: reflected at entry
    w = normalize(w);
    chord = std::max(0.0, -2.0 * dot(start - centre, w));
  } else {
    start = light;
    w = d;
    chord = -b + std::sqrt(disc);
  }
  if (inside) *inside = Ray{start, w, 0.0, chord};
  const Vec3 exit = start + w * chord;
  const Vec3 normal = (exit - centre) / radius;
  Vec3 out;
  if (!refract(w, -normal, eta, out)) return std::nullopt;  // reflected at exit
  return Ray{exit, normalize(out)};
}

}  // namespace lmm
