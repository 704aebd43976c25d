#include "core/view_checks.h"

#include <algorithm>
#include <cmath>

namespace lmm {

namespace {

constexpr size_t kSampledTriangles = 4096;

// Projected and face-on areas of triangles, on the image plane at distance 1 from the eye.
class AreaMeter {
 public:
  explicit AreaMeter(const Camera& camera)
      : eye_(camera.eye),
        forward_(normalize(camera.look_at - camera.eye)),
        right_(normalize(cross(camera.up, forward_))),
        up_(cross(forward_, right_)) {}

  void add(const Vec3 v[3]) {
    double px[3], py[3], depth = 0.0;
    for (int i = 0; i < 3; ++i) {
      const Vec3 d = v[i] - eye_;
      const double z = dot(d, forward_);
      if (!(z > 0.0)) return;  // partly behind the eye: not judged
      px[i] = dot(d, right_) / z;
      py[i] = dot(d, up_) / z;
      depth += z / 3.0;
    }
    projected_ +=
        0.5 * std::abs((px[1] - px[0]) * (py[2] - py[0]) - (px[2] - px[0]) * (py[1] - py[0]));
    facing_ += 0.5 * length(cross(v[1] - v[0], v[2] - v[0])) / (depth * depth);
  }
  bool edge_on() const { return facing_ > 0.0 && projected_ < kEdgeOnAreaFraction * facing_; }

 private:
  Vec3 eye_, forward_, right_, up_;
  double projected_ = 0.0, facing_ = 0.0;
};

size_t sample_stride(size_t triangles) {
  return std::max<size_t>(1, triangles / kSampledTriangles);
}

}  // namespace

std::vector<std::string> edge_on_shapes(const Scene& scene) {
  std::vector<std::string> names;
  for (const TriangleMesh& mesh : scene.meshes) {
    AreaMeter meter(scene.camera);
    for (size_t t = 0; t < mesh.triangle_count(); t += sample_stride(mesh.triangle_count())) {
      const Vec3 v[3] = {mesh.vertex(mesh.indices[3 * t]), mesh.vertex(mesh.indices[3 * t + 1]),
                         mesh.vertex(mesh.indices[3 * t + 2])};
      meter.add(v);
    }
    if (meter.edge_on()) names.push_back(mesh.name);
  }
  for (const MeshInstance& instance : scene.instances) {
    const TriangleMesh& mesh = scene.prototypes[instance.prototype];
    AreaMeter meter(scene.camera);
    for (size_t t = 0; t < mesh.triangle_count(); t += sample_stride(mesh.triangle_count())) {
      Vec3 v[3];
      for (int k = 0; k < 3; ++k)
        v[k] = instance.object_to_world.point(mesh.vertex(mesh.indices[3 * t + k]));
      meter.add(v);
    }
    if (meter.edge_on()) names.push_back(instance.name);
  }
  return names;
}

bool is_black(const Image& image) {
  for (int y = 0; y < image.height(); ++y)
    for (int x = 0; x < image.width(); ++x) {
      const Rgb c = image.rgb(x, y);
      if (c.r != 0.0 || c.g != 0.0 || c.b != 0.0) return false;
    }
  return true;
}

}  // namespace lmm
