#pragma once
// A light mesh on disk, so that re-rendering a scene (other camera, other image size, other
// light intensities) skips preprocessing. A cache file is only ever used for the exact inputs
// it was computed from: its key hashes everything the values depend on, and anything that does
// not verify (key, version, size, checksum) is rejected with a reason so the caller recomputes.
//
// File layout (native byte order; version kLightMeshCacheVersion below):
//   header:  char[8] magic "LMMLMESH", uint32 version, uint32 0, uint64 key,
//            uint64 payload size, uint64 payload checksum (Hasher64 of the payload)
//   payload: lattice (h, kl, origin, key anchor), near distance, channels; then arrays, each after
//   its
//            uint64 count: per-column scales (columns = lights x channels), value palette,
//            bricks (key, occupancy), values (uint16, row per point), sole-surface ids (uint16
//            per point), surfaces (Plane, Sphere, ConvexMesh or Pair); last, the statistics of
//            the original build.

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>

#include "core/scene.h"
#include "lightmesh/lattice.h"
#include "lightmesh/light_mesh.h"

namespace lmm {

inline constexpr uint32_t kLightMeshCacheVersion =
    7;  // 6: the lattice key anchor; 7: logarithmic palette, cell means

// Hash of everything the lattice values depend on: all geometry (vertex positions, indices,
// sphere centres and radii), each primitive's kt (and eta, for any mode but "straight", since
// refracted paths depend on it), light positions, h, kl, the lattice origin and key anchor and the
// shadow mode (LatticeValueSource::mode()). Light intensities, kd, ks, the camera and the image are
// not in it: they do not change the values.
uint64_t light_mesh_key(const Scene& scene, const Lattice& lattice, std::string_view mode);
uint64_t light_mesh_key(const Scene& scene, const LightMeshSettings& settings,
                        std::string_view mode);

// Writes atomically (a temporary file renamed over `path`). Throws IoError on failure.
void write_light_mesh_cache(const std::string& path, const LightMesh& mesh, uint64_t key);

// What a cache read for one scene must hold beyond its key. A cache file is input: one with
// crafted contents and a recomputed checksum passes every header check, so its payload is checked
// value by value against what the scene would build.
struct LightMeshCacheExpectation {
  Lattice lattice;       // step, radius factor and origin must be equal to these
  double near_distance;  // lmm::near_distance() of the scene and lattice
  Bounds3 point_bounds;  // every stored point must lie in it (the scene's box grown by that)
  size_t lights;         // columns must be lights x channels
  size_t channels;
  std::optional<double> max_value;  // the value source's: palette entries must not exceed it
};
LightMeshCacheExpectation light_mesh_cache_expectation(const Scene& scene, const Lattice& lattice,
                                                       const LatticeValueSource& source);

// The cached mesh if `path` holds a complete, uncorrupted cache of the current version whose key
// equals expected_key; otherwise nullopt and, if `reason` is given, why (missing file, not a cache,
// other version, key mismatch, truncated, checksum mismatch, inconsistent contents). Every value
// of the payload is checked (finite, in range, counts against the bytes left before anything is
// allocated for them, indices against their tables), and with `expect` also against the scene.
std::optional<LightMesh> read_light_mesh_cache(const std::string& path, uint64_t expected_key,
                                               std::string* reason = nullptr,
                                               const LightMeshCacheExpectation* expect = nullptr);
// The same from the file's bytes already in memory; `path` names them in the reason.
std::optional<LightMesh> parse_light_mesh_cache(std::span<const unsigned char> file,
                                                const std::string& path, uint64_t expected_key,
                                                std::string* reason = nullptr,
                                                const LightMeshCacheExpectation* expect = nullptr);

// What an integrator calls: the mesh from the cache at `path` if it is valid for these inputs,
// else built (and written to `path`). An empty path means no cache. A cache that cannot be
// written does not fail the build: the mesh is still returned, and `note` says why.
struct LightMeshLoad {
  LightMesh mesh;
  bool from_cache = false;
  std::string note;         // why the cache was not used; empty when it was, or was absent
  std::string write_error;  // why the recomputed mesh could not be written; empty when it was
};
// A build reports its progress to `progress`. With a share, the processes sharing it build the
// mesh together unless every one of them read the cache, and only the one that
// writes_shared_files() writes it.
LightMeshLoad load_or_build_light_mesh(const Scene& scene, const Lattice& lattice,
                                       const LatticeValueSource& source, const std::string& path,
                                       const ProgressSink& progress = {},
                                       LightMeshShare* share = nullptr);

}  // namespace lmm
