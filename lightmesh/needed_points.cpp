#include "lightmesh/needed_points.h"

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_sort.h>

#include <algorithm>
#include <tuple>

#include "core/error.h"
#include "core/stats.h"
#include "lightmesh/large_arrays.h"
#include "lightmesh/light_mesh.h"
#include "lightmesh/needed_points_search.h"

namespace lmm {
namespace {

using needed_points_detail::Emit;
using needed_points_detail::ItemPoints;
using needed_points_detail::Searcher;
using needed_points_detail::WorkItem;

// Reduces a key-sorted run of emits to one entry per key: needed if any primitive needs it; a
// group only if every near primitive belongs to that same group.
void reduce_sorted(LargeVector<Emit>& items) {
  size_t out = 0;
  for (size_t i = 0; i < items.size();) {
    Emit merged = items[i];
    size_t j = i + 1;
    for (; j < items.size() && items[j].key == merged.key; ++j) {
      merged.needed |= items[j].needed;
      merged.groups.add(items[j].groups);
    }
    items[out++] = merged;
    i = j;
  }
  items.resize(out);
}

// A primitive's size for the plan, from a parallel pass (one ranges() per primitive was most
// of the planning, serially, on a 10M-triangle scene): its columns, or one of these.
constexpr uint32_t kOverGivenPoints = UINT32_MAX, kManyColumns = UINT32_MAX - 1,
                   kRangeFailed = UINT32_MAX - 2;
constexpr int64_t kColumnsPerItem = 1 << 14;

LargeVector<uint32_t> primitive_sizes(const Searcher& searcher) {
  LargeVector<uint32_t> sizes(searcher.primitive_count());
  tbb::parallel_for(tbb::blocked_range<uint32_t>(0, searcher.primitive_count(), 4096),
                    [&](const tbb::blocked_range<uint32_t>& r) {
                      for (uint32_t prim = r.begin(); prim != r.end(); ++prim) {
                        int64_t lo[3], hi[3];
                        int s;
                        try {
                          searcher.ranges(prim, lo, hi, s);
                        } catch (const UsageError&) {
                          // Thrown again by the serial pass at the first such primitive, so
                          // that the message does not depend on which thread failed first.
                          sizes[prim] = kRangeFailed;
                          continue;
                        }
                        const int t = (s + 1) % 3;
                        const int64_t columns = std::max<int64_t>(hi[s] - lo[s] + 1, 1) *
                                                std::max<int64_t>(hi[t] - lo[t] + 1, 1);
                        if (searcher.searched_over_given_points(double(hi[s] - lo[s] + 1) *
                                                                double(hi[t] - lo[t] + 1)))
                          sizes[prim] = kOverGivenPoints;
                        else
                          sizes[prim] =
                              columns > kColumnsPerItem ? kManyColumns : uint32_t(columns);
                      }
                    });
  return sizes;
}

// Splits the primitives into work items of roughly kColumnsPerItem lattice columns each; the
// columns each item walks go to `costs` (a share balances processes by them).
std::vector<WorkItem> plan_work(const Searcher& searcher, std::vector<double>& costs) {
  const LargeVector<uint32_t> sizes = primitive_sizes(searcher);
  std::vector<WorkItem> items;
  costs.clear();
  int64_t pending = 0;  // columns of the open item of small primitives
  for (uint32_t prim = 0; prim < searcher.primitive_count(); ++prim) {
    if (sizes[prim] == kOverGivenPoints) {
      items.push_back({prim, prim + 1, INT64_MIN, INT64_MAX, true});
      costs.push_back(double(kColumnsPerItem));  // a walk over the given bricks: the view's size
      pending = 0;
      continue;
    }
    if (sizes[prim] == kManyColumns || sizes[prim] == kRangeFailed) {
      int64_t lo[3], hi[3];
      int s;
      searcher.ranges(prim, lo, hi, s);
      const int t = (s + 1) % 3;
      const int64_t width = std::max<int64_t>(hi[s] - lo[s] + 1, 1);
      const int64_t columns = width * std::max<int64_t>(hi[t] - lo[t] + 1, 1);
      const int64_t per_slab = std::max<int64_t>(1, kColumnsPerItem / (columns / width));
      for (int64_t a = lo[s]; a <= hi[s]; a += per_slab) {
        const int64_t b = std::min(hi[s], a + per_slab - 1);
        items.push_back({prim, prim + 1, a, b});
        costs.push_back(double(b - a + 1) * double(columns / width));
      }
      pending = 0;
      continue;
    }
    const int64_t columns = sizes[prim];
    if (pending > 0 && pending + columns <= kColumnsPerItem && items.back().last == prim) {
      items.back().last = prim + 1;
      costs.back() += double(columns);
      pending += columns;
    } else {
      items.push_back({prim, prim + 1, INT64_MIN, INT64_MAX});
      costs.push_back(double(columns));
      pending = columns;
    }
  }
  return items;
}

}  // namespace

double near_distance(const Scene& scene, const Lattice& lattice) {
  const double spawn_offset = kRelativeSpawnOffset * coordinate_scale(scene);
  return lattice.radius() * (1.0 + 1.0 / 1024.0) + 2.0 * spawn_offset;
}

double estimated_needed_points(const Scene& scene, const Lattice& lattice) {
  double area = 0.0;
  const SceneTriangles triangles(scene);
  for (size_t t = 0; t < triangles.size(); ++t) {
    Vec3 v[3];
    triangles.corners(t, v);
    area += 0.5 * length(cross(v[1] - v[0], v[2] - v[0]));
  }
  for (const Sphere& s : scene.spheres) area += 4.0 * kPi * s.radius * s.radius;
  const double h = lattice.step();
  return area * 2.0 * lattice.radius() / (h * h * h);
}

namespace {

// Sorts by key and reduces. The merge is commutative, associative and idempotent (OR of needed,
// union of groups), so the unstable parallel sort, and reducing parts first, still yield one
// deterministic result.
void sort_and_reduce(LargeVector<Emit>& all) {
  tbb::parallel_sort(all.begin(), all.end(),
                     [](const Emit& x, const Emit& y) { return x.key < y.key; });
  reduce_sorted(all);
}

// Every process's reduced emits, as one process's: three words per emit.
LargeVector<Emit> exchange_emits(const LargeVector<Emit>& mine, LightMeshShare& share) {
  std::vector<uint64_t> words;
  words.reserve(3 * mine.size());
  for (const Emit& e : mine) {
    words.push_back(e.key);
    words.push_back(uint64_t(e.groups.first) << 32 | e.groups.second);
    words.push_back(e.needed);
  }
  const std::vector<uint64_t> every = share.gather_all(words);
  LargeVector<Emit> all(every.size() / 3);
  for (size_t i = 0; i < all.size(); ++i) {
    const uint64_t groups = every[3 * i + 1];
    all[i] = {every[3 * i], {uint32_t(groups >> 32), uint32_t(groups)}, uint8_t(every[3 * i + 2])};
  }
  sort_and_reduce(all);
  return all;
}

}  // namespace

NeededPoints find_needed_points(const Scene& scene, const Lattice& lattice,
                                const SparseLattice* only, const ProgressSink& progress,
                                LightMeshShare* share, const LazySurfaceGroups* groups) {
  const Timer timer;
  Searcher searcher(scene, lattice, only, groups);
  std::vector<double> costs;
  const std::vector<WorkItem> items = plan_work(searcher, costs);
  size_t first_item = 0, end_item = items.size();
  if (share) std::tie(first_item, end_item) = share->own_run(costs);

  // One output per work item, reduced within the item, so the result is the same whatever
  // thread ran which item.
  std::vector<std::vector<Emit>> partial(end_item - first_item);
  tbb::enumerable_thread_specific<ItemPoints> maps;  // reused across items: no reallocation
  ProgressReporter reporter("needed points", partial.size(), progress);
  tbb::parallel_for(first_item, end_item, [&](size_t i) {
    ItemPoints& map = maps.local();
    searcher.search(items[i], map);
    map.take(partial[i - first_item]);
    reporter.update(1);
  });
  reporter.done();

  size_t total = 0;
  for (const auto& p : partial) total += p.size();
  LargeVector<Emit> all;
  all.reserve(total);
  for (auto& p : partial) {
    all.insert(all.end(), p.begin(), p.end());
    std::vector<Emit>().swap(p);
  }
  sort_and_reduce(all);
  if (share) all = exchange_emits(all, *share);

  NeededPoints result;
  size_t needed = 0;
  for (const Emit& e : all) needed += e.needed;
  result.keys.reserve(needed);
  result.sole.reserve(needed);
  std::vector<uint32_t> used;  // the groups stored points have, alone or in a pair
  std::vector<std::pair<uint32_t, uint32_t>> pairs;
  for (const Emit& e : all) {
    if (!e.needed) continue;
    result.keys.push_back(e.key);
    if (e.groups.mixed()) continue;
    used.push_back(e.groups.first);
    if (e.groups.second == needed_points_detail::kNoSecondGroup) continue;
    used.push_back(e.groups.second);
    pairs.emplace_back(e.groups.first, e.groups.second);
  }
  std::sort(used.begin(), used.end());
  used.erase(std::unique(used.begin(), used.end()), used.end());
  std::sort(pairs.begin(), pairs.end());
  pairs.erase(std::unique(pairs.begin(), pairs.end()), pairs.end());
  SoleSurfaceTable table = number_sole_surfaces(scene, searcher.groups(), used, pairs);
  for (const Emit& e : all) {
    if (!e.needed) continue;
    uint16_t id = kNoSoleSurface;
    if (!e.groups.mixed()) {
      if (e.groups.second == needed_points_detail::kNoSecondGroup) {
        id = table.id[size_t(std::lower_bound(used.begin(), used.end(), e.groups.first) -
                             used.begin())];
      } else {
        const std::pair<uint32_t, uint32_t> key{e.groups.first, e.groups.second};
        id =
            table
                .pair_id[size_t(std::lower_bound(pairs.begin(), pairs.end(), key) - pairs.begin())];
      }
    }
    result.sole.push_back(id);
  }
  result.surfaces = std::move(table.surfaces);
  result.seconds = timer.seconds();
  return result;
}

}  // namespace lmm