#pragma once
// Private to core/shapes.cpp and core/mesh_shapes.cpp: the pieces of shape reading both use, and
// the readers of the shapes that name a mesh file ("mesh", "instances").

#include <string>

#include "core/json.h"
#include "core/scene.h"
#include "core/shapes.h"
#include "core/transform.h"

namespace lmm::shape_reading {

[[noreturn]] inline void fail(const JsonValue& at, const std::string& message) {
  throw SceneError(at.where(), message);
}

// The scene material a shape's "material" value names; an unknown name is an error suggesting
// the closest defined one.
uint32_t material_index(const JsonValue& value, const ShapeContext& context);

// The shape's "transform", or the identity without one.
Transform optional_transform(const JsonObjectReader& reader);

// A SceneError at `at` if a vertex position is not finite (after a transform).
void check_finite(const TriangleMesh& mesh, const JsonValue& at, const std::string& what);

void read_mesh(const JsonObjectReader& reader, ShapeContext& context, Scene& scene);
void read_instances(const JsonObjectReader& reader, ShapeContext& context, Scene& scene);

}  // namespace lmm::shape_reading
