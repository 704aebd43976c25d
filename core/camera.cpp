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

std::array<double, 16> PinholeCamera::world_to_camera() const {
  // Row i of the upper 3x3 holds world axis i's components along right, up and forward.
  return {right_.x,           up_.x,           forward_.x,           0.0,
          right_.y,           up_.y,           forward_.y,           0.0,
          right_.z,           up_.z,           forward_.z,           0.0,
          -dot(eye_, right_), -dot(eye_, up_), -dot(eye_, forward_), 1.0};
}

std::array<double, 16> PinholeCamera::world_to_ndc() const {
  // From camera space: x_ndc = (1 + x / (z t a)) / 2 and y_ndc = (1 - y / (z t)) / 2 (the
  // inverse of ray()), as X / W and Y / W with W = z.
  const double t = tan_half_fov_, a = aspect_;
  const std::array<double, 16> projection = {0.5 / (t * a), 0.0,      0.0, 0.0,  //
                                             0.0,           -0.5 / t, 0.0, 0.0,  //
                                             0.5,           0.5,      1.0, 1.0,  //
                                             0.0,           0.0,      0.0, 0.0};
  const std::array<double, 16> view = world_to_camera();
  std::array<double, 16> m{};
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c)
      for (int k = 0; k < 4; ++k) m[r * 4 + c] += view[r * 4 + k] * projection[k * 4 + c];
  return m;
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
