#pragma once
// Rendering a model directly (`lmm render model.glb|.obj|.ply|.stl`): the loader synthesises the
// scene JSON a user would have written for it, a stage that shows what lmm is for (a floor under
// the model, a key light throwing its shadow onto the floor, a camera framing both), and
// interprets that, so -D overrides (camera.fov, lights.0.intensity, render.spp, ...) apply
// exactly as they do to a scene file. `lmm scene model.glb` writes the same JSON.

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "core/json.h"
#include "core/mesh_io.h"
#include "core/scene.h"
#include "core/scene_loader.h"
#include "core/shapes.h"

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

// What the stage needs to know of a model.
struct StagedModel {
  Bounds3 bounds;                  // of the model as placed (y is up)
  bool needs_material = false;     // no materials of its own: the stage gives it one, and says so
  std::vector<PointLight> lights;  // the model's own (glTF); none: the stage's key light
  std::optional<Camera> camera;    // the model's own (glTF); none: the stage's framing camera
};

// The stage's key light: from the camera's front left and 52 degrees above the model's centre, 4
// bounding radii away, so that the shadow falls back and to the right, where the camera sees it
// (not hidden behind the model as a light behind the camera would have it); the intensity gives
// irradiance 1 at the centre (no falloff where that intensity would exceed kMaxRadiant, as for
// key_light). y is up.
PointLight stage_key_light(const Bounds3& bounds, const Camera& camera);

// The scene JSON for one model file: format, name (the file stem), the model's camera or one
// framing model and shadow, its lights or the key light, the "floor" and (when needed) "model"
// materials, the mesh shape (`mesh_file` as given) and, with `floor`, a floor quad a hair below
// the model's lowest point and large enough to hold the shadow; integrator.light_mesh.step is
// "auto". Values carry the location `where`; numbers are rounded to 7 significant digits so that
// the JSON reads well and reads back to the same scene.
JsonValue model_stage_json(const std::string& mesh_file, const StagedModel& model, bool floor,
                           const SourceLocation& where);

// Reads a model file and builds its stage as above. `mesh_file` is how the JSON names the file
// (the path itself when empty). The model read is stored in `*loaded` when given, so that the
// scene is interpreted without reading the file again. Warns (through `warn`) once when the
// model has no materials, and passes on the reader's warnings.
JsonValue model_scene_json(const std::string& path, bool floor, const WarningHandler& warn,
                           const std::string& mesh_file = {}, MeshModel* loaded = nullptr);

// Reads a model file and builds its staged scene, with options.overrides applied to the
// synthesised JSON. The file is read once.
Scene load_model_scene(const std::string& path, const SceneLoadOptions& options = {});

}  // namespace lmm
