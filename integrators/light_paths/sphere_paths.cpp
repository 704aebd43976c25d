// Exact refracted light paths through one sphere. The method is described in sphere_paths.h; the
// geometry (angles of the meridional construction) in docs/refracted-paths-notes.md.
//
// Units inside: lengths are in units of R, the centre is the origin, the light is at (d, 0) and
// the receiver at (xa, rho), rho >= 0, in the meridional plane spanned by the axis (C -> L) and
// e (towards x). Every polar angle that is pi at s = 0 is written as pi + offset, so that the
// axial ray is exactly on the axis (sin(pi) in double is 1.2e-16, which would bias f by that much
// of |x| and break the odd symmetry the on-axis case relies on).

#include "integrators/light_paths/sphere_paths.h"
#include "integrators/light_paths/sphere_paths_roots.h"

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
using namespace sphere_paths_detail;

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

namespace {

// Unit complex numbers for the polar angles of the construction: sums and differences of angles
// become products, so one sincos per evaluation replaces a dozen trigonometric calls (and
// asin, whose values are never needed, only their sines and cosines).
struct Turn {
  double c, s;  // cos, sin
};
inline Turn operator*(const Turn& a, const Turn& b) {
  return {a.c * b.c - a.s * b.s, a.s * b.c + a.c * b.s};
}
inline Turn conj(const Turn& a) { return {a.c, -a.s}; }
inline Turn turn_from_sine(double sine) {  // the angle in [-pi/2, pi/2] with this sine
  return {std::sqrt(std::max(0.0, (1.0 - sine) * (1.0 + sine))), sine};
}
inline Turn doubled(const Turn& a) { return {(a.c - a.s) * (a.c + a.s), 2.0 * a.s * a.c}; }

}  // namespace

SphereLightPaths::State SphereLightPaths::evaluate(const Family& family, double s) const {
  const double n = eta_, d = d_;
  State st;
  st.s = s;
  const Turn param{std::cos(s), std::sin(s)};
  if (family.kind != Kind::OutOf) {
    // s is the angle on the optically thinner side: the incidence angle t for glass, the internal
    // angle t' for a bubble. The other angle has sine sin(s) * min(n, 1/n): smooth on all of
    // [-pi/2, pi/2], and the bubble's total internal reflection is outside the interval.
    Turn t, tp;
    double dt, dtp;
    if (n > 1.0) {
      t = param;
      tp = turn_from_sine(param.s / n);
      dt = 1.0;
      dtp = t.c / (n * std::max(tp.c, kMinCosine));
    } else {
      tp = param;
      t = turn_from_sine(n * param.s);
      dtp = 1.0;
      dt = n * tp.c / std::max(t.c, kMinCosine);
    }
    // Emission angle gamma from the axis: d sin gamma = sin t (the impact parameter).
    const double sg = t.s / d;
    const double dcg = std::sqrt(std::max(0.0, (d - t.s) * (d + t.s)));  // d cos gamma
    const Turn g{dcg / d, sg};
    // dgamma/dt = cos t / (d cos gamma); its limit is 1 for a light on the surface at grazing.
    const double dg = dcg > 0.0 ? t.c * dt / dcg : dt;
    // |L - P1| = d cos gamma - cos t, without the cancellation for a light near the surface.
    const double to_entry = dcg + t.c > 0.0 ? (d - 1.0) * ((d + 1.0) / (dcg + t.c)) : 0.0;
    st.ex = -g.c;  // emission direction: polar angle pi - gamma
    st.ey = g.s;
    st.sin_emission = sg;
    st.demission = dg;
    const Turn entry = t * conj(g);  // polar angle t - gamma of the entry point
    st.fx = entry.c;
    st.fy = entry.s;
    if (family.kind == Kind::Through) {
      // The chord subtends pi - 2t': exit at pi + (t - gamma - 2t'); each crossing turns the ray
      // by t - t': direction pi + 2(t - t') - gamma.
      const Turn exit = entry * conj(doubled(tp));
      const Turn dir = exit * t;
      st.ox = -exit.c;
      st.oy = -exit.s;
      st.ux = -dir.c;
      st.uy = -dir.s;
      st.dphi = dt - dg - 2.0 * dtp;
      st.dbeta = 2.0 * (dt - dtp) - dg;
      st.lead = to_entry + 2.0 * tp.c;
    } else {
      const Turn dir = entry * conj(tp);  // direction pi + t - t' - gamma
      st.ox = st.fx;
      st.oy = st.fy;
      st.ux = -dir.c;
      st.uy = -dir.s;
      st.dphi = dt - dg;
      st.dbeta = dt - dtp - dg;
      st.lead = to_entry;
    }
  } else {
    // Light inside at (d, 0), d < 1; s is the emission angle measured from the axis direction
    // +branch (pointing away from C for the forward branch). The internal angle at the exit is
    // tau, sin tau = d sin s (impact parameter); the outgoing angle has sine n sin tau.
    const double sig = family.branch;
    const Turn tau = turn_from_sine(d * param.s);
    const Turn tauo = turn_from_sine(std::clamp(n * tau.s, -1.0, 1.0));
    const double dtau = d * param.c / tau.c;
    const double dtauo = n * d * param.c / std::max(tauo.c, kMinCosine);
    // Polar angles: exit point base + s - sig tau, outgoing direction that + sig tauo, where the
    // branch's base is 0 or pi (cos(base + a) = sig cos a).
    const Turn exit = param * (sig > 0.0 ? conj(tau) : tau);
    const Turn dir = exit * (sig > 0.0 ? tauo : conj(tauo));
    st.ox = sig * exit.c;
    st.oy = sig * exit.s;
    st.ux = sig * dir.c;
    st.uy = sig * dir.s;
    st.dphi = 1.0 - sig * dtau;
    st.dbeta = 1.0 - sig * (dtau - dtauo);
    st.fx = st.ox;
    st.fy = st.oy;
    st.ex = sig * param.c;
    st.ey = sig * param.s;
    st.sin_emission = sig * param.s;
    st.demission = 1.0;
    // Distance to the exit: cos tau - sig d cos s, without cancellation when both are positive.
    const double toward = sig * d * param.c;
    st.lead = toward > 0.0 ? (1.0 - d) * (1.0 + d) / (tau.c + toward) : tau.c - toward;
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
  // No tolerance here: a light just inside the glass sends half its rays straight out through
  // the nearby surface, one just outside refracts every entering ray at its own position. The
  // two differ physically, and the light-inside family is well-conditioned up to d = 1.
  light_inside_ = dist < radius;
  if (!light_inside_) d_ = std::max(d_, 1.0);  // rounding of dist / radius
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
  // Rounding of f: products of unit vectors with coordinates up to |x| (and 1 for the vertex).
  const double tolerance = 32.0 * kEpsilon * (1.0 + std::hypot(xa, rho));

  auto full = [&](double s) {
    ++stats.evaluations;
    return residual(evaluate(family, s).sample(), xa, rho);
  };

  // Per-thread scratch: no allocation per query once warm.
  thread_local std::vector<GridPoint> grid;
  thread_local std::vector<Root> roots;
  roots.clear();
  RootCounts counts;
  if (!on_axis) {
    grid.resize(samples.size());
    for (size_t i = 0; i < samples.size(); ++i) {
      const Residual r = residual(samples[i], xa, rho);
      grid[i] = {samples[i].s, r.f, r.df};
    }
    stats.samples += grid.size();
    find_roots(
        grid,
        [&](double s) {
          const Residual r = full(s);
          return ValueSlope{r.f, r.df};
        },
        [&](double, double v) { return std::abs(v) <= tolerance; }, family.skip_end_zeros,
        roots, counts);
  } else {
    // On the axis f is odd in s: f(0) = 0 is the axial path, and each other root s stands for a
    // ring (s and -s, all meridional planes). Roots of h = f / sin s on s >= 0 find the rings,
    // also those that shrink onto the axis near the paraxial focus.
    auto h = [](double s, double f, double df) {
      const double sn = std::sin(s), cs = std::cos(s);
      if (sn == 0.0) return ValueSlope{df / cs, 0.0};  // h is even: h'(0) = 0
      return ValueSlope{f / sn, (df * sn - f * cs) / (sn * sn)};
    };
    grid.clear();
    for (size_t i = samples.size() / 2; i < samples.size(); ++i) {
      const Residual r = residual(samples[i], xa, 0.0);
      const ValueSlope vs = h(samples[i].s, r.f, r.df);
      grid.push_back({samples[i].s, vs.v, vs.dv});
    }
    stats.samples += grid.size();
    find_roots(
        grid,
        [&](double s) {
          const Residual r = full(s);
          return h(s, r.f, r.df);
        },
        [&](double s, double v) { return std::abs(v * std::sin(s)) <= tolerance; },
        family.skip_end_zeros, roots, counts);
  }

  stats.critical_points += counts.critical_points;
  stats.dip_searches += counts.dip_searches;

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
    path.focusing = singular ? kInfinity : focusing / radius_ / radius_;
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
      // F = |sin gamma| |dgamma/ds| / (rho |f'|). The rays of ds around s and of dpsi in azimuth
      // about the axis leave the light in the solid angle |sin gamma| |dgamma/ds| ds dpsi. At x
      // they cover, perpendicular to the arriving ray, |f'| ds in the meridional plane (f' is
      // the rate at which the ray's line sweeps past the fixed x) times rho dpsi across it.
      // Without refraction f(s) = r sin(gamma - gamma_x) at distance r, so f' = r dgamma/ds at the
      // root, and rho = r sin gamma: F = 1/r^2.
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
  const double miss = length(oc - w * b);  // the line's distance from C (stable form)
  const double disc = (radius_ - miss) * (radius_ + miss);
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
  // R^2 - (distance of the line from C)^2, not b^2 - (|oc|^2 - R^2), which cancels
  // catastrophically for a distant light (Haines et al., Ray Tracing Gems, ch. 7).
  const double miss = length(oc - d * b);
  const double disc = (radius - miss) * (radius + miss);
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
