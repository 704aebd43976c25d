#include "lightmesh/candidate_cells.h"

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <cstring>
#include <limits>
#include <memory>

#include "core/error.h"
#include "core/hash.h"
#include "core/simd.h"

namespace lmm {
namespace {

// A cell's list holds about (1 + 2 kl)^3 points: 64 for kl = 1.5, 343 for kl = 3, where walking
// the sphere (4.19 kl^3 = 113 points) costs less than testing the list; the walk decides there.
constexpr double kMaxCachedRadiusFactor = 2.5;
// Direct-mapped slots per thread: the primary, reflected and refracted hits of a tile's pixels
// fall in a few runs of cells each.
constexpr size_t kSlots = 128;
// |(P - o) / h| below this keeps P's computed cell within 2^-22 h of the one it lies in.
constexpr double kMaxCellIndex = 0x1p30;

struct Slot {
  uint64_t owner = 0;  // 0: empty
  int64_t cell[3] = {};
  CandidateCells::List list;
};

// A list's room in doubles: kMaxListSize points of three coordinates and a key and a mark word
// (or a 32-bit index), rounded up to whole cache lines.
constexpr size_t kSlotDoubles = CandidateCells::kMaxListSize * 5;
static_assert(CandidateCells::kMaxListSize % CandidateCells::kPadding == 0);

struct alignas(64) Cache {
  Slot slots[kSlots];
  // The slots' lists, allocated once per thread: a miss writes into the thread's own block, never
  // into memory next to another thread's.
  std::vector<double> arena;
  std::vector<const Brick*> bricks;
  // The query's flags: every query writes them.
  alignas(64) uint64_t sphere[CandidateCells::kMaxListSize];
  alignas(64) uint64_t front[CandidateCells::kMaxListSize];
  uint8_t chosen[CandidateCells::kMaxListSize];
  std::vector<Vec3> positions;  // a list being filled
  std::vector<uint64_t> payload;
  // The offsets from a cell's corner index of the lattice points within `pattern_reach` steps of
  // the cell, in for_each_candidate's order, and their extent per axis.
  double pattern_reach = 0.0;
  std::vector<std::array<int, 3>> pattern;
  int pattern_lo = 0, pattern_hi = 0;
};

// Allocated on a thread's first query: a static thread-local block this large would be reserved in
// every thread, rendering or not.
thread_local std::unique_ptr<Cache> thread_cache;

Cache& this_thread_cache() {
  if (!thread_cache) thread_cache = std::make_unique<Cache>();
  return *thread_cache;
}

// False when the list would outgrow its room.
// The offsets of the lattice points within `reach` steps of the cell [0, 1]^3, in steps: the
// distance from point i to the box is exactly the norm of its per-axis gaps max(0, -i, i - 1)
// (times h), so a point outside the pattern lies farther than the reach from any point of the
// cell. The same for every cell, so computed once per reach.
void make_pattern(Cache& cache, double reach) {
  if (cache.pattern_reach == reach) return;
  cache.pattern.clear();
  const int steps = int(std::ceil(reach));
  auto gap = [](int i) { return i < 0 ? -i : (i > 1 ? i - 1 : 0); };
  cache.pattern_lo = 0;
  cache.pattern_hi = 1;
  for (int a = -steps; a <= steps + 1; ++a)
    for (int b = -steps; b <= steps + 1; ++b)
      for (int c = -steps; c <= steps + 1; ++c) {
        if (double(gap(a) * gap(a) + gap(b) * gap(b) + gap(c) * gap(c)) >= reach * reach) continue;
        cache.pattern.push_back({a, b, c});
        cache.pattern_lo = std::min({cache.pattern_lo, a, b, c});
        cache.pattern_hi = std::max({cache.pattern_hi, a, b, c});
      }
  cache.pattern_reach = reach;
}

// With `points`, the stored points and their indices; without, every lattice point, its key and a
// mark word of 0.
bool fill(CandidateCells::List& list, double* room, const SparseLattice* points,
          const Lattice& lattice, const int64_t cell[3], const int64_t lo[3], const int64_t hi[3]) {
  Cache& cache = this_thread_cache();
  std::vector<Vec3>& positions = cache.positions;
  std::vector<uint64_t>& payload = cache.payload;
  positions.clear();
  payload.clear();
  int64_t key_lo[3], key_hi[3];
  for (int axis = 0; axis < 3; ++axis) {
    key_lo[axis] = lattice.key_index(axis, lo[axis]);
    key_hi[axis] = lattice.key_index(axis, hi[axis]);
  }
  const BrickRange range(key_lo, key_hi);
  cache.bricks.clear();
  if (points)
    points->for_each_brick_in(range, [&](const Brick* brick) { cache.bricks.push_back(brick); });
  for (const std::array<int, 3>& offset : cache.pattern) {
    const LatticeCoord k =
        lattice.coord_at(cell[0] + offset[0], cell[1] + offset[1], cell[2] + offset[2]);
    if (points) {
      const Brick* brick = cache.bricks[range.number(k)];
      if (!brick) continue;
      const uint32_t index = SparseLattice::index_in(*brick, local_index_of(k));
      if (index == SparseLattice::kAbsent) continue;
      payload.push_back(index);
    } else {
      payload.push_back(point_key_of(k));
    }
    positions.push_back(lattice.point(k));
  }
  const size_t n = payload.size();
  if (n > CandidateCells::kMaxListSize) return false;
  const size_t stride =
      (n + CandidateCells::kPadding - 1) / CandidateCells::kPadding * CandidateCells::kPadding;
  // Padding at infinity is never within r (|d|^2 is infinite, or NaN) and never in front.
  std::fill(room, room + 3 * stride, std::numeric_limits<double>::infinity());
  for (size_t i = 0; i < n; ++i) {
    room[i] = positions[i].x;
    room[stride + i] = positions[i].y;
    room[2 * stride + i] = positions[i].z;
  }
  list.block = room;
  list.count = n;
  list.stride = stride;
  if (points) {
    uint32_t* index = list.index();
    for (size_t i = 0; i < n; ++i) index[i] = uint32_t(payload[i]);
  } else {
    uint64_t* keys = reinterpret_cast<uint64_t*>(room + 3 * stride);
    std::copy(payload.begin(), payload.end(), keys);
    std::fill(keys + n, keys + 2 * n, uint64_t(0));
  }
  return true;
}

}  // namespace

namespace detail {
// Flags as 64-bit words and lists padded to whole vectors: a byte per flag would make the loop
// 64 points wide, wider than most lists, which would then run in its scalar remainder.
LMM_VECTOR_CLONES void classify(const CandidateCells::List& list, const Vec3& position,
                                const Vec3& normal, double r2, uint64_t* __restrict sphere,
                                uint64_t* __restrict front) {
  const double* __restrict xs = list.x();
  const double* __restrict ys = list.y();
  const double* __restrict zs = list.z();
  const double px = position.x, py = position.y, pz = position.z;
  const double nx = normal.x, ny = normal.y, nz = normal.z;
  const size_t n = list.stride;
  for (size_t i = 0; i < n; ++i) {
    // The expressions of length_squared(d) and dot(normal, d), operation for operation.
    const double dx = xs[i] - px, dy = ys[i] - py, dz = zs[i] - pz;
    const uint64_t in = dx * dx + dy * dy + dz * dz < r2;
    sphere[i] = in;
    front[i] = in & uint64_t(!(nx * dx + ny * dy + nz * dz < 0.0));
  }
}

const uint8_t* front_of(const CandidateCells::List& list, const Lattice& lattice,
                        const Vec3& position, const Vec3& normal, size_t& count, size_t& inside) {
  Cache& cache = this_thread_cache();
  const double r = lattice.radius();
  classify(list, position, normal, r * r, cache.sphere, cache.front);
  // Without a branch per point: which points pass is as good as random to a branch predictor.
  size_t chosen = 0, within = 0;  // locals: the compiler keeps them in registers
  uint8_t* out = cache.chosen;
  for (size_t i = 0; i < list.count; ++i) {
    out[chosen] = uint8_t(i);
    chosen += cache.front[i];
    within += cache.sphere[i];
  }
  count = chosen;
  inside = within;
  return out;
}
}  // namespace detail

uint64_t CandidateCells::new_owner() {
  static std::atomic<uint64_t> next{1};
  return next.fetch_add(1, std::memory_order_relaxed);
}

CandidateCells::List* CandidateCells::near(uint64_t owner, const SparseLattice* points,
                                           const Lattice& lattice, const Vec3& position) {
  if (lattice.radius_factor() > kMaxCachedRadiusFactor) return nullptr;
  const double h = lattice.step();
  const double inv_h = 1.0 / h;
  int64_t cell[3];
  for (int axis = 0; axis < 3; ++axis) {
    const double t = (position[axis] - lattice.origin()[axis]) * inv_h;
    if (!(std::abs(t) < kMaxCellIndex)) return nullptr;
    cell[axis] = int64_t(std::floor(t));
  }
  uint64_t key = owner * kGoldenGamma;
  for (int axis = 0; axis < 3; ++axis) key = hash_combine(key, uint64_t(cell[axis]));
  const size_t slot_number = key & (kSlots - 1);
  Cache& cache = this_thread_cache();
  Slot& slot = cache.slots[slot_number];
  if (slot.owner == owner && slot.cell[0] == cell[0] && slot.cell[1] == cell[1] &&
      slot.cell[2] == cell[2])
    return &slot.list;

  // P may lie a rounding's width outside the cell it was put in, and |x - P|^2 < r^2 may accept
  // a point a rounding beyond r: the list reaches a little further than r.
  const double reach = lattice.radius() * (1.0 + 1e-6) + 1e-5 * h;
  make_pattern(cache, reach * inv_h);
  int64_t lo[3], hi[3];
  for (int axis = 0; axis < 3; ++axis) {
    lo[axis] = cell[axis] + cache.pattern_lo;
    hi[axis] = cell[axis] + cache.pattern_hi;
  }
  if (!lattice.in_key_range(lo[0], lo[1], lo[2]) || !lattice.in_key_range(hi[0], hi[1], hi[2]))
    return nullptr;
  slot.owner = 0;  // until filled: an exception below must not leave a half list behind
  if (cache.arena.empty()) cache.arena.resize(kSlots * kSlotDoubles);
  if (!fill(slot.list, cache.arena.data() + slot_number * kSlotDoubles, points, lattice, cell, lo,
            hi))
    return nullptr;
  slot.owner = owner;
  for (int axis = 0; axis < 3; ++axis) slot.cell[axis] = cell[axis];
  return &slot.list;
}

}  // namespace lmm
