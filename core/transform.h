#pragma once
// Affine transforms of scene shapes, and the "transform" key of the scene format that builds them.

#include <optional>

#include "core/json.h"
#include "core/math.h"

namespace lmm {

// An affine map p -> L p + t, stored as a 4x4 row-major matrix acting on column vectors whose
// last row is always [0 0 0 1].
class Transform {
 public:
  Transform();  // identity

  static Transform translate(const Vec3& t);
  static Transform scale(const Vec3& s);
  // Right-handed rotation about `axis` (any non-zero length) by `degrees`.
  static Transform rotate(const Vec3& axis, double degrees);
  // From 12 numbers: the top three rows of the matrix, row-major.
  static Transform from_rows(const double rows[12]);

  // (a * b)(p) = a(b(p)): b is applied first.
  Transform operator*(const Transform& other) const;

  double m(int row, int col) const { return m_[row][col]; }
  Vec3 point(const Vec3& p) const;
  Vec3 vector(const Vec3& v) const;
  // A surface normal: the inverse transpose of the linear part applied to n, not normalised.
  // Requires an invertible transform.
  Vec3 normal(const Vec3& n) const;

  double determinant() const;  // of the linear part
  bool is_identity() const;
  // Mirroring transforms turn counter-clockwise triangles clockwise.
  bool flips_orientation() const { return determinant() < 0.0; }
  // The scale factor s when the linear part is s times an orthogonal matrix (within a relative
  // tolerance), i.e. the map sends spheres to spheres; nullopt otherwise.
  std::optional<double> similarity_scale() const;

 private:
  double m_[4][4];
};

// Builds the transform of a shape from its "transform" value: a list of steps applied in order,
// {"translate": vec3}, {"scale": number or vec3}, {"rotate": {"axis": vec3, "degrees": number}},
// {"matrix": [16 numbers, row-major]}. Zero scales, zero axes, singular matrices and matrices
// whose last row is not [0, 0, 0, 1] are SceneErrors at the offending value.
Transform parse_transform(const JsonValue& steps);

}  // namespace lmm
