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

class LightMeshShare;  // light_mesh.h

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
  // `lattice` must outlive this. With lights, record() also notes the directions of the shading
  // normals that read each point, from which Points::mask_for() finds the lights some shaded
  // point can see from its front (formula 5 weighs a light behind the shading normal by 0,
  // whatever its value); without, every light counts.
  explicit LatticeUse(const Lattice& lattice, std::span<const PointLight> lights = {});
  ~LatticeUse();

  // A shaded point of the view, as Psi will see it: its position and the normal of the shaded
  // side (geometric) choose the candidates; the shading normal chooses the lights. Thread-safe.
  void record(const Vec3& position, const Vec3& side_normal, const Vec3& shading_normal);

  struct Points {
    SparseLattice points;  // every recorded lattice point, in key order
    // Per point, one bit per direction bin (cube-map cells, see lattice_use.cpp) of the shading
    // normals that read it; empty without lights.
    std::vector<uint64_t> directions;
    uint64_t recorded = 0;  // shaded points recorded
    // The light bits of `kept` (a subset of `points`), in its order: a light counts for a point
    // unless no normal of its bins, at no position within r of the point, faces it. A superset
    // of the lights shading reads with a weight above 0, whatever the points' exact normals.
    // With a share, each process finds the bits of a run of the points, and all get them all.
    LightMask mask_for(const SparseLattice& kept, LightMeshShare* share = nullptr) const;

    std::vector<Vec3> light_positions;  // empty: every light of every point counts
    const Lattice* lattice = nullptr;   // the recorder's
  };
  // Everything recorded so far, merged over threads (the same whatever thread recorded what);
  // leaves this empty. With a share, the processes sharing it each recorded a part of the view
  // (their tiles), and every one gets the points of them all: one process's recording them all.
  Points take(LightMeshShare* share = nullptr);

 private:
  class Local;
  struct Threads;

  const Lattice& lattice_;
  std::vector<Vec3> light_positions_;
  std::unique_ptr<Threads> threads_;
  // This use's entries in the threads' cell lists (candidate_cells.h), renewed with the threads.
  uint64_t cache_owner_;
};

}  // namespace lmm
