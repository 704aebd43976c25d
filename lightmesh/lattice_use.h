#pragma once
// The lattice points (and, per point, the lights) one view actually reads. A frame rendered once
// only needs the values Psi will average at its own shaded points: the stored points in front
// of them within r. Preprocessing only those gives the same image as the whole light mesh, at a
// fraction of the segments when the lattice is about as dense as the lit pixels.
//
// Use:
//   LightMeshData d = LightMesh::find_points(scene, lattice);
//   LatticeUse use(d.points, d.lattice, scene.lights);  // lights: also record which lights
//   ...per shaded point, from any thread: use.record(position, side_normal, shading_normal);
//   const LightMask mask = keep_used_points(d, use);
//   compute_light_mesh_values(d, source, &mask);

#include <atomic>
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "core/scene.h"
#include "lightmesh/lattice.h"
#include "lightmesh/sparse_lattice.h"

namespace lmm {

// Per point, one bit per light: the lights whose value some shaded point reads with a non-zero
// weight. Empty (no words) means every light of every point.
struct LightMask {
  size_t words_per_point = 0;
  std::vector<uint64_t> bits;
  bool empty() const { return words_per_point == 0; }
  bool test(size_t point, size_t light) const {
    return empty() || ((bits[point * words_per_point + light / 64] >> (light % 64)) & 1u);
  }
};

class LatticeUse {
 public:
  // `points` and `lattice` must outlive this. With lights, record() also notes which lights can
  // reach each point's shaded points from their front (formula 5 weighs a light behind the
  // shading normal by 0, whatever its value); without, every light counts.
  LatticeUse(const SparseLattice& points, const Lattice& lattice,
             std::span<const PointLight> lights = {});

  // A shaded point of the view, as Psi will see it: its position and the normal of the shaded
  // side (geometric) choose the candidates; the shading normal chooses the lights. Thread-safe.
  void record(const Vec3& position, const Vec3& side_normal, const Vec3& shading_normal);

  size_t point_count() const { return point_count_; }
  bool used(size_t point) const { return words_[point * stride_].load(std::memory_order_relaxed); }
  uint64_t light_word(size_t point, size_t word) const {
    return words_[point * stride_ + 1 + word].load(std::memory_order_relaxed);
  }
  size_t light_words() const { return stride_ - 1; }
  uint64_t recorded() const { return recorded_.load(std::memory_order_relaxed); }

 private:
  const SparseLattice& points_;
  const Lattice& lattice_;
  // The lights as float columns, for a test of every light per shaded point that vectorises.
  std::vector<float> light_x_, light_y_, light_z_, light_norm_;
  size_t point_count_ = 0;
  size_t stride_ = 1;  // words per point: a used flag, then the light bits
  std::unique_ptr<std::atomic<uint64_t>[]> words_;
  std::atomic<uint64_t> recorded_{0};
};

struct LightMeshData;

// Drops from `mesh` (points found, no values yet) every point `use` did not mark, keeping their
// order, and returns the light bits of the kept points (empty if `use` records no lights).
LightMask keep_used_points(LightMeshData& mesh, const LatticeUse& use);

}  // namespace lmm
