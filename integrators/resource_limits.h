#pragma once
// Refusing a render whose preprocessing would not fit, before it starts: a light mesh with
// h = 1e-3 grew to gigabytes before running out of memory, and a path grid of 4096 took 6 GB.
// The estimates are cheap (linear in the primitives, no lattice work); the light mesh's counts a
// slab of 2r per unit of surface area (thin parts' overlapping slabs twice), the wavefronts' is
// a lower bound. `force` (lmm render --force) skips the refusal.

#include <cstdint>
#include <string>

#include "core/render_settings.h"
#include "core/scene.h"
#include "lightmesh/lattice.h"

namespace lmm {

// Preprocessing may use at most half of the machine's physical memory (sysconf), and trace at
// most this many segments (about an hour at this machine's ~30M segments/s).
uint64_t preprocessing_memory_limit();
inline constexpr double kMaxPreprocessingSegments = 1e11;

struct LightMeshEstimate {
  double points = 0.0;    // lattice points within r of a surface
  double segments = 0.0;  // (point, light) values to compute
  double bytes = 0.0;     // peak: the search's per-point records, then values and ids
};
// The whole mesh (every needed point): `columns` values per point (lights x channels).
LightMeshEstimate estimate_light_mesh(const Scene& scene, const Lattice& lattice, size_t columns);
// A mesh of `points` lattice points (e.g. those a frame's view pass recorded).
LightMeshEstimate estimate_light_mesh(double points, size_t lights, size_t columns);

// Bytes of the refracted-path wavefronts: (path_grid + 1)^2 grid rays per (light, refractor
// searched by wavefront), at least two ray tubes of one segment each (a lower bound: refinement
// near silhouettes and deeper segments add to it; measured 950 bytes per grid ray at 512).
double estimate_wavefront_bytes(const Scene& scene, const RefractedPathSettings& paths);

// Throw UsageError naming the estimate, the limit and --force, unless force.
void check_light_mesh_estimate(const LightMeshEstimate& estimate, bool force);
void check_wavefront_estimate(double bytes, int path_grid, bool force);

}  // namespace lmm
