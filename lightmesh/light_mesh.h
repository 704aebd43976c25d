#pragma once
// The light mesh of the light meshes method: the needed lattice points of a scene with one
// quantised value per (point, light) (formula 4), and algorithm Psi, the interpolation query
// that turns them into the per-light means of formula 5 at a shaded point.
//
// Use:
//   Lattice lattice = Lattice::for_scene(scene.integrator.light_mesh, scene.bounds());
//   StraightTransmittanceSource source(scene, tracer);
//   LightMesh mesh = LightMesh::build(scene, lattice, source);
//   ...per shaded point, from any thread:
//   InterpolationResult r = mesh.interpolate(surface_point, side_normal, tracer, means);
//   if (r.m == 0) -> shadow rays (formula 1), else sum_i means[i] * Q(i, P) (formula 5).

#include <cstdint>
#include <memory>
#include <span>
#include <utility>
#include <vector>

#include "accel/ray_tracer.h"
#include "core/progress.h"
#include "core/render_settings.h"
#include "core/scene.h"
#include "lightmesh/candidate_cells.h"
#include "lightmesh/large_arrays.h"
#include "lightmesh/lattice.h"
#include "lightmesh/needed_points.h"
#include "lightmesh/quantisation.h"
#include "lightmesh/sparse_lattice.h"
#include "lightmesh/value_source.h"

namespace lmm {

using LatticeValues = std::vector<uint16_t, UninitialisedAllocator<uint16_t>>;

struct LightMeshStats {
  uint64_t needed_points = 0;  // stored lattice points
  uint64_t dense_points = 0;   // lattice points of the scene's bounding box (a dense 3D array)
  uint64_t bricks = 0;         // occupied 4x4x4 bricks
  uint64_t sole_surface_points = 0;  // points with a sole surface (Psi may skip their tests)
  uint64_t bytes = 0;                // memory of the mesh: bricks, hash table, values, surface ids
  double search_seconds = 0.0;       // finding the needed points
  double preprocessing_seconds = 0.0;   // computing the values
  uint64_t preprocessing_segments = 0;  // segments traced by the value source
  // A view's mesh (lattice_use.h): the lattice points its shaded points read (0: not a view's
  // mesh), and the (point, light) values left at 0 because no shaded point weighs them.
  uint64_t view_points = 0;
  uint64_t masked_values = 0;
};

// Everything a light mesh holds; what the cache file stores.
struct LightMeshData {
  explicit LightMeshData(const Lattice& l) : lattice(l) {}

  Lattice lattice;
  SparseLattice points;
  size_t light_count = 0;
  size_t channels = 1;  // values per (point, light): LatticeValueSource::channels()
  size_t columns() const { return light_count * channels; }
  std::vector<double> scale;  // per column: quantisation scale s_i (see quantisation.h)
  // When not empty, values are indices into this sorted table: the distinct values of the whole
  // mesh (lossless), or the logarithmic palette of continuous values (relative error 1.7e-4; see
  // quantisation.h); `scale` is then unused.
  std::vector<float> palette;
  LatticeValues values;        // row per point, columns() entries per row (light-major)
  std::vector<uint16_t> sole;  // per point, see NeededPoints::sole
  std::vector<SoleSurface> surfaces;
  double near_distance = 0.0;  // see lmm::near_distance(); bounds Psi's skipping
  LightMeshStats stats;
};

struct InterpolationResult {
  uint32_t candidates = 0;     // |D(P)|: stored points with |x - P| < r
  uint32_t front = 0;          // of those, on the shaded side: dot(n, x - P) >= 0
  uint32_t segment_tests = 0;  // segments traced to test the visibility of front points
  uint32_t skipped_tests = 0;  // front points proven visible without one (InterpolationOptions)
  uint32_t m = 0;              // survivors: front points visible from P (1 when alike)
  // Every front point holds the same values and one was proven visible: the mean is those
  // values whichever others survive, so the rest went untested (InterpolationOptions).
  bool alike = false;
  // With InterpolationOptions::float_means, where the means came out in float:
  // columns() floats, each the float of the mean mean_values would hold (an alike set's row as
  // the mesh decodes it, or this thread's buffer until its next query), and mean_values was left
  // unwritten. Null where mean_values holds the means.
  const float* float_means = nullptr;
};

struct InterpolationOptions {
  // Skip the segment test of a front point when only its sole surface could block the segment
  // and provably does not: the point and the segment origin lie on one side of that plane, or
  // the segment stays outside (or inside) that sphere. Off: every front point is tested (for
  // measurement and tests).
  bool skip_provably_visible = true;
  // Smooth (the default): the mean weighted by w = (1 - |x - P|^2 / r^2)^2, so that a survivor
  // near the sphere's edge counts little (smooth_psi_weight()). Mean: the paper's plain mean
  // over the survivors (formula 5).
  PsiWeight weight = PsiWeight::Smooth;
  // When every front point holds the same values, stop at the first survivor proven without a
  // segment: the mean is those values exactly, bit for bit, however many others survive. With
  // the plain mean only where its means come out in float (float_means): its double may differ
  // in the last bit with the survivors' count, its float does not. Off (or with `survivors`
  // set): the whole set is found.
  bool shortcut_alike_sets = true;
  // The means rounded to float (InterpolationResult::float_means) rather than written to
  // mean_values, where the values are decoded floats or affine codes: a shading loop in float
  // reads them as they are, and an alike set's decoded row is not copied at all.
  bool float_means = false;
  // If set, receives the survivors' lattice coordinates (tests, debugging).
  std::vector<LatticeCoord>* survivors = nullptr;
};

// The smooth weight of a survivor at squared distance d2 from P, for radius r (squared: r2): a
// compact kernel, 1 at P, falling to 0 with zero slope at the sphere's edge.
inline double smooth_psi_weight(double d2, double r2) {
  const double t = 1.0 - d2 / r2;
  return t > 0.0 ? t * t : 0.0;
}

class LightMeshShare;     // below
class LazySurfaceGroups;  // sole_surfaces.h

class LightMesh {
 public:
  // Validates sizes and throws Error if they disagree.
  explicit LightMesh(LightMeshData data);

  // The needed points of `scene`, their values from `source` (in parallel), and statistics.
  // Reports both phases' progress to `progress`.
  static LightMesh build(const Scene& scene, const Lattice& lattice,
                         const LatticeValueSource& source, const ProgressSink& progress = {});
  // The first half of build(): the needed points (among `only`, if given), their sole surfaces,
  // no values yet. With a share, the processes sharing it search a part each and all get the
  // whole result.
  // `groups`: the scene's surface groups, shared with another user (the shaft proofs).
  static LightMeshData find_points(const Scene& scene, const Lattice& lattice,
                                   const SparseLattice* only = nullptr,
                                   const ProgressSink& progress = {},
                                   LightMeshShare* share = nullptr,
                                   const LazySurfaceGroups* groups = nullptr);

  const Lattice& lattice() const { return d_.lattice; }
  size_t light_count() const { return d_.light_count; }
  size_t channels() const { return d_.channels; }
  size_t columns() const { return d_.columns(); }
  size_t point_count() const { return d_.points.point_count(); }
  const SparseLattice& points() const { return d_.points; }
  const LightMeshStats& stats() const { return d_.stats; }
  const LightMeshData& data() const { return d_; }

  // v(light, point) as stored (dequantised) and the raw fixed-point value; `column` is
  // light * channels() + channel (just the light with one channel).
  double value(uint32_t point, size_t column) const {
    const uint16_t q = raw_value(point, column);
    return d_.palette.empty() ? dequantise(q, d_.scale[column]) : double(d_.palette[q]);
  }
  // Values are palette codes: the exact palette of a few distinct values, or the logarithmic
  // palette of continuous ones (quantisation.h); else fixed point with per-column scales.
  bool palette_coded() const { return !d_.palette.empty(); }
  uint16_t raw_value(uint32_t point, size_t column) const {
    return d_.values[size_t(point) * d_.columns() + column];
  }
  double value_scale(size_t column) const { return d_.scale[column]; }

  // Algorithm Psi at a shaded point. `side_normal` is the unit normal turned towards the side
  // being shaded; segments start at sp.spawn_point(side_normal). Writes into mean_values (size
  // columns()) the mean over the survivors of each column's value, the bracket of formula 5,
  // or zeros when m == 0 (then the caller falls back to shadow rays).
  // Thread-safe (const, no shared mutable state); allocation-free for kl up to about 4.
  InterpolationResult interpolate(const SurfacePoint& sp, const Vec3& side_normal,
                                  const RayTracer& tracer, std::span<double> mean_values,
                                  const InterpolationOptions& options = {}) const;

  // The same with an explicit segment origin (P moved off its surface, e.g. by spawn_point).
  InterpolationResult interpolate(const Vec3& position, const Vec3& side_normal,
                                  const Vec3& spawn_origin, const RayTracer& tracer,
                                  std::span<double> mean_values,
                                  const InterpolationOptions& options = {}) const;

 private:
  // `face_normal`: side_normal is the normal of the face P lies on (the SurfacePoint form).
  bool provably_visible(uint32_t point, const Vec3& x, const Vec3& origin, const Vec3& position,
                        const Vec3& side_normal, bool face_normal) const;
  bool clear_of(const SoleSurface& s, const Vec3& x, const Vec3& origin, const Vec3& position,
                const Vec3& side_normal, bool face_normal) const;
  // The smooth weight's means (InterpolationOptions::weight) over `visible`; false when every
  // weight is 0 (the plain mean then).
  // With `floats` (only where the values are decoded or affine codes), the means go there in
  // float instead.
  bool smooth_means(std::span<const uint32_t> visible, std::span<const double> distance2,
                    std::span<double> mean_values, float* floats = nullptr) const;
  // The mean of a set of front points that all hold the same values (InterpolationOptions::
  // shortcut_alike_sets), written to mean_values; false where the whole query must decide.
  bool alike_mean(std::span<const uint32_t> front, std::span<const Vec3> front_x,
                  std::span<const double> front_d2, const Vec3& position, const Vec3& side_normal,
                  const Vec3& spawn_origin, bool face_normal, const InterpolationOptions& options,
                  std::span<double> mean_values, float* floats, const float*& float_means) const;
  InterpolationResult query(const Vec3& position, const Vec3& side_normal, const Vec3& spawn_origin,
                            bool face_normal, const RayTracer& tracer,
                            std::span<double> mean_values,
                            const InterpolationOptions& options) const;

  LightMeshData d_;
  // Set when palette[q] == palette_offset_ + q * palette_step_ exactly for every code (the {0, 1}
  // palette of an opaque scene): Psi then averages codes in integers.
  bool palette_affine_ = false;
  double palette_offset_ = 0.0, palette_step_ = 0.0;
  // Affine codes whose offset and step are both >= 0: a plain mean of m equal codes, however
  // its m rounds it, is then within a few double ulps of the code's value, a float, so its
  // float is that value (the plain mean's alike sets, InterpolationOptions::float_means).
  bool plain_alike_in_float_ = false;
  // The values as floats, for a palette that is not affine (semitransparent surfaces), when they
  // fit kMaxDecodedBytes: a palette lookup per value is a gather, which does not vectorise.
  std::vector<float, UninitialisedAllocator<float>> decoded_;  // every entry written at once
  // This mesh's entries in the threads' caches of candidate lists (candidate_cells.h); copies
  // share it with the points.
  uint64_t cache_owner_ = CandidateCells::new_owner();
};

// The values of `mesh` (points and light_count set) from `source`, in parallel over blocks of
// bricks; fills scale, values and the preprocessing statistics. The result does not depend on
// the thread count. Throws Error if the source returns a negative or non-finite value, or one
// above its own max_value(). With a mask (LatticeUse::Points::mask_for), a (point, light) whose bit
// is clear is not evaluated and stores 0. Reports its progress ("light mesh", in bricks) to
// `progress`.
//
// With a share, this process computes only the bricks the share assigns it and the share fills in
// the rest: the values, and so the mesh, are those of one process computing all of them.
struct LightMask;
void compute_light_mesh_values(LightMeshData& mesh, const LatticeValueSource& source,
                               const LightMask* mask = nullptr, const ProgressSink& progress = {},
                               LightMeshShare* share = nullptr);

// Splits the light mesh's preprocessing (a view pass's points, the needed-point search, the
// values) over cooperating processes that each hold the same scene (apps/distributed/ does it
// over MPI; the light mesh knows nothing of how). Every process calls each function in the same
// order with the same arguments, except what it computed itself.
class LightMeshShare {
 public:
  virtual ~LightMeshShare() = default;
  // The run [first, second) of `costs.size()` ordered work items (bricks, search items) this
  // process does, given each item's estimated cost: the processes' runs tile the items in order.
  virtual std::pair<size_t, size_t> own_run(std::span<const double> costs) = 0;
  // Every process's `words`, concatenated in process order.
  virtual std::vector<uint64_t> gather_all(std::span<const uint64_t> words) = 0;
  // `codes` holds rows of `columns` coded values per point, this process's own rows
  // [first_row, end_row) filled in; fills every other row from the process that coded it.
  virtual void combine(std::span<uint16_t> codes, size_t columns, size_t first_row,
                       size_t end_row) = 0;
  // Each entry summed over the processes (in place).
  virtual void sum(std::span<uint64_t> counts) = 0;
  // The largest of the processes' `local`.
  virtual uint64_t max(uint64_t local) = 0;
  // Whether `local` holds on every process.
  virtual bool all(bool local) = 0;
  // Whether this process writes what the processes share (the cache file): one of them does.
  virtual bool writes_shared_files() const = 0;
};

}  // namespace lmm
