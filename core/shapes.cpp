#include "core/shapes.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <optional>

#include "core/shape_reading.h"

namespace lmm {

namespace fs = std::filesystem;

// ------------------------------------------------------------------------------ mesh building

TriangleMesh make_box(const Vec3& lo, const Vec3& hi) {
  TriangleMesh mesh;
  mesh.name = "box";
  // Vertex i has hi.x if bit 0 is set, hi.y for bit 1, hi.z for bit 2.
  for (int i = 0; i < 8; ++i)
    mesh.add_vertex({i & 1 ? hi.x : lo.x, i & 2 ? hi.y : lo.y, i & 4 ? hi.z : lo.z});
  // Each face as a quad a,b,c,d counter-clockwise from outside: -x, +x, -y, +y, -z, +z.
  static constexpr uint32_t kFaces[6][4] = {{0, 4, 6, 2}, {1, 3, 7, 5}, {0, 1, 5, 4},
                                            {2, 6, 7, 3}, {0, 2, 3, 1}, {4, 5, 7, 6}};
  for (const auto& f : kFaces)
    mesh.indices.insert(mesh.indices.end(), {f[0], f[1], f[2], f[0], f[2], f[3]});
  return mesh;
}

TriangleMesh make_quad(const Vec3& corner, const Vec3& edge1, const Vec3& edge2) {
  TriangleMesh mesh;
  mesh.name = "quad";
  for (const Vec3& p : {corner, corner + edge1, corner + edge1 + edge2, corner + edge2})
    mesh.add_vertex(p);
  mesh.indices = {0, 1, 2, 0, 2, 3};
  return mesh;
}

TriangleMesh make_uv_sphere(const Vec3& centre, double radius, int slices, int stacks) {
  TriangleMesh mesh;
  mesh.name = "sphere";
  auto add = [&](const Vec3& unit) { return mesh.add_vertex(centre + unit * radius, unit); };
  add({0, 1, 0});
  for (int j = 1; j < stacks; ++j) {
    const double phi = kPi * j / stacks;
    for (int i = 0; i < slices; ++i) {
      const double theta = 2.0 * kPi * i / slices;
      add({std::sin(phi) * std::cos(theta), std::cos(phi), std::sin(phi) * std::sin(theta)});
    }
  }
  const uint32_t south = add({0, -1, 0});
  const uint32_t S = static_cast<uint32_t>(slices);
  auto ring = [&](int j, uint32_t i) { return 1 + static_cast<uint32_t>(j - 1) * S + i % S; };
  for (uint32_t i = 0; i < S; ++i) {
    mesh.indices.insert(mesh.indices.end(), {0, ring(1, i + 1), ring(1, i)});
    for (int j = 1; j + 1 < stacks; ++j) {
      const uint32_t a = ring(j, i), b = ring(j, i + 1), c = ring(j + 1, i), d = ring(j + 1, i + 1);
      mesh.indices.insert(mesh.indices.end(), {a, b, c, b, d, c});
    }
    mesh.indices.insert(mesh.indices.end(), {ring(stacks - 1, i), ring(stacks - 1, i + 1), south});
  }
  return mesh;
}

void transform_mesh(TriangleMesh& mesh, const Transform& transform) {
  if (transform.is_identity()) return;
  for (size_t i = 0; i < mesh.vertex_count(); ++i)
    mesh.set_vertex(i, transform.point(mesh.vertex(static_cast<uint32_t>(i))));
  for (size_t i = 0; i + 2 < mesh.normals.size(); i += 3) {
    const Vec3 n = transform.normal({mesh.normals[i], mesh.normals[i + 1], mesh.normals[i + 2]});
    const double len = length(n);
    // A zero normal stays zero: the renderer then falls back to the facet normal.
    const Vec3 unit = len > 0.0 && std::isfinite(len) ? n / len : Vec3{};
    for (int k = 0; k < 3; ++k) mesh.normals[i + k] = static_cast<float>(unit[k]);
  }
  if (transform.flips_orientation())
    for (size_t t = 0; t + 2 < mesh.indices.size(); t += 3)
      std::swap(mesh.indices[t + 1], mesh.indices[t + 2]);
}

size_t remove_degenerate_triangles(TriangleMesh& mesh) {
  size_t kept = 0;
  const size_t count = mesh.triangle_count();
  for (size_t t = 0; t < count; ++t) {
    const uint32_t* tri = &mesh.indices[3 * t];
    const Vec3 p0 = mesh.vertex(tri[0]);
    const Vec3 n = cross(mesh.vertex(tri[1]) - p0, mesh.vertex(tri[2]) - p0);
    if (!(length_squared(n) > 0.0)) continue;  // zero, or NaN from a non-finite vertex
    if (kept != t) std::copy(tri, tri + 3, &mesh.indices[3 * kept]);
    ++kept;
  }
  mesh.indices.resize(3 * kept);
  return count - kept;
}

void flatten_instances(Scene& scene) {
  scene.meshes.reserve(scene.meshes.size() + scene.instances.size());
  for (const MeshInstance& instance : scene.instances) {
    TriangleMesh mesh = scene.prototypes[instance.prototype];
    mesh.name = instance.name;
    mesh.material = instance.material;
    mesh.where = instance.where;
    transform_mesh(mesh, instance.object_to_world);
    remove_degenerate_triangles(mesh);
    if (mesh.triangle_count() > 0) scene.meshes.push_back(std::move(mesh));
  }
  scene.instances.clear();
  scene.prototypes.clear();
}

std::string resolve_scene_path(const std::string& base_dir, const std::string& file) {
  const fs::path p(file);
  const fs::path full = p.is_absolute() ? p : fs::path(base_dir) / p;
  return full.lexically_normal().string();
}

// ---------------------------------------------------------------------------- shape reading

namespace shape_reading {

uint32_t material_index(const JsonValue& value, const ShapeContext& context) {
  const std::string& name = json_string(value, "material");
  const auto& names = context.material_names;
  const auto it = std::find(names.begin(), names.end(), name);
  if (it != names.end()) return static_cast<uint32_t>(it - names.begin());
  std::string message = "unknown material " + json_quote(name);
  const std::string suggestion = closest_match(name, std::span<const std::string>(names));
  if (!suggestion.empty()) {
    message += " (did you mean " + json_quote(suggestion) + "?)";
  } else if (names.empty()) {
    message += " (the scene defines no materials)";
  } else {
    message += " (the scene defines";
    for (const std::string& n : names) message.append(" ").append(json_quote(n));
    message += ")";
  }
  fail(value, message);
}

Transform optional_transform(const JsonObjectReader& reader) {
  const JsonValue* steps = reader.find("transform");
  return steps ? parse_transform(*steps) : Transform();
}

void check_finite(const TriangleMesh& mesh, const JsonValue& at, const std::string& what) {
  const std::span<const float> positions = mesh.positions();
  for (size_t i = 0; i < positions.size(); ++i) {
    if (!std::isfinite(positions[i]))
      fail(at, what + " has a non-finite vertex position (vertex " + std::to_string(i / 3) +
                   "; check the transform)");
    if (!in_scene_range(double(positions[i])))
      fail(at, what + " has a vertex beyond the tracer's range |x| <= 1e15 (vertex " +
                   std::to_string(i / 3) + ", coordinate " + std::to_string(positions[i]) + ")");
  }
}

}  // namespace shape_reading

namespace {

using namespace shape_reading;

constexpr std::string_view kShapeTypes[] = {"sphere", "box", "quad", "mesh", "instances"};

void read_sphere(const JsonObjectReader& reader, ShapeContext& context, Scene& scene) {
  Sphere sphere;
  const JsonValue& centre = reader.require("centre");
  sphere.centre = json_vec3(centre, "centre");
  const JsonValue& radius = reader.require("radius");
  sphere.radius = json_number(radius, "radius");
  if (!(sphere.radius > 0.0)) fail(radius, "'radius' must be > 0, found " + radius.number_text());
  // A sphere is traced in double but bounded in float for Embree: both must stay in range.
  auto check_range = [&](const JsonValue& at) {
    if (!in_scene_range(sphere.centre) || !in_scene_range(sphere.radius) ||
        !in_scene_range(std::abs(sphere.centre.x) + sphere.radius) ||
        !in_scene_range(std::abs(sphere.centre.y) + sphere.radius) ||
        !in_scene_range(std::abs(sphere.centre.z) + sphere.radius))
      fail(at, "the sphere reaches beyond the tracer's range |x| <= 1e15");
  };
  check_range(centre);
  sphere.material = material_index(reader.require("material"), context);
  sphere.where = reader.object().where();
  if (const JsonValue* steps = reader.find("transform")) {
    const Transform t = parse_transform(*steps);
    const std::optional<double> scale = t.similarity_scale();
    if (!scale)
      fail(*steps,
           "the transform of a sphere must be a similarity (rotation, uniform scale, "
           "translation): " +
               steps->dump() + " would make an ellipsoid");
    sphere.centre = t.point(sphere.centre);
    sphere.radius *= *scale;
    if (!is_finite(sphere.centre) || !std::isfinite(sphere.radius))
      fail(*steps, "the transformed sphere is not finite");
    check_range(*steps);
  }
  if (const JsonValue* tessellation = reader.find("tessellation")) {
    // A UV-sphere mesh with smooth normals instead of the analytic sphere: the same shape
    // through the triangle code paths (refraction by interpolated normals, for instance).
    if (!tessellation->is_array() || tessellation->items().size() != 2)
      fail(*tessellation, "'tessellation' must be [slices, stacks], found " +
                              tessellation->describe());
    const int slices = json_int(tessellation->items()[0], "slices");
    const int stacks = json_int(tessellation->items()[1], "stacks");
    if (slices < 3 || stacks < 2 || double(slices) * stacks > 5e7)
      fail(*tessellation, "'tessellation' needs slices >= 3 and stacks >= 2 (and at most 5e7 "
                          "quads), found " + tessellation->dump());
    TriangleMesh mesh = make_uv_sphere(sphere.centre, sphere.radius, slices, stacks);
    mesh.material = sphere.material;
    mesh.where = sphere.where;
    scene.meshes.push_back(std::move(mesh));
    return;
  }
  scene.spheres.push_back(sphere);
}

void read_box(const JsonObjectReader& reader, ShapeContext& context, Scene& scene) {
  const JsonValue& lo_value = reader.require("min");
  const JsonValue& hi_value = reader.require("max");
  const Vec3 lo = json_vec3(lo_value, "min"), hi = json_vec3(hi_value, "max");
  for (size_t axis = 0; axis < 3; ++axis) {
    if (lo[static_cast<int>(axis)] < hi[static_cast<int>(axis)]) continue;
    const std::string name(1, "xyz"[axis]);
    fail(hi_value.items()[axis],
         "degenerate box: max." + name + " = " + hi_value.items()[axis].number_text() +
             " is not greater than min." + name + " = " + lo_value.items()[axis].number_text());
  }
  TriangleMesh mesh = make_box(lo, hi);
  mesh.material = material_index(reader.require("material"), context);
  transform_mesh(mesh, optional_transform(reader));
  check_finite(mesh, reader.object(), "the box");
  mesh.where = reader.object().where();
  scene.meshes.push_back(std::move(mesh));
}

void read_quad(const JsonObjectReader& reader, ShapeContext& context, Scene& scene) {
  const Vec3 corner = json_vec3(reader.require("corner"), "corner");
  const JsonValue& e1_value = reader.require("edge1");
  const JsonValue& e2_value = reader.require("edge2");
  const Vec3 e1 = json_vec3(e1_value, "edge1"), e2 = json_vec3(e2_value, "edge2");
  if (length(e1) == 0.0) fail(e1_value, "degenerate quad: 'edge1' has zero length");
  if (length(e2) == 0.0) fail(e2_value, "degenerate quad: 'edge2' has zero length");
  // Relative test: the sine of the angle between the edges.
  if (length(cross(e1, e2)) <= 1e-12 * length(e1) * length(e2))
    fail(e2_value, "degenerate quad: 'edge1' " + e1_value.dump() + " and 'edge2' " +
                       e2_value.dump() + " are parallel");
  TriangleMesh mesh = make_quad(corner, e1, e2);
  mesh.material = material_index(reader.require("material"), context);
  transform_mesh(mesh, optional_transform(reader));
  check_finite(mesh, reader.object(), "the quad");
  mesh.where = reader.object().where();
  scene.meshes.push_back(std::move(mesh));
}

}  // namespace

void read_shape(const JsonValue& shape, ShapeContext& context, Scene& scene) {
  if (!shape.is_object()) fail(shape, "expected an object for a shape, found " + shape.describe());
  const JsonValue* type_value = shape.find("type");
  if (!type_value)
    fail(shape, "missing key 'type' in shape (sphere, box, quad, mesh or instances)");
  const std::string& type = json_string(*type_value, "type");
  const size_t first_mesh = scene.meshes.size(), first_instance = scene.instances.size();
  if (type == "sphere") {
    read_sphere(
        JsonObjectReader(shape, "sphere", {"type", "material", "transform", "centre", "radius",
                                            "tessellation"}),
        context, scene);
  } else if (type == "box") {
    read_box(
        JsonObjectReader(shape, "box", {"type", "name", "material", "transform", "min", "max"}),
        context, scene);
  } else if (type == "quad") {
    read_quad(
        JsonObjectReader(shape, "quad",
                         {"type", "name", "material", "transform", "corner", "edge1", "edge2"}),
        context, scene);
  } else if (type == "mesh") {
    read_mesh(JsonObjectReader(shape, "mesh",
                               {"type", "name", "material", "transform", "file", "smooth"}),
              context, scene);
  } else if (type == "instances") {
    read_instances(JsonObjectReader(shape, "instances",
                                    {"type", "name", "material", "transform", "transforms", "file",
                                     "smooth"}),
                   context, scene);
  } else {
    const std::string suggestion =
        closest_match(type, std::span<const std::string_view>(kShapeTypes));
    fail(*type_value, "unknown shape type " + json_quote(type) +
                          (suggestion.empty() ? " (expected sphere, box, quad, mesh or instances)"
                                              : " (did you mean " + json_quote(suggestion) + "?)"));
  }
  if (const JsonValue* name = shape.find("name")) {
    const std::string& n = json_string(*name, "name");
    for (size_t i = first_mesh; i < scene.meshes.size(); ++i) scene.meshes[i].name = n;
    for (size_t i = first_instance; i < scene.instances.size(); ++i) scene.instances[i].name = n;
  }
}

}  // namespace lmm
