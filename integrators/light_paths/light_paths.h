#pragma once
// All light paths from a point light to a receiver point x: the straight segment, and the paths
// refracted at semitransparent surfaces (formulas 3 and 4 of the method document). The shadow
// query of the "refracted" shadow mode, for RRTA (per shading point) and LMM (per lattice point).
//
// How the paths are found (docs/refracted-paths.md has the reasoning and the measurements):
// - The straight term: one forward trace from the light towards x; it counts when it reaches x
//   crossing no refracting surface (non-bending semitransparent surfaces multiply their kt).
// - Analytic spheres: the exact one-sphere solver (integrators/light_paths/sphere_paths.h) gives every path through
//   the sphere alone; each is re-traced through the scene, which checks blocking on every segment.
// - Meshes, and chains through several objects: a wavefront from each light. Per (light,
//   refractor) a grid of emission directions over the refractor's bounding cone is traced once;
//   neighbouring rays with the same crossing sequence bound ray tubes, kept in a cone hierarchy.
//   A query finds the tubes that contain x (linearised), seeds Newton's method on the 2-D
//   emission direction from there (Jacobian by finite differences of the double-precision
//   trace, a step halved until the residual drops), and reads the focusing factor F = dOmega/dA
//   off the converged Jacobian. At most seed_budget_of(options) seeds per query: past them the
//   query is cut and counted (LightPathCounters::truncated_queries).
// - Culling: a refractor is searched only if the deviation that a path through it would need
//   (from the light's cone onto it to the direction towards x) is within what max_crossings
//   refractions at its eta can turn. A scene with no refracting surface runs no search at all.
//
// Immutable after construction; find() is thread-safe.

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "accel/ray_tracer.h"
#include "core/enum_names.h"
#include "core/math.h"
#include "core/progress.h"
#include "core/scene.h"

namespace lmm {

// How a refracted path is weighted in formulas (3) and (4): CausticWeight (core/render_settings.h).

struct LightPathOptions {
  int max_crossings = 4;          // refracting surfaces crossed per path
  int wavefront_resolution = 128; // emission-direction grid per (light, refractor), per side
  bool exact_spheres = true;      // analytic spheres by the exact solver (else by the wavefront)
  // The physical weight's focusing gain is capped here (a receiver on a caustic has F = inf).
  double max_focusing_gain = 1000.0;
  // Newton seeds (tubes containing x, one solve each) per (x, light, refractor) query; 0:
  // kSeedsPerGridSide * wavefront_resolution (seed_budget_of). Past this many the query stops
  // seeding and counts as truncated (docs/refracted-paths.md has the measurements).
  int max_seeds_per_query = 0;
};

// A receiver on a caustic of a smooth refractor lies in a line of tubes across the grid, O(n)
// of an n x n wavefront (4n on the axis behind a UV ball, where its pole's fan focuses); a
// hostile mesh (a non-manifold refracting soup of many tiny facets) can put O(n^2) tubes over
// one point. A budget linear in n keeps the first and bounds the second.
inline constexpr int kSeedsPerGridSide = 16;
inline int seed_budget_of(const LightPathOptions& o) {
  return o.max_seeds_per_query > 0 ? o.max_seeds_per_query
                                   : kSeedsPerGridSide * o.wavefront_resolution;
}

enum class PathSolver : uint8_t { Straight, ExactSphere, Wavefront };

struct LightPath {
  Vec3 emission_direction;  // unit, leaving the light
  Vec3 arrival_direction;   // unit, of the last segment, towards x
  double length = 0.0;      // geometric length light -> x along the path
  double transmittance = 0.0;  // product of kt over every crossing (refracting or not)
  double focusing = 0.0;    // F: solid angle leaving the light per unit area at x, finite (capped)
  bool singular = false;    // F was infinite or above the cap (on a caustic)
  int refractions = 0;      // refracting crossings
  PathSolver solver = PathSolver::Straight;

  // F * length^2, the irradiance relative to an unobstructed light at the path's length.
  double focusing_gain() const { return focusing * length * length; }
  double weight(CausticWeight w) const {
    return w == CausticWeight::Paper ? transmittance : transmittance * focusing_gain();
  }
};

// Why a candidate path was dropped (the failure statistics).
enum class PathFailure : uint8_t {
  Blocked,            // an opaque or extra surface on a segment, or x behind the last vertex
  LeftSequence,       // Newton's iterate stopped crossing the tube's surface sequence
  TotalInternalReflection,
  NoDescent,          // step halving found no smaller residual
  NotConverged,       // iteration limit
  Count
};
inline constexpr EnumNames<PathFailure, size_t(PathFailure::Count)> kPathFailureNames{
    "path failure",
    {{{PathFailure::Blocked, "blocked"},
      {PathFailure::LeftSequence, "left_sequence"},
      {PathFailure::TotalInternalReflection, "total_internal_reflection"},
      {PathFailure::NoDescent, "no_descent"},
      {PathFailure::NotConverged, "not_converged"}}}};
inline std::string_view to_string(PathFailure failure) { return kPathFailureNames.name(failure); }

// Work done, summed over threads (most_seeds_per_query: the maximum). Integers: deterministic.
struct LightPathCounters {
  uint64_t queries = 0;                 // (x, light) pairs
  std::array<uint64_t, 4> paths_histogram{};  // queries with 0, 1, 2, 3+ paths
  uint64_t straight_paths = 0;
  uint64_t exact_sphere_paths = 0;
  uint64_t wavefront_paths = 0;
  uint64_t singular_paths = 0;
  uint64_t culled_refractors = 0;       // (query, refractor) pairs skipped by the deviation bound
  uint64_t tube_candidates = 0;         // tubes containing x (Newton seeds)
  uint64_t most_seeds_per_query = 0;    // the largest seed count of one (x, light, refractor)
  uint64_t truncated_queries = 0;       // (x, light, refractor) queries cut at max_seeds_per_query
  uint64_t tube_nodes = 0;              // tube-tree nodes whose bound was tested
  uint64_t tube_tests = 0;              // tube triangles tested for containing x
  uint64_t newton_solves = 0;
  uint64_t newton_iterations = 0;
  uint64_t duplicates = 0;              // seeds converging to a path already found
  uint64_t traces = 0;                  // forward traces of light rays
  std::array<uint64_t, size_t(PathFailure::Count)> failures{};

  void add(const LightPathCounters& o);
  uint64_t paths() const { return straight_paths + exact_sphere_paths + wavefront_paths; }
};

class LightPathFinder {
 public:
  // scene and tracer must outlive the finder. Builds the per-light wavefronts in parallel,
  // reporting to `progress` ("wavefronts", per light and refractor).
  LightPathFinder(const Scene& scene, const RayTracer& tracer, const LightPathOptions& options = {},
                  const ProgressSink& progress = {});
  ~LightPathFinder();
  LightPathFinder(const LightPathFinder&) = delete;
  LightPathFinder& operator=(const LightPathFinder&) = delete;

  // Appends every path from light `light` to x (does not clear `out`).
  void find(const Vec3& x, size_t light, std::vector<LightPath>& out,
            LightPathCounters& counters) const;

  // The vertices of a path find() returned for `light` and x: the light, every crossing (the
  // refracting ones, where Snell's law holds, and those of non-bending surfaces), then x. Re-traces
  // the path, so it costs one forward trace; for inspection and tests, not per shading point.
  std::vector<Vec3> vertices(size_t light, const LightPath& path, const Vec3& x) const;

  // Does any surface bend light? Without one, refracted mode is straight mode.
  bool bends_light() const;
  size_t refractor_count() const;
  size_t wavefront_count() const;  // (light, refractor) grids traced
  size_t wavefront_rays() const;
  size_t wavefront_bytes() const;
  double build_seconds() const;
  const LightPathOptions& options() const;
  int seed_budget() const;  // seed_budget_of(options())
  // Meshes that refract facet by facet (no vertex normals): the caller warns about them.
  std::vector<std::string> faceted_refractors() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace lmm
