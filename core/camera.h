#pragma once
// Pinhole camera rays. Pixel (0,0) is the top-left corner of the image; +x of the camera frame is
// to the right (POV-Ray and pbrt convention: up +y, view +z, +x right).

#include <array>

#include "core/math.h"
#include "core/scene.h"

namespace lmm {

class PinholeCamera {
 public:
  explicit PinholeCamera(const Camera& camera);

  // The ray through image position (px, py) in pixel units, (0,0) the top-left corner of pixel
  // (0,0). The direction is unit length.
  Ray ray(double px, double py) const;

  // OpenEXR's standard camera attributes, row-major for row vectors (p' = p M), as Imath's M44f:
  // world to the camera's left-handed frame (origin at the eye, x right, y up, z the view
  // direction), and world to NDC ((0, 0) the image's top-left corner, (1, 1) its bottom-right,
  // after the divide by w; z is to be discarded).
  std::array<double, 16> world_to_camera() const;
  std::array<double, 16> world_to_ndc() const;

  int width() const { return width_; }
  int height() const { return height_; }

 private:
  Vec3 eye_, forward_, right_, up_;
  double tan_half_fov_ = 1.0, aspect_ = 1.0;
  int width_ = 1, height_ = 1;
};

// Sample k of n on a stratified grid over a pixel: ceil(sqrt(n)) columns, cell centres.
void stratified_sample_offset(int k, int n, double& dx, double& dy);

}  // namespace lmm
