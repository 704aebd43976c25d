#pragma once
// Exact refracted light paths from a point light through ONE refracting sphere to a receiver
// point: the "with refraction" paths of formulas 3 and 4 (docs: method.md sections
// 4-5, refracted-paths-notes.md "Exact solution for one sphere"). Pure double-precision geometry,
// no Embree; blocking by other geometry and the kt weights are the caller's business.
//
// Method. By symmetry every path lies in the meridional plane through the light L, the centre C
// and the receiver x. The rays leaving L form a one-parameter family in that plane (parameter s:
// the incidence angle at the entry point, or the internal angle for bubbles, or the emission
// angle for a light inside the glass). The residual f(s) is the signed distance of x from the
// last segment's line, and the paths are the roots of f with x in front of the last vertex.
// f and f' (analytic) are sampled on a grid of 257 s, Chebyshev-spaced (the x-independent part
// is tabulated per light, so a sample costs ~10 flops); sign changes of f' (and dips of f'
// hidden between samples, found from a Hermite fit of f) split the grid into monotone pieces
// that hold at most one root each; each critical point and each root is refined with Brent's
// method to machine precision (integrators/light_paths/sphere_paths_roots.h). Roots at folds (f = f' = 0) and on
// the axis (x on the line LC: a ring of paths) are reported once, flagged singular, with
// infinite focusing. Entry on the lit side and transmission (no total internal reflection) hold
// by construction: the parameter interval contains only the rays that enter and leave.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

#include "core/math.h"

namespace lmm {

struct RefractedPath {
  // The path is light -> entry [-> exit] -> x. `entry` is the first vertex on the sphere and
  // `exit` the second (has_exit). One vertex only (has_exit == false) when x is inside the glass
  // (entry = where the light enters) or the light is inside it (entry = where the light leaves).
  Vec3 entry;
  Vec3 exit;
  bool has_exit = false;
  Vec3 emission_direction;  // unit, from the light towards `entry`
  Vec3 arrival_direction;   // unit direction of the last segment, from the last vertex towards x
  double length = 0.0;      // |L - entry| + |entry - exit| + |exit - x| (geometric, not optical)
  // F: solid angle leaving the light per unit area at x perpendicular to the arriving ray (1/r^2
  // in free space). Irradiance at x from this path: I * kt^crossings * F * |cos theta_x|. +inf
  // when singular.
  double focusing = 0.0;
  // F is infinite: x on the axis LC where a ring of paths meets (one representative path of the
  // ring is reported), or on a fold caustic (two paths merged into this one). Average such
  // points over a lattice cell rather than storing inf.
  bool singular = false;
  int crossings = 0;  // sphere surfaces crossed: 2 (through), 1 (x or the light inside the glass)
};

struct SpherePathStats {
  uint64_t queries = 0;           // receiver points asked for
  uint64_t samples = 0;           // grid samples of f, f' (cheap, from the per-light table)
  uint64_t evaluations = 0;       // full evaluations of the ray family in refinement
  uint64_t critical_points = 0;   // zeros of f' refined (fold directions)
  uint64_t dip_searches = 0;      // minimisations of |f'| between samples (hidden fold pairs)
  uint64_t roots = 0;             // zeros of f found, before the "x in front" test
  uint64_t rejected_behind = 0;   // roots with x behind the last vertex (the line, not the ray)
  uint64_t paths = 0;             // paths reported
  uint64_t singular_paths = 0;    // of which singular (axis rings, folds)
  uint64_t straight = 0;          // queries answered by the straight segment (eta ~ 1)

  SpherePathStats& operator+=(const SpherePathStats& o);
};

// |eta - 1| at or below this: the sphere does not bend light (double-precision round-off of the
// decimal 1.0001 included), and the one path is the straight segment if it crosses the sphere.
inline constexpr double kStraightEtaTolerance = 1e-4 * (1.0 + 1e-9);

// Grid intervals per parameter interval. Tests find the same paths with 16x as many; measured on
// 600k receivers around and behind spheres (eta 1.33-4, lights at 1.05 R to 1000 R, focal
// regions included), even 16 intervals missed none: 256 is a wide margin at a few ns a sample.
inline constexpr int kDefaultSpherePathSamples = 256;

// The paths from one light through one sphere to any number of receivers. Construction tabulates
// the ray family (2 x 257 evaluations, ~30 us); a query then costs ~2 us (about 11 full
// evaluations to refine a critical point and the roots). Immutable after construction:
// paths() may be called from many threads at once.
//
// Conventions and cases:
// - eta = n_inside / n_outside (> 0). eta < 1 is a bubble: total internal reflection at entry
//   removes the rays beyond the critical angle. A light inside the glass with eta > 1 loses the
//   rays beyond the critical angle at exit. Reflected rays are never paths here.
// - A receiver within 1e-10 R of the surface counts as outside (the light that has crossed it).
//   A light is inside iff |L - C| < R, without tolerance (on the surface it is outside).
// - Light outside: x outside -> paths with 2 crossings; x inside -> 1 crossing. Light inside:
//   x outside -> 1 crossing; x inside -> no path here (the straight segment, which crosses no
//   surface, is the caller's unrefracted term u of formula 4).
// - |eta - 1| <= kStraightEtaTolerance: the straight segment L -> x if it crosses the surface,
//   with F = 1/|L - x|^2 (paths through the near-grazing family, which carry vanishing flux,
//   are not searched for).
// - x on the axis LC (within 1e-12 of the scene scale): the axial path with finite F (the limit
//   of the off-axis formula), plus one representative of each ring of paths, singular.
// All thresholds are relative to R and the distances involved: scaling the inputs scales the
// outputs (F by 1/scale^2).
class SphereLightPaths {
 public:
  SphereLightPaths(const Vec3& light, const Vec3& centre, double radius, double eta,
                   int samples = kDefaultSpherePathSamples);

  // Appends the paths to x to `out` (does not clear it). Never produces NaN.
  void paths(const Vec3& x, std::vector<RefractedPath>& out, SpherePathStats* stats = nullptr) const;

  bool light_inside() const { return light_inside_; }
  bool straight() const { return straight_; }

 private:
  friend void sphere_refracted_paths(const Vec3&, const Vec3&, double, double, const Vec3&,
                                     std::vector<RefractedPath>&, SpherePathStats*);
  // only_for: tabulate just the family that receiver needs (the one-shot free function).
  SphereLightPaths(const Vec3& light, const Vec3& centre, double radius, double eta, int samples,
                   const Vec3* only_for);

  // The x-independent part of the residual at one grid parameter s (units of R, C at the origin,
  // the light on the +axis): f = u x (x - O), f' = -beta' (u . (x - O)) - phi' (u . O) where O is
  // the last vertex (on the unit circle), u the last direction, phi and beta their polar angles.
  struct Sample {
    double s, ux, uy, cross_uo, dot_uo, dbeta, dphi;
  };
  // Through: light outside, two crossings. Into: light outside, x inside the glass. OutOf: light
  // inside, `branch` +1 for emission directions towards the light's side of the centre (angle
  // from the axis within 90 degrees), -1 for the others.
  enum class Kind : uint8_t { Through, Into, OutOf };
  struct Family {
    Kind kind = Kind::Through;
    int branch = 1;
    bool skip_end_zeros = false;  // the ends are shared with the other branch: count roots once
    std::vector<Sample> samples;  // Chebyshev-spaced over the parameter interval, s = 0 included
  };
  struct State;
  State evaluate(const Family& family, double s) const;
  void build(Kind kind, int branch);
  void solve(const Family& family, double xa, double rho, bool on_axis, const Vec3& axis,
             const Vec3& e, std::vector<RefractedPath>& out, SpherePathStats& stats) const;
  void straight_path(const Vec3& x, bool x_inside, std::vector<RefractedPath>& out,
                     SpherePathStats& stats) const;

  Vec3 light_, centre_;
  double radius_ = 1.0, eta_ = 1.0;
  double d_ = 0.0;  // |L - C| / R
  Vec3 axis_;       // unit, from C towards L (chosen per receiver when the light is at C)
  bool light_inside_ = false;
  bool straight_ = false;
  int samples_ = kDefaultSpherePathSamples;
  // Light outside: Through and Into. Light inside: OutOf forward and backward.
  std::vector<Family> families_;
};

// All refracted paths from a point light through the sphere to x (appended to out). One-shot
// form of SphereLightPaths: tabulates only the family x needs (~15 us a call); use the class
// for many x.
void sphere_refracted_paths(const Vec3& light, const Vec3& centre, double radius, double eta,
                            const Vec3& x, std::vector<RefractedPath>& out,
                            SpherePathStats* stats = nullptr);

// Forward trace of one emission direction from the light: the ray leaving the sphere after
// refraction at every crossing (origin on the sphere, unit direction), or nothing when the ray
// misses the sphere or is totally internally reflected. `inside`, when given, receives the
// segment inside the glass (unit direction, tmax = its length). Independent 3-D code (core's
// refract()); the oracle of the tests.
std::optional<Ray> forward_trace_through_sphere(const Vec3& light, const Vec3& centre,
                                                double radius, double eta, const Vec3& direction,
                                                Ray* inside = nullptr);

}  // namespace lmm
