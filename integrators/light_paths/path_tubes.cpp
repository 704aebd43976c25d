#include "integrators/light_paths/path_tubes.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace lmm {

namespace {

constexpr uint32_t kLeafTubes = 4;
// A receiver counts as inside a linearised tube down to this barycentric coordinate: the tube
// is curved between its corners, and Newton decides.
constexpr double kBarycentricMargin = 0.05;
// Node bounds are widened by this factor for the margin above and for float rounding.
constexpr double kInflation = 1.1;

Vec3 to_vec(const float* f) { return {f[0], f[1], f[2]}; }

double angle_between(const Vec3& a, const Vec3& b) {
  return std::atan2(length(cross(a, b)), dot(a, b));
}

}  // namespace

TubeTree::TubeTree(uint32_t face, uint32_t k, std::vector<Tube> tubes, double scale)
    : face_(face), k_(k), scale_(scale), tubes_(std::move(tubes)) {
  if (tubes_.empty()) return;
  nodes_.reserve(2 * tubes_.size() / kLeafTubes + 2);
  nodes_.emplace_back();
  build(0, 0, uint32_t(tubes_.size()));
}

void TubeTree::build(uint32_t index, uint32_t begin, uint32_t end) {
  Vec3 centre{}, axis{};
  double reach = 0.0;
  const double count = 3.0 * (end - begin);
  for (uint32_t t = begin; t < end; ++t)
    for (const TubeRay& r : tubes_[t].corner) {
      centre += to_vec(r.origin);
      axis += to_vec(r.direction);
      reach = std::max(reach, double(r.length));
    }
  centre = centre / count;
  const double axis_length = length(axis);
  axis = axis_length > 0.0 ? axis / axis_length : Vec3{1, 0, 0};
  double radius = 0.0, half = axis_length > 0.0 ? 0.0 : kPi;
  for (uint32_t t = begin; t < end; ++t)
    for (const TubeRay& r : tubes_[t].corner) {
      radius = std::max(radius, length(to_vec(r.origin) - centre));
      half = std::max(half, angle_between(axis, to_vec(r.direction)));
    }
  Node node;
  for (int a = 0; a < 3; ++a) {
    node.centre[a] = float(centre[a]);
    node.axis[a] = float(axis[a]);
  }
  node.radius = float(radius * kInflation + 1e-9 * scale_);
  node.half_angle = float(std::min(kPi, half * kInflation + 1e-6));
  node.reach = float(reach);
  node.first = begin;
  node.count = end - begin;
  if (end - begin <= kLeafTubes) {
    nodes_[index] = node;
    return;
  }
  // Split the patch across its longer side in (u, v), at the median.
  float lo[2] = {std::numeric_limits<float>::max(), std::numeric_limits<float>::max()};
  float hi[2] = {-lo[0], -lo[1]};
  auto centre_of = [](const Tube& t, int side) {
    const float* c = side == 0 ? t.u : t.v;
    return (c[0] + c[1] + c[2]) * (1.0f / 3.0f);
  };
  for (uint32_t t = begin; t < end; ++t)
    for (int a = 0; a < 2; ++a) {
      lo[a] = std::min(lo[a], centre_of(tubes_[t], a));
      hi[a] = std::max(hi[a], centre_of(tubes_[t], a));
    }
  const int split = hi[0] - lo[0] >= hi[1] - lo[1] ? 0 : 1;
  const uint32_t mid = begin + (end - begin) / 2;
  std::nth_element(tubes_.begin() + begin, tubes_.begin() + mid, tubes_.begin() + end,
                   [&](const Tube& a, const Tube& b) {
                     return centre_of(a, split) < centre_of(b, split);
                   });
  // Indices, not references: emplace_back may move the nodes.
  const uint32_t children = uint32_t(nodes_.size());
  nodes_.emplace_back();
  nodes_.emplace_back();
  node.first = children;
  node.count = 0;
  nodes_[index] = node;
  build(children, begin, mid);
  build(children + 1, mid, end);
}

bool TubeTree::holds(const Tube& tube, const Vec3& x, std::vector<TubeSeed>& out) const {
  Vec3 mean{};
  for (const TubeRay& r : tube.corner) mean += to_vec(r.direction);
  const Vec3 n = normalize(mean);
  Vec3 q[3];
  const double slack = 1e-7 * scale_;
  for (int a = 0; a < 3; ++a) {
    const TubeRay& r = tube.corner[a];
    const Vec3 p = to_vec(r.origin), d = to_vec(r.direction);
    const double denom = dot(d, n);
    if (denom < 0.05) return false;
    // The plane through x may cut a corner's line behind its origin (x close to the surface, the
    // corner ray leaving at a slant): the tube test still holds there, Newton checks the rest.
    const double t = dot(x - p, n) / denom;
    if (t > double(r.length) * 1.05 + slack) return false;
    q[a] = p + d * t;
  }
  const double area = dot(cross(q[1] - q[0], q[2] - q[0]), n);
  if (!(std::abs(area) > 0.0)) return false;
  double b[3];
  b[0] = dot(cross(q[1] - x, q[2] - x), n) / area;
  b[1] = dot(cross(q[2] - x, q[0] - x), n) / area;
  b[2] = 1.0 - b[0] - b[1];
  if (b[0] < -kBarycentricMargin || b[1] < -kBarycentricMargin || b[2] < -kBarycentricMargin)
    return false;
  TubeSeed seed;
  seed.face = face_;
  seed.k = k_;
  seed.key = tube.key;
  seed.plane_normal = n;
  for (int a = 0; a < 3; ++a) {
    seed.u += b[a] * double(tube.u[a]);
    seed.v += b[a] * double(tube.v[a]);
  }
  out.push_back(seed);
  return true;
}

bool TubeTree::seeds(const Vec3& x, size_t limit, std::vector<TubeSeed>& out,
                     LightPathCounters& counters) const {
  if (out.size() >= limit) return false;
  if (nodes_.empty()) return true;
  uint32_t stack[128];
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const Node& node = nodes_[stack[--top]];
    ++counters.tube_nodes;
    const Vec3 w = x - to_vec(node.centre);
    const double dist = length(w);
    if (dist > node.radius) {
      if (dist > double(node.reach) + node.radius) continue;
      const double allowed = double(node.half_angle) + std::asin(std::min(1.0, node.radius / dist));
      if (allowed < kPi && dot(w, to_vec(node.axis)) < dist * std::cos(allowed)) continue;
    }
    if (node.count > 0) {
      for (uint32_t t = node.first; t < node.first + node.count; ++t) {
        ++counters.tube_tests;
        if (holds(tubes_[t], x, out) && out.size() >= limit) return false;
      }
      continue;
    }
    stack[top++] = node.first;
    stack[top++] = node.first + 1;
  }
  return true;
}

size_t TubeTree::bytes() const {
  return tubes_.size() * sizeof(Tube) + nodes_.size() * sizeof(Node);
}

}  // namespace lmm
