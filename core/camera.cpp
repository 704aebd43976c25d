#include "core/camera.h"

#include <cmath>

namespace lmm {

PinholeCamera::PinholeCamera(const Camera& camera)
    : eye_(camera.eye), width_(camera.width), height_(camera.height) {
  forward_ = normalize(camera.look_at - camera.eye);
  right_ = normalize(cross(camera.up, forward_));
  up_ = cross(forward_, right_);
  tan_half_fov_ = std::tan(radians(camera.vertical_fov_degrees) * 0.5);
  aspect_ = double(width_) / double(height_);
}

Ray PinholeCamera::ray(double px, double py) const {
  const double sx = (2.0 * px / width_ - 1.0) * tan_half_fov_ * aspect_;
  const double sy = (1.0 - 2.0 * py / height_) * tan_half_fov_;
  Ray r;
  r.origin = eye_;
  r.direction = normalize(forward_ + right_ * sx + up_ * sy);
  return r;
}

void stratified_sample_offset(int k, int n, double& dx, double& dy) {
  const int columns = int(std::ceil(std::sqrt(double(n)) - 1e-9));
  const int rows = (n + columns - 1) / columns;
  dx = (double(k % columns) + 0.5) / columns;
  dy = (double(k / columns) + 0.5) / rows;
}

}  // namespace lmm
