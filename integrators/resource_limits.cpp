#include "integrators/resource_limits.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <sstream>

#include "core/error.h"
#include "integrators/light_paths/light_path_trace.h"
#include "lightmesh/needed_points.h"

namespace lmm {

namespace {

// Per needed point during the search: its key, group and distance in the per-item maps and the
// merged key list (measured: 25 bytes a point of peak memory on the paper scene at h = 0.05);
// afterwards a sole-surface id, and two bytes per value.
constexpr double kSearchBytesPerPoint = 24.0;
constexpr double kBytesPerTube = 2.0 * 120.0;  // two triangles of float corner rays per cell

std::string gigabytes(double bytes) {
  std::ostringstream os;
  os.precision(3);
  os << bytes / 1e9 << " GB";
  return os.str();
}

}  // namespace

uint64_t preprocessing_memory_limit() {
  const long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGE_SIZE);
  if (pages <= 0 || page <= 0) return uint64_t(8) << 30;  // unknown: a modest machine's half
  return uint64_t(pages) * uint64_t(page) / 2;
}

LightMeshEstimate estimate_light_mesh(const Scene& scene, const Lattice& lattice, size_t columns) {
  // The area estimate, capped by the lattice points of the scene's box grown by r (a dense
  // array is the most any surface can need).
  Bounds3 box = scene.bounds();
  if (box.empty()) return {};
  const double r = lattice.radius();
  const double h = lattice.step();
  double dense = 1.0;
  for (int axis = 0; axis < 3; ++axis) dense *= std::floor((box.hi[axis] - box.lo[axis] + 2 * r) / h) + 1;
  return estimate_light_mesh(std::min(estimated_needed_points(scene, lattice), dense),
                             scene.lights.size(), columns);
}

LightMeshEstimate estimate_light_mesh(double points, size_t lights, size_t columns) {
  LightMeshEstimate e;
  e.points = points;
  e.segments = points * double(lights);
  e.bytes = points * (kSearchBytesPerPoint + 2.0 + 2.0 * double(columns));
  return e;
}

double estimate_wavefront_bytes(const Scene& scene, const RefractedPathSettings& paths) {
  // As LightPathFinder decides: meshes and instances always by wavefront; analytic spheres too
  // unless solved exactly, and when chains through a second refractor are searched.
  size_t meshes = 0, spheres = 0;
  for (const TriangleMesh& m : scene.meshes) meshes += refracts(scene.materials[m.material]);
  for (const MeshInstance& i : scene.instances) meshes += refracts(scene.materials[i.material]);
  for (const Sphere& s : scene.spheres) spheres += refracts(scene.materials[s.material]);
  const bool chains = meshes + spheres > 1 && paths.max_crossings > 2;
  const size_t searched = meshes + (!paths.exact_spheres || chains ? spheres : 0);
  const double side = double(paths.path_grid) + 1.0;
  return double(scene.lights.size()) * double(searched) * side * side * kBytesPerTube;
}

void check_light_mesh_estimate(const LightMeshEstimate& e, bool force) {
  if (force) return;
  const double limit = double(preprocessing_memory_limit());
  if (e.bytes <= limit && e.segments <= kMaxPreprocessingSegments) return;
  std::ostringstream os;
  os.precision(3);
  os << "the light mesh would hold about " << e.points << " lattice points and " << e.segments
     << " (point, light) segments in " << gigabytes(e.bytes) << "; the limit is "
     << gigabytes(limit) << " (half the physical memory) and " << kMaxPreprocessingSegments
     << " segments. Use a larger step (--step) or a smaller radius factor, or --force to try "
        "anyway";
  throw UsageError(os.str());
}

void check_wavefront_estimate(double bytes, int path_grid, bool force) {
  const double limit = double(preprocessing_memory_limit());
  if (force || bytes <= limit) return;
  std::ostringstream os;
  os << "the refracted-path wavefronts at --path-grid " << path_grid << " would take at least "
     << gigabytes(bytes) << "; the limit is " << gigabytes(limit)
     << " (half the physical memory). Use a smaller --path-grid, or --force to try anyway";
  throw UsageError(os.str());
}

}  // namespace lmm
