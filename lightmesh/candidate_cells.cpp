#include "lightmesh/candidate_cells.h"

#include <atomic>
#include <cmath>
#include <cstring>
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
constexpr size_t kSlotDoubles = (CandidateCells::kMaxListSize * 5 + 7) / 8 * 8;

struct alignas(64) Cache {
  Slot slots[kSlots];
  // The slots' lists, allocated once per thread: a miss writes into the thread's own block, never
  // into memory next to another thread's.
  std::vector<double> arena;
  std::vector<const Brick*> bricks;
  // The query's flags: every query writes them.
  alignas(64) uint8_t scratch[3 * (CandidateCells::kMaxListSize + 1)];
  std::vector<Vec3> positions;  // a list being filled
  std::vector<uint64_t> payload;
};

// Allocated on a thread's first query: a static thread-local block this large would be reserved in
// every thread, rendering or not.
thread_local std::unique_ptr<Cache> thread_cache;

Cache& this_thread_cache() {
  if (!thread_cache) thread_cache = std::make_unique<Cache>();
  return *thread_cache;
}

// False when the list would outgrow its room.
// With `points`, the stored points and their indices; without, every lattice point, its key and a
// mark word of 0.
bool fill(CandidateCells::List& list, double* room, const SparseLattice* points,
          const Lattice& lattice, const int64_t cell[3], const int64_t lo[3], const int64_t hi[3],
          double reach2) {
  Cache& cache = this_thread_cache();
  std::vector<Vec3>& positions = cache.positions;
  std::vector<uint64_t>& payload = cache.payload;
  positions.clear();
  payload.clear();
  int64_t key_lo[3], key_hi[3];
  double box_lo[3], box_hi[3];
  for (int axis = 0; axis < 3; ++axis) {
    key_lo[axis] = lattice.key_index(axis, lo[axis]);
    key_hi[axis] = lattice.key_index(axis, hi[axis]);
    box_lo[axis] = lattice.coordinate(axis, cell[axis]);
    box_hi[axis] = lattice.coordinate(axis, cell[axis] + 1);
  }
  const BrickRange range(key_lo, key_hi);
  cache.bricks.clear();
  if (points)
    points->for_each_brick_in(range, [&](const Brick* brick) { cache.bricks.push_back(brick); });
  // The squared distance from the cell's box along one axis.
  auto gap2 = [&](int axis, double v) {
    const double g =
        v < box_lo[axis] ? box_lo[axis] - v : (v > box_hi[axis] ? v - box_hi[axis] : 0.0);
    return g * g;
  };
  for (int64_t a = lo[0]; a <= hi[0]; ++a) {
    const double ga = gap2(0, lattice.coordinate(0, a));
    if (ga >= reach2) continue;
    for (int64_t b = lo[1]; b <= hi[1]; ++b) {
      const double gb = ga + gap2(1, lattice.coordinate(1, b));
      if (gb >= reach2) continue;
      for (int64_t c = lo[2]; c <= hi[2]; ++c) {
        const LatticeCoord k = lattice.coord_at(a, b, c);
        const Vec3 x = lattice.point(k);
        if (gb + gap2(2, x.z) >= reach2) continue;
        if (points) {
          const Brick* brick = cache.bricks[range.number(k)];
          if (!brick) continue;
          const uint32_t index = SparseLattice::index_in(*brick, local_index_of(k));
          if (index == SparseLattice::kAbsent) continue;
          payload.push_back(index);
        } else {
          payload.push_back(point_key_of(k));
        }
        positions.push_back(x);
      }
    }
  }
  const size_t n = payload.size();
  if (n > CandidateCells::kMaxListSize) return false;
  for (size_t i = 0; i < n; ++i) {
    room[i] = positions[i].x;
    room[n + i] = positions[i].y;
    room[2 * n + i] = positions[i].z;
  }
  list.block = room;
  list.count = n;
  if (points) {
    uint32_t* index = list.index();
    for (size_t i = 0; i < n; ++i) index[i] = uint32_t(payload[i]);
  } else {
    uint64_t* keys = reinterpret_cast<uint64_t*>(room + 3 * n);
    std::copy(payload.begin(), payload.end(), keys);
    std::fill(keys + n, keys + 2 * n, uint64_t(0));
  }
  return true;
}

}  // namespace

namespace detail {
LMM_VECTOR_CLONES void classify(const CandidateCells::List& list, const Vec3& position,
                                const Vec3& normal, double r2, uint8_t* __restrict sphere,
                                uint8_t* __restrict front) {
  const double* __restrict xs = list.x();
  const double* __restrict ys = list.y();
  const double* __restrict zs = list.z();
  const double px = position.x, py = position.y, pz = position.z;
  const double nx = normal.x, ny = normal.y, nz = normal.z;
  const size_t n = list.size();
  for (size_t i = 0; i < n; ++i) {
    // The expressions of length_squared(d) and dot(normal, d), operation for operation.
    const double dx = xs[i] - px, dy = ys[i] - py, dz = zs[i] - pz;
    const bool in = dx * dx + dy * dy + dz * dz < r2;
    sphere[i] = in;
    front[i] = in & !(nx * dx + ny * dy + nz * dz < 0.0);
  }
}

const uint8_t* front_of(const CandidateCells::List& list, const Lattice& lattice,
                        const Vec3& position, const Vec3& normal, size_t& count) {
  const double r = lattice.radius();
  const size_t n = list.size();
  uint8_t* chosen = CandidateCells::scratch(3 * n);
  uint8_t* front = chosen + n;
  uint8_t* sphere = chosen + 2 * n;
  classify(list, position, normal, r * r, sphere, front);
  // Without a branch per point: which points pass is as good as random to a branch predictor.
  count = 0;
  for (size_t i = 0; i < n; ++i) {
    chosen[count] = uint8_t(i);
    count += front[i];
  }
  return chosen;
}
}  // namespace detail

uint8_t* CandidateCells::scratch(size_t n) {
  Cache& cache = this_thread_cache();
  if (n > sizeof cache.scratch) throw Error("internal: candidate list beyond its bound");
  return cache.scratch;
}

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
  const int64_t steps = int64_t(std::ceil(reach * inv_h));
  int64_t lo[3], hi[3];
  for (int axis = 0; axis < 3; ++axis) {
    lo[axis] = cell[axis] - steps;
    hi[axis] = cell[axis] + 1 + steps;
  }
  if (!lattice.in_key_range(lo[0], lo[1], lo[2]) || !lattice.in_key_range(hi[0], hi[1], hi[2]))
    return nullptr;
  slot.owner = 0;  // until filled: an exception below must not leave a half list behind
  if (cache.arena.empty()) cache.arena.resize(kSlots * kSlotDoubles);
  if (!fill(slot.list, cache.arena.data() + slot_number * kSlotDoubles, points, lattice, cell, lo,
            hi, reach * reach))
    return nullptr;
  slot.owner = owner;
  for (int axis = 0; axis < 3; ++axis) slot.cell[axis] = cell[axis];
  return &slot.list;
}

}  // namespace lmm
