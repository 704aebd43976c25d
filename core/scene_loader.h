#pragma once
// Reading scene files (docs/scene-format.md) into a Scene. Every problem in the input is a
// SceneError whose location names the offending value ("scene.json:12:7") and whose message
// quotes it; a file that cannot be opened is an IoError.

#include <functional>
#include <map>
#include <string>
#include <vector>

#include "core/json.h"
#include "core/progress.h"
#include "core/scene.h"

namespace lmm {

struct MeshModel;

// Bounds on every scalar that multiplies into radiance, so that no product of them overflows
// float (3.4e38) on its way through the Whitted tree: a light's term at a shaded point is at most
// intensity * colour * (kd + ks) = 1e15 * 1e3 * 2e3 = 2e21 times the falloff, and each branch
// of the tree weighs it by kr or kt <= 1. Finite values near the double range (intensity 1e300)
// passed the old ">= 0" checks and overflowed to inf and NaN in the float image. The radiant
// quantities (intensity, ambient, background) share the coordinates' 1e15; the reflectances
// (colour, kd, ks; an MTL's Kd and Ks) allow a thousand times more than any physical one.
inline constexpr double kMaxRadiant = 1e15;
inline constexpr double kMaxReflectance = 1e3;
inline constexpr double kMaxMirror = 1.0;  // kr > 1 amplified light at every bounce of two mirrors

struct SceneLoadOptions {
  // "dotted.path=value" assignments from -D, applied in order to the JSON tree before it is
  // interpreted (see apply_json_override).
  std::vector<std::string> overrides;
  // Called for input that was read but deserves a look (zero-area triangles dropped, OBJ
  // warnings). Nothing is reported when empty.
  std::function<void(const SourceLocation& where, const std::string& message)> on_warning;
  // The shapes read so far ("load", one unit per shape: mesh files are most of a load).
  ProgressSink progress;
  // A model rendered directly (not a .json scene) stands on a floor (core/model_stage.h).
  bool floor = true;
};

// Reads a .json scene, or a model file (.obj, .ply, .stl, .gltf, .glb) rendered directly on the
// stage of core/model_stage.h.
Scene load_scene(const std::string& path, const SceneLoadOptions& options = {});

// Reads scene JSON text. file_name is used in locations and for the default scene name (its
// stem); relative mesh paths are resolved against base_dir.
Scene parse_scene(const std::string& json_text, const std::string& file_name,
                  const std::string& base_dir, const SceneLoadOptions& options = {});

// Interprets a parsed scene tree whose overrides are already applied. `preloaded` holds OBJ
// models already read, by resolved path; an entry is taken by the first mesh shape naming it.
Scene interpret_scene(const JsonValue& root, const std::string& file_name,
                      const std::string& base_dir, const SceneLoadOptions& options = {},
                      std::map<std::string, MeshModel>* preloaded = nullptr);

}  // namespace lmm
