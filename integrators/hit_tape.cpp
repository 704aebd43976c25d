#include "integrators/hit_tape.h"

#include <algorithm>
#include <cstring>

#include "core/error.h"
#include "lightmesh/large_arrays.h"

namespace lmm {

HitTape::HitTape(size_t tile_count, size_t byte_limit)
    : tiles_(tile_count), capacity_(byte_limit / sizeof(Entry)) {
  if (capacity_ > 0) entries_ = LargeArrayAllocator<Entry>().allocate(capacity_);
}

HitTape::~HitTape() {
  if (entries_) LargeArrayAllocator<Entry>().deallocate(entries_, capacity_);
}

namespace {
constexpr uint32_t kKindShift = 30, kMissKind = 3, kShapeMask = (uint32_t(1) << kKindShift) - 1;
static_assert(uint32_t(ShapeKind::Instance) < kMissKind);
}  // namespace

void HitTape::Track::record(const SurfaceHit& hit) {
  if (spoiled_) return;
  Entry e{};
  e.shape_and_kind = kMissKind << kKindShift;
  if (hit.hit) {
    e.t = hit.t;
    e.u = float(hit.u);
    e.v = float(hit.v);
    e.shape_and_kind = hit.shape | (uint32_t(hit.kind) << kKindShift);
    e.primitive = hit.primitive;
    // A tracer of double barycentrics, or a shape index past 2^30, would not come back the same.
    if (double(e.u) != hit.u || double(e.v) != hit.v || hit.shape > kShapeMask) {
      spoiled_ = true;
      return;
    }
  }
  scratch_->push_back(e);
}

SurfaceHit HitTape::Track::next() {
  if (!replay_ || next_ >= count_)
    throw Error("internal: a replayed Whitted tree asked for more hits than its pass traced");
  const Entry& e = replay_[next_++];
  SurfaceHit hit;
  const uint32_t kind = e.shape_and_kind >> kKindShift;
  if (kind == kMissKind) return hit;
  hit.hit = true;
  hit.t = e.t;
  hit.u = e.u;
  hit.v = e.v;
  hit.shape = e.shape_and_kind & kShapeMask;
  hit.primitive = e.primitive;
  hit.kind = ShapeKind(kind);
  return hit;
}

HitTape::Track HitTape::start_recording() const {
  thread_local std::vector<Entry> scratch;
  scratch.clear();
  Track track;
  track.scratch_ = &scratch;
  return track;
}

void HitTape::keep(size_t tile, const PixelRect& rect, const Track& track) {
  if (tile >= tiles_.size() || track.spoiled_ || !track.scratch_) return;
  const size_t n = track.scratch_->size();
  // Claim the entries first: tiles kept from other threads meanwhile claim theirs after them.
  const size_t first = used_.fetch_add(n, std::memory_order_relaxed);
  if (first + n > capacity_) {
    used_.fetch_sub(n, std::memory_order_relaxed);
    return;
  }
  std::memcpy(entries_ + first, track.scratch_->data(), n * sizeof(Entry));
  tiles_[tile] = {rect, first, n, true};
}

bool HitTape::replay(size_t tile, const PixelRect& rect, Track& track) const {
  if (tile >= tiles_.size()) return false;
  const Tile& t = tiles_[tile];
  if (!t.kept || !(t.rect == rect)) return false;
  track = Track{};
  track.replay_ = entries_ + t.first;
  track.count_ = t.count;
  return true;
}

size_t HitTape::kept_tiles() const {
  return size_t(std::count_if(tiles_.begin(), tiles_.end(), [](const Tile& t) { return t.kept; }));
}

}  // namespace lmm
