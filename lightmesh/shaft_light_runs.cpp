#include <algorithm>
#include <atomic>
#include <bit>
#include <cmath>
#include <memory>

#include "lightmesh/shaft_proofs.h"

// Runs of neighbouring lights, whose shafts from one cluster take their occluders from one
// cached query of the hull of the cluster and the run (docs/design.md, "Runs of lights").

namespace lmm {
namespace {

// Lights per run at most, and how wide a run may be against its distance from the scene.
constexpr size_t kMaxRunLights = 8;
constexpr double kRunSpread = 0.25;
// Occluders kept per hull of a cluster and a run; a hull with more is not kept.
constexpr size_t kMaxHullOccluders = 48;

// Each thread's last hull queries, direct-mapped by cluster box and run: the values pass asks
// for every light of a run in turn about the same clusters.
struct HullCache {
  static constexpr size_t kSlots = 256;
  struct Entry {
    uint64_t owner = 0;  // 0: empty
    uint32_t run = 0;
    uint32_t count = 0;  // > kMaxHullOccluders: too many
    Bounds3 box;         // the cluster's
    uint32_t found[kMaxHullOccluders];
  };
  Entry slots[kSlots];
};

HullCache& hull_cache() {
  thread_local std::unique_ptr<HullCache> cache = std::make_unique<HullCache>();
  return *cache;
}

std::atomic<uint64_t> next_cache_owner{1};

size_t hull_slot(const Bounds3& box, uint32_t run) {
  uint64_t h = run;
  for (double v : {box.lo.x, box.lo.y, box.lo.z, box.hi.x}) {
    h ^= std::bit_cast<uint64_t>(v) + 0x9e3779b97f4a7c15ull + (h << 6) + (h >> 2);
    h *= 0xbf58476d1ce4e5b9ull;
  }
  return size_t(h >> 40) % HullCache::kSlots;
}

// Distance from x to the box (0 inside).
double distance_to_box(const Bounds3& b, const Vec3& x) {
  double d2 = 0.0;
  for (int a = 0; a < 3; ++a) {
    const double gap = std::max({b.lo[a] - x[a], 0.0, x[a] - b.hi[a]});
    d2 += gap * gap;
  }
  return std::sqrt(d2);
}

}  // namespace

void ShaftProofs::form_light_runs(const Bounds3& scene_box) {
  for (size_t i = 0; i < lights_.size(); ++i) {
    if (!runs_.empty() && runs_.back().size < kMaxRunLights) {
      Bounds3 grown = runs_.back().box;
      grown.extend(lights_[i]);
      if (grown.extent() <= kRunSpread * distance_to_box(scene_box, grown.centre())) {
        runs_.back().box = grown;
        ++runs_.back().size;
        run_of_light_.push_back(uint32_t(runs_.size() - 1));
        continue;
      }
    }
    Bounds3 alone;
    alone.extend(lights_[i]);
    runs_.push_back({alone, 1});
    run_of_light_.push_back(uint32_t(runs_.size() - 1));
  }
  cache_owner_ = next_cache_owner.fetch_add(1);
}

size_t ShaftProofs::occluders_in_shaft(const Bounds3& box, size_t light_index, const Vec3& light,
                                       std::span<uint32_t> found) const {
  const uint32_t run = run_of_light_[light_index];
  if (runs_[run].size < 2) return hierarchy_->boxes_in_shaft(box, light, found);
  HullCache::Entry& e = hull_cache().slots[hull_slot(box, run)];
  if (!(e.owner == cache_owner_ && e.run == run && e.box.lo == box.lo && e.box.hi == box.hi)) {
    e.owner = cache_owner_;
    e.run = run;
    e.box = box;
    e.count = uint32_t(hierarchy_->boxes_in_hull(box, runs_[run].box, e.found));
  }
  if (e.count > kMaxHullOccluders) return hierarchy_->boxes_in_shaft(box, light, found);
  // The shaft's occluders are among the hull's: the same set, in another order, which no
  // verdict depends on.
  size_t n = 0;
  for (uint32_t k = 0; k < e.count; ++k) {
    if (!hierarchy_->box_in_shaft(e.found[k], box, light)) continue;
    if (n == found.size()) return found.size() + 1;
    found[n++] = e.found[k];
  }
  return n;
}

}  // namespace lmm
