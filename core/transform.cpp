#include "core/transform.h"

#include <cmath>
#include <string>

namespace lmm {

Transform::Transform() {
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) m_[r][c] = r == c ? 1.0 : 0.0;
}

Transform Transform::translate(const Vec3& t) {
  Transform x;
  for (int r = 0; r < 3; ++r) x.m_[r][3] = t[r];
  return x;
}

Transform Transform::scale(const Vec3& s) {
  Transform x;
  for (int r = 0; r < 3; ++r) x.m_[r][r] = s[r];
  return x;
}

Transform Transform::rotate(const Vec3& axis, double degrees) {
  // Rodrigues' formula.
  const Vec3 a = normalize(axis);
  const double c = std::cos(radians(degrees)), s = std::sin(radians(degrees)), t = 1.0 - c;
  Transform x;
  x.m_[0][0] = t * a.x * a.x + c;
  x.m_[0][1] = t * a.x * a.y - s * a.z;
  x.m_[0][2] = t * a.x * a.z + s * a.y;
  x.m_[1][0] = t * a.x * a.y + s * a.z;
  x.m_[1][1] = t * a.y * a.y + c;
  x.m_[1][2] = t * a.y * a.z - s * a.x;
  x.m_[2][0] = t * a.x * a.z - s * a.y;
  x.m_[2][1] = t * a.y * a.z + s * a.x;
  x.m_[2][2] = t * a.z * a.z + c;
  return x;
}

Transform Transform::from_rows(const double rows[12]) {
  Transform x;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 4; ++c) x.m_[r][c] = rows[4 * r + c];
  return x;
}

Transform Transform::operator*(const Transform& o) const {
  Transform x;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) {
      double sum = 0.0;
      for (int k = 0; k < 4; ++k) sum += m_[r][k] * o.m_[k][c];
      x.m_[r][c] = sum;
    }
  return x;
}

Vec3 Transform::point(const Vec3& p) const {
  return vector(p) + Vec3{m_[0][3], m_[1][3], m_[2][3]};
}

Vec3 Transform::vector(const Vec3& v) const {
  return {m_[0][0] * v.x + m_[0][1] * v.y + m_[0][2] * v.z,
          m_[1][0] * v.x + m_[1][1] * v.y + m_[1][2] * v.z,
          m_[2][0] * v.x + m_[2][1] * v.y + m_[2][2] * v.z};
}

Vec3 Transform::normal(const Vec3& n) const {
  // inverse(L)^T = cofactor(L) / det(L); the 1/det is a positive or negative uniform factor,
  // and its sign matters (a mirror must not turn normals inside out), so keep it as a sign.
  const auto& a = m_;
  const double c00 = a[1][1] * a[2][2] - a[1][2] * a[2][1];
  const double c01 = a[1][2] * a[2][0] - a[1][0] * a[2][2];
  const double c02 = a[1][0] * a[2][1] - a[1][1] * a[2][0];
  const double c10 = a[0][2] * a[2][1] - a[0][1] * a[2][2];
  const double c11 = a[0][0] * a[2][2] - a[0][2] * a[2][0];
  const double c12 = a[0][1] * a[2][0] - a[0][0] * a[2][1];
  const double c20 = a[0][1] * a[1][2] - a[0][2] * a[1][1];
  const double c21 = a[0][2] * a[1][0] - a[0][0] * a[1][2];
  const double c22 = a[0][0] * a[1][1] - a[0][1] * a[1][0];
  const double sign = determinant() < 0.0 ? -1.0 : 1.0;
  return Vec3{c00 * n.x + c01 * n.y + c02 * n.z, c10 * n.x + c11 * n.y + c12 * n.z,
              c20 * n.x + c21 * n.y + c22 * n.z} *
         sign;
}

double Transform::determinant() const {
  const auto& a = m_;
  return a[0][0] * (a[1][1] * a[2][2] - a[1][2] * a[2][1]) -
         a[0][1] * (a[1][0] * a[2][2] - a[1][2] * a[2][0]) +
         a[0][2] * (a[1][0] * a[2][1] - a[1][1] * a[2][0]);
}

bool Transform::is_identity() const {
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c)
      if (m_[r][c] != (r == c ? 1.0 : 0.0)) return false;
  return true;
}

std::optional<double> Transform::similarity_scale() const {
  // Columns of s*R are orthogonal with equal length s.
  const Vec3 c0{m_[0][0], m_[1][0], m_[2][0]};
  const Vec3 c1{m_[0][1], m_[1][1], m_[2][1]};
  const Vec3 c2{m_[0][2], m_[1][2], m_[2][2]};
  const double s2 = (dot(c0, c0) + dot(c1, c1) + dot(c2, c2)) / 3.0;
  if (!(s2 > 0.0) || !std::isfinite(s2)) return std::nullopt;
  constexpr double kTolerance = 1e-9;
  const double gram[3][3] = {{dot(c0, c0), dot(c0, c1), dot(c0, c2)},
                             {dot(c1, c0), dot(c1, c1), dot(c1, c2)},
                             {dot(c2, c0), dot(c2, c1), dot(c2, c2)}};
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c)
      if (std::abs(gram[r][c] - (r == c ? s2 : 0.0)) > kTolerance * s2) return std::nullopt;
  return std::sqrt(s2);
}

// ------------------------------------------------------------------------------ JSON transform

namespace {

Transform parse_step(const JsonValue& step) {
  const JsonObjectReader reader(step, "transform step", {"translate", "scale", "rotate", "matrix"});
  // Exactly one operation per step keeps the order of operations explicit.
  if (step.size() - (step.find("comment") ? 1 : 0) != 1)
    throw SceneError(step.where(),
                     "a transform step must have exactly one of 'translate', "
                     "'scale', 'rotate', 'matrix', found " +
                         step.describe());
  if (const JsonValue* t = reader.find("translate"))
    return Transform::translate(json_vec3(*t, "translate"));
  if (const JsonValue* s = reader.find("scale")) {
    if (!s->is_number() && !s->is_array())
      throw SceneError(
          s->where(),
          "expected a number or an array of 3 numbers for 'scale', found " + s->describe());
    const Vec3 factors = s->is_number() ? Vec3{s->as_number(), s->as_number(), s->as_number()}
                                        : json_vec3(*s, "scale");
    if (factors.x == 0.0 || factors.y == 0.0 || factors.z == 0.0)
      throw SceneError(s->where(), "'scale' must be non-zero on every axis, found " + s->dump());
    return Transform::scale(factors);
  }
  if (const JsonValue* r = reader.find("rotate")) {
    const JsonObjectReader rotate(*r, "rotate", {"axis", "degrees"});
    const JsonValue& axis_value = rotate.require("axis");
    const Vec3 axis = json_vec3(axis_value, "axis");
    if (length(axis) == 0.0)
      throw SceneError(axis_value.where(),
                       "rotation 'axis' must be non-zero, found " + axis_value.dump());
    return Transform::rotate(axis, json_number(rotate.require("degrees"), "degrees"));
  }
  const JsonValue& matrix = *reader.find("matrix");
  if (!matrix.is_array() || matrix.size() != 16)
    throw SceneError(matrix.where(),
                     "expected an array of 16 numbers (row-major 4x4) for "
                     "'matrix', found " +
                         matrix.describe());
  double values[16];
  for (int i = 0; i < 16; ++i)
    values[i] =
        json_number(matrix.items()[static_cast<size_t>(i)], "matrix[" + std::to_string(i) + "]");
  if (values[12] != 0.0 || values[13] != 0.0 || values[14] != 0.0 || values[15] != 1.0)
    throw SceneError(
        matrix.items()[12].where(),
        "the last row of 'matrix' must be [0, 0, 0, 1] (an affine transform), found [" +
            matrix.items()[12].number_text() + ", " + matrix.items()[13].number_text() + ", " +
            matrix.items()[14].number_text() + ", " + matrix.items()[15].number_text() + "]");
  const Transform x = Transform::from_rows(values);
  if (x.determinant() == 0.0 || !std::isfinite(x.determinant()))
    throw SceneError(matrix.where(), "'matrix' is singular (it flattens shapes)");
  return x;
}

}  // namespace

Transform parse_transform(const JsonValue& steps) {
  json_array(steps, "transform");
  Transform total;
  for (const JsonValue& step : steps.items()) total = parse_step(step) * total;
  if (total.determinant() == 0.0 || !std::isfinite(total.determinant()))
    throw SceneError(steps.where(), "the transform is singular or not finite");
  return total;
}

}  // namespace lmm
