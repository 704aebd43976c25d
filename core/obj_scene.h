#pragma once
// Rendering an OBJ model directly (`lmm render model.obj`): the loader synthesises the scene JSON
// a user would have written for it and interprets that, so -D overrides (camera.fov,
// lights.0.intensity, render.spp, ...) apply exactly as they do to a scene file.

#include <functional>
#include <string>

#include "core/json.h"
#include "core/scene.h"
#include "core/scene_loader.h"

namespace lmm {

// A camera looking along +z (from the front) and down from above at the centre of `bounds`, far
// enough back that the bounding sphere fits the vertical field of view.
Camera frame_bounds(const Bounds3& bounds, double fov_degrees = 40.0, int width = 800,
                    int height = 600);

// A point light above and behind `camera`, with inverse-square intensity chosen so that a surface
// at the centre of `bounds` facing the light receives irradiance 1 (times `scale`); for a model
// so large that this intensity would exceed kMaxRadiant, the same irradiance without falloff.
PointLight key_light(const Camera& camera, const Bounds3& bounds, double scale = 1.0);

// The "camera" object of a scene file, every number written by `number` (generated scenes round
// theirs for people reading them).
JsonValue camera_json(const Camera& camera, const SourceLocation& where,
                      const std::function<JsonValue(double)>& number);

// The scene JSON for one OBJ file: format, name (the file stem), the framing camera, the key
// light and one mesh shape without "material" (so the MTL materials are used). No floor.
// `mesh_file` is written as given; values carry the location `where`.
JsonValue obj_scene_json(const std::string& mesh_file, const Bounds3& bounds,
                         const SourceLocation& where);

// Reads an OBJ (+MTL) and builds its scene as above, with options.overrides applied to the
// synthesised JSON. The OBJ is read once.
Scene load_obj_scene(const std::string& path, const SceneLoadOptions& options = {});

}  // namespace lmm
