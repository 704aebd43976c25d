#pragma once
// Private to the light-path solver: the wavefront of one light through one refractor
// (light_paths.h explains the method). A grid of emission directions over the cone from the light onto the refractor's
// bounding sphere is traced once; cells whose corner rays share a crossing sequence are ray
// tubes (cells where the sequence changes are refined into finer ones), kept per segment index
// in a tree of ray cones (integrators/light_paths/path_tubes.h) so that a receiver visits only the tubes that can
// hold it. Seeds from the tubes containing x are made exact by Newton's method on the emission
// direction.

#include <cstdint>
#include <vector>

#include "integrators/light_paths/light_path_trace.h"
#include "integrators/light_paths/light_paths.h"
#include "integrators/light_paths/path_tubes.h"

namespace lmm {

// A refracting object as the path search sees it: its identity and a bounding ball.
struct Refractor {
  RefractorId id;
  Vec3 centre;
  double radius = 0.0;
  double eta = 1.0;
  std::string name;
  bool faceted = false;  // a mesh without vertex normals
};

class Wavefront {
 public:
  // skip_lone_sphere: paths crossing only this refractor are the exact sphere solver's, so tubes
  // of sequences with at most two crossings of it alone are not kept.
  Wavefront(const RefractiveTracer& tracer, const Vec3& light, const Refractor& refractor,
            uint32_t refractor_index, int resolution, bool skip_lone_sphere);

  // Appends a seed for each tube holding x, at most max_seeds of them (in tree order, so the
  // same ones for any thread count). False when more tubes hold x: the walk stopped there.
  bool seeds(const Vec3& x, size_t max_seeds, std::vector<TubeSeed>& out,
             LightPathCounters& counters) const;

  // Newton on the emission direction from `seed`. On success fills `path` (focusing capped at
  // max_gain) and returns true; otherwise counts the reason.
  bool solve(const Vec3& x, const TubeSeed& seed, double max_gain, LightPath& path,
             LightPathCounters& counters, LightRayTrace& scratch) const;

  size_t rays() const { return rays_; }
  size_t bytes() const;
  bool empty() const { return trees_.empty(); }

 private:
  struct Face {
    Vec3 axis, e1, e2;
    double extent = 1.0;  // u, v in [-extent, extent]
  };
  struct SegmentRecord {  // one segment of one grid ray, in float (seeding only)
    float origin[3];
    float direction[3];
    float length;
    uint8_t flags;  // kFirstHere, kLone
    uint64_t key;
  };
  // A grid ray as refinement sees it: where it starts on the face and its segments.
  struct CornerRay {
    double u = 0.0, v = 0.0;
    std::vector<SegmentRecord> segments;
  };
  // A tube from adaptive refinement of a cell where the crossing sequence changes (silhouettes,
  // total internal reflection edges, the rims of other objects): a triangle of finer rays.
  struct RefinedTube {
    uint32_t k = 0;
    Tube tube;
  };

  Vec3 direction(const Face& f, double u, double v) const;
  double grid_u(int i) const;
  const SegmentRecord* segment(uint32_t face, int i, int j, uint32_t k) const;
  const SegmentRecord* usable(const std::vector<SegmentRecord>& segments, uint32_t k) const;
  void trace_corner(uint32_t face, double u, double v, CornerRay& out,
                    LightRayTrace& scratch) const;
  bool uniform(const CornerRay* const c[4], uint32_t max_k) const;
  void refine(uint32_t face, const CornerRay* const c[4], int depth, uint32_t max_k,
              std::vector<RefinedTube>& out, LightRayTrace& scratch) const;
  // The tube over three usable segment records (same key) with their grid directions.
  static Tube make_tube(const SegmentRecord* const c[3], const double u[3], const double v[3]);
  bool evaluate(const Vec3& x, const TubeSeed& seed, const Vec3& f1, const Vec3& f2, double u,
                double v, double r[2], LightRayTrace& trace, LightPathCounters& counters,
                bool& left_sequence) const;

  const RefractiveTracer& tracer_;
  Vec3 light_;
  uint32_t refractor_index_;
  RefractorId refractor_id_;
  bool skip_lone_sphere_;
  int max_refinement_;  // levels of subdivision of a mixed cell
  int n_ = 0;  // cells per side
  std::vector<Face> faces_;
  // Per face, per grid vertex ((n+1)^2): its segments in records_[first[v] .. first[v+1]).
  std::vector<std::vector<uint32_t>> first_;
  std::vector<SegmentRecord> records_;
  std::vector<TubeTree> trees_;  // per face and segment index k
  size_t rays_ = 0;
};

}  // namespace lmm
