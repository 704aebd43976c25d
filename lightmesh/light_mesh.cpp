#include "lightmesh/light_mesh.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>

#include <algorithm>
#include <atomic>
#include <bit>
#include <cmath>
#include <mutex>
#include <optional>
#include <span>
#include <sstream>
#include <tuple>
#include <unordered_set>

#include "core/error.h"
#include "core/stats.h"
#include "lightmesh/lattice_use.h"

namespace lmm {
namespace {

// Segments per value-source call: large enough for the tracer's stream batches to pay off,
// small enough for the buffers to stay in L1/L2.
constexpr size_t kBatchPoints = 256;

// The most memory a mesh spends on float copies of palette-coded values (LightMesh::decoded_).
constexpr size_t kMaxDecodedBytes = size_t(512) << 20;

void check_value(float v, double bound) {
  if (std::isfinite(v) && v >= 0.0f && double(v) <= bound) return;
  std::ostringstream os;
  os << "light mesh value source returned " << v << " (values must be finite, >= 0";
  if (std::isfinite(bound)) os << " and <= its max_value() " << bound;
  os << ")";
  throw Error(os.str());
}

// Whether every value passes check_value(), without a branch per value (check_value() then names
// the first that does not). NaN fails v >= 0, infinity v < INFINITY.
bool all_valid(std::span<const float> values, double bound) {
  bool ok = true;
  for (const float v : values) ok &= (v >= 0.0f) & (v < INFINITY) & (double(v) <= bound);
  return ok;
}

// The distinct values of `raw` (a zero of either sign as +0), or nothing once there are more
// than a palette holds. Most values repeat their neighbour (runs of 0 and 1), so the scan is
// cheap, and it stops as soon as the palette would overflow.
std::optional<std::vector<float>> distinct_values(std::span<const float> raw) {
  // Straight values have a handful of distinct values (0, 1 and a few products of kt): a small
  // array holds them until a seventeenth appears, and only then the hash set takes over.
  constexpr size_t kFew = 16;
  float few[kFew];
  size_t count = 0;
  std::unordered_set<float> seen;
  float previous = -1.0f;
  for (float v : raw) {
    if (v == previous) continue;
    previous = v;
    const float value = v == 0.0f ? 0.0f : v;
    if (count <= kFew) {
      if (std::find(few, few + count, value) != few + count) continue;
      if (count < kFew) {
        few[count++] = value;
        continue;
      }
      seen.insert(few, few + count);
      count = kFew + 1;  // the set from here on
    }
    if (seen.insert(value).second && seen.size() > kMaxPaletteSize) return {};
  }
  std::vector<float> values;
  if (count <= kFew)
    values.assign(few, few + count);
  else
    values.assign(seen.begin(), seen.end());
  std::sort(values.begin(), values.end());
  return values;
}

// The code of each value of `raw` in `palette` (sorted, holding every value): its lower bound.
// A short palette is searched by counting the entries below each value, without a branch, which
// is the lower bound's index exactly.
void code_in_palette(std::span<const float> raw, std::span<const float> palette, uint16_t* out) {
  constexpr size_t kCounted = 8;
  if (palette.size() > kCounted) {
    for (size_t i = 0; i < raw.size(); ++i)
      out[i] = uint16_t(std::lower_bound(palette.begin(), palette.end(), raw[i]) - palette.begin());
    return;
  }
  float entries[kCounted];
  const size_t n = palette.size();
  for (size_t q = 0; q < kCounted; ++q) entries[q] = q < n ? palette[q] : INFINITY;
  const float* __restrict in = raw.data();
  uint16_t* __restrict codes = out;
  for (size_t i = 0; i < raw.size(); ++i) {
    uint16_t below = 0;
    for (size_t q = 0; q < kCounted; ++q) below += uint16_t(entries[q] < in[i]);
    codes[i] = below;
  }
}

// The sorted distinct values of `all`, or nothing beyond a palette's size.
std::optional<std::vector<float>> palette_of(std::vector<float> all) {
  std::sort(all.begin(), all.end());
  all.erase(std::unique(all.begin(), all.end()), all.end());
  if (all.size() > kMaxPaletteSize) return {};
  return all;
}

// The palette of the whole mesh from each process's distinct values: their union, or nothing
// if a process's or the union overflows.
std::optional<std::vector<float>> shared_palette(const std::optional<std::vector<float>>& mine,
                                                 LightMeshShare& share) {
  // Per process: [overflowed, count, values as bits...].
  std::vector<uint64_t> words{mine ? 0u : 1u, mine ? mine->size() : 0u};
  if (mine)
    for (float v : *mine) words.push_back(std::bit_cast<uint32_t>(v));
  const std::vector<uint64_t> every = share.gather_all(words);
  std::vector<float> all;
  for (size_t at = 0; at < every.size(); at += 2 + every[at + 1]) {
    if (every[at]) return {};
    for (size_t k = 0; k < every[at + 1]; ++k)
      all.push_back(std::bit_cast<float>(uint32_t(every[at + 2 + k])));
  }
  return palette_of(std::move(all));
}

// Codes this process's rows (`raw`, from row `row_begin` on) into mesh.values: a lossless
// palette of the mesh's few distinct values (always so in straight mode), else fixed point
// against the source's bound, else (refracted mode) a logarithmic palette. Every choice is made
// from the whole mesh's values, so a process's codes are those a single process gives its rows.
void code_values(LightMeshData& mesh, std::span<const float> raw, size_t row_begin,
                 std::optional<double> bound, LightMeshShare* share) {
  uint16_t* out = mesh.values.data() + row_begin * mesh.columns();
  std::optional<std::vector<float>> palette = distinct_values(raw);
  if (share) palette = shared_palette(palette, *share);
  if (palette) {
    mesh.palette = std::move(*palette);
    tbb::parallel_for(size_t(0), raw.size(), [&](size_t i) {
      out[i] = uint16_t(std::lower_bound(mesh.palette.begin(), mesh.palette.end(), raw[i]) -
                        mesh.palette.begin());
    });
  } else if (bound) {
    tbb::parallel_for(size_t(0), raw.size(), [&](size_t i) { out[i] = quantise(raw[i], *bound); });
  } else {
    // Continuous values without a bound (refracted mode): a logarithmic palette, whose error is
    // relative to each value, however small it is beside the largest (a caustic reaches hundreds
    // of times the lit level; fixed point scaled by that maximum put contour rings into the dim
    // refracted light).
    float largest = 0.0f;
    for (float v : raw) largest = std::max(largest, v);
    // Non-negative floats order as their bits do.
    if (share)
      largest = std::bit_cast<float>(uint32_t(share->max(std::bit_cast<uint32_t>(largest))));
    mesh.palette = logarithmic_palette(largest);
    mesh.scale.assign(mesh.columns(), 1.0);
    tbb::parallel_for(size_t(0), raw.size(),
                      [&](size_t i) { out[i] = logarithmic_code(raw[i], mesh.palette); });
  }
}

}  // namespace

void compute_light_mesh_values(LightMeshData& mesh, const LatticeValueSource& source,
                               const LightMask* mask, const ProgressSink& progress,
                               LightMeshShare* share) {
  const Timer timer;
  const size_t lights = mesh.light_count;
  const size_t channels = source.channels();
  if (channels == 0) throw Error("light mesh value source has no channels");
  mesh.channels = channels;
  const size_t columns = lights * channels;
  const size_t n = mesh.points.point_count();
  const std::optional<double> bound = source.max_value();
  if (bound && !(std::isfinite(*bound) && *bound > 0.0))
    throw Error("light mesh value source has a max_value() that is not a positive number");

  if (mask && !mask->empty() &&
      (mask->bits.size() != n * mask->words_per_point || mask->words_per_point * 64 < lights))
    throw Error("internal: the light mask does not fit the light mesh's points and lights");
  // Zeroed in parallel: the first touch of the values' pages costs as much as the zeros.
  mesh.values.clear();
  mesh.values.resize(n * columns);
  tbb::parallel_for(tbb::blocked_range<size_t>(0, mesh.values.size(), size_t(1) << 16),
                    [&](const tbb::blocked_range<size_t>& r) {
                      std::fill(mesh.values.begin() + std::ptrdiff_t(r.begin()),
                                mesh.values.begin() + std::ptrdiff_t(r.end()), uint16_t(0));
                    });
  mesh.scale.assign(columns, bound ? *bound : 1.0);
  mesh.palette.clear();
  // A tiny slack for a source whose float results round up past its own bound (1.0f is exact).
  const double limit = bound ? *bound * (1.0 + 1e-6) : INFINITY;

  std::span<const Brick> bricks = mesh.points.bricks();
  const size_t per_brick = bricks.empty() ? 1 : std::max<size_t>(1, n / bricks.size());
  const size_t grain = std::max<size_t>(1, 2 * kBatchPoints / per_brick);
  const bool selective = mask && !mask->empty();
  // A share splits the bricks by their estimated cost: points x the lights evaluated at them.
  size_t brick_begin = 0, brick_end = bricks.size();
  if (share) {
    std::vector<double> costs(bricks.size());
    tbb::parallel_for(size_t(0), bricks.size(), [&](size_t b) {
      uint64_t evaluations = 0;
      SparseLattice::for_each_point_in(bricks[b], [&](uint32_t point, const LatticeCoord&) {
        if (!selective) {
          evaluations += lights;
          return;
        }
        for (size_t light = 0; light < lights; ++light) evaluations += mask->test(point, light);
      });
      costs[b] = double(evaluations);
    });
    std::tie(brick_begin, brick_end) = share->own_run(costs);
  }
  const auto first_row = [&](size_t b) { return b < bricks.size() ? bricks[b].first : n; };
  const size_t row_begin = first_row(brick_begin), row_end = first_row(brick_end);
  ProgressReporter reporter("light mesh", brick_end - brick_begin, progress);
  std::atomic<uint64_t> segments{0}, masked{0};

  // The values of the bricks in `range` into rows of `out`, whose first row is point
  // `out_first_row`; rows of points not evaluated for a light keep their 0.
  const auto compute_chunk = [&](const tbb::blocked_range<size_t>& range, float* out_rows,
                                 size_t out_first_row, uint64_t& traced, uint64_t& skipped) {
    std::vector<Vec3> positions;
    std::vector<uint32_t> indices;  // of the block's points, into the mesh
    const uint32_t first = bricks[range.begin()].first;
    for (size_t b = range.begin(); b != range.end(); ++b)
      SparseLattice::for_each_point_in(bricks[b], [&](uint32_t, const LatticeCoord& k) {
        positions.push_back(mesh.lattice.point(k));
      });
    // With light bits, each light runs on the block's points that need it; without, on all
    // of them, with no per-light copy.
    // The positions of the points this light is evaluated at: the first `chosen_count`.
    std::vector<Vec3> chosen(selective ? positions.size() : 0);
    if (selective) indices.resize(positions.size());
    size_t chosen_count = 0;
    std::vector<float> out(kBatchPoints * channels);
    for (size_t light = 0; light < lights; ++light) {
      if (selective) {
        // Without a branch per point: which points a light needs is as good as random to a
        // branch predictor. Each point is written and kept by its bit.
        const uint64_t* bits = mask->bits.data() + light / 64;
        const size_t words = mask->words_per_point;
        const unsigned shift = unsigned(light % 64);
        chosen_count = 0;
        for (uint32_t k = 0; k < positions.size(); ++k) {
          chosen[chosen_count] = positions[k];
          indices[chosen_count] = first + k;
          chosen_count += size_t((bits[size_t(first + k) * words] >> shift) & 1u);
        }
        skipped += positions.size() - chosen_count;
      }
      const std::span<const Vec3> at =
          selective ? std::span<const Vec3>(chosen.data(), chosen_count) : positions;
      for (size_t begin = 0; begin < at.size(); begin += kBatchPoints) {
        const size_t count = std::min(kBatchPoints, at.size() - begin);
        std::span<float> batch(out.data(), count * channels);
        traced += source.evaluate(at.subspan(begin, count), light, batch);
        if (!all_valid(batch, limit))
          for (const float v : batch) check_value(v, limit);
        const double most = bound ? *bound : INFINITY;
        for (size_t k = 0; k < count; ++k) {
          const size_t point = selective ? indices[begin + k] : first + begin + k;
          float* row = out_rows + (point - out_first_row) * columns + light * channels;
          for (size_t c = 0; c < channels; ++c)
            row[c] = float(std::min(double(batch[k * channels + c]), most));
        }
      }
    }
  };
  // A range in chunks of about two batches of points, each for every light in turn: the chunk's
  // clusters are what the shaft proofs' cache of hull queries holds from one light to the next.
  const auto compute_bricks = [&](const tbb::blocked_range<size_t>& range, float* out_rows,
                                  size_t out_first_row) {
    uint64_t traced = 0, skipped = 0;
    for (size_t b = range.begin(); b < range.end(); b += grain)
      compute_chunk({b, std::min(range.end(), b + grain)}, out_rows, out_first_row, traced,
                    skipped);
    masked += skipped;
    segments += traced;
    reporter.update(range.size());
  };
  const tbb::blocked_range<size_t> own_bricks(brick_begin, brick_end, grain);

  // A bounded source (straight transmittance) has few distinct values: each block codes its rows
  // against a palette of its own at once, and the codes are renumbered into the union of the
  // blocks' palettes afterwards, so no float copy of the values is kept (as many bytes again as
  // the mesh, twice over). Should a palette overflow, the values are computed again below.
  bool coded = false;
  if (bound) {
    struct BlockCodes {
      size_t first_row, end_row;
      std::vector<float> palette;
    };
    std::mutex blocks_mutex;
    std::vector<BlockCodes> blocks;
    std::atomic<bool> overflow{false};
    tbb::parallel_for(own_bricks, [&](const tbb::blocked_range<size_t>& range) {
      if (overflow.load()) return;
      const size_t first = first_row(range.begin()), end = first_row(range.end());
      thread_local std::vector<float> rows;
      rows.assign((end - first) * columns, 0.0f);
      compute_bricks(range, rows.data(), first);
      std::optional<std::vector<float>> palette = distinct_values(rows);
      if (!palette) {
        overflow = true;
        return;
      }
      code_in_palette(rows, *palette, mesh.values.data() + first * columns);
      const std::lock_guard<std::mutex> lock(blocks_mutex);
      blocks.push_back({first, end, std::move(*palette)});
    });
    std::optional<std::vector<float>> palette;
    if (!overflow.load()) {
      std::vector<float> all;
      for (const BlockCodes& b : blocks) all.insert(all.end(), b.palette.begin(), b.palette.end());
      palette = palette_of(std::move(all));
    }
    if (share) palette = shared_palette(palette, *share);  // every process decides alike
    if (palette) {
      mesh.palette = std::move(*palette);
      tbb::parallel_for(size_t(0), blocks.size(), [&](size_t k) {
        const BlockCodes& b = blocks[k];
        std::vector<uint16_t> renumber(b.palette.size());
        bool same = true;  // codes of the block's own palette that are the mesh's already
        for (size_t q = 0; q < b.palette.size(); ++q) {
          renumber[q] =
              uint16_t(std::lower_bound(mesh.palette.begin(), mesh.palette.end(), b.palette[q]) -
                       mesh.palette.begin());
          same = same && renumber[q] == q;
        }
        if (same) return;
        uint16_t* codes = mesh.values.data() + b.first_row * columns;
        for (size_t i = 0; i < (b.end_row - b.first_row) * columns; ++i)
          codes[i] = renumber[codes[i]];
      });
      coded = true;
    } else {
      segments = 0;
      masked = 0;
    }
  }
  if (!coded) {
    // The coding (palette or fixed point) needs every value first: keep floats of this
    // process's rows until then.
    std::vector<float> raw((row_end - row_begin) * columns);
    tbb::parallel_for(own_bricks, [&](const tbb::blocked_range<size_t>& range) {
      compute_bricks(range, raw.data(), row_begin);
    });
    code_values(mesh, raw, row_begin, bound, share);
  }
  reporter.done();
  uint64_t traced_segments = segments.load(), masked_values = masked.load();
  if (share) {
    share->combine(mesh.values, columns, row_begin, row_end);
    uint64_t counts[2] = {traced_segments, masked_values};
    share->sum(counts);
    traced_segments = counts[0];
    masked_values = counts[1];
  }
  mesh.stats.preprocessing_segments = traced_segments;
  mesh.stats.masked_values = masked_values;
  mesh.stats.preprocessing_seconds = timer.seconds();
}

LightMesh::LightMesh(LightMeshData data) : d_(std::move(data)) {
  const size_t n = d_.points.point_count();
  if (d_.channels == 0 || d_.values.size() != n * d_.columns() || d_.scale.size() != d_.columns() ||
      d_.sole.size() != n)
    throw Error("light mesh data sizes disagree (points, lights, values, surface ids)");
  for (double s : d_.scale)
    if (!(std::isfinite(s) && s > 0.0)) throw Error("light mesh value scale is not positive");
  uint64_t sole_points = 0;
  for (uint16_t p : d_.sole) {
    if (p == kNoSoleSurface) continue;
    if (p >= d_.surfaces.size()) throw Error("light mesh surface id out of range");
    ++sole_points;
  }
  for (const SoleSurface& s : d_.surfaces) {
    if (s.kind != SoleSurface::Kind::Pair) continue;
    for (uint16_t m : s.members)
      if (m >= d_.surfaces.size() || d_.surfaces[m].kind == SoleSurface::Kind::Pair)
        throw Error("light mesh pair surface with an invalid member");
  }
  if (!(d_.near_distance >= d_.lattice.radius()))
    throw Error("light mesh near distance is smaller than the interpolation radius");
  if (!d_.palette.empty()) {
    const size_t codes = d_.palette.size();
    palette_offset_ = d_.palette[0];
    palette_step_ = d_.palette.size() > 1 ? double(d_.palette[1]) - double(d_.palette[0]) : 0.0;
    palette_affine_ = true;
    for (size_t q = 0; q < d_.palette.size(); ++q)
      if (double(d_.palette[q]) != palette_offset_ + double(q) * palette_step_)
        palette_affine_ = false;
    plain_alike_in_float_ = palette_affine_ && palette_offset_ >= 0.0 && palette_step_ >= 0.0;
    const bool decode = !palette_affine_ && d_.values.size() * sizeof(float) <= kMaxDecodedBytes;
    if (decode) decoded_.resize(d_.values.size());
    // One pass checks the codes (their largest, without a branch per value) and decodes them.
    const uint16_t* values = d_.values.data();
    const float* palette = d_.palette.data();
    const uint16_t largest = tbb::parallel_reduce(
        tbb::blocked_range<size_t>(0, d_.values.size(), size_t(1) << 14), uint16_t(0),
        [&](const tbb::blocked_range<size_t>& r, uint16_t most) {
          for (size_t i = r.begin(); i != r.end(); ++i) most = std::max(most, values[i]);
          if (decode)
            for (size_t i = r.begin(); i != r.end(); ++i)
              decoded_[i] = palette[std::min(size_t(values[i]), codes - 1)];
          return most;
        },
        [](uint16_t a, uint16_t b) { return std::max(a, b); });
    if (!d_.values.empty() && largest >= codes) throw Error("light mesh value outside its palette");
  }
  d_.stats.needed_points = n;
  d_.stats.bricks = d_.points.brick_count();
  d_.stats.sole_surface_points = sole_points;
  // Sizes rather than capacities, so a mesh read from a cache reports the same number.
  d_.stats.bytes = d_.points.bytes() + d_.values.size() * sizeof(uint16_t) +
                   d_.sole.size() * sizeof(uint16_t) + d_.surfaces.size() * sizeof(SoleSurface) +
                   d_.scale.size() * sizeof(double) + decoded_.size() * sizeof(float) +
                   sizeof(LightMesh);
}

LightMeshData LightMesh::find_points(const Scene& scene, const Lattice& lattice,
                                     const SparseLattice* only, const ProgressSink& progress,
                                     LightMeshShare* share, const LazySurfaceGroups* groups) {
  NeededPoints needed = find_needed_points(scene, lattice, only, progress, share, groups);
  LightMeshData d{lattice};
  d.points = SparseLattice(needed.keys);
  std::vector<PointKey>().swap(needed.keys);  // the bricks hold the same information
  d.sole = std::move(needed.sole);
  d.surfaces = std::move(needed.surfaces);
  d.light_count = scene.lights.size();
  d.near_distance = near_distance(scene, lattice);
  d.stats.dense_points = lattice.dense_point_count(scene.bounds());
  d.stats.search_seconds = needed.seconds;
  if (only) d.stats.view_points = only->point_count();
  return d;
}

LightMesh LightMesh::build(const Scene& scene, const Lattice& lattice,
                           const LatticeValueSource& source, const ProgressSink& progress) {
  LightMeshData d = find_points(scene, lattice, nullptr, progress);
  compute_light_mesh_values(d, source, nullptr, progress);
  return LightMesh(std::move(d));
}

}  // namespace lmm
