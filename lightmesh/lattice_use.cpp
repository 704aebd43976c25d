#include "lightmesh/lattice_use.h"

#include <cmath>

#include "core/error.h"

#include "lightmesh/candidates.h"
#include "lightmesh/light_mesh.h"

namespace lmm {

LatticeUse::LatticeUse(const SparseLattice& points, const Lattice& lattice,
                       std::span<const PointLight> lights)
    : points_(points), lattice_(lattice), point_count_(points.point_count()),
      stride_(1 + (lights.size() + 63) / 64),
      words_(new std::atomic<uint64_t>[points.point_count() * stride_]) {
  for (size_t i = 0; i < point_count_ * stride_; ++i)
    words_[i].store(0, std::memory_order_relaxed);
  for (const PointLight& light : lights) {
    light_x_.push_back(float(light.position.x));
    light_y_.push_back(float(light.position.y));
    light_z_.push_back(float(light.position.z));
    light_norm_.push_back(float(length(light.position)));
  }
}

void LatticeUse::record(const Vec3& position, const Vec3& side_normal,
                        const Vec3& shading_normal) {
  recorded_.fetch_add(1, std::memory_order_relaxed);
  // The lights formula 5 can weigh by more than 0 here. Shading tests n.l > 0 in float, whose
  // rounding is a few ulps of the coordinates; this test, also in float, lets through every light
  // within a margin of 1e-4 of the coordinates' size of the tangent plane (far above both
  // roundings), so no light that shading might use is left out.
  const size_t lights = light_x_.size();
  const size_t words = stride_ - 1;
  thread_local std::vector<uint8_t> facing;
  facing.resize(lights);
  {
    const float px = float(position.x), py = float(position.y), pz = float(position.z);
    const float nx = float(shading_normal.x), ny = float(shading_normal.y),
                nz = float(shading_normal.z);
    const float p_norm = float(length(position));
    const float* __restrict X = light_x_.data();
    const float* __restrict Y = light_y_.data();
    const float* __restrict Z = light_z_.data();
    const float* __restrict N = light_norm_.data();
    uint8_t* __restrict out = facing.data();
    for (size_t i = 0; i < lights; ++i) {
      const float along = nx * (X[i] - px) + ny * (Y[i] - py) + nz * (Z[i] - pz);
      out[i] = along > -1e-4f * (N[i] + p_norm) ? 1 : 0;
    }
  }
  thread_local std::vector<uint64_t> light_bits;
  light_bits.assign(words, 0);
  for (size_t i = 0; i < lights; ++i)
    light_bits[i / 64] |= uint64_t(facing[i]) << (i % 64);
  for_each_candidate(points_, lattice_, position,
                     [&](uint32_t index, const LatticeCoord&, const Vec3&, const Vec3& d) {
                       // Psi's own test (step 2): the front points are the ones it may average.
                       if (index == SparseLattice::kAbsent || dot(side_normal, d) < 0.0) return;
                       std::atomic<uint64_t>* row = &words_[size_t(index) * stride_];
                       if (!row[0].load(std::memory_order_relaxed))
                         row[0].store(1, std::memory_order_relaxed);
                       for (size_t w = 0; w < words; ++w) {
                         const uint64_t bits = light_bits[w];
                         if ((row[1 + w].load(std::memory_order_relaxed) & bits) != bits)
                           row[1 + w].fetch_or(bits, std::memory_order_relaxed);
                       }
                     });
}

LightMask keep_used_points(LightMeshData& mesh, const LatticeUse& use) {
  if (use.point_count() != mesh.points.point_count())
    throw Error("internal: a lattice use recorded for another set of points");
  std::vector<PointKey> keys;
  std::vector<uint16_t> sole;
  LightMask mask;
  mask.words_per_point = use.light_words();
  for (const Brick& brick : mesh.points.bricks())
    SparseLattice::for_each_point_in(brick, [&](uint32_t index, const LatticeCoord& k) {
      if (use.used(index)) {
        keys.push_back(point_key_of(k));
        sole.push_back(mesh.sole[index]);
        for (size_t w = 0; w < mask.words_per_point; ++w)
          mask.bits.push_back(use.light_word(index, w));
      }
    });
  mesh.stats.scene_points = mesh.points.point_count();
  mesh.points = SparseLattice(keys);
  mesh.sole = std::move(sole);
  return mask;
}

}  // namespace lmm
