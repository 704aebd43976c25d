#include "core/obj_scene.h"

#include <cmath>
#include <filesystem>
#include <map>

#include "core/mesh_io.h"
#include "core/shapes.h"

namespace lmm {

namespace fs = std::filesystem;

namespace {

// Seen from 25 degrees above the horizontal: enough to show the top of a model without losing
// its front.
constexpr double kElevationDegrees = 25.0;
// Headroom around the bounding sphere in the image.
constexpr double kFramingMargin = 1.05;

double bounding_radius(const Bounds3& bounds) {
  const double r = 0.5 * bounds.extent();
  return r > 0.0 && std::isfinite(r) ? r : 1.0;  // a single point still gets a usable view
}

}  // namespace

Camera frame_bounds(const Bounds3& bounds, double fov_degrees, int width, int height) {
  const double radius = bounding_radius(bounds);
  const Vec3 centre = bounds.empty() ? Vec3{} : bounds.centre();
  // The bounding sphere fits the vertical field of view; a wider image only adds margin.
  const double distance = kFramingMargin * radius / std::sin(radians(0.5 * fov_degrees));
  const double e = radians(kElevationDegrees);
  Camera camera;
  camera.look_at = centre;
  camera.eye = centre + Vec3{0.0, std::sin(e), -std::cos(e)} * distance;
  camera.up = {0.0, 1.0, 0.0};
  camera.vertical_fov_degrees = fov_degrees;
  camera.width = width;
  camera.height = height;
  return camera;
}

PointLight key_light(const Camera& camera, const Bounds3& bounds, double scale) {
  const double radius = bounding_radius(bounds);
  const Vec3 centre = bounds.empty() ? Vec3{} : bounds.centre();
  const Vec3 back = normalize(camera.eye - camera.look_at);
  PointLight light;
  light.position = camera.eye + back * (0.5 * radius) + Vec3{0.0, radius, 0.0};
  light.intensity = Rgb(scale * length_squared(light.position - centre));
  light.falloff = Falloff::InverseSquare;
  // A model a billion units across would need an intensity beyond the bound on radiant values:
  // the same irradiance at the centre without the falloff.
  if (!(light.intensity.r <= kMaxRadiant)) {
    light.intensity = Rgb(scale);
    light.falloff = Falloff::None;
  }
  return light;
}

JsonValue camera_json(const Camera& camera, const SourceLocation& where,
                      const std::function<JsonValue(double)>& number) {
  auto vec3 = [&](const Vec3& v) {
    JsonValue a = JsonValue::make_array(where);
    for (int i = 0; i < 3; ++i) a.append(number(v[i]));
    return a;
  };
  JsonValue cam = JsonValue::make_object(where);
  cam.set("eye", vec3(camera.eye), where);
  cam.set("look_at", vec3(camera.look_at), where);
  cam.set("up", vec3(camera.up), where);
  cam.set("fov", number(camera.vertical_fov_degrees), where);
  JsonValue resolution = JsonValue::make_array(where);
  resolution.append(number(camera.width));
  resolution.append(number(camera.height));
  cam.set("resolution", std::move(resolution), where);
  return cam;
}

JsonValue obj_scene_json(const std::string& mesh_file, const Bounds3& bounds,
                         const SourceLocation& where) {
  const Camera camera = frame_bounds(bounds);
  const PointLight light = key_light(camera, bounds);
  auto number = [&](double v) { return JsonValue::make_number(v, where); };
  auto string = [&](std::string s) { return JsonValue::make_string(std::move(s), where); };

  JsonValue root = JsonValue::make_object(where);
  root.set("format", number(1), where);
  root.set("name", string(fs::path(mesh_file).stem().string()), where);
  root.set("camera", camera_json(camera, where, number), where);

  JsonValue lights = JsonValue::make_array(where);
  JsonValue l = JsonValue::make_object(where);
  l.set("position", JsonValue::make_vec3(light.position, where), where);
  l.set("intensity", number(light.intensity.r), where);
  if (light.falloff == Falloff::None) l.set("falloff", string("none"), where);
  lights.append(std::move(l));
  root.set("lights", std::move(lights), where);

  JsonValue shapes = JsonValue::make_array(where);
  JsonValue mesh = JsonValue::make_object(where);
  mesh.set("type", string("mesh"), where);
  mesh.set("file", string(mesh_file), where);
  shapes.append(std::move(mesh));
  root.set("shapes", std::move(shapes), where);
  return root;
}

Scene load_obj_scene(const std::string& path, const SceneLoadOptions& options) {
  if (!fs::is_regular_file(path)) throw IoError("cannot open OBJ file '" + path + "'");
  ObjModel model = load_obj(path);
  const Bounds3 bounds = model.bounds();
  if (bounds.empty()) throw SceneError({path, 0, 0}, "the OBJ file has no faces to render");

  const std::string dir = fs::path(path).parent_path().string();
  const std::string base_dir = dir.empty() ? "." : dir;
  const std::string file = fs::path(path).filename().string();
  JsonValue root = obj_scene_json(file, bounds, {"<scene generated for " + path + ">", 0, 0});
  for (const std::string& assignment : options.overrides) apply_json_override(root, assignment);

  std::map<std::string, ObjModel> preloaded;
  preloaded.emplace(resolve_scene_path(base_dir, file), std::move(model));
  return interpret_scene(root, path, base_dir, options, &preloaded);
}

}  // namespace lmm
