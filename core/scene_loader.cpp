#include "core/scene_loader.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>

#include "core/light_array.h"
#include "core/mesh_io.h"
#include "core/model_stage.h"
#include "core/shapes.h"

namespace lmm {

namespace fs = std::filesystem;

namespace {

constexpr int kFormatVersion = 1;
// An image side beyond which a frame is a typo rather than a render (65536^2 pixels of RGBA
// float are 64 GiB).
constexpr int kMaxImageSide = 65536;

[[noreturn]] void fail(const JsonValue& at, const std::string& message) {
  throw SceneError(at.where(), message);
}

std::string quote_name(std::string_view name) { return std::string("'").append(name).append("'"); }

// A number with a range check; `rule` reads like "must be > 0".
template <typename Valid>
double checked_number(const JsonValue& value, std::string_view name, const Valid& valid,
                      const char* rule) {
  const double v = json_number(value, name);
  if (!valid(v)) fail(value, quote_name(name) + " " + rule + ", found " + value.number_text());
  return v;
}

template <typename Valid>
double optional_number(const JsonObjectReader& reader, std::string_view key, double fallback,
                       const Valid& valid, const char* rule) {
  const JsonValue* v = reader.find(key);
  return v ? checked_number(*v, key, valid, rule) : fallback;
}

template <typename Valid>
int optional_int(const JsonObjectReader& reader, std::string_view key, int fallback,
                 const Valid& valid, const char* rule) {
  const JsonValue* v = reader.find(key);
  if (!v) return fallback;
  const int i = json_int(*v, key);
  if (!valid(i)) fail(*v, quote_name(key) + " " + rule + ", found " + v->number_text());
  return i;
}

// A name from an enum's table; anything else is an error listing the names.
template <typename Enum, size_t N>
Enum read_enum(const JsonValue& value, std::string_view key, const EnumNames<Enum, N>& names) {
  const std::string& name = json_string(value, key);
  const std::optional<Enum> found = names.find(name);
  if (!found) fail(value, names.unknown_message(name));
  return *found;
}

template <typename Enum, size_t N>
Enum optional_enum(const JsonObjectReader& reader, std::string_view key, Enum fallback,
                   const EnumNames<Enum, N>& names) {
  const JsonValue* v = reader.find(key);
  return v ? read_enum(*v, key, names) : fallback;
}

// A position the tracer can take: finite and within kMaxCoordinate.
Vec3 scene_point(const JsonValue& value, std::string_view name) {
  const Vec3 p = json_vec3(value, name);
  if (!in_scene_range(p))
    fail(value,
         quote_name(name) + " " + value.dump() + " is beyond the tracer's range (|x| <= 1e15)");
  return p;
}

const auto kPositive = [](double v) { return v > 0.0; };

std::string range_rule(double max) {
  std::ostringstream os;
  os << "must be in [0, " << max << "]";
  return os.str();
}

auto in_range(double max) {
  return [max](double v) { return v >= 0.0 && v <= max; };
}

// [r, g, b] with every component in [0, max].
Rgb bounded_rgb(const JsonValue& value, std::string_view name, double max) {
  const Rgb c = json_rgb(value, name);
  for (size_t i = 0; i < 3; ++i) {
    const JsonValue& component = value.items()[i];
    const double v = component.as_number();
    if (!(v >= 0.0 && v <= max))
      fail(component, quote_name(std::string(name) + "[" + std::to_string(i) + "]") + " " +
                          range_rule(max) + ", found " + component.number_text());
  }
  return c;
}

Rgb optional_rgb(const JsonObjectReader& reader, std::string_view key, Rgb fallback, double max) {
  const JsonValue* v = reader.find(key);
  return v ? bounded_rgb(*v, key, max) : fallback;
}

double optional_bounded(const JsonObjectReader& reader, std::string_view key, double fallback,
                        double max) {
  return optional_number(reader, key, fallback, in_range(max), range_rule(max).c_str());
}

void read_format(const JsonValue& root) {
  const JsonValue* format = root.find("format");
  if (!format) fail(root, "missing key 'format' in the scene (add \"format\": 1)");
  const int version = json_int(*format, "format");
  if (version != kFormatVersion)
    fail(*format, "unsupported scene format " + format->number_text() + " (this lmm reads format " +
                      std::to_string(kFormatVersion) + ")");
}

Camera read_camera(const JsonValue& value) {
  const JsonObjectReader reader(value, "camera", {"eye", "look_at", "up", "fov", "resolution"});
  Camera camera;
  const JsonValue& eye = reader.require("eye");
  const JsonValue& look_at = reader.require("look_at");
  camera.eye = scene_point(eye, "eye");
  camera.look_at = scene_point(look_at, "look_at");
  const JsonValue* up = reader.find("up");
  if (up) camera.up = json_vec3(*up, "up");
  camera.vertical_fov_degrees = optional_number(
      reader, "fov", camera.vertical_fov_degrees, [](double v) { return v > 0.0 && v < 180.0; },
      "must be in (0, 180) degrees");
  if (const JsonValue* resolution = reader.find("resolution")) {
    if (!resolution->is_array() || resolution->size() != 2)
      fail(*resolution,
           "expected [width, height] for 'resolution', found " + resolution->describe());
    int size[2];
    for (size_t i = 0; i < 2; ++i) {
      const JsonValue& v = resolution->items()[i];
      size[i] = json_int(v, i == 0 ? "resolution[0]" : "resolution[1]");
      if (size[i] <= 0 || size[i] > kMaxImageSide)
        fail(v, std::string(i == 0 ? "the width" : "the height") +
                    " in 'resolution' must be in [1, " + std::to_string(kMaxImageSide) +
                    "], found " + resolution->dump());
    }
    camera.width = size[0];
    camera.height = size[1];
  }
  const Vec3 view = camera.look_at - camera.eye;
  if (length(view) == 0.0)
    fail(look_at, "'look_at' equals 'eye' " + eye.dump() + ": the view direction is undefined");
  if (!(length(cross(view, camera.up)) > 1e-9 * length(view) * length(camera.up))) {
    if (up) fail(*up, "'up' " + up->dump() + " is parallel to the view direction (look_at - eye)");
    fail(value,
         "the default 'up' [0, 1, 0] is parallel to the view direction (look_at - eye); "
         "give the camera an 'up'");
  }
  return camera;
}

Rgb read_intensity(const JsonObjectReader& reader, Rgb fallback) {
  const JsonValue* intensity = reader.find("intensity");
  if (!intensity) return fallback;
  if (intensity->is_number())
    return Rgb(checked_number(*intensity, "intensity", in_range(kMaxRadiant),
                              range_rule(kMaxRadiant).c_str()));
  if (intensity->is_array()) return bounded_rgb(*intensity, "intensity", kMaxRadiant);
  fail(*intensity,
       "expected a number or [r, g, b] for 'intensity', found " + intensity->describe());
}

// A direction of the array's plane: finite and not zero.
Vec3 nonzero_vector(const JsonValue& value, std::string_view name) {
  const Vec3 d = json_vec3(value, name);
  if (!is_finite(d) || !(length(d) > 0.0) || !in_scene_range(d))
    fail(value, quote_name(name) + " must be a finite, nonzero vector, found " + value.dump());
  return d;
}

void read_light_array(const JsonObjectReader& reader, Falloff default_falloff,
                      std::vector<PointLight>& lights) {
  LightArray a;
  const JsonValue& shape = reader.require("shape");
  const std::string& shape_name = json_string(shape, "shape");
  a.centre = scene_point(reader.require("centre"), "centre");
  if (shape_name == "rectangle") {
    if (reader.find("normal") || reader.find("radius"))
      fail(reader.object(), "a rectangle light_array takes 'edges', not 'normal' or 'radius'");
    const JsonValue& edges = reader.require("edges");
    if (!edges.is_array() || edges.size() != 2)
      fail(edges, "expected two edge vectors [[x, y, z], [x, y, z]] for 'edges', found " +
                      edges.describe());
    a.u = nonzero_vector(edges.items()[0], "edges[0]");
    a.v = nonzero_vector(edges.items()[1], "edges[1]");
    if (!(length(cross(a.u, a.v)) > 1e-9 * length(a.u) * length(a.v)))
      fail(edges, "the two 'edges' " + edges.dump() + " are parallel: they span no rectangle");
  } else if (shape_name == "disc") {
    a.shape = LightArray::Shape::Disc;
    if (reader.find("edges"))
      fail(reader.object(), "a disc light_array takes 'normal' and 'radius', not 'edges'");
    const Vec3 n = normalize(nonzero_vector(reader.require("normal"), "normal"));
    const double radius =
        checked_number(reader.require("radius"), "radius", kPositive, "must be > 0");
    const Vec3 helper = std::abs(n.x) < 0.9 ? Vec3{1, 0, 0} : Vec3{0, 1, 0};
    a.u = normalize(cross(helper, n)) * radius;
    a.v = cross(n, normalize(a.u)) * radius;
  } else {
    fail(shape, "unknown light_array shape '" + shape_name + "': expected 'rectangle' or 'disc'");
  }
  const JsonValue& count = reader.require("count");
  if (!count.is_array() || count.size() != 2)
    fail(count, "expected [n, m] for 'count', found " + count.describe());
  for (size_t i = 0; i < 2; ++i) {
    a.count[i] = json_int(count.items()[i], i == 0 ? "count[0]" : "count[1]");
    if (a.count[i] < 1 || a.count[i] > kMaxLightArrayLights)
      fail(count.items()[i], "'count' entries must be in [1, " +
                                 std::to_string(kMaxLightArrayLights) + "], found " + count.dump());
  }
  if (int64_t(a.count[0]) * a.count[1] > kMaxLightArrayLights)
    fail(count, "a light_array has at most " + std::to_string(kMaxLightArrayLights) +
                    " lights, found " + count.dump());
  a.total_intensity = read_intensity(reader, a.total_intensity);
  a.falloff = optional_enum(reader, "falloff", default_falloff, kFalloffNames);
  a.jitter = optional_number(reader, "jitter", 0.0, in_range(1.0), "must be in [0, 1]");
  a.seed = uint64_t(optional_int(
      reader, "seed", 0, [](int v) { return v >= 0; }, "must be >= 0"));
  for (const PointLight& light : expand_light_array(a)) lights.push_back(light);
}

// One entry of "lights": a point light, or a light_array expanded to its point lights. A light
// without its own "falloff" takes the scene's.
void read_light(const JsonValue& value, Falloff default_falloff, std::vector<PointLight>& lights) {
  const JsonValue* type = value.is_object() ? value.find("type") : nullptr;
  const std::string type_name = type ? json_string(*type, "type") : "point";
  if (type_name == "light_array") {
    read_light_array(JsonObjectReader(value, "light_array",
                                      {"type", "shape", "centre", "edges", "normal", "radius",
                                       "count", "intensity", "falloff", "jitter", "seed"}),
                     default_falloff, lights);
    return;
  }
  if (type_name != "point")
    fail(*type, "unknown light type '" + type_name + "': expected 'point' or 'light_array'");
  const JsonObjectReader reader(value, "light", {"type", "position", "intensity", "falloff"});
  PointLight light;
  light.position = scene_point(reader.require("position"), "position");
  light.intensity = read_intensity(reader, light.intensity);
  light.falloff = optional_enum(reader, "falloff", default_falloff, kFalloffNames);
  lights.push_back(light);
}

Material read_material(const JsonMember& member) {
  if (member.key.empty()) throw SceneError(member.key_where, "a material name must not be empty");
  const JsonObjectReader reader(member.value, "material " + json_quote(member.key),
                                {"colour", "kd", "ks", "exponent", "kr", "kt", "eta"});
  Material m;
  m.name = member.key;
  m.colour = optional_rgb(reader, "colour", m.colour, kMaxReflectance);
  m.kd = optional_bounded(reader, "kd", m.kd, kMaxReflectance);
  m.ks = optional_bounded(reader, "ks", m.ks, kMaxReflectance);
  m.exponent = optional_number(reader, "exponent", m.exponent, kPositive, "must be > 0");
  m.kr = optional_bounded(reader, "kr", m.kr, kMaxMirror);
  m.kt = optional_number(
      reader, "kt", m.kt, [](double v) { return v >= 0.0 && v <= 1.0; }, "must be in [0, 1]");
  m.eta = optional_number(
      reader, "eta", m.eta, [](double v) { return v >= kMinEta && v <= kMaxEta; },
      "must be in [0.001, 1000]");
  return m;
}

RenderSettings read_render(const JsonValue& value) {
  const JsonObjectReader reader(value, "render",
                                {"max_depth", "min_weight", "spp", "background", "ambient"});
  RenderSettings r;
  r.max_depth = optional_int(
      reader, "max_depth", r.max_depth, [](int v) { return v >= 1; }, "must be >= 1");
  r.min_weight = optional_number(
      reader, "min_weight", r.min_weight, [](double v) { return v >= 0.0 && v < 1.0; },
      "must be in [0, 1)");
  r.samples_per_pixel = optional_int(
      reader, "spp", r.samples_per_pixel, [](int v) { return v >= 1; }, "must be >= 1");
  r.background = optional_rgb(reader, "background", r.background, kMaxRadiant);
  r.ambient = optional_rgb(reader, "ambient", r.ambient, kMaxRadiant);
  return r;
}

LightMeshSettings read_light_mesh(const JsonValue& value, const std::string& base_dir) {
  const JsonObjectReader reader(
      value, "light_mesh",
      {"step", "radius_factor", "cache", "lattice_points", "directions", "weight"});
  LightMeshSettings s;
  if (const JsonValue* step = reader.find("step"); step && step->is_string()) {
    if (step->as_string() != "auto")
      fail(*step, "expected a number > 0 or \"auto\" for 'step', found " + step->describe());
    s.auto_step = true;
  } else {
    s.step = optional_number(reader, "step", s.step, kPositive, "must be > 0");
  }
  s.radius_factor = optional_number(
      reader, "radius_factor", s.radius_factor, [](double v) { return v >= kMinRadiusFactor; },
      "must be >= sqrt(3)/2 = 0.866 (a sphere of radius kl*h can then contain no lattice point)");
  s.radius_factor = optional_number(
      reader, "radius_factor", s.radius_factor, [](double v) { return v <= kMaxRadiusFactor; },
      "must be <= 8 (Psi's work per shaded point grows as kl^3: 2145 lattice points at 8)");
  if (const JsonValue* cache = reader.find("cache")) {
    const std::string& file = json_string(*cache, "cache");
    if (file.empty()) fail(*cache, "'cache' must name a file");
    s.cache = resolve_scene_path(base_dir, file);
  }
  s.lattice_points = optional_enum(reader, "lattice_points", s.lattice_points, kLatticePointsNames);
  s.directions = optional_enum(reader, "directions", s.directions, kLmmDirectionsNames);
  s.weight = optional_enum(reader, "weight", s.weight, kPsiWeightNames);
  return s;
}

RefractedPathSettings read_light_paths(const JsonValue& value) {
  const JsonObjectReader reader(value, "light_paths",
                                {"max_crossings", "path_grid", "exact_spheres", "max_seeds"});
  RefractedPathSettings s;
  s.max_crossings = optional_int(
      reader, "max_crossings", s.max_crossings, [](int v) { return v >= 1 && v <= 64; },
      "must be in [1, 64]");
  s.path_grid = optional_int(
      reader, "path_grid", s.path_grid, [](int v) { return v >= 2 && v <= 4096; },
      "must be in [2, 4096]");
  s.max_seeds = optional_int(
      reader, "max_seeds", s.max_seeds, [](int v) { return v >= 0 && v <= 1000000; },
      "must be in [0, 1000000]");
  if (const JsonValue* exact = reader.find("exact_spheres"))
    s.exact_spheres = json_bool(*exact, "exact_spheres");
  return s;
}

IntegratorSettings read_integrator(const JsonValue& value, const std::string& base_dir) {
  const JsonObjectReader reader(
      value, "integrator",
      {"method", "shadows", "caustic_weight", "light_samples", "light_paths", "light_mesh"});
  IntegratorSettings s;
  s.method = optional_enum(reader, "method", s.method, kRenderMethodNames);
  s.shadows = optional_enum(reader, "shadows", s.shadows, kShadowModeNames);
  s.caustic_weight = optional_enum(reader, "caustic_weight", s.caustic_weight, kCausticWeightNames);
  s.light_samples = optional_int(
      reader, "light_samples", 0, [](int v) { return v >= 0 && v <= kMaxLightSamples; },
      ("must be in [0, " + std::to_string(kMaxLightSamples) + "]").c_str());
  if (const JsonValue* paths = reader.find("light_paths")) s.paths = read_light_paths(*paths);
  if (const JsonValue* mesh = reader.find("light_mesh"))
    s.light_mesh = read_light_mesh(*mesh, base_dir);
  return s;
}

}  // namespace

Scene interpret_scene(const JsonValue& root, const std::string& file_name,
                      const std::string& base_dir, const SceneLoadOptions& options,
                      std::map<std::string, MeshModel>* preloaded) {
  if (!root.is_object()) fail(root, "expected an object for the scene, found " + root.describe());
  read_format(root);
  const JsonObjectReader reader(root, "the scene",
                                {"format", "name", "camera", "falloff", "lights", "materials",
                                 "shapes", "render", "integrator", "light_mesh"});
  Scene scene;
  scene.source_path = file_name;
  scene.name = fs::path(file_name).stem().string();
  if (const JsonValue* name = reader.find("name")) scene.name = json_string(*name, "name");
  scene.camera = read_camera(reader.require("camera"));
  const Falloff default_falloff =
      optional_enum(reader, "falloff", Falloff::InverseSquare, kFalloffNames);
  if (const JsonValue* lights = reader.find("lights"))
    for (const JsonValue& light : json_array(*lights, "lights").items())
      read_light(light, default_falloff, scene.lights);

  ShapeContext context;
  context.base_dir = base_dir;
  context.preloaded = preloaded;
  context.warn = options.on_warning;
  if (const JsonValue* materials = reader.find("materials")) {
    if (!materials->is_object())
      fail(*materials,
           "expected an object (name -> material) for 'materials', found " + materials->describe());
    for (const JsonMember& member : materials->members()) {
      // As in every other object, "comment" is a note, never a material (docs/scene-format.md).
      if (member.key == "comment") {
        json_string(member.value, "comment");
        continue;
      }
      scene.materials.push_back(read_material(member));
      context.material_names.push_back(member.key);
    }
  }
  if (const JsonValue* shapes = reader.find("shapes")) {
    const auto& items = json_array(*shapes, "shapes").items();
    ProgressReporter progress("load", items.size(), options.progress);
    for (const JsonValue& shape : items) {
      read_shape(shape, context, scene);
      progress.update(1);
    }
    progress.done();
  }
  if (const JsonValue* render = reader.find("render")) scene.render = read_render(*render);
  if (const JsonValue* light_mesh = reader.find("light_mesh"))
    fail(*light_mesh,
         "'light_mesh' belongs in the \"integrator\" block: write "
         "\"integrator\": {\"light_mesh\": " +
             light_mesh->dump() + "}");
  if (const JsonValue* integrator = reader.find("integrator"))
    scene.integrator = read_integrator(*integrator, base_dir);
  return scene;
}

Scene parse_scene(const std::string& json_text, const std::string& file_name,
                  const std::string& base_dir, const SceneLoadOptions& options) {
  JsonValue root = parse_json(json_text, file_name);
  for (const std::string& assignment : options.overrides) apply_json_override(root, assignment);
  return interpret_scene(root, file_name, base_dir, options);
}

Scene load_scene(const std::string& path, const SceneLoadOptions& options) {
  std::string ext = fs::path(path).extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  // A device or a pipe is no scene: /dev/zero would be read until memory runs out.
  std::error_code ec;
  const fs::file_status status = fs::status(path, ec);
  if (fs::exists(status) && !fs::is_regular_file(status))
    throw IoError("scene file '" + path + "' is not a regular file" +
                  (fs::is_directory(status) ? " (a directory)" : ""));
  if (is_mesh_file_extension(ext)) return load_model_scene(path, options);
  std::ifstream in(path, std::ios::binary);
  if (!in)
    throw IoError("cannot open scene file '" + path + "'" +
                  (fs::exists(status) ? "" : ": no such file"));
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw IoError("cannot read scene file '" + path + "'");
  const std::string dir = fs::path(path).parent_path().string();
  return parse_scene(text.str(), path, dir.empty() ? "." : dir, options);
}

}  // namespace lmm
