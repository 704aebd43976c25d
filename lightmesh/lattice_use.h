#pragma once
// The lattice points (and, per point, the lights) one view actually reads. A frame rendered once
// only needs the values Psi will average at its own shaded points: the lattice points in front
// of them within r. Preprocessing only those gives the same image as the whole light mesh, at a
// fraction of the segments when the lattice is about as dense as the lit pixels, and the search
// for needed points only has to look at them.
//
// Use:
//   LatticeUse use(lattice, scene.lights);  // lights: also record which lights count
//   ...per shaded point, from any thread: use.record(position, side_normal, shading_normal);
//   LatticeUse::Points used = use.take();
//   LightMeshData d = LightMesh::find_points(scene, lattice, &used.points);
//   const LightMask mask = used.mask_for(d.points);
//   compute_light_mesh_values(d, source, &mask);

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
  // `lattice` must outlive this. With lights, record() also notes which lights can reach each
  // point's shaded points from their front (formula 5 weighs a light behind the shading normal
  // by 0, whatever its value); without, every light counts.
  explicit LatticeUse(const Lattice& lattice, std::span<const PointLight> lights = {});
  ~LatticeUse();

  // A shaded point of the view, as Psi will see it: its position and the normal of the shaded
  // side (geometric) choose the candidates; the shading normal chooses the lights. Thread-safe.
  void record(const Vec3& position, const Vec3& side_normal, const Vec3& shading_normal);

  struct Points {
    SparseLattice points;          // every recorded lattice point, in key order
    std::vector<uint64_t> lights;  // light words per point (words_per_point each)
    size_t words_per_point = 0;
    uint64_t recorded = 0;  // shaded points recorded
    // The light bits of `kept` (a subset of `points`), in its order.
    LightMask mask_for(const SparseLattice& kept) const;
  };
  // Everything recorded so far, merged over threads (the same whatever thread recorded what);
  // leaves this empty.
  Points take();

 private:
  class Local;
  struct Threads;

  const Lattice& lattice_;
  size_t words_ = 0;  // light words per point
  // The lights as float columns, and per block of 64 a bounding sphere, so that a block wholly
  // in front of or behind the tangent plane costs one test instead of 64.
  std::vector<float> light_x_, light_y_, light_z_, light_norm_;
  std::vector<Vec3> block_centre_;
  std::vector<double> block_radius_, block_norm_;
  std::unique_ptr<Threads> threads_;
};

}  // namespace lmm
