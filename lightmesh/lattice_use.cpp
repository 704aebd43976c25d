#include "lightmesh/lattice_use.h"

#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_sort.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <tuple>

#include "core/error.h"
#include "core/simd.h"
#include "lightmesh/candidate_cells.h"
#include "lightmesh/candidates.h"
#include "lightmesh/light_mesh.h"
#include "lightmesh/point_key_table.h"

namespace lmm {
namespace {

// Shading normals are recorded by direction bin: the cells of a cube map, 3 x 3 per face, 54 in
// all, one bit each. A bit is all record() has to merge per candidate (rather than a word per 64
// lights), and a bin's cone, which holds every normal of the bin, bounds which lights any of
// them can face.
constexpr int kCellsPerSide = 3;
constexpr int kBins = 6 * kCellsPerSide * kCellsPerSide;
static_assert(kBins < 64);
// The bit of a cell list's mark word (CandidateCells::List::marks) that says a point was marked,
// with the bins of the others.
constexpr uint64_t kMarked = uint64_t(1) << 63;

struct Cone {
  Vec3 axis;
  double cos_half = 1.0, sin_half = 0.0;
};

int face_cell(double x) {  // x in [-1, 1] -> 0 .. kCellsPerSide - 1
  return std::clamp(int((x + 1.0) * 0.5 * kCellsPerSide), 0, kCellsPerSide - 1);
}

// The bin of direction n (any length > 0): the face of its largest component (ties: the lower
// axis), then the cell of the other two over it. A normal on a face's edge belongs to the cells
// of both sides; the cones include their boundaries, so either bin is right.
int direction_bin(const Vec3& n) {
  int axis = 0;
  for (int i = 1; i < 3; ++i)
    if (std::abs(n[i]) > std::abs(n[axis])) axis = i;
  const double major = std::abs(n[axis]);
  const int face = 2 * axis + (n[axis] < 0.0 ? 1 : 0);
  const int iu = face_cell(n[(axis + 1) % 3] / major), iv = face_cell(n[(axis + 2) % 3] / major);
  return (face * kCellsPerSide + iu) * kCellsPerSide + iv;
}

// The cone of each bin: its axis through the middle of the cell's four corner directions, its
// half-angle the largest to a corner (a cell is a geodesically convex quadrilateral on the
// sphere, farthest from any inner point at a corner), widened by 1e-9 for rounding.
const std::array<Cone, kBins>& bin_cones() {
  static const std::array<Cone, kBins> cones = [] {
    std::array<Cone, kBins> out{};
    for (int axis = 0; axis < 3; ++axis)
      for (int sign = 0; sign < 2; ++sign)
        for (int iu = 0; iu < kCellsPerSide; ++iu)
          for (int iv = 0; iv < kCellsPerSide; ++iv) {
            Vec3 corners[4];
            int c = 0;
            for (int du = 0; du < 2; ++du)
              for (int dv = 0; dv < 2; ++dv) {
                Vec3 d;
                d[axis] = sign ? -1.0 : 1.0;
                d[(axis + 1) % 3] = -1.0 + 2.0 * double(iu + du) / kCellsPerSide;
                d[(axis + 2) % 3] = -1.0 + 2.0 * double(iv + dv) / kCellsPerSide;
                corners[c++] = normalize(d);
              }
            const Vec3 axis_dir = normalize(corners[0] + corners[1] + corners[2] + corners[3]);
            double cos_half = 1.0;
            for (const Vec3& corner : corners) cos_half = std::min(cos_half, dot(axis_dir, corner));
            cos_half = std::max(-1.0, cos_half - 1e-9);
            Cone& cone = out[size_t(((2 * axis + sign) * kCellsPerSide + iu) * kCellsPerSide + iv)];
            cone = {axis_dir, cos_half, std::sqrt(std::max(0.0, 1.0 - cos_half * cos_half))};
          }
    return out;
  }();
  return cones;
}

// Whether a shading normal in `cone`, at a shaded point within r of x, may face the light at L:
// max n.(L - P) <= max over the cone of n.(L - x) + r, and the cone's maximum of n.v is
// |v| cos(max(0, angle(axis, v) - half)). Shading tests n.l > 0 in float, whose rounding is a
// few ulps of the coordinates; lights within 1e-4 of the coordinates' size of facing away are
// let through (far above that rounding), so no light shading might use is left out.
bool may_face(const Cone& cone, const Vec3& v, double v_length, double r, double margin) {
  if (!(v_length > 0.0)) return true;
  const double cos_a = dot(cone.axis, v) / v_length;
  double best = v_length;  // the axis' angle to v is within the cone
  if (cos_a < cone.cos_half) {
    const double sin_a = std::sqrt(std::max(0.0, 1.0 - cos_a * cos_a));
    best = v_length * (cos_a * cone.cos_half + sin_a * cone.sin_half);
  }
  return best + r > -margin;
}

// Whether each light faces along `axis` from x, as mask_for()'s first test, for all lights at
// once (the same double expressions, so the same answers): or-ed into `facing`.
LMM_VECTOR_CLONES void face_along_axis(const double* __restrict lx, const double* __restrict ly,
                                       const double* __restrict lz,
                                       const double* __restrict light_norms, size_t lights,
                                       const Vec3& x, double x_norm, double r, const Vec3& axis,
                                       uint8_t* __restrict facing) {
  const double px = x.x, py = x.y, pz = x.z, ax = axis.x, ay = axis.y, az = axis.z;
  for (size_t l = 0; l < lights; ++l) {
    const double vx = lx[l] - px, vy = ly[l] - py, vz = lz[l] - pz;
    const double margin = 1e-4 * (light_norms[l] + x_norm);
    facing[l] |= uint8_t((ax * vx + ay * vy + az * vz) + r > -margin);
  }
}

}  // namespace

// One thread's records: the direction bins of each point key. Neighbouring shaded points share
// most of their candidates, so most marks find their key already there.
class LatticeUse::Local {
 public:
  void mark(PointKey key, uint64_t bins) { bins_of.insert(key, 0).first |= bins; }

  PointKeyTable<uint64_t> bins_of;
  uint64_t recorded = 0;
};

struct LatticeUse::Threads {
  // ets_key_per_instance: local() is a native TLS read rather than a hash of the thread id,
  // once per shaded point.
  tbb::enumerable_thread_specific<Local, tbb::cache_aligned_allocator<Local>,
                                  tbb::ets_key_per_instance>
      locals;
};

LatticeUse::LatticeUse(const Lattice& lattice, std::span<const PointLight> lights)
    : lattice_(lattice),
      threads_(std::make_unique<Threads>()),
      cache_owner_(CandidateCells::new_owner()) {
  for (const PointLight& light : lights) light_positions_.push_back(light.position);
}

LatticeUse::~LatticeUse() = default;

void LatticeUse::record(const Vec3& position, const Vec3& side_normal, const Vec3& shading_normal) {
  Local& local = threads_->locals.local();
  ++local.recorded;
  uint64_t bins = 0;
  if (!light_positions_.empty()) {
    const bool usable = is_finite(shading_normal) && shading_normal != Vec3{};
    bins = usable ? uint64_t(1) << direction_bin(shading_normal) : ~uint64_t(0);
  }
  // Psi's own tests (steps 1-2): the front points are the ones it may average. Neighbouring
  // shaded points mark the same points with the same bins; a point's word in the thread's cell
  // list remembers what this thread has marked already, so most marks skip the table.
  const uint64_t marking = bins | kMarked;
  const bool cached = for_each_cached_front_point(cache_owner_, lattice_, position, side_normal,
                                                  [&](PointKey key, uint64_t& marked) {
                                                    if ((marked | marking) == marked) return;
                                                    local.mark(key, bins);
                                                    marked |= marking;
                                                  });
  if (!cached)
    for_each_front_candidate(
        lattice_, position, side_normal,
        [&](const LatticeCoord& k, const Vec3&) { local.mark(point_key_of(k), bins); });
}

namespace {

struct UseEntry {
  PointKey key;
  uint64_t bins;
};

// Sorted by key, one entry per key with the OR of its bins. OR is commutative and idempotent:
// the result does not depend on the (unstable) order of equal keys, nor on reducing parts first.
void sort_and_merge(std::vector<UseEntry>& entries) {
  tbb::parallel_sort(entries.begin(), entries.end(),
                     [](const UseEntry& a, const UseEntry& b) { return a.key < b.key; });
  size_t out = 0;
  for (size_t i = 0; i < entries.size();) {
    UseEntry merged = entries[i];
    size_t j = i + 1;
    for (; j < entries.size() && entries[j].key == merged.key; ++j) merged.bins |= entries[j].bins;
    entries[out++] = merged;
    i = j;
  }
  entries.resize(out);
}

// Every process's entries and shaded-point count: theirs as blocks of [recorded, entries,
// (key, bins) x entries], in process order.
void exchange_entries(std::vector<UseEntry>& entries, uint64_t& recorded, LightMeshShare& share) {
  std::vector<uint64_t> words{recorded, entries.size()};
  words.reserve(2 + 2 * entries.size());
  for (const UseEntry& e : entries) {
    words.push_back(e.key);
    words.push_back(e.bins);
  }
  const std::vector<uint64_t> every = share.gather_all(words);
  entries.clear();
  recorded = 0;
  for (size_t at = 0; at + 2 <= every.size();) {
    recorded += every[at];
    const size_t n = size_t(every[at + 1]);
    at += 2;
    if (every.size() - at < 2 * n) throw Error("internal: a view pass's points arrived cut short");
    for (size_t i = 0; i < n; ++i, at += 2) entries.push_back({every[at], every[at + 1]});
  }
  sort_and_merge(entries);
}

}  // namespace

LatticeUse::Points LatticeUse::take(LightMeshShare* share) {
  std::vector<UseEntry> entries;
  uint64_t recorded = 0;
  for (Local& local : threads_->locals) {
    recorded += local.recorded;
    for (const auto& e : local.bins_of.entries()) entries.push_back({e.key, e.value});
  }
  sort_and_merge(entries);
  if (share) exchange_entries(entries, recorded, *share);
  Points out;
  out.recorded = recorded;
  out.light_positions = light_positions_;
  out.lattice = &lattice_;
  std::vector<PointKey> keys;
  keys.reserve(entries.size());
  for (const UseEntry& e : entries) {
    keys.push_back(e.key);
    if (!light_positions_.empty()) out.directions.push_back(e.bins);
  }
  out.points = SparseLattice(keys);
  threads_ = std::make_unique<Threads>();
  cache_owner_ = CandidateCells::new_owner();  // the marks the cell lists remember are gone
  return out;
}

LightMask LatticeUse::Points::mask_for(const SparseLattice& kept, LightMeshShare* share) const {
  LightMask mask;
  if (light_positions.empty()) return mask;
  const size_t lights = light_positions.size();
  mask.words_per_point = (lights + 63) / 64;
  size_t first = 0, end = kept.point_count();
  if (share) std::tie(first, end) = share->own_run(std::vector<double>(kept.point_count(), 1.0));
  std::vector<uint64_t> own((end - first) * mask.words_per_point, 0);
  const std::array<Cone, kBins>& cones = bin_cones();
  // A shading normal need not be exactly unit: its dot with x - P stays below r by a margin.
  const double r = lattice->radius() * (1.0 + 1e-6);
  std::vector<double> light_norms(lights), lx(lights), ly(lights), lz(lights);
  for (size_t l = 0; l < lights; ++l) {
    light_norms[l] = length(light_positions[l]);
    lx[l] = light_positions[l].x;
    ly[l] = light_positions[l].y;
    lz[l] = light_positions[l].z;
  }
  tbb::parallel_for(first, end, [&](size_t i) {
    const LatticeCoord k = kept.coord(uint32_t(i));
    const uint32_t j = points.find(k);
    if (j == SparseLattice::kAbsent)
      throw Error("internal: a kept lattice point was not recorded by the view");
    const uint64_t bins = directions[j];
    const Vec3 x = lattice->point(k);
    const double x_norm = length(x) + r;
    uint64_t* row = &own[(i - first) * mask.words_per_point];
    // The cone's axis is one of its normals: facing along it settles the light (most lights,
    // most bins) without the cone's bound; that test runs for every light at once.
    thread_local std::vector<uint8_t> facing;
    facing.assign(lights, 0);
    for (uint64_t rest = bins; rest; rest &= rest - 1)
      face_along_axis(lx.data(), ly.data(), lz.data(), light_norms.data(), lights, x, x_norm, r,
                      cones[size_t(std::countr_zero(rest))].axis, facing.data());
    // A word of 64 lights at a time: the facing ones' bits without a branch per light, then
    // the cones' bound for the few others (a branch per light was most of this function).
    for (size_t w = 0; w < mask.words_per_point; ++w) {
      const size_t base = 64 * w, count = std::min<size_t>(64, lights - base);
      uint64_t word = 0;
      for (size_t b = 0; b < count; ++b) word |= uint64_t(facing[base + b] != 0) << b;
      const uint64_t all = count == 64 ? ~uint64_t(0) : (uint64_t(1) << count) - 1;
      for (uint64_t others = ~word & all; others; others &= others - 1) {
        const unsigned b = unsigned(std::countr_zero(others));
        const size_t l = base + b;
        const Vec3 v = light_positions[l] - x;
        const double margin = 1e-4 * (light_norms[l] + x_norm);
        const double v_length = length(v);
        bool faces = false;
        for (uint64_t rest = bins; rest && !faces; rest &= rest - 1)
          faces = may_face(cones[size_t(std::countr_zero(rest))], v, v_length, r, margin);
        word |= uint64_t(faces) << b;
      }
      row[w] = word;
    }
  });
  // The runs tile the points in process order, so their rows concatenate to the whole mask.
  mask.bits = share ? share->gather_all(own) : std::move(own);
  return mask;
}

}  // namespace lmm
