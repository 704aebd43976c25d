#include "integrators/light_paths/path_wavefront.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>

namespace lmm {

namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();
// Emission cones wider than this (half-angle, radians) are covered by the six faces of a cube
// instead: the gnomonic map of one face stretches too much towards 90 degrees.
constexpr double kMaxConeHalfAngle = 1.15;
// Neighbouring cube faces overlap by this much (in tangent units) so that no tube is lost on a
// seam; the duplicate check removes the paths found twice.
constexpr double kCubeOverlap = 1.04;
// Levels of 2 x 2 subdivision of a cell whose corners cross different sequences: a silhouette
// is then resolved to 1/64 of a cell.
constexpr int kMaxRefinement = 6;
// On a mesh refracted facet by facet most such cells straddle a facet edge, where the tubes of
// the two facets part and no path lies between them: 1/8 of a cell finds the paths near the
// edge at an eighth of the cost (a 12-triangle slab: 1.6 s and ~200 MB at 6 levels).
constexpr int kMaxFacetedRefinement = 3;
constexpr int kMaxNewtonIterations = 30;
constexpr int kMaxHalvings = 24;
// Newton converges when x is this close to the final ray (relative to the scene).
constexpr double kRelativeTolerance = 1e-9;
// ... and is accepted down to this when no step descends any more (kinks at mesh edges).
constexpr double kAcceptanceTolerance = 1e-7;

constexpr uint8_t kFirstHere = 1, kLone = 2;

}  // namespace

Vec3 Wavefront::direction(const Face& f, double u, double v) const {
  return normalize(f.axis + f.e1 * u + f.e2 * v);
}

Wavefront::Wavefront(const RefractiveTracer& tracer, const Vec3& light, const Refractor& refractor,
                     uint32_t refractor_index, int resolution, bool skip_lone_sphere)
    : tracer_(tracer), light_(light), refractor_index_(refractor_index),
      refractor_id_(refractor.id), skip_lone_sphere_(skip_lone_sphere),
      max_refinement_(refractor.faceted ? kMaxFacetedRefinement : kMaxRefinement) {
  n_ = 1;
  while (n_ < std::max(2, resolution)) n_ *= 2;
  const Vec3 to_centre = refractor.centre - light;
  const double d = length(to_centre);
  const double half_angle = d > refractor.radius ? std::asin(std::min(1.0, refractor.radius / d))
                                                 : kInfinity;
  if (half_angle <= kMaxConeHalfAngle) {
    Face f;
    f.axis = to_centre / d;
    orthonormal_basis(f.axis, f.e1, f.e2);
    f.extent = std::tan(half_angle) * 1.01;
    faces_.push_back(f);
  } else {
    const Vec3 axes[3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    for (int a = 0; a < 3; ++a)
      for (double sign : {1.0, -1.0}) {
        Face f;
        f.axis = axes[a] * sign;
        f.e1 = axes[(a + 1) % 3];
        f.e2 = cross(f.axis, f.e1);
        f.extent = kCubeOverlap;
        faces_.push_back(f);
      }
  }

  const int side = n_ + 1;
  const size_t vertices = size_t(side) * side;
  first_.resize(faces_.size());
  for (uint32_t face = 0; face < faces_.size(); ++face) {
    std::vector<CornerRay> grid(vertices);
    tbb::parallel_for(0, side, [&](int j) {
      LightRayTrace trace;
      for (int i = 0; i < side; ++i)
        trace_corner(face, grid_u(i), grid_u(j), grid[size_t(j) * side + i], trace);
    });
    rays_ += vertices;
    uint32_t max_k = 0;
    std::vector<uint32_t>& first = first_[face];
    first.resize(vertices + 1);
    for (size_t v = 0; v < vertices; ++v) {
      first[v] = uint32_t(records_.size());
      records_.insert(records_.end(), grid[v].segments.begin(), grid[v].segments.end());
      if (!grid[v].segments.empty())
        max_k = std::max(max_k, uint32_t(grid[v].segments.size() - 1));
    }
    first[vertices] = uint32_t(records_.size());

    // Cells whose corners agree give two tubes each; cells whose corners disagree on the
    // crossing sequence are refined into finer tubes. Per row in parallel, concatenated in row
    // order (deterministic).
    std::vector<std::vector<RefinedTube>> per_row(static_cast<size_t>(n_));
    tbb::parallel_for(0, n_, [&](int cj) {
      LightRayTrace trace;
      std::vector<RefinedTube>& out = per_row[size_t(cj)];
      for (int ci = 0; ci < n_; ++ci) {
        const CornerRay* c[4] = {&grid[size_t(cj) * side + ci], &grid[size_t(cj) * side + ci + 1],
                                 &grid[size_t(cj + 1) * side + ci + 1],
                                 &grid[size_t(cj + 1) * side + ci]};
        bool any = false;
        for (const CornerRay* r : c) any = any || !r->segments.empty();
        if (!any) continue;
        if (uniform(c, max_k)) {
          // refine() at its depth limit emits the cell's own two triangles.
          refine(face, c, max_refinement_, max_k, out, trace);
        } else {
          refine(face, c, 0, max_k + 2, out, trace);
        }
      }
    });
    std::vector<std::vector<Tube>> by_k;
    for (const auto& row : per_row)
      for (const RefinedTube& t : row) {
        if (by_k.size() <= t.k) by_k.resize(t.k + 1);
        by_k[t.k].push_back(t.tube);
      }
    for (uint32_t k = 1; k < by_k.size(); ++k)
      if (!by_k[k].empty()) trees_.emplace_back(face, k, std::move(by_k[k]), tracer_.scale());
  }
}

void Wavefront::trace_corner(uint32_t face, double u, double v, CornerRay& out,
                             LightRayTrace& trace) const {
  out.u = u;
  out.v = v;
  out.segments.clear();
  tracer_.trace(light_, direction(faces_[face], u, v), trace);
  // Only rays whose first refraction is on this refractor belong to its wavefront.
  if (trace.segments.size() < 2 || !(trace.segments[1].first_refractor == refractor_id_)) return;
  for (const TracedSegment& s : trace.segments) {
    SegmentRecord r;
    for (int c = 0; c < 3; ++c) {
      r.origin[c] = float(s.origin[c]);
      r.direction[c] = float(s.direction[c]);
    }
    r.length = float(s.length);
    r.key = s.key;
    r.flags = uint8_t((s.first_refractor == refractor_id_ ? kFirstHere : 0) |
                      (s.one_refractor ? kLone : 0));
    out.segments.push_back(r);
  }
}

const Wavefront::SegmentRecord* Wavefront::usable(const std::vector<SegmentRecord>& segments,
                                                  uint32_t k) const {
  if (k >= segments.size()) return nullptr;
  const SegmentRecord& r = segments[k];
  if (!(r.flags & kFirstHere)) return nullptr;
  if (skip_lone_sphere_ && (r.flags & kLone) && k <= 2) return nullptr;
  return &r;
}

bool Wavefront::uniform(const CornerRay* const c[4], uint32_t max_k) const {
  size_t longest = 0;
  for (int q = 0; q < 4; ++q) longest = std::max(longest, c[q]->segments.size());
  for (uint32_t k = 1; k < std::max<size_t>(longest, max_k + 1); ++k) {
    const SegmentRecord* r0 = usable(c[0]->segments, k);
    for (int q = 1; q < 4; ++q) {
      const SegmentRecord* r = usable(c[q]->segments, k);
      if ((r == nullptr) != (r0 == nullptr) || (r && r->key != r0->key)) return false;
    }
  }
  return true;
}

Tube Wavefront::make_tube(const SegmentRecord* const c[3], const double u[3],
                         const double v[3]) {
  Tube t;
  for (int a = 0; a < 3; ++a) {
    for (int i = 0; i < 3; ++i) {
      t.corner[a].origin[i] = c[a]->origin[i];
      t.corner[a].direction[i] = c[a]->direction[i];
    }
    t.corner[a].length = c[a]->length;
    t.u[a] = float(u[a]);
    t.v[a] = float(v[a]);
  }
  t.key = c[0]->key;
  return t;
}

void Wavefront::refine(uint32_t face, const CornerRay* const c[4], int depth, uint32_t max_k,
                       std::vector<RefinedTube>& out, LightRayTrace& trace) const {
  if (depth >= max_refinement_ || uniform(c, max_k)) {
    const int tri[2][3] = {{0, 1, 2}, {0, 2, 3}};
    size_t longest = 0;
    for (int q = 0; q < 4; ++q) longest = std::max(longest, c[q]->segments.size());
    for (uint32_t k = 1; k < longest; ++k)
      for (const auto& t : tri) {
        const SegmentRecord* r[3];
        double u[3], v[3];
        bool ok = true;
        for (int a = 0; a < 3 && ok; ++a) {
          r[a] = usable(c[t[a]]->segments, k);
          ok = r[a] && r[a]->key == (r[0] ? r[0]->key : 0);
          u[a] = c[t[a]]->u;
          v[a] = c[t[a]]->v;
        }
        if (ok) out.push_back({k, make_tube(r, u, v)});
      }
    return;
  }
  const double u0 = c[0]->u, u1 = c[1]->u, v0 = c[0]->v, v1 = c[3]->v;
  const double um = 0.5 * (u0 + u1), vm = 0.5 * (v0 + v1);
  CornerRay bottom, right, top, left, centre;
  trace_corner(face, um, v0, bottom, trace);
  trace_corner(face, u1, vm, right, trace);
  trace_corner(face, um, v1, top, trace);
  trace_corner(face, u0, vm, left, trace);
  trace_corner(face, um, vm, centre, trace);
  const CornerRay* quads[4][4] = {{c[0], &bottom, &centre, &left},
                                  {&bottom, c[1], &right, &centre},
                                  {&centre, &right, c[2], &top},
                                  {&left, &centre, &top, c[3]}};
  for (const auto& q : quads) refine(face, q, depth + 1, max_k, out, trace);
}

double Wavefront::grid_u(int i) const {
  // Every face has the same extent (one cone or the cube), so one grid serves all.
  const double e = faces_.front().extent;
  return -e + 2.0 * e * double(i) / double(n_);
}

const Wavefront::SegmentRecord* Wavefront::segment(uint32_t face, int i, int j, uint32_t k) const {
  const size_t v = size_t(j) * (n_ + 1) + i;
  const uint32_t begin = first_[face][v], end = first_[face][v + 1];
  if (begin + k >= end) return nullptr;
  const SegmentRecord& r = records_[begin + k];
  if (!(r.flags & kFirstHere)) return nullptr;
  if (skip_lone_sphere_ && (r.flags & kLone) && k <= 2) return nullptr;
  return &r;
}

bool Wavefront::seeds(const Vec3& x, size_t max_seeds, std::vector<TubeSeed>& out,
                      LightPathCounters& counters) const {
  // One seed past the budget tells a truncated query from one that had exactly max_seeds.
  const size_t limit = out.size() + max_seeds + 1;
  for (const TubeTree& tree : trees_)
    if (!tree.seeds(x, limit, out, counters)) break;
  if (out.size() < limit) return true;
  out.pop_back();
  return false;
}

bool Wavefront::evaluate(const Vec3& x, const TubeSeed& seed, const Vec3& f1, const Vec3& f2,
                         double u, double v, double r[2], LightRayTrace& trace,
                         LightPathCounters& counters, bool& left_sequence) const {
  tracer_.trace(light_, direction(faces_[seed.face], u, v), trace);
  ++counters.traces;
  if (trace.segments.size() <= seed.k || trace.segments[seed.k].key != seed.key) {
    left_sequence = true;
    return false;
  }
  const TracedSegment& s = trace.segments[seed.k];
  const double denom = dot(s.direction, seed.plane_normal);
  if (denom < 0.01) {
    left_sequence = true;
    return false;
  }
  const Vec3 q = s.origin + s.direction * (dot(x - s.origin, seed.plane_normal) / denom);
  r[0] = dot(q - x, f1);
  r[1] = dot(q - x, f2);
  return std::isfinite(r[0]) && std::isfinite(r[1]);
}

bool Wavefront::solve(const Vec3& x, const TubeSeed& seed, double max_gain, LightPath& path,
                      LightPathCounters& counters, LightRayTrace& trace) const {
  ++counters.newton_solves;
  auto fail = [&](PathFailure why) {
    ++counters.failures[size_t(why)];
    return false;
  };
  Vec3 f1, f2;
  orthonormal_basis(seed.plane_normal, f1, f2);
  const double cell = 2.0 * faces_[seed.face].extent / n_;
  const double h = 1e-5 * cell, max_step = 2.0 * cell;
  const double tolerance = kRelativeTolerance * tracer_.scale();
  double u = seed.u, v = seed.v, r[2];
  bool left = false;
  if (!evaluate(x, seed, f1, f2, u, v, r, trace, counters, left))
    return fail(trace.end == TraceEnd::TotalInternalReflection
                    ? PathFailure::TotalInternalReflection
                    : PathFailure::LeftSequence);
  double jacobian[2][2] = {};
  // The Jacobian by one-sided differences, stepping away from a sequence boundary if needed.
  auto differentiate = [&](double pu, double pv, const double r0[2]) {
    for (int axis = 0; axis < 2; ++axis) {
      bool ok = false;
      for (double sign : {1.0, -1.0}) {
        double rs[2];
        bool unused = false;
        const double du = axis == 0 ? sign * h : 0.0, dv = axis == 1 ? sign * h : 0.0;
        if (evaluate(x, seed, f1, f2, pu + du, pv + dv, rs, trace, counters, unused)) {
          jacobian[0][axis] = (rs[0] - r0[0]) / (sign * h);
          jacobian[1][axis] = (rs[1] - r0[1]) / (sign * h);
          ok = true;
          break;
        }
      }
      if (!ok) return false;
    }
    return true;
  };
  bool converged = false;
  int iteration = 0;
  for (; iteration < kMaxNewtonIterations; ++iteration) {
    const double norm = std::hypot(r[0], r[1]);
    if (norm <= tolerance) {
      converged = true;
      break;
    }
    if (!differentiate(u, v, r)) return fail(PathFailure::LeftSequence);
    const double det = jacobian[0][0] * jacobian[1][1] - jacobian[0][1] * jacobian[1][0];
    if (!(std::abs(det) > 0.0) || !std::isfinite(det)) return fail(PathFailure::NoDescent);
    double du = -(jacobian[1][1] * r[0] - jacobian[0][1] * r[1]) / det;
    double dv = -(-jacobian[1][0] * r[0] + jacobian[0][0] * r[1]) / det;
    const double step = std::hypot(du, dv);
    if (step > max_step) {
      du *= max_step / step;
      dv *= max_step / step;
    }
    // Never accept a worse residual: halve until it drops.
    bool accepted = false;
    left = false;
    double lambda = 1.0;
    for (int halving = 0; halving < kMaxHalvings; ++halving, lambda *= 0.5) {
      double rn[2];
      if (evaluate(x, seed, f1, f2, u + lambda * du, v + lambda * dv, rn, trace, counters, left) &&
          std::hypot(rn[0], rn[1]) < norm) {
        u += lambda * du;
        v += lambda * dv;
        r[0] = rn[0];
        r[1] = rn[1];
        accepted = true;
        break;
      }
    }
    if (!accepted) {
      // On an edge of a mesh the interpolated normal has a kink and the finite-difference
      // Jacobian stops descending just above the tolerance: a residual within the acceptance
      // tolerance is a solution all the same.
      if (norm <= kAcceptanceTolerance * tracer_.scale()) {
        converged = true;
        break;
      }
      counters.newton_iterations += uint64_t(iteration + 1);
      return fail(left ? PathFailure::LeftSequence : PathFailure::NoDescent);
    }
  }
  counters.newton_iterations += uint64_t(iteration);
  if (!converged) return fail(PathFailure::NotConverged);
  // F from the Jacobian at the solution, then the trace of the solution itself.
  const bool have_jacobian = differentiate(u, v, r);
  if (!evaluate(x, seed, f1, f2, u, v, r, trace, counters, left))
    return fail(PathFailure::LeftSequence);
  const TracedSegment& s = trace.segments[seed.k];
  const double along = dot(x - s.origin, s.direction);
  const double slack = tracer_.end_tolerance();
  if (along < -slack || along > s.length + slack) return fail(PathFailure::Blocked);

  path.emission_direction = direction(faces_[seed.face], u, v);
  path.arrival_direction = s.direction;
  path.length = s.path_length + length(x - s.origin);
  path.transmittance = tracer_.transmittance_at(trace, seed.k, along);
  path.refractions = int(seed.k);
  path.solver = PathSolver::Wavefront;
  const double det = jacobian[0][0] * jacobian[1][1] - jacobian[0][1] * jacobian[1][0];
  const double jacobian_area = std::abs(det) * std::abs(dot(s.direction, seed.plane_normal));
  const double w = 1.0 + u * u + v * v;
  const double focusing = have_jacobian ? 1.0 / (w * std::sqrt(w) * jacobian_area) : kInfinity;
  const double length2 = path.length * path.length;
  path.singular = !(focusing * length2 <= max_gain);
  path.focusing = path.singular ? max_gain / length2 : focusing;
  return true;
}

size_t Wavefront::bytes() const {
  size_t total = records_.size() * sizeof(SegmentRecord);
  for (const TubeTree& t : trees_) total += t.bytes();
  for (const auto& f : first_) total += f.size() * sizeof(uint32_t);
  return total;
}

}  // namespace lmm
