#include "core/model_stage.h"

#include <cmath>
#include <filesystem>
#include <map>

#include "core/gltf_loader.h"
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
// The stage, in bounding radii of the model: the key light's distance from the centre, the gap
// under the model's lowest point, the floor's margin around the shadow and its largest reach.
constexpr double kKeyLightDistance = 4.0;
constexpr double kFloorGap = 1e-3;
constexpr double kFloorMarginRadii = 0.5;
constexpr double kMaxFloorRadii = 6.0;
constexpr double kStageAmbient = 0.1;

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

PointLight stage_key_light(const Bounds3& bounds, const Camera& camera) {
  const double radius = bounding_radius(bounds);
  const Vec3 centre = bounds.empty() ? Vec3{} : bounds.centre();
  // The camera's horizontal view direction and its right; a camera looking straight down
  // counts as looking along +z.
  Vec3 forward = camera.look_at - camera.eye;
  forward.y = 0.0;
  forward = length(forward) > 0.0 ? normalize(forward) : Vec3{0.0, 0.0, 1.0};
  const Vec3 right = cross(Vec3{0.0, 1.0, 0.0}, forward);
  // Left, up and towards the camera: elevation atan(1 / |(0.6, 0.5)|) = 52 degrees.
  const Vec3 direction = normalize(right * -0.6 + Vec3{0.0, 1.0, 0.0} + forward * -0.5);
  PointLight light;
  light.position = centre + direction * (kKeyLightDistance * radius);
  light.intensity = Rgb(length_squared(light.position - centre));
  if (!(light.intensity.r <= kMaxRadiant)) {
    light.intensity = Rgb(1.0);
    light.falloff = Falloff::None;
  }
  return light;
}

namespace {

// Where the shadow of the model's bounding box from `light` falls on the floor plane y = floor_y,
// with the box's own footprint: the part of the floor the camera should see.
Bounds3 shadow_region(const Bounds3& bounds, const PointLight& light, double floor_y) {
  const double radius = bounding_radius(bounds);
  Bounds3 region;
  for (int corner = 0; corner < 8; ++corner) {
    const Vec3 p{corner & 1 ? bounds.hi.x : bounds.lo.x, corner & 2 ? bounds.hi.y : bounds.lo.y,
                 corner & 4 ? bounds.hi.z : bounds.lo.z};
    region.extend(Vec3{p.x, floor_y, p.z});
    if (light.position.y > p.y + 1e-9 * radius) {
      const double t = (light.position.y - floor_y) / (light.position.y - p.y);
      const Vec3 q = light.position + (p - light.position) * t;
      region.extend(Vec3{q.x, floor_y, q.z});
    }
  }
  // A light level with the model's top throws shadows towards the horizon: the floor stops at
  // kMaxFloorRadii bounding radii around the model.
  const Vec3 c = bounds.centre();
  const double r = kMaxFloorRadii * radius;
  region.lo = max(region.lo, Vec3{c.x - r, floor_y, c.z - r});
  region.hi = min(region.hi, Vec3{c.x + r, floor_y, c.z + r});
  return region;
}

// 7 significant digits: a generated scene reads well and its numbers read back exactly.
double rounded(double v) {
  if (v == 0.0 || !std::isfinite(v)) return v;
  const double scale = std::pow(10.0, 6 - int(std::floor(std::log10(std::abs(v)))));
  const double r = std::round(v * scale) / scale;
  return std::isfinite(r) ? r : v;
}

}  // namespace

JsonValue model_stage_json(const std::string& mesh_file, const StagedModel& model, bool floor,
                           const SourceLocation& where) {
  auto number = [&](double v) { return JsonValue::make_number(rounded(v), where); };
  auto string = [&](std::string s) { return JsonValue::make_string(std::move(s), where); };
  auto vec3 = [&](const Vec3& v) {
    JsonValue a = JsonValue::make_array(where);
    for (int i = 0; i < 3; ++i) a.append(number(v[i]));
    return a;
  };
  const Bounds3& b = model.bounds;
  const double radius = bounding_radius(b);
  // Just below the lowest point: a model standing at y = 0 does not share its base with the floor.
  const double floor_y = b.lo.y - kFloorGap * radius;
  // The framing camera looks along +z whatever it frames, so the key light can be placed
  // before the shadow it throws is framed.
  const Camera along_z = frame_bounds(b);
  const PointLight key = stage_key_light(b, model.camera ? *model.camera : along_z);
  // The shadow of the light that casts it: the model's first light if it is above the model.
  const PointLight& caster =
      !model.lights.empty() && model.lights[0].position.y > b.hi.y ? model.lights[0] : key;
  Bounds3 shadow = shadow_region(b, caster, floor_y);
  if (&caster != &key)  // no key light: its shadow is the model's own lights'; show some floor
    shadow.extend(shadow_region(b, key, floor_y));

  JsonValue root = JsonValue::make_object(where);
  root.set("format", number(1), where);
  root.set("name", string(fs::path(mesh_file).stem().string()), where);
  Camera camera;
  if (model.camera) {
    camera = *model.camera;
  } else {
    Bounds3 framed = b;
    if (floor) framed.extend(shadow);
    camera = frame_bounds(framed);
  }
  root.set("camera", camera_json(camera, where, number), where);

  JsonValue lights = JsonValue::make_array(where);
  auto add_light = [&](const PointLight& light) {
    JsonValue l = JsonValue::make_object(where);
    l.set("position", vec3(light.position), where);
    if (light.intensity.r == light.intensity.g && light.intensity.g == light.intensity.b)
      l.set("intensity", number(light.intensity.r), where);
    else
      l.set("intensity", vec3({light.intensity.r, light.intensity.g, light.intensity.b}), where);
    if (light.falloff == Falloff::None) l.set("falloff", string("none"), where);
    lights.append(std::move(l));
  };
  if (model.lights.empty()) add_light(key);
  for (const PointLight& light : model.lights) add_light(light);
  root.set("lights", std::move(lights), where);

  JsonValue materials = JsonValue::make_object(where);
  if (model.needs_material) {
    JsonValue m = JsonValue::make_object(where);
    m.set("colour", vec3({0.9, 0.6, 0.4}), where);  // clay, apart from the white floor
    m.set("kd", number(0.8), where);
    m.set("ks", number(0.2), where);
    m.set("exponent", number(40), where);
    materials.set("model", std::move(m), where);
  }
  if (floor) {
    JsonValue m = JsonValue::make_object(where);
    m.set("kd", number(0.7), where);
    materials.set("floor", std::move(m), where);
  }
  if (materials.size() > 0) root.set("materials", std::move(materials), where);

  JsonValue shapes = JsonValue::make_array(where);
  JsonValue mesh = JsonValue::make_object(where);
  mesh.set("type", string("mesh"), where);
  mesh.set("file", string(mesh_file), where);
  if (model.needs_material) mesh.set("material", string("model"), where);
  shapes.append(std::move(mesh));
  if (floor) {
    // Around the shadow and the model with a margin; edge1 x edge2 points up.
    const double margin = kFloorMarginRadii * radius;
    const Vec3 lo = shadow.lo - Vec3{margin, 0.0, margin};
    const Vec3 hi = shadow.hi + Vec3{margin, 0.0, margin};
    JsonValue quad = JsonValue::make_object(where);
    quad.set("type", string("quad"), where);
    quad.set("name", string("floor"), where);
    quad.set("corner", vec3({lo.x, floor_y, lo.z}), where);
    quad.set("edge1", vec3({0.0, 0.0, hi.z - lo.z}), where);
    quad.set("edge2", vec3({hi.x - lo.x, 0.0, 0.0}), where);
    quad.set("material", string("floor"), where);
    shapes.append(std::move(quad));
  }
  root.set("shapes", std::move(shapes), where);

  // Shadowed sides of the model stay readable against the black background.
  JsonValue render = JsonValue::make_object(where);
  render.set("ambient", vec3({kStageAmbient, kStageAmbient, kStageAmbient}), where);
  root.set("render", std::move(render), where);
  JsonValue step = JsonValue::make_object(where);
  step.set("step", string("auto"), where);
  JsonValue integrator = JsonValue::make_object(where);
  integrator.set("light_mesh", std::move(step), where);
  root.set("integrator", std::move(integrator), where);
  return root;
}

JsonValue model_scene_json(const std::string& path, bool floor, const WarningHandler& warn,
                           const std::string& mesh_file, MeshModel* loaded) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) throw IoError("cannot open model file '" + path + "'");
  const std::string ext = lowercase_extension(path);
  if (!is_mesh_file_extension(ext))
    throw UsageError("'" + path + "' is no scene (.json) or model (.obj, .ply, .stl, .gltf, .glb)");
  StagedModel staged;
  MeshModel model;
  const SourceLocation file{path, 0, 0};
  if (ext == ".gltf" || ext == ".glb") {
    GltfModel gltf = load_gltf(path);
    model = std::move(gltf.model);
    staged.lights = std::move(gltf.lights);
    staged.camera = gltf.camera;
  } else if (ext == ".obj") {
    model = load_obj(path);
  } else {
    model.meshes.push_back(ext == ".ply" ? load_ply(path) : load_stl(path));
  }
  staged.bounds = model.bounds();
  if (staged.bounds.empty()) throw SceneError(file, "the model has no faces to render");
  // A model without materials of its own (PLY, STL, an OBJ without usable MTL) gets the stage's.
  const bool obj_without =
      ext == ".obj" && (!model.missing_material_libraries.empty() ||
                        model.materials.size() == 1 && model.uses_fallback_material);
  staged.needs_material = ext == ".ply" || ext == ".stl" || obj_without;
  if (staged.needs_material && warn) {
    if (!model.missing_material_libraries.empty())
      warn(file, "material library '" + model.missing_material_libraries.front() +
                     "' not found: the model is rendered in the stage's default material");
    else
      warn(file,
           "the model has no materials: rendered in the stage's default material (write "
           "the scene with `lmm scene` to choose one)");
  }
  if (staged.needs_material) {
    // The shape names the stage's material, and the warning above said why: tinyobjloader's
    // own note on the missing library would say it twice.
    model.missing_material_libraries.clear();
    std::erase_if(model.warnings, [](const std::string& w) {
      return w.find("Failed to load material file") != std::string::npos;
    });
  }
  const std::string file_name = mesh_file.empty() ? path : mesh_file;
  JsonValue root =
      model_stage_json(file_name, staged, floor, {"<scene generated for " + path + ">", 0, 0});
  if (loaded) *loaded = std::move(model);
  return root;
}

Scene load_model_scene(const std::string& path, const SceneLoadOptions& options) {
  const std::string dir = fs::path(path).parent_path().string();
  const std::string base_dir = dir.empty() ? "." : dir;
  const std::string file = fs::path(path).filename().string();
  MeshModel model;
  // The reader's own warnings are reported when the shape takes the model, as for a scene file.
  JsonValue root = model_scene_json(path, options.floor, options.on_warning, file, &model);
  for (const std::string& assignment : options.overrides) apply_json_override(root, assignment);
  std::map<std::string, MeshModel> preloaded;
  preloaded.emplace(resolve_scene_path(base_dir, file), std::move(model));
  return interpret_scene(root, path, base_dir, options, &preloaded);
}

}  // namespace lmm
