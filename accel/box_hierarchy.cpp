#include "accel/box_hierarchy.h"

#include <embree3/rtcore.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "core/error.h"

namespace lmm {

bool box_meets_hull(const Bounds3& node, const Bounds3& box, const Bounds3& far, double slack) {
  double t_lo = 0.0, t_hi = 1.0;
  // c0 + c1 t <= 0 for t in [t_lo, t_hi].
  auto keep = [&](double c0, double c1) {
    if (c1 == 0.0) {
      if (c0 > 0.0) t_hi = -1.0;
    } else if (c1 > 0.0) {
      t_hi = std::min(t_hi, -c0 / c1);
    } else {
      t_lo = std::max(t_lo, -c0 / c1);
    }
  };
  for (int a = 0; a < 3 && t_lo <= t_hi; ++a) {
    keep(box.lo[a] - node.hi[a], far.lo[a] - box.lo[a]);     // the moving box's lo <= node's hi
    keep(node.lo[a] - box.hi[a], -(far.hi[a] - box.hi[a]));  // the moving box's hi >= node's lo
  }
  return t_lo <= t_hi + slack;
}

namespace {
// A relative slack for the rounding of the divisions: erring towards meeting. The hull's is far
// wider, so that it never rejects a box a shaft inside it meets by rounding alone.
constexpr double kShaftSlack = 1e-9, kHullSlack = 1e-6;
}  // namespace

bool box_meets_shaft(const Bounds3& node, const Bounds3& box, const Vec3& apex) {
  return box_meets_hull(node, box, Bounds3{apex, apex}, kShaftSlack);
}

namespace {

struct Node {
  bool leaf = false;
  // Inner: two children and their float boxes (exact unions of the leaves' widened boxes).
  Node* child[2] = {nullptr, nullptr};
  Bounds3 bounds[2];
  // Leaf: a run of box indices.
  uint32_t count = 0;
  uint32_t index[1];  // `count` entries (allocated past the struct)
};

void* create_node(RTCThreadLocalAllocator alloc, unsigned int children, void*) {
  if (children != 2) return nullptr;
  return new (rtcThreadLocalAlloc(alloc, sizeof(Node), 16)) Node();
}

void set_children(void* node, void** children, unsigned int count, void*) {
  Node* n = static_cast<Node*>(node);
  for (unsigned i = 0; i < count && i < 2; ++i) n->child[i] = static_cast<Node*>(children[i]);
}

void set_bounds(void* node, const RTCBounds** bounds, unsigned int count, void*) {
  Node* n = static_cast<Node*>(node);
  for (unsigned i = 0; i < count && i < 2; ++i)
    n->bounds[i] = {{bounds[i]->lower_x, bounds[i]->lower_y, bounds[i]->lower_z},
                    {bounds[i]->upper_x, bounds[i]->upper_y, bounds[i]->upper_z}};
}

void* create_leaf(RTCThreadLocalAllocator alloc, const RTCBuildPrimitive* prims, size_t count,
                  void*) {
  const size_t bytes = sizeof(Node) + sizeof(uint32_t) * (count > 0 ? count - 1 : 0);
  Node* n = new (rtcThreadLocalAlloc(alloc, bytes, 16)) Node();
  n->leaf = true;
  n->count = uint32_t(count);
  for (size_t i = 0; i < count; ++i) n->index[i] = prims[i].primID;
  return n;
}

float down(double v) {
  const float f = float(v);
  return double(f) > v ? std::nextafter(f, -INFINITY) : f;
}
float up(double v) {
  const float f = float(v);
  return double(f) < v ? std::nextafter(f, INFINITY) : f;
}

}  // namespace

struct BoxHierarchy::Impl {
  RTCDevice device = nullptr;
  RTCBVH bvh = nullptr;
  Node* root = nullptr;
  Bounds3 root_bounds;
  std::vector<Bounds3> widened;  // per box index: its float box
  ~Impl() {
    if (bvh) rtcReleaseBVH(bvh);
    if (device) rtcReleaseDevice(device);
  }
};

BoxHierarchy::BoxHierarchy(std::span<const Bounds3> boxes) : impl_(std::make_unique<Impl>()) {
  std::vector<RTCBuildPrimitive> prims;
  prims.reserve(boxes.size());
  impl_->widened.resize(boxes.size());
  for (size_t i = 0; i < boxes.size(); ++i) {
    const Bounds3& b = boxes[i];
    if (b.empty()) continue;
    RTCBuildPrimitive p;
    p.lower_x = down(b.lo.x);
    p.lower_y = down(b.lo.y);
    p.lower_z = down(b.lo.z);
    p.upper_x = up(b.hi.x);
    p.upper_y = up(b.hi.y);
    p.upper_z = up(b.hi.z);
    p.geomID = 0;
    p.primID = uint32_t(i);
    prims.push_back(p);
    impl_->widened[i] = {{p.lower_x, p.lower_y, p.lower_z}, {p.upper_x, p.upper_y, p.upper_z}};
    impl_->root_bounds.extend(impl_->widened[i]);
  }
  count_ = prims.size();
  if (prims.empty()) return;
  impl_->device = rtcNewDevice("verbose=0");
  if (!impl_->device) throw Error("Embree: could not create a device for the box hierarchy");
  impl_->bvh = rtcNewBVH(impl_->device);
  RTCBuildArguments args = rtcDefaultBuildArguments();
  args.byteSize = sizeof(args);
  args.buildQuality = RTC_BUILD_QUALITY_MEDIUM;
  args.maxBranchingFactor = 2;
  args.minLeafSize = 1;
  args.maxLeafSize = 4;
  args.bvh = impl_->bvh;
  args.primitives = prims.data();
  args.primitiveCount = prims.size();
  args.primitiveArrayCapacity = prims.size();
  args.createNode = create_node;
  args.setNodeChildren = set_children;
  args.setNodeBounds = set_bounds;
  args.createLeaf = create_leaf;
  impl_->root = static_cast<Node*>(rtcBuildBVH(&args));
  if (!impl_->root) throw Error("Embree: the box hierarchy's build failed");
}

BoxHierarchy::~BoxHierarchy() = default;

template <class Meets>
size_t BoxHierarchy::walk(Meets&& meets, std::span<uint32_t> found) const {
  size_t n = 0;
  if (!impl_->root || !meets(impl_->root_bounds)) return 0;
  const Node* stack[64];
  size_t depth = 0;
  stack[depth++] = impl_->root;
  while (depth > 0) {
    const Node* node = stack[--depth];
    if (node->leaf) {
      for (uint32_t i = 0; i < node->count; ++i) {
        const uint32_t index = node->index[i];
        if (!meets(impl_->widened[index])) continue;
        if (n == found.size()) return found.size() + 1;
        found[n++] = index;
      }
      continue;
    }
    for (int c = 0; c < 2; ++c)
      if (node->child[c] && meets(node->bounds[c])) {
        if (depth == 64) throw Error("internal: the box hierarchy is deeper than 64");
        stack[depth++] = node->child[c];
      }
  }
  return n;
}

size_t BoxHierarchy::boxes_in_shaft(const Bounds3& box, const Vec3& apex,
                                    std::span<uint32_t> found) const {
  return walk([&](const Bounds3& node) { return box_meets_shaft(node, box, apex); }, found);
}

size_t BoxHierarchy::boxes_in_hull(const Bounds3& box, const Bounds3& far,
                                   std::span<uint32_t> found) const {
  return walk([&](const Bounds3& node) { return box_meets_hull(node, box, far, kHullSlack); },
              found);
}

bool BoxHierarchy::box_in_shaft(uint32_t index, const Bounds3& box, const Vec3& apex) const {
  return box_meets_shaft(impl_->widened[index], box, apex);
}

}  // namespace lmm
