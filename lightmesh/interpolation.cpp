// Algorithm Psi (section 3 of the method document): the interpolation set of a shaded point and
// the per-light means of formula 5 over it.

#include <algorithm>
#include <cmath>
#include <cstring>
#include <memory>
#include <new>
#include <type_traits>
#include <vector>

#include "core/simd.h"
#include "lightmesh/candidate_cells.h"
#include "lightmesh/candidates.h"
#include "lightmesh/light_mesh.h"

namespace lmm {
namespace {

constexpr size_t kInlineCandidates = 320;

}  // namespace

namespace detail {

// One survivor's row added to the sums; the loops of steps 4-5 (core/simd.h).
LMM_VECTOR_CLONES void add_row(const uint16_t* __restrict row, uint32_t* __restrict sums,
                               size_t n) {
  for (size_t i = 0; i < n; ++i) sums[i] += row[i];
}
LMM_VECTOR_CLONES void add_row(const float* __restrict row, double* __restrict sums, size_t n) {
  for (size_t i = 0; i < n; ++i) sums[i] += double(row[i]);
}
LMM_VECTOR_CLONES void affine_means(const uint32_t* __restrict sums, double step, double offset,
                                    double* __restrict out, size_t n) {
  for (size_t i = 0; i < n; ++i) out[i] = double(sums[i]) * step + offset;
}
// The plain mean's loops with the means rounded to float where they are made: the expressions
// of the double loops, so each float is the float of the double those give.
LMM_VECTOR_CLONES void affine_means(const uint32_t* __restrict sums, double step, double offset,
                                    float* __restrict out, size_t n) {
  for (size_t i = 0; i < n; ++i) out[i] = float(double(sums[i]) * step + offset);
}
LMM_VECTOR_CLONES void affine_means(const uint16_t* __restrict codes, double step, double offset,
                                    float* __restrict out, size_t n) {
  for (size_t i = 0; i < n; ++i) out[i] = float(double(codes[i]) * step + offset);
}
LMM_VECTOR_CLONES void scaled_means(const double* __restrict sums, double scale,
                                    float* __restrict out, size_t n) {
  for (size_t i = 0; i < n; ++i) out[i] = float(sums[i] * scale);
}
// The smooth weight's loops: a survivor's row as offsets from the first survivor's (`base`),
// weighted; offsets of equal values are exactly 0, which keeps property P1 for any weights.
LMM_VECTOR_CLONES void add_weighted_offsets(const float* __restrict row,
                                            const float* __restrict base, double weight,
                                            double* __restrict sums, size_t n) {
  for (size_t i = 0; i < n; ++i) sums[i] += weight * (double(row[i]) - double(base[i]));
}
LMM_VECTOR_CLONES void add_weighted_offsets(const uint16_t* __restrict row,
                                            const uint16_t* __restrict base, double weight,
                                            double* __restrict sums, size_t n) {
  for (size_t i = 0; i < n; ++i) sums[i] += weight * double(int32_t(row[i]) - int32_t(base[i]));
}
LMM_VECTOR_CLONES void offset_means(const float* __restrict base, const double* __restrict sums,
                                    double inv_total, double* __restrict out, size_t n) {
  for (size_t i = 0; i < n; ++i) out[i] = double(base[i]) + sums[i] * inv_total;
}
LMM_VECTOR_CLONES void offset_means(const float* __restrict base, const double* __restrict sums,
                                    double inv_total, float* __restrict out, size_t n) {
  for (size_t i = 0; i < n; ++i) out[i] = float(double(base[i]) + sums[i] * inv_total);
}
// Codes of an affine palette: value = offset + step * code.
LMM_VECTOR_CLONES void affine_offset_means(const uint16_t* __restrict base,
                                           const double* __restrict sums, double inv_total,
                                           double step, double offset, double* __restrict out,
                                           size_t n) {
  for (size_t i = 0; i < n; ++i) out[i] = offset + step * (double(base[i]) + sums[i] * inv_total);
}
LMM_VECTOR_CLONES void affine_offset_means(const uint16_t* __restrict base,
                                           const double* __restrict sums, double inv_total,
                                           double step, double offset, float* __restrict out,
                                           size_t n) {
  for (size_t i = 0; i < n; ++i)
    out[i] = float(offset + step * (double(base[i]) + sums[i] * inv_total));
}

}  // namespace detail

bool LightMesh::provably_visible(uint32_t point, const Vec3& x, const Vec3& origin,
                                 const Vec3& position, const Vec3& side_normal,
                                 bool face_normal) const {
  const uint16_t id = d_.sole[point];
  if (id == kNoSoleSurface) return false;
  // Every primitive within near_distance of x belongs to surface `id`. Any point of the segment
  // origin -> x is within |origin - x| of x, so if that is below near_distance only this
  // surface could block the segment ...
  if (length_squared(origin - x) >= d_.near_distance * d_.near_distance) return false;
  const SoleSurface& s = d_.surfaces[id];
  if (s.kind != SoleSurface::Kind::Pair)
    return clear_of(s, x, origin, position, side_normal, face_normal);
  // ... or to one of a pair. A segment (and P, whose primitive is near x) wholly on one side of
  // the pair's slab cannot meet the member beyond it: only the near member's rule remains.
  const double o = dot(s.normal, origin), p = dot(s.normal, position), q = dot(s.normal, x);
  if (o < s.second_min && p < s.second_min && q < s.second_min)
    return clear_of(d_.surfaces[s.members[0]], x, origin, position, side_normal, face_normal);
  if (o > s.first_max && p > s.first_max && q > s.first_max)
    return clear_of(d_.surfaces[s.members[1]], x, origin, position, side_normal, face_normal);
  return false;
}

// Whether surface s, the only one that could block the segment origin -> x, provably does not.
bool LightMesh::clear_of(const SoleSurface& s, const Vec3& x, const Vec3& origin,
                         const Vec3& position, const Vec3& side_normal, bool face_normal) const {
  if (s.kind == SoleSurface::Kind::ConvexMesh) {
    // A closed convex mesh K cannot when P is on its outer side: P lies on a face of K (its
    // primitive is near x, so part of K) and the side normal, that face's normal, points away
    // from K's centroid; K then lies behind the plane through P (within the rounding of its
    // vertices), and a segment starting in front of that plane and ending in front of it by
    // more than that rounding stays off K. Another normal (a tilted shading normal) proves
    // nothing: K may reach in front of its plane.
    if (!face_normal || !(dot(side_normal, s.centre - position) < -s.tolerance)) return false;
    return dot(side_normal, origin - position) > 0.0 &&
           dot(side_normal, x - position) > s.tolerance;
  }
  if (s.kind == SoleSurface::Kind::Plane) {
    // A plane cannot when the origin is strictly off its slab (of half-width the triangles'
    // rounding) and x is on the same side, at most touching it (a segment's end point does not
    // count as a crossing).
    const double so = dot(s.normal, origin) - s.offset;
    const double sx = dot(s.normal, x) - s.offset;
    if (std::abs(so) <= s.tolerance) return false;
    return (so > 0.0 ? sx : -sx) >= s.tolerance;
  }
  if (s.kind != SoleSurface::Kind::Sphere) return false;
  // A sphere cannot when f(t) = |origin + t (x - origin) - c|^2 - R^2 keeps one sign on [0, 1]:
  // the segment stays outside the ball, or inside it (the ball is convex). A margin of 1e-9 R^2
  // leaves near-tangent segments to the tracer, whose rounding decides them.
  const double margin = 1e-9 * s.radius * s.radius;
  const Vec3 d = x - origin;
  const Vec3 oc = origin - s.centre;
  const double f0 = length_squared(oc) - s.radius * s.radius;
  const double f1 = length_squared(x - s.centre) - s.radius * s.radius;
  if (f0 < -margin && f1 < -margin) return true;  // inside: the ball is convex
  if (!(f0 > margin && f1 > margin)) return false;
  // Both ends outside: the segment's closest point to the centre decides.
  const double dd = length_squared(d);
  if (!(dd > 0.0)) return true;
  const double t = std::clamp(-dot(oc, d) / dd, 0.0, 1.0);
  return length_squared(oc + d * t) - s.radius * s.radius > margin;
}

bool LightMesh::smooth_means(std::span<const uint32_t> visible, std::span<const double> distance2,
                             std::span<double> mean_values, float* floats) const {
  const double r = d_.lattice.radius();
  const double r2 = r * r;
  thread_local std::vector<double> weights;
  weights.resize(visible.size());
  double total = 0.0;
  for (size_t j = 0; j < visible.size(); ++j) {
    weights[j] = smooth_psi_weight(distance2[j], r2);
    total += weights[j];
  }
  if (!(total > 0.0)) return false;
  const double inv_total = 1.0 / total;
  const size_t columns = d_.columns();
  // Weighted sums of the rows' offsets from the first survivor's row, row by row as the mean's
  // loops are (contiguous, vectorised, in survivor order), so that survivors of one value give
  // exactly that value (property P1), whatever the rounding of the weights.
  thread_local std::vector<double> sums;
  sums.assign(columns, 0.0);
  double* acc = sums.data();
  const size_t first = size_t(visible[0]) * columns;
  if (!decoded_.empty()) {
    const float* base = decoded_.data() + first;
    for (size_t j = 1; j < visible.size(); ++j)
      detail::add_weighted_offsets(decoded_.data() + size_t(visible[j]) * columns, base, weights[j],
                                   acc, columns);
    if (floats)
      detail::offset_means(base, acc, inv_total, floats, columns);
    else
      detail::offset_means(base, acc, inv_total, mean_values.data(), columns);
    return true;
  }
  const uint16_t* values = d_.values.data();
  const uint16_t* base = values + first;
  if (!d_.palette.empty() && !palette_affine_) {
    // A palette too large to decode: a lookup per value (a gather).
    const float* palette = d_.palette.data();
    for (size_t j = 1; j < visible.size(); ++j) {
      const uint16_t* row = values + size_t(visible[j]) * columns;
      for (size_t i = 0; i < columns; ++i)
        acc[i] += weights[j] * (double(palette[row[i]]) - double(palette[base[i]]));
    }
    for (size_t i = 0; i < columns; ++i)
      mean_values[i] = double(palette[base[i]]) + acc[i] * inv_total;
    return true;
  }
  // Codes: their offsets are exact integers. The mean code maps back as value() does, so a
  // zero offset gives value() exactly.
  for (size_t j = 1; j < visible.size(); ++j)
    detail::add_weighted_offsets(values + size_t(visible[j]) * columns, base, weights[j], acc,
                                 columns);
  if (palette_affine_ && floats) {
    detail::affine_offset_means(base, acc, inv_total, palette_step_, palette_offset_, floats,
                                columns);
  } else if (palette_affine_) {
    detail::affine_offset_means(base, acc, inv_total, palette_step_, palette_offset_,
                                mean_values.data(), columns);
  } else {
    for (size_t i = 0; i < columns; ++i)
      mean_values[i] = (double(base[i]) + acc[i] * inv_total) * (d_.scale[i] / kQuantisationLevels);
  }
  return true;
}

bool LightMesh::alike_mean(std::span<const uint32_t> front, std::span<const Vec3> front_x,
                           std::span<const double> front_d2, const Vec3& position,
                           const Vec3& side_normal, const Vec3& spawn_origin, bool face_normal,
                           const InterpolationOptions& options, std::span<double> mean_values,
                           float* floats, const float*& float_means) const {
  if (front.empty() || !options.skip_provably_visible) return false;
  const size_t columns = d_.columns();
  const uint16_t* first = d_.values.data() + size_t(front[0]) * columns;
  for (size_t j = 1; j < front.size(); ++j)
    if (std::memcmp(d_.values.data() + size_t(front[j]) * columns, first,
                    columns * sizeof(uint16_t)) != 0)
      return false;
  // Every front point holds the same values, so any set of survivors has them as its mean:
  // exactly for the smooth weight (smooth_means sums offsets of 0), and in float for the plain
  // mean, whose double may differ in its last bit with the survivors' count (query() asks this
  // of the plain mean only where the floats hold that exactly): one survivor decides.
  const bool smooth = options.weight == PsiWeight::Smooth;
  const double r = d_.lattice.radius();
  for (size_t j = 0; j < front.size(); ++j) {
    if (smooth && !(smooth_psi_weight(front_d2[j], r * r) > 0.0)) continue;
    if (!provably_visible(front[j], front_x[j], spawn_origin, position, side_normal, face_normal))
      continue;
    // One survivor's mean is its row: the decoded floats exactly.
    if (floats && !decoded_.empty()) {
      float_means = decoded_.data() + size_t(front[j]) * columns;
      return true;
    }
    if (!smooth) {
      detail::affine_means(d_.values.data() + size_t(front[j]) * columns, palette_step_,
                           palette_offset_, floats, columns);
      float_means = floats;
      return true;
    }
    if (!smooth_means(front.subspan(j, 1), front_d2.subspan(j, 1), mean_values, floats))
      return false;
    float_means = floats;
    return true;
  }
  return false;  // no survivor without a segment: the whole query decides
}

InterpolationResult LightMesh::interpolate(const SurfacePoint& sp, const Vec3& side_normal,
                                           const RayTracer& tracer, std::span<double> mean_values,
                                           const InterpolationOptions& options) const {
  // The convex-mesh rule of provably_visible() needs the plane of P's own face.
  const bool face_normal = std::abs(dot(side_normal, sp.geometric_normal)) > 1.0 - 1e-12;
  return query(sp.position, side_normal, sp.spawn_point(side_normal), face_normal, tracer,
               mean_values, options);
}

InterpolationResult LightMesh::interpolate(const Vec3& position, const Vec3& side_normal,
                                           const Vec3& spawn_origin, const RayTracer& tracer,
                                           std::span<double> mean_values,
                                           const InterpolationOptions& options) const {
  return query(position, side_normal, spawn_origin, false, tracer, mean_values, options);
}

InterpolationResult LightMesh::query(const Vec3& position, const Vec3& side_normal,
                                     const Vec3& spawn_origin, bool face_normal,
                                     const RayTracer& tracer, std::span<double> mean_values,
                                     const InterpolationOptions& options) const {
  if (mean_values.size() != d_.columns())
    throw UsageError("interpolate: mean_values must have one entry per light and channel");
  InterpolationResult result;
  if (options.survivors) options.survivors->clear();

  // Steps 1-2 of Psi: D(P) = stored points with |x - P| < r, then drop dot(n, x - P) < 0.
  InlineBuffer<uint32_t, kInlineCandidates> front;
  InlineBuffer<Vec3, kInlineCandidates> front_x;
  InlineBuffer<double, kInlineCandidates> front_d2;  // |x - P|^2
  auto keep = [&](uint32_t index, const Vec3& x, const Vec3& d) {
    front.push_back(index);
    front_x.push_back(x);
    front_d2.push_back(length_squared(d));
  };
  const int64_t cached = for_each_cached_front_candidate(cache_owner_, d_.points, d_.lattice,
                                                         position, side_normal, keep);
  bool inside = cached >= 0;
  if (inside) {
    result.candidates = uint32_t(cached);
  } else {
    inside =
        for_each_candidate(&d_.points, d_.lattice, position,
                           [&](uint32_t index, const LatticeCoord&, const Vec3& x, const Vec3& d) {
                             if (index == SparseLattice::kAbsent) return;
                             ++result.candidates;
                             if (!(dot(side_normal, d) < 0.0)) keep(index, x, d);
                           });
  }
  if (!inside) {
    std::fill(mean_values.begin(), mean_values.end(), 0.0);
    return result;
  }
  result.front = uint32_t(front.size());
  const bool smooth = options.weight == PsiWeight::Smooth;
  // Where the means can come out in float: this thread's buffer for them.
  float* floats = nullptr;
  if (options.float_means && (!decoded_.empty() || palette_affine_)) {
    thread_local std::vector<float> buffer;
    buffer.resize(d_.columns());
    floats = buffer.data();
  }
  // The plain mean of equal values is their value only once rounded to float, and for codes only
  // where offset and step cannot cancel (plain_alike_in_float_).
  const bool alike_exact = smooth || (floats && (!decoded_.empty() || plain_alike_in_float_));
  if (alike_exact && options.shortcut_alike_sets && !options.survivors &&
      alike_mean(front.span(), front_x.span(), front_d2.span(), position, side_normal, spawn_origin,
                 face_normal, options, mean_values, floats, result.float_means)) {
    result.alike = true;
    result.m = 1;
    return result;
  }

  // Step 3: drop the points P cannot see, unless nothing can block the segment.
  InlineBuffer<uint32_t, kInlineCandidates> visible;  // survivors known without a test
  InlineBuffer<uint32_t, kInlineCandidates> tested;   // points whose segment is traced
  InlineBuffer<Segment, kInlineCandidates> segments;
  // |x - P|^2 of each point of `visible` and `tested`, for the smooth weight only.
  InlineBuffer<double, kInlineCandidates> visible_d2, tested_d2;
  for (size_t j = 0; j < front.size(); ++j) {
    if (options.skip_provably_visible &&
        provably_visible(front[j], front_x[j], spawn_origin, position, side_normal, face_normal)) {
      visible.push_back(front[j]);
      if (smooth) visible_d2.push_back(front_d2[j]);
    } else {
      tested.push_back(front[j]);
      segments.push_back({spawn_origin, front_x[j]});
      if (smooth) tested_d2.push_back(front_d2[j]);
    }
  }
  result.skipped_tests = uint32_t(visible.size());
  result.segment_tests = uint32_t(segments.size());

  // One batch per shaded point: every surface blocks, opaque or semitransparent, because
  // transmission is already in the lattice values (interpretation in section 3, step 3).
  InlineBuffer<uint8_t, kInlineCandidates> blocked;
  for (size_t i = 0; i < segments.size(); ++i) blocked.push_back(0);
  if (segments.size() > 0) tracer.occluded(segments.span(), blocked.span());
  for (size_t i = 0; i < tested.size(); ++i)
    if (!blocked[i]) {
      visible.push_back(tested[i]);
      if (smooth) visible_d2.push_back(tested_d2[i]);
    }

  // Steps 4-5: the mean over the survivors, a row of values per survivor (contiguous, so the
  // light loop vectorises). Summation runs in survivor order, which is deterministic.
  const size_t lights = d_.columns();  // every channel of every light is averaged alike
  result.m = uint32_t(visible.size());
  // Integer sums (an affine palette, as every straight-mode mesh has, or fixed point) write each
  // mean; the float paths accumulate into it.
  const bool weighted = smooth && result.m > 0 &&
                        smooth_means(visible.span(), visible_d2.span(), mean_values, floats);
  if (weighted) result.float_means = floats;
  // The double sums of a palette start from 0 (a float mean has buffers of its own).
  if (!weighted && (result.m == 0 || (!d_.palette.empty() && !palette_affine_ && !floats)))
    std::fill(mean_values.begin(), mean_values.end(), 0.0);
  if (!weighted && result.m > 0) {
    const uint16_t* values = d_.values.data();
    const double inv_m = 1.0 / double(result.m);
    if (!decoded_.empty()) {
      // The float means leave mean_values unwritten: their sums go to this thread's buffer.
      thread_local std::vector<double> float_sums;
      if (floats) float_sums.assign(lights, 0.0);
      double* sums = floats ? float_sums.data() : mean_values.data();
      for (size_t j = 0; j < visible.size(); ++j)
        detail::add_row(decoded_.data() + size_t(visible[j]) * lights, sums, lights);
      if (floats) {
        detail::scaled_means(sums, inv_m, floats, lights);
        result.float_means = floats;
      } else {
        for (size_t i = 0; i < lights; ++i) mean_values[i] *= inv_m;
      }
    } else if (!d_.palette.empty() && !palette_affine_) {
      const float* palette = d_.palette.data();
      for (size_t j = 0; j < visible.size(); ++j) {
        const uint16_t* row = values + size_t(visible[j]) * lights;
        for (size_t i = 0; i < lights; ++i) mean_values[i] += double(palette[row[i]]);
      }
      for (size_t i = 0; i < lights; ++i) mean_values[i] *= inv_m;
    } else {
      // Sums of the codes in integers: at most a few hundred survivors of 16 bits each fit 32
      // bits, and the sums are exact.
      thread_local std::vector<uint32_t> sums;
      sums.assign(lights, 0);
      for (size_t j = 0; j < visible.size(); ++j)
        detail::add_row(values + size_t(visible[j]) * lights, sums.data(), lights);
      const uint32_t* acc = sums.data();
      if (palette_affine_ && floats) {
        // palette[q] = offset + q * step exactly, so the mean is offset + step * mean(q).
        detail::affine_means(acc, palette_step_ * inv_m, palette_offset_, floats, lights);
        result.float_means = floats;
      } else if (palette_affine_) {
        detail::affine_means(acc, palette_step_ * inv_m, palette_offset_, mean_values.data(),
                             lights);
      } else {
        for (size_t i = 0; i < lights; ++i)
          mean_values[i] =
              double(acc[i]) * (d_.scale[i] / (kQuantisationLevels * double(result.m)));
      }
    }
  }
  if (options.survivors) {
    for (size_t j = 0; j < visible.size(); ++j)
      options.survivors->push_back(d_.points.coord(visible[j]));
  }
  return result;
}

}  // namespace lmm
