#include "accel/path_wavefront.h"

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
// A receiver counts as inside a linearised tube down to this barycentric coordinate: the tube
// is curved between its corners, and Newton decides.
constexpr double kBarycentricMargin = 0.05;
// The corner bound of a cell is widened by this factor for the rays between its corners.
constexpr double kCellInflation = 1.25;
// Levels of 2 x 2 subdivision of a cell whose corners cross different sequences: a silhouette
// is then resolved to 1/64 of a cell.
constexpr int kMaxRefinement = 6;
constexpr int kMaxNewtonIterations = 30;
constexpr int kMaxHalvings = 24;
// Newton converges when x is this close to the final ray (relative to the scene).
constexpr double kRelativeTolerance = 1e-9;
// ... and is accepted down to this when no step descends any more (kinks at mesh edges).
constexpr double kAcceptanceTolerance = 1e-7;

constexpr uint8_t kFirstHere = 1, kLone = 2;

Vec3 to_vec(const float* f) { return {f[0], f[1], f[2]}; }

double angle_between(const Vec3& a, const Vec3& b) {
  return std::atan2(length(cross(a, b)), dot(a, b));
}

}  // namespace

Vec3 Wavefront::direction(const Face& f, double u, double v) const {
  return normalize(f.axis + f.e1 * u + f.e2 * v);
}

Wavefront::Wavefront(const RefractiveTracer& tracer, const Vec3& light, const Refractor& refractor,
                     uint32_t refractor_index, int resolution, bool skip_lone_sphere)
    : tracer_(tracer), light_(light), refractor_index_(refractor_index),
      refractor_id_(refractor.id), skip_lone_sphere_(skip_lone_sphere) {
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
  mixed_.resize(faces_.size());
  micro_.resize(faces_.size());
  micro_first_.resize(faces_.size());
  uint32_t max_k = 0;
  for (uint32_t face = 0; face < faces_.size(); ++face) {
    std::vector<CornerRay> grid(vertices);
    tbb::parallel_for(0, side, [&](int j) {
      LightRayTrace trace;
      for (int i = 0; i < side; ++i)
        trace_corner(face, grid_u(i), grid_u(j), grid[size_t(j) * side + i], trace);
    });
    rays_ += vertices;
    std::vector<uint32_t>& first = first_[face];
    first.resize(vertices + 1);
    for (size_t v = 0; v < vertices; ++v) {
      first[v] = uint32_t(records_.size());
      records_.insert(records_.end(), grid[v].segments.begin(), grid[v].segments.end());
      if (!grid[v].segments.empty())
        max_k = std::max(max_k, uint32_t(grid[v].segments.size() - 1));
    }
    first[vertices] = uint32_t(records_.size());

    // Cells whose corners disagree on the crossing sequence are refined into micro tubes.
    const size_t cells = size_t(n_) * n_;
    std::vector<uint8_t>& mixed = mixed_[face];
    mixed.assign(cells, 0);
    std::vector<std::vector<MicroTube>> per_cell(cells);
    std::atomic<size_t> refined_rays{0};
    tbb::parallel_for(0, n_, [&](int cj) {
      LightRayTrace trace;
      for (int ci = 0; ci < n_; ++ci) {
        const CornerRay* c[4] = {&grid[size_t(cj) * side + ci], &grid[size_t(cj) * side + ci + 1],
                                 &grid[size_t(cj + 1) * side + ci + 1],
                                 &grid[size_t(cj + 1) * side + ci]};
        bool any = false;
        for (const CornerRay* r : c) any = any || !r->segments.empty();
        if (!any || uniform(c, max_k)) continue;
        mixed[size_t(cj) * n_ + ci] = 1;
        refine(face, c, 0, max_k + 2, per_cell[size_t(cj) * n_ + ci], trace);
      }
    });
    std::vector<uint32_t>& micro_first = micro_first_[face];
    micro_first.resize(cells + 1);
    for (size_t c = 0; c < cells; ++c) {
      micro_first[c] = uint32_t(micro_[face].size());
      for (const MicroTube& t : per_cell[c]) max_k = std::max(max_k, t.k);
      micro_[face].insert(micro_[face].end(), per_cell[c].begin(), per_cell[c].end());
    }
    micro_first[cells] = uint32_t(micro_[face].size());
  }
  for (uint32_t face = 0; face < faces_.size(); ++face)
    for (uint32_t k = 1; k <= max_k; ++k) build_tree(face, k);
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
      r.origin[c] = float((&s.origin.x)[c]);
      r.direction[c] = float((&s.direction.x)[c]);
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

void Wavefront::refine(uint32_t face, const CornerRay* const c[4], int depth, uint32_t max_k,
                       std::vector<MicroTube>& out, LightRayTrace& trace) const {
  if (depth == kMaxRefinement || uniform(c, max_k)) {
    const int tri[2][3] = {{0, 1, 2}, {0, 2, 3}};
    for (uint32_t k = 1; k <= max_k; ++k)
      for (const auto& t : tri) {
        MicroTube m;
        m.k = k;
        bool ok = true;
        for (int a = 0; a < 3 && ok; ++a) {
          const SegmentRecord* r = usable(c[t[a]]->segments, k);
          ok = r && (a == 0 || r->key == m.corner[0].key);
          if (!ok) break;
          m.corner[a] = *r;
          m.u[a] = c[t[a]]->u;
          m.v[a] = c[t[a]]->v;
        }
        if (ok) out.push_back(m);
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

void Wavefront::build_tree(uint32_t face, uint32_t k) {
  Tree tree;
  tree.face = face;
  tree.k = k;
  tree.triangle_mask.assign(size_t(n_) * n_, 0);
  std::vector<Bound> cells(size_t(n_) * n_);
  bool any = false;
  const double slack = 1e-9 * tracer_.scale();
  std::vector<const SegmentRecord*> rays;
  for (int cj = 0; cj < n_; ++cj)
    for (int ci = 0; ci < n_; ++ci) {
      const size_t cell = size_t(cj) * n_ + ci;
      Bound& b = cells[cell];
      b.half_angle = -1.0f;
      rays.clear();
      if (mixed_[face][cell]) {
        for (uint32_t m = micro_first_[face][cell]; m < micro_first_[face][cell + 1]; ++m)
          if (micro_[face][m].k == k)
            for (const SegmentRecord& r : micro_[face][m].corner) rays.push_back(&r);
      } else {
        const SegmentRecord* c[4] = {segment(face, ci, cj, k), segment(face, ci + 1, cj, k),
                                     segment(face, ci + 1, cj + 1, k),
                                     segment(face, ci, cj + 1, k)};
        // Unmixed: all four corners agree, so both triangles are tubes or neither is.
        if (c[0] && c[1] && c[2] && c[3]) {
          tree.triangle_mask[cell] = 3;
          rays.assign(c, c + 4);
        }
      }
      if (rays.empty()) continue;
      any = true;
      Vec3 centre{}, axis{};
      double reach = 0.0;
      for (const SegmentRecord* r : rays) {
        centre += to_vec(r->origin);
        axis += to_vec(r->direction);
        reach = std::max(reach, double(r->length));
      }
      centre = centre / double(rays.size());
      axis = normalize(axis);
      double radius = 0.0, half = 0.0;
      for (const SegmentRecord* r : rays) {
        radius = std::max(radius, length(to_vec(r->origin) - centre));
        half = std::max(half, angle_between(axis, to_vec(r->direction)));
      }
      for (int a = 0; a < 3; ++a) {
        b.centre[a] = float((&centre.x)[a]);
        b.axis[a] = float((&axis.x)[a]);
      }
      b.radius = float(radius * kCellInflation + slack);
      b.half_angle = float(std::min(kPi, half * kCellInflation + 1e-6));
      b.reach = float(reach);
    }
  if (!any) return;
  tree.levels.push_back(std::move(cells));
  for (int width = n_; width > 1; width /= 2) {
    const std::vector<Bound>& below = tree.levels.back();
    const int up = width / 2;
    std::vector<Bound> level(size_t(up) * up);
    for (int j = 0; j < up; ++j)
      for (int i = 0; i < up; ++i) {
        const Bound* kids[4] = {&below[size_t(2 * j) * width + 2 * i],
                                &below[size_t(2 * j) * width + 2 * i + 1],
                                &below[size_t(2 * j + 1) * width + 2 * i],
                                &below[size_t(2 * j + 1) * width + 2 * i + 1]};
        Bound& b = level[size_t(j) * up + i];
        b.half_angle = -1.0f;
        Vec3 centre{}, axis{};
        int count = 0;
        for (const Bound* kid : kids)
          if (kid->half_angle >= 0.0f) {
            centre += to_vec(kid->centre);
            axis += to_vec(kid->axis);
            ++count;
          }
        if (!count) continue;
        centre = centre / double(count);
        const double axis_length = length(axis);
        axis = axis_length > 0.0 ? axis / axis_length : Vec3{1, 0, 0};
        double radius = 0.0, half = axis_length > 0.0 ? 0.0 : kPi, reach = 0.0;
        for (const Bound* kid : kids)
          if (kid->half_angle >= 0.0f) {
            radius = std::max(radius, length(to_vec(kid->centre) - centre) + kid->radius);
            half = std::max(half, angle_between(axis, to_vec(kid->axis)) + kid->half_angle);
            reach = std::max(reach, double(kid->reach));
          }
        for (int a = 0; a < 3; ++a) {
          b.centre[a] = float((&centre.x)[a]);
          b.axis[a] = float((&axis.x)[a]);
        }
        // Rounded up: the float bound must contain the double one.
        b.radius = std::nextafter(float(radius), std::numeric_limits<float>::infinity());
        b.half_angle = float(std::min(kPi, half * (1.0 + 1e-6)));
        b.reach = float(reach);
      }
    tree.levels.push_back(std::move(level));
  }
  trees_.push_back(std::move(tree));
}

namespace {

bool may_contain(const float* centre, float radius, const float* axis, float half_angle,
                 float reach, const Vec3& x) {
  if (half_angle < 0.0f) return false;
  const Vec3 w = x - to_vec(centre);
  const double dist = length(w);
  if (dist <= radius) return true;
  if (dist > double(reach) + radius) return false;
  const double allowed = double(half_angle) + std::asin(std::min(1.0, radius / dist));
  if (allowed >= kPi) return true;
  return dot(w, to_vec(axis)) >= dist * std::cos(allowed);
}

}  // namespace

bool Wavefront::triangle_seed(const SegmentRecord* const c[3], const double u[3],
                              const double v[3], uint32_t face, uint32_t k, const Vec3& x,
                              std::vector<TubeSeed>& out) const {
  Vec3 mean{};
  for (int a = 0; a < 3; ++a) mean += to_vec(c[a]->direction);
  const Vec3 n = normalize(mean);
  Vec3 q[3];
  const double slack = tracer_.end_tolerance();
  for (int a = 0; a < 3; ++a) {
    const Vec3 p = to_vec(c[a]->origin), d = to_vec(c[a]->direction);
    const double denom = dot(d, n);
    if (denom < 0.05) return false;
    // The plane through x may cut a corner's line behind its origin (x close to the surface, the
    // corner ray leaving at a slant): the tube test still holds there, Newton checks the rest.
    const double t = dot(x - p, n) / denom;
    if (t > double(c[a]->length) * 1.05 + slack) return false;
    q[a] = p + d * t;
  }
  const double area = dot(cross(q[1] - q[0], q[2] - q[0]), n);
  if (!(std::abs(area) > 0.0)) return false;
  double b[3];
  b[0] = dot(cross(q[1] - x, q[2] - x), n) / area;
  b[1] = dot(cross(q[2] - x, q[0] - x), n) / area;
  b[2] = 1.0 - b[0] - b[1];
  if (b[0] < -kBarycentricMargin || b[1] < -kBarycentricMargin || b[2] < -kBarycentricMargin)
    return false;
  TubeSeed seed;
  seed.face = face;
  seed.k = k;
  seed.key = c[0]->key;
  seed.plane_normal = n;
  for (int a = 0; a < 3; ++a) {
    seed.u += b[a] * u[a];
    seed.v += b[a] * v[a];
  }
  out.push_back(seed);
  return true;
}

void Wavefront::seeds(const Vec3& x, std::vector<TubeSeed>& out) const {
  struct Item {
    uint32_t level;
    int i, j;
  };
  Item stack[256];
  for (const Tree& tree : trees_) {
    int top = 0;
    stack[top++] = {uint32_t(tree.levels.size() - 1), 0, 0};
    while (top > 0) {
      const Item item = stack[--top];
      const int width = n_ >> item.level;
      const Bound& b = tree.levels[item.level][size_t(item.j) * width + item.i];
      if (!may_contain(b.centre, b.radius, b.axis, b.half_angle, b.reach, x)) continue;
      if (item.level == 0) {
        const size_t cell = size_t(item.j) * n_ + item.i;
        if (tree.triangle_mask[cell]) {
          const int ci = item.i, cj = item.j;
          const SegmentRecord* c[4] = {
              segment(tree.face, ci, cj, tree.k), segment(tree.face, ci + 1, cj, tree.k),
              segment(tree.face, ci + 1, cj + 1, tree.k), segment(tree.face, ci, cj + 1, tree.k)};
          const double u[4] = {grid_u(ci), grid_u(ci + 1), grid_u(ci + 1), grid_u(ci)};
          const double v[4] = {grid_u(cj), grid_u(cj), grid_u(cj + 1), grid_u(cj + 1)};
          const SegmentRecord* lower[3] = {c[0], c[1], c[2]};
          const SegmentRecord* upper[3] = {c[0], c[2], c[3]};
          const double lu[3] = {u[0], u[1], u[2]}, lv[3] = {v[0], v[1], v[2]};
          const double uu[3] = {u[0], u[2], u[3]}, uv[3] = {v[0], v[2], v[3]};
          triangle_seed(lower, lu, lv, tree.face, tree.k, x, out);
          triangle_seed(upper, uu, uv, tree.face, tree.k, x, out);
        } else if (mixed_[tree.face][cell]) {
          for (uint32_t m = micro_first_[tree.face][cell]; m < micro_first_[tree.face][cell + 1];
               ++m) {
            const MicroTube& t = micro_[tree.face][m];
            if (t.k != tree.k) continue;
            const SegmentRecord* c[3] = {&t.corner[0], &t.corner[1], &t.corner[2]};
            triangle_seed(c, t.u, t.v, tree.face, tree.k, x, out);
          }
        }
        continue;
      }
      for (int dj = 0; dj < 2; ++dj)
        for (int di = 0; di < 2; ++di)
          stack[top++] = {item.level - 1, 2 * item.i + di, 2 * item.j + dj};
    }
  }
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
  for (const auto& m : micro_) total += m.size() * sizeof(MicroTube);
  for (const auto& m : micro_first_) total += m.size() * sizeof(uint32_t);
  for (const auto& m : mixed_) total += m.size();
  for (const auto& f : first_) total += f.size() * sizeof(uint32_t);
  for (const Tree& t : trees_) {
    total += t.triangle_mask.size();
    for (const auto& level : t.levels) total += level.size() * sizeof(Bound);
  }
  return total;
}

}  // namespace lmm
