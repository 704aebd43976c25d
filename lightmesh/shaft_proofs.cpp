#include "lightmesh/shaft_proofs.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <memory>

#include "core/simd.h"
#include "core/stats.h"
#include "lightmesh/sole_surfaces.h"

namespace lmm {
namespace {

// More groups than this in one shaft: its segments are traced (a fine mesh has a group per
// triangle, and testing hundreds per point costs more than the segment).
constexpr size_t kMaxShaftOccluders = 24;
// Points per shaft at most (a brick's).
constexpr size_t kMaxClusterPoints = 64;
// The margin of every rule, relative to the magnitude of the coordinates: 256 float ulps, far
// above the rounding of a float ray and of Embree's intersection tests.
const double kRelativeMargin = std::ldexp(1.0, -16);

double distance2_to_segment(const Vec3& c, const Vec3& s, const Vec3& x) {
  const Vec3 d = x - s;
  const double dd = length_squared(d);
  const double t = dd > 0.0 ? std::clamp(dot(c - s, d) / dd, 0.0, 1.0) : 0.0;
  return length_squared(s + d * t - c);
}

// A cluster's segments as arrays, and each point's state as the occluders are tested.
struct ClusterSegments {
  alignas(64) double sx[kMaxClusterPoints], sy[kMaxClusterPoints], sz[kMaxClusterPoints];
  alignas(64) double xx[kMaxClusterPoints], xy[kMaxClusterPoints], xz[kMaxClusterPoints];
  alignas(64) uint64_t clear[kMaxClusterPoints];
  ShaftProofs::Verdict verdict[kMaxClusterPoints];
  const ShaftProofs::Occluder* crossed[kMaxClusterPoints];  // the one Transmitted occluder
  int crossings[kMaxClusterPoints];
  bool done[kMaxClusterPoints];  // Blocked, or an empty segment: no occluder changes it
};

ClusterSegments& cluster_segments() {
  thread_local std::unique_ptr<ClusterSegments> segments = std::make_unique<ClusterSegments>();
  return *segments;
}

// clear[i] = the segment s_i -> x_i stays farther than sqrt(outer2) from c: distance2_to_segment
// operation for operation (with -ffp-contract=off every lane rounds as the scalar code does).
LMM_VECTOR_CLONES void clear_of_ball_lanes(const double* __restrict sx, const double* __restrict sy,
                                           const double* __restrict sz, const double* __restrict xx,
                                           const double* __restrict xy, const double* __restrict xz,
                                           size_t n, double cx, double cy, double cz, double outer2,
                                           uint64_t* __restrict clear) {
  for (size_t i = 0; i < n; ++i) {
    const double dx = xx[i] - sx[i], dy = xy[i] - sy[i], dz = xz[i] - sz[i];
    const double dd = dx * dx + dy * dy + dz * dz;
    const double along = ((cx - sx[i]) * dx + (cy - sy[i]) * dy + (cz - sz[i]) * dz) / dd;
    // std::clamp(along, 0, 1), and 0 for an empty segment.
    const double t = dd > 0.0 ? (along < 0.0 ? 0.0 : (1.0 < along ? 1.0 : along)) : 0.0;
    const double px = sx[i] + dx * t - cx, py = sy[i] + dy * t - cy, pz = sz[i] + dz * t - cz;
    clear[i] = px * px + py * py + pz * pz > outer2;
  }
}

}  // namespace

namespace detail {
// max_abs_component is the larger of the larger, whatever the order, without NaNs: coordinates
// are finite.
LMM_VECTOR_CLONES void segment_starts_lanes(const double* __restrict xx,
                                            const double* __restrict xy,
                                            const double* __restrict xz, size_t n, double lx,
                                            double ly, double lz, double light_magnitude,
                                            double* __restrict sx, double* __restrict sy,
                                            double* __restrict sz) {
  for (size_t i = 0; i < n; ++i) {
    const double bx = xx[i] - lx, by = xy[i] - ly, bz = xz[i] - lz;
    const double distance = std::sqrt(bx * bx + by * by + bz * bz);
    const double ax = std::abs(xx[i]), ay = std::abs(xy[i]), az = std::abs(xz[i]);
    const double from_magnitude = std::max(std::max(ax, ay), az);
    const double magnitude = std::max(std::max(from_magnitude, light_magnitude), distance);
    const double offset = kRelativeSpawnOffset * magnitude;
    const double scale = offset / distance;
    const bool at_light = !(distance > offset);
    sx[i] = at_light ? xx[i] : lx + bx * scale;
    sy[i] = at_light ? xy[i] : ly + by * scale;
    sz[i] = at_light ? xz[i] : lz + bz * scale;
  }
}
}  // namespace detail

namespace {

void clear_of_ball(ClusterSegments& c, size_t n, const Vec3& centre, double outer2) {
  clear_of_ball_lanes(c.sx, c.sy, c.sz, c.xx, c.xy, c.xz, n, centre.x, centre.y, centre.z, outer2,
                      c.clear);
}

Bounds3 triangle_bounds(const Vec3 v[3]) {
  Bounds3 b;
  for (int i = 0; i < 3; ++i) b.extend(v[i]);
  return b;
}

// What a run of consecutive triangles of one group adds to the group.
struct Run {
  uint32_t group = kNoGroup;  // kNoGroup: an ungrouped (degenerate) triangle
  Bounds3 bounds;
  double deviation = 0.0;           // planes: vertices' largest distance from the reference
  double face_distance = INFINITY;  // convex meshes: the centroid's least distance to a face
};

}  // namespace

ShaftProofs::ShaftProofs(const Scene& scene, double cluster_extent)
    : ShaftProofs(scene, group_surfaces(scene), cluster_extent) {}

ShaftProofs::ShaftProofs(const Scene& scene, const SurfaceGroups& groups, double cluster_extent)
    : cluster_extent_(cluster_extent) {
  const Timer timer;
  double magnitude = coordinate_scale(scene);
  for (const PointLight& light : scene.lights)
    magnitude = std::max(magnitude, max_abs_component(light.position));
  margin_ = kRelativeMargin * magnitude;
  for (const Material& m : scene.materials)
    if (m.kt > 0.0) opaque_ = false;
  for (const TriangleMesh& m : scene.meshes)
    if (scene.materials.at(m.material).kt > 0.0) opaque_triangles_ = false;
  for (const MeshInstance& i : scene.instances)
    if (scene.materials.at(i.material).kt > 0.0) opaque_triangles_ = false;

  const SceneTriangles tris(scene);
  const size_t planes = groups.planes.size(), first_convex = planes + groups.sphere_count;
  occluders_.resize(first_convex + groups.convex.size());
  std::vector<Bounds3> boxes(occluders_.size());

  // The reference plane of each plane group: its first triangle's.
  tbb::parallel_for(size_t(0), planes, [&](size_t g) {
    Vec3 v[3];
    tris.corners(groups.planes[g].first, v);
    const Vec3 n = cross(v[1] - v[0], v[2] - v[0]);
    const double len = length(n);
    Occluder& o = occluders_[g];
    if (!(len > 0.0) || !std::isfinite(len)) return;  // stays Unknown
    o.kind = Occluder::Kind::Plane;
    o.normal = n / len;
    o.offset = dot(o.normal, v[0]);
  });

  // Runs of consecutive triangles of one group, per chunk, merged in order below.
  constexpr size_t kChunk = 1 << 15;
  const size_t chunks = (tris.size() + kChunk - 1) / kChunk;
  std::vector<std::vector<Run>> chunk_runs(chunks);
  tbb::parallel_for(size_t(0), chunks, [&](size_t c) {
    std::vector<Run>& runs = chunk_runs[c];
    const size_t end = std::min(tris.size(), (c + 1) * kChunk);
    for (size_t t = c * kChunk; t < end; ++t) {
      const uint32_t g = groups.triangle[t];
      Vec3 v[3];
      tris.corners(t, v);
      if (g == kNoGroup || runs.empty() || runs.back().group != g) {
        runs.emplace_back().group = g;
      }
      Run& run = runs.back();
      run.bounds.extend(triangle_bounds(v));
      if (g == kNoGroup) continue;
      if (g < planes) {
        const Occluder& o = occluders_[g];
        for (int i = 0; i < 3; ++i)
          run.deviation = std::max(run.deviation, std::abs(dot(o.normal, v[i]) - o.offset));
      } else if (g >= first_convex) {
        const Vec3 n = cross(v[1] - v[0], v[2] - v[0]);
        const double len = length(n);
        const Vec3 centre = groups.convex[g - first_convex].centroid;
        run.face_distance =
            len > 0.0 ? std::min(run.face_distance, dot(n / len, v[0] - centre)) : -INFINITY;
      }
    }
  });
  std::vector<double> deviation(planes, 0.0), face_distance(groups.convex.size(), INFINITY);
  for (const std::vector<Run>& runs : chunk_runs)
    for (const Run& run : runs) {
      if (run.group == kNoGroup) {  // a triangle no rule covers: its shafts are traced
        occluders_.push_back({});
        boxes.push_back(run.bounds);
        continue;
      }
      boxes[run.group].extend(run.bounds);
      if (run.group < planes) deviation[run.group] = std::max(deviation[run.group], run.deviation);
      if (run.group >= first_convex) {
        double& f = face_distance[run.group - first_convex];
        f = std::min(f, run.face_distance);
      }
    }
  chunk_runs.clear();

  for (size_t g = 0; g < planes; ++g) occluders_[g].half_width = deviation[g] + margin_;
  // The triangles of plane groups of a few (a floor, a wall), for the blocking rule: opaque
  // triangles block in any scene, since the tracer stops at an opaque hit.
  if (opaque_triangles_) {
    constexpr uint32_t kMaxTriangles = 4;
    // Convex meshes of a few faces too (a box): a segment into one crosses its surface.
    constexpr uint32_t kMaxConvexTriangles = 16;
    std::vector<uint32_t> count(occluders_.size(), 0);
    for (size_t t = 0; t < tris.size(); ++t)
      if (groups.triangle[t] < occluders_.size()) ++count[groups.triangle[t]];
    auto kept = [&](size_t g) {
      if (g < planes)
        return count[g] <= kMaxTriangles && occluders_[g].kind == Occluder::Kind::Plane;
      return g >= first_convex && count[g] <= kMaxConvexTriangles;
    };
    for (size_t g = 0; g < occluders_.size(); ++g) {
      if (!kept(g)) continue;
      occluders_[g].first_triangle = uint32_t(faces_.size());
      faces_.resize(faces_.size() + count[g]);
    }
    for (size_t t = 0; t < tris.size(); ++t) {
      const uint32_t g = groups.triangle[t];
      if (g >= occluders_.size() || !kept(g)) continue;
      Occluder& o = occluders_[g];
      Vec3 v[3];
      tris.corners(t, v);
      Face& f = faces_[o.first_triangle + o.triangle_count++];
      const Vec3 n = cross(v[1] - v[0], v[2] - v[0]);
      const double n_length = length(n);
      if (!(n_length > 0.0) || !std::isfinite(n_length)) continue;  // stays invalid
      f.valid = true;
      f.normal = n / n_length;
      for (int e = 0; e < 3; ++e) {
        const Vec3 edge = v[(e + 1) % 3] - v[e];
        const double edge_length = length(edge);
        if (!(edge_length > 0.0)) f.valid = false;
        f.edge_normal[e] = cross(f.normal, edge / edge_length);
        f.edge_offset[e] = dot(f.edge_normal[e], v[e]);
      }
      if (g >= first_convex && dot(f.normal, groups.convex[g - first_convex].centroid - v[0]) > 0.0)
        f.normal = -f.normal;  // outwards (the edges' inside is only used for plane groups)
      f.offset = dot(f.normal, v[0]);
    }
  }
  for (size_t i = 0; i < groups.sphere_count; ++i) {
    const Sphere& s = scene.spheres[i];
    Occluder& o = occluders_[planes + i];
    o.kind = Occluder::Kind::Ball;
    o.centre = s.centre;
    // Embree's sphere test runs on float rays: a relative 1e-6 of the radius on either side.
    o.outer = s.radius * (1.0 + 1e-6) + margin_;
    o.inner = s.radius * (1.0 - 1e-6) - margin_;
    o.kt = scene.materials.at(s.material).kt;
    o.analytic = true;
    boxes[planes + i] = {s.centre - Vec3{o.outer, o.outer, o.outer},
                         s.centre + Vec3{o.outer, o.outer, o.outer}};
  }
  for (size_t i = 0; i < groups.convex.size(); ++i) {
    const SurfaceGroups::Convex& c = groups.convex[i];
    Occluder& o = occluders_[first_convex + i];
    o.kind = Occluder::Kind::Ball;
    o.centre = c.centroid;
    o.outer = c.radius + c.tolerance + margin_;
    o.tolerance = c.tolerance;
    // The mesh holds the intersection of its faces' half-spaces, up to its rounding.
    o.inner = face_distance[i] - c.tolerance - margin_;
  }
  for (Bounds3& b : boxes)
    if (!b.empty())
      b = {b.lo - Vec3{margin_, margin_, margin_}, b.hi + Vec3{margin_, margin_, margin_}};
  hierarchy_ = std::make_unique<BoxHierarchy>(boxes);
  for (const PointLight& light : scene.lights) lights_.push_back(light.position);
  form_light_runs(scene.bounds());
  build_seconds_ = timer.seconds();
}

ShaftProofs::~ShaftProofs() = default;

ShaftProofs::Verdict ShaftProofs::test(const Occluder& o, const Vec3& s, const Vec3& x,
                                       int& crossings) const {
  switch (o.kind) {
    case Occluder::Kind::Plane: {
      const double ds = dot(o.normal, s) - o.offset, dx = dot(o.normal, x) - o.offset;
      const bool one_side =
          (ds > o.half_width && dx > o.half_width) || (ds < -o.half_width && dx < -o.half_width);
      if (one_side) return Verdict::Lit;
      const bool across =
          (ds > o.half_width && dx < -o.half_width) || (ds < -o.half_width && dx > o.half_width);
      return across && crosses_inside(o, s, x, ds, dx) ? Verdict::Blocked : Verdict::Trace;
    }
    case Occluder::Kind::Ball: {
      const double d2 = distance2_to_segment(o.centre, s, x);
      if (d2 > o.outer * o.outer) return Verdict::Lit;
      // Through the inner ball from outside the outer one: the segment enters the closed surface
      // at least one margin from either end, where the tracer cannot miss it.
      const double outer2 = o.outer * o.outer, inner2 = o.inner * o.inner;
      // An opaque analytic sphere blocks in any scene: the tracer stops at an opaque hit.
      const bool blocks = opaque_ || (o.analytic && o.kt == 0.0);
      if (blocks && o.inner > 0.0 && d2 < inner2 && length_squared(s - o.centre) > outer2)
        return Verdict::Blocked;
      // So does a closed convex mesh of opaque triangles that the segment enters.
      if (!o.analytic && opaque_triangles_ && enters_convex(o, s, x)) return Verdict::Blocked;
      // A semitransparent sphere: through the inner ball with both ends outside the outer one,
      // both roots lie a margin inside the segment; from outside to a point inside the inner
      // ball, one root does. Either way the tracer multiplies in kt per crossing, and nothing
      // else may decide.
      if (o.kt > 0.0 && o.inner > 0.0 && d2 < inner2 && length_squared(s - o.centre) > outer2) {
        const double x2 = length_squared(x - o.centre);
        crossings = x2 > outer2 ? 2 : (x2 < inner2 ? 1 : 0);
        if (crossings > 0) return Verdict::Transmitted;
      }
      return Verdict::Trace;
    }
    case Occluder::Kind::Unknown:
      break;
  }
  return Verdict::Trace;
}

bool ShaftProofs::missed_by_all(const Occluder& o, const Bounds3& box, const Vec3& light) const {
  switch (o.kind) {
    case Occluder::Kind::Plane: {
      // Every segment lies in the hull of the box's corners and the light.
      double lo = dot(o.normal, light) - o.offset, hi = lo;
      for (int corner = 0; corner < 8; ++corner) {
        const Vec3 p{corner & 1 ? box.hi.x : box.lo.x, corner & 2 ? box.hi.y : box.lo.y,
                     corner & 4 ? box.hi.z : box.lo.z};
        const double d = dot(o.normal, p) - o.offset;
        lo = std::min(lo, d);
        hi = std::max(hi, d);
      }
      return lo > o.half_width || hi < -o.half_width;
    }
    case Occluder::Kind::Ball: {
      // A convex mesh's face plane with the box and the light beyond it: every segment stays
      // outside the mesh.
      if (!o.analytic && o.triangle_count > 0 && beyond_a_face(o, box, light)) return true;
      // A segment from x to the light stays within |x - b| of the one from the box's centre b.
      const Vec3 b = box.centre();
      const double spread = 0.5 * box.extent();
      const double d = std::sqrt(distance2_to_segment(o.centre, b, light));
      return d > o.outer + spread;
    }
    case Occluder::Kind::Unknown:
      break;
  }
  return false;
}

bool ShaftProofs::blocked_by_all(const Occluder& o, const Bounds3& box, const Vec3& light) const {
  if (o.kind != Occluder::Kind::Ball) return false;
  // The box inside a convex mesh of opaque triangles (shrunk by its rounding and the margin) and
  // the light outside it: every segment crosses its closed surface.
  if (!o.analytic && opaque_triangles_ && o.triangle_count > 0 && inside_convex(o, box, light))
    return true;
  if (!(opaque_ || (o.analytic && o.kt == 0.0)) || !(o.inner > 0.0)) return false;
  // The segment from x to the light at the parameter where the one from the box's centre passes
  // nearest the centre is within |x - b| of it, so inside the inner ball; the light, and so each
  // segment's start (a spawn offset from it, far less than the margin), is outside the outer one.
  if (!(length(light - o.centre) > o.outer + margin_)) return false;
  const double d = std::sqrt(distance2_to_segment(o.centre, box.centre(), light));
  return d + 0.5 * box.extent() < o.inner;
}

void ShaftProofs::decide(std::span<const Vec3> points, size_t light_index, std::span<Verdict> out,
                         std::span<float> transmitted) const {
  const Vec3& light = lights_.at(light_index);
  uint32_t found[kMaxShaftOccluders];
  for (size_t begin = 0; begin < points.size();) {
    Bounds3 box;
    box.extend(points[begin]);
    size_t end = begin + 1;
    for (; end < points.size() && end - begin < kMaxClusterPoints; ++end) {
      Bounds3 grown = box;
      grown.extend(points[end]);
      const Vec3 e = grown.diagonal();
      if (std::max({e.x, e.y, e.z}) > cluster_extent_) break;
      box = grown;
    }
    const auto fill = [&](Verdict v) { std::fill(out.begin() + begin, out.begin() + end, v); };
    size_t n = occluders_in_shaft(box, light_index, light, found);
    if (n > kMaxShaftOccluders) {
      fill(Verdict::Trace);
      begin = end;
      continue;
    }
    // Occluders every segment of the cluster misses need no test per point; one that blocks
    // them all decides the cluster.
    bool all_blocked = false;
    n = size_t(std::remove_if(found, found + n,
                              [&](uint32_t k) {
                                const Occluder& o = occluders_[k];
                                if (missed_by_all(o, box, light)) return true;
                                all_blocked = all_blocked || blocked_by_all(o, box, light);
                                return false;
                              }) -
               found);
    if (all_blocked || n == 0) {
      fill(all_blocked ? Verdict::Blocked : Verdict::Lit);
      begin = end;
      continue;
    }
    // Each occluder against all of the cluster's segments, in the order a point would test
    // them, so that each point's verdict is the one its own loop over the occluders gives; the
    // first rule of a ball (the segment clear of it) for all of them at once, vectorised.
    const size_t m = end - begin;
    ClusterSegments& c = cluster_segments();
    for (size_t i = 0; i < m; ++i) {
      const Vec3& x = points[begin + i];
      c.xx[i] = x.x, c.xy[i] = x.y, c.xz[i] = x.z;
    }
    detail::segment_starts_lanes(c.xx, c.xy, c.xz, m, light.x, light.y, light.z,
                                 max_abs_component(light), c.sx, c.sy, c.sz);
    for (size_t i = 0; i < m; ++i) {
      c.verdict[i] = Verdict::Lit;
      c.crossed[i] = nullptr;
      c.crossings[i] = 0;
      // An empty segment is visible, as the tracer says.
      c.done[i] = c.sx[i] == c.xx[i] && c.sy[i] == c.xy[i] && c.sz[i] == c.xz[i];
    }
    for (size_t k = 0; k < n; ++k) {
      const Occluder& o = occluders_[found[k]];
      const bool ball = o.kind == Occluder::Kind::Ball;
      if (ball) clear_of_ball(c, m, o.centre, o.outer * o.outer);
      for (size_t i = 0; i < m; ++i) {
        if (c.done[i] || (ball && c.clear[i])) continue;
        const Vec3 s{c.sx[i], c.sy[i], c.sz[i]};
        int crossings = 0;
        const Verdict w = test(o, s, points[begin + i], crossings);
        if (w == Verdict::Lit) continue;
        // A second crossed sphere: the tracer's product depends on its order of hits.
        if (w == Verdict::Transmitted && !c.crossed[i] && c.verdict[i] == Verdict::Lit) {
          c.crossed[i] = &o;
          c.crossings[i] = crossings;
          c.verdict[i] = w;
          continue;
        }
        c.verdict[i] = w == Verdict::Blocked ? w : Verdict::Trace;
        c.done[i] = w == Verdict::Blocked;
      }
    }
    for (size_t i = 0; i < m; ++i) {
      const Verdict v = c.verdict[i];
      // The tracer's arithmetic: a transmittance of 1.0 times kt * kt (both crossings in one
      // call) or kt, rounded to float.
      if (v == Verdict::Transmitted) {
        const double kt = c.crossed[i]->kt;
        transmitted[begin + i] = float(1.0 * (c.crossings[i] == 2 ? kt * kt : kt));
      }
      out[begin + i] = v;
    }
    begin = end;
  }
}

}  // namespace lmm
