#include "lightmesh/lattice_use.h"

#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_sort.h>

#include <algorithm>
#include <cmath>

#include "core/error.h"
#include "lightmesh/candidates.h"

namespace lmm {

// One thread's records: an open-addressing map from point key to its light words. Neighbouring
// shaded points share most of their candidates, so most marks find their key already there.
class LatticeUse::Local {
 public:
  explicit Local(size_t words) : words_(words) {}

  void mark(PointKey key, const uint64_t* bits) {
    if (2 * (keys_.size() + 1) > slots_.size()) grow();
    size_t s = hash(key) & (slots_.size() - 1);
    while (slots_[s] != kEmpty && keys_[slots_[s]] != key) s = (s + 1) & (slots_.size() - 1);
    if (slots_[s] == kEmpty) {
      slots_[s] = uint32_t(keys_.size());
      keys_.push_back(key);
      lights_.insert(lights_.end(), bits, bits + words_);
      return;
    }
    uint64_t* row = &lights_[size_t(slots_[s]) * words_];
    for (size_t w = 0; w < words_; ++w) row[w] |= bits[w];
  }

  std::vector<PointKey> keys_;
  std::vector<uint64_t> lights_;  // words_ per key, in the order of keys_
  uint64_t recorded = 0;

 private:
  static constexpr uint32_t kEmpty = UINT32_MAX;
  static size_t hash(PointKey x) {
    x ^= x >> 31;
    x *= 0x9E3779B97F4A7C15ull;
    return size_t(x ^ (x >> 29));
  }
  void grow() {
    std::vector<uint32_t>(std::max<size_t>(1024, 2 * slots_.size()), kEmpty).swap(slots_);
    for (uint32_t i = 0; i < keys_.size(); ++i) {
      size_t s = hash(keys_[i]) & (slots_.size() - 1);
      while (slots_[s] != kEmpty) s = (s + 1) & (slots_.size() - 1);
      slots_[s] = i;
    }
  }

  size_t words_;
  std::vector<uint32_t> slots_;
};

struct LatticeUse::Threads {
  explicit Threads(size_t words) : locals([words] { return Local(words); }) {}
  tbb::enumerable_thread_specific<Local> locals;
};

LatticeUse::LatticeUse(const Lattice& lattice, std::span<const PointLight> lights)
    : lattice_(lattice), words_((lights.size() + 63) / 64) {
  for (const PointLight& light : lights) {
    light_x_.push_back(float(light.position.x));
    light_y_.push_back(float(light.position.y));
    light_z_.push_back(float(light.position.z));
    light_norm_.push_back(float(length(light.position)));
  }
  for (size_t first = 0; first < lights.size(); first += 64) {
    const size_t last = std::min(lights.size(), first + 64);
    Bounds3 box;
    double norm = 0.0;
    for (size_t i = first; i < last; ++i) {
      box.extend(lights[i].position);
      norm = std::max(norm, length(lights[i].position));
    }
    const Vec3 centre = (box.lo + box.hi) * 0.5;
    double radius = 0.0;
    for (size_t i = first; i < last; ++i)
      radius = std::max(radius, length(lights[i].position - centre));
    block_centre_.push_back(centre);
    block_radius_.push_back(radius);
    block_norm_.push_back(norm);
  }
  threads_ = std::make_unique<Threads>(words_);
}

LatticeUse::~LatticeUse() = default;

void LatticeUse::record(const Vec3& position, const Vec3& side_normal,
                        const Vec3& shading_normal) {
  Local& local = threads_->locals.local();
  ++local.recorded;
  // The lights formula 5 can weigh by more than 0 here. Shading tests n.l > 0 in float, whose
  // rounding is a few ulps of the coordinates; this test lets through every light within 1e-4 of
  // the coordinates' size of the tangent plane (far above that rounding), so no light that
  // shading might use is left out. A block of 64 lights wholly on one side is decided at once.
  uint64_t bits[64];  // up to 4096 lights; beyond, every light counts
  const bool per_light = words_ <= 64;
  const double p_norm = length(position);
  for (size_t w = 0; w < std::min<size_t>(words_, 64); ++w) {
    const size_t first = 64 * w, count = std::min<size_t>(64, light_x_.size() - first);
    const uint64_t all = count == 64 ? ~uint64_t(0) : (uint64_t(1) << count) - 1;
    if (!per_light) {
      bits[w] = all;
      continue;
    }
    const double along = dot(shading_normal, block_centre_[w] - position);
    const double margin = 2e-4 * (block_norm_[w] + p_norm);
    if (along - block_radius_[w] > margin) {
      bits[w] = all;
      continue;
    }
    if (along + block_radius_[w] < -margin) {
      bits[w] = 0;
      continue;
    }
    const float px = float(position.x), py = float(position.y), pz = float(position.z);
    const float nx = float(shading_normal.x), ny = float(shading_normal.y),
                nz = float(shading_normal.z);
    uint64_t word = 0;
    for (size_t j = 0; j < count; ++j) {
      const size_t i = first + j;
      const float d = nx * (light_x_[i] - px) + ny * (light_y_[i] - py) + nz * (light_z_[i] - pz);
      if (d > -1e-4f * (light_norm_[i] + float(p_norm))) word |= uint64_t(1) << j;
    }
    bits[w] = word;
  }
  for_each_candidate(nullptr, lattice_, position,
                     [&](uint32_t, const LatticeCoord& k, const Vec3&, const Vec3& d) {
                       // Psi's own test (step 2): the front points are the ones it may average.
                       if (dot(side_normal, d) >= 0.0) local.mark(point_key_of(k), bits);
                     });
}

LatticeUse::Points LatticeUse::take() {
  struct Entry {
    PointKey key;
    const uint64_t* lights;
  };
  std::vector<Entry> entries;
  uint64_t recorded = 0;
  for (Local& local : threads_->locals) {
    recorded += local.recorded;
    for (size_t i = 0; i < local.keys_.size(); ++i)
      entries.push_back({local.keys_[i], local.lights_.data() + i * words_});
  }
  // OR is commutative: the merged words do not depend on the (unstable) order of equal keys.
  tbb::parallel_sort(entries.begin(), entries.end(),
                     [](const Entry& a, const Entry& b) { return a.key < b.key; });
  Points out;
  out.words_per_point = words_;
  out.recorded = recorded;
  std::vector<PointKey> keys;
  for (size_t i = 0; i < entries.size();) {
    keys.push_back(entries[i].key);
    const size_t row = out.lights.size();
    out.lights.insert(out.lights.end(), entries[i].lights, entries[i].lights + words_);
    size_t j = i + 1;
    for (; j < entries.size() && entries[j].key == entries[i].key; ++j)
      for (size_t w = 0; w < words_; ++w) out.lights[row + w] |= entries[j].lights[w];
    i = j;
  }
  out.points = SparseLattice(keys);
  threads_ = std::make_unique<Threads>(words_);
  return out;
}

LightMask LatticeUse::Points::mask_for(const SparseLattice& kept) const {
  LightMask mask;
  mask.words_per_point = words_per_point;
  if (words_per_point == 0) return mask;
  mask.bits.reserve(kept.point_count() * words_per_point);
  for (const Brick& brick : kept.bricks())
    SparseLattice::for_each_point_in(brick, [&](uint32_t, const LatticeCoord& k) {
      const uint32_t i = points.find(k);
      if (i == SparseLattice::kAbsent)
        throw Error("internal: a kept lattice point was not recorded by the view");
      mask.bits.insert(mask.bits.end(), lights.begin() + std::ptrdiff_t(i * words_per_point),
                       lights.begin() + std::ptrdiff_t((i + 1) * words_per_point));
    });
  return mask;
}

}  // namespace lmm
