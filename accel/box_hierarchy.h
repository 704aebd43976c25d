#pragma once
// A bounding-volume hierarchy over boxes of one's own (the light mesh's occluders), for the
// query Embree's ray scene does not answer: which boxes meet a shaft, the convex hull of a box
// and a point (a cluster of lattice points and a light). Built by Embree's BVH builder.

#include <cstdint>
#include <memory>
#include <span>

#include "core/math.h"

namespace lmm {

class BoxHierarchy {
 public:
  // Builds over `boxes` (empty boxes are left out), in parallel.
  explicit BoxHierarchy(std::span<const Bounds3> boxes);
  ~BoxHierarchy();
  BoxHierarchy(const BoxHierarchy&) = delete;
  BoxHierarchy& operator=(const BoxHierarchy&) = delete;

  // Writes into `found` the indices of the boxes that meet the convex hull of `box` and `apex`
  // (a superset: boxes are widened to float, and the test of a hierarchy node only ever errs
  // towards meeting), in no particular order, and returns how many; or, when there are more than
  // found.size(), returns found.size() + 1 with `found` filled.
  size_t boxes_in_shaft(const Bounds3& box, const Vec3& apex, std::span<uint32_t> found) const;

  // The same for the convex hull of `box` and `far` (a cluster and a group of lights), with a
  // wider slack: it finds every box that boxes_in_shaft(box, apex) finds for an apex in `far`,
  // so those can be picked from its result with box_in_shaft().
  size_t boxes_in_hull(const Bounds3& box, const Bounds3& far, std::span<uint32_t> found) const;

  // boxes_in_shaft()'s test of box `index` alone.
  bool box_in_shaft(uint32_t index, const Bounds3& box, const Vec3& apex) const;

  size_t box_count() const { return count_; }

 private:
  template <class Meets>
  size_t walk(Meets&& meets, std::span<uint32_t> found) const;
  struct Impl;
  std::unique_ptr<Impl> impl_;
  size_t count_ = 0;
};

// Whether axis-aligned box `node` meets the convex hull of `box` and `apex`: the union over
// t in [0, 1] of box moved towards the apex, box + t (apex - box), which meets `node` where, on
// every axis, the interval lo + t (apex - lo) .. hi + t (apex - hi) meets the node's (a linear
// inequality in t per bound).
bool box_meets_shaft(const Bounds3& node, const Bounds3& box, const Vec3& apex);

// Whether `node` meets the convex hull of boxes `box` and `far`, the union over t in [0, 1] of
// the box with bounds lo + t (far.lo - lo) .. hi + t (far.hi - hi); `slack` widens the interval
// of t, towards meeting.
bool box_meets_hull(const Bounds3& node, const Bounds3& box, const Bounds3& far, double slack);

}  // namespace lmm
