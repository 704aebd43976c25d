#pragma once
// Private to the light-path solver: the ray tubes of one wavefront face at one segment index
// k, in a bounding hierarchy of ray cones, and the linearised test "does this tube hold x?"
// that seeds Newton.
//
// A tube is a triangle of neighbouring grid rays (u, v on the face) that cross the same surface
// sequence; at segment k each corner is a ray from its last crossing. The hierarchy is a binary
// tree split at the median of the tubes' (u, v) centres, so that a node holds a compact patch
// of the wavefront; its bound is a ray cone (every corner ray starts in a ball and points
// within a cone), which a receiver x can only be inside if it lies within the cone's angle seen
// from the ball. Refined tubes (tiny, near silhouettes) get nodes of their own size, which the
// cell quadtree this replaced could not give them: a query tested ~3000 tubes there.

#include <cstdint>
#include <vector>

#include "integrators/light_paths/light_paths.h"
#include "core/math.h"

namespace lmm {

struct TubeRay {  // one corner ray at segment k, in float (seeding only)
  float origin[3];
  float direction[3];
  float length;  // to the surface that ends the segment; +inf when it leaves the scene
};

struct Tube {
  TubeRay corner[3];
  float u[3], v[3];  // the corners' emission directions on the face
  uint64_t key = 0;  // the crossing sequence
};

// Where Newton starts: a direction (u, v) on a face of the emission grid, the segment index k
// (refracting crossings before x) and the crossing sequence the tube holds.
struct TubeSeed {
  uint32_t face = 0;
  double u = 0.0, v = 0.0;
  uint32_t k = 0;
  uint64_t key = 0;
  Vec3 plane_normal;  // mean corner direction at x: the residual is measured across it
};

class TubeTree {
 public:
  // scale: the scene size (tolerances are relative to it).
  TubeTree(uint32_t face, uint32_t k, std::vector<Tube> tubes, double scale);

  // Appends a seed for every tube that holds x (linearised, with a small margin), stopping the
  // walk when `out` reaches `limit` seeds; returns false if it stopped there.
  bool seeds(const Vec3& x, size_t limit, std::vector<TubeSeed>& out,
             LightPathCounters& counters) const;

  size_t size() const { return tubes_.size(); }
  size_t bytes() const;

 private:
  struct Node {
    float centre[3];
    float radius;
    float axis[3];
    float half_angle;          // of the direction cone, radians (pi: every direction)
    float reach;               // longest corner segment (+inf allowed)
    uint32_t first, count;     // leaf: tubes_[first, first + count); inner: count 0,
                               // children at first and first + 1
  };
  void build(uint32_t index, uint32_t begin, uint32_t end);  // node `index` over [begin, end)
  bool holds(const Tube& t, const Vec3& x, std::vector<TubeSeed>& out) const;

  uint32_t face_, k_;
  double scale_;
  std::vector<Tube> tubes_;
  std::vector<Node> nodes_;
};

}  // namespace lmm
