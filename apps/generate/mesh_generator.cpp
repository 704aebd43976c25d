#include "apps/generate/mesh_generator.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "core/hash.h"
#include "core/model_stage.h"
#include "core/shapes.h"

namespace lmm {

namespace fs = std::filesystem;

namespace {

void check_target(size_t target) {
  if (target < kMinGeneratedTriangles || target > kMaxGeneratedTriangles)
    throw UsageError("the triangle count must be in [" + std::to_string(kMinGeneratedTriangles) +
                     ", " + std::to_string(kMaxGeneratedTriangles) + "], found " +
                     std::to_string(target));
}

// Appends `part` to `into`, offsetting its indices.
void append_mesh(TriangleMesh& into, const TriangleMesh& part) {
  const uint32_t base = static_cast<uint32_t>(into.vertex_count());
  for (uint32_t v = 0; v < part.vertex_count(); ++v) into.add_vertex(part.vertex(v));
  into.normals.insert(into.normals.end(), part.normals.begin(), part.normals.end());
  for (const uint32_t i : part.indices) into.indices.push_back(base + i);
}

double lattice_value(int64_t ix, int64_t iz, uint64_t octave) {
  // splitmix64 is the same on every platform, so a generated terrain is too.
  const uint64_t h = splitmix64(static_cast<uint64_t>(ix) * 0x100000001B3ull ^
                                splitmix64(static_cast<uint64_t>(iz) + (octave << 40)));
  return static_cast<double>(h >> 11) * (1.0 / 9007199254740992.0);  // [0, 1)
}

// Value noise with a quintic fade: C2-smooth, so the shading normals are smooth too.
double value_noise(double x, double z, uint64_t octave) {
  const double fx = std::floor(x), fz = std::floor(z);
  const auto ix = static_cast<int64_t>(fx), iz = static_cast<int64_t>(fz);
  auto fade = [](double t) { return t * t * t * (t * (t * 6.0 - 15.0) + 10.0); };
  const double u = fade(x - fx), w = fade(z - fz);
  const double a = lattice_value(ix, iz, octave), b = lattice_value(ix + 1, iz, octave);
  const double c = lattice_value(ix, iz + 1, octave), d = lattice_value(ix + 1, iz + 1, octave);
  return (a + (b - a) * u) * (1.0 - w) + (c + (d - c) * u) * w;
}

constexpr double kTerrainSize = 100.0;
constexpr double kTerrainAmplitude = 8.0;

double terrain_height(double x, double z) {
  double sum = 0.0, amplitude = 1.0, frequency = 1.0 / 25.0;
  for (uint64_t octave = 0; octave < 5; ++octave) {
    sum += amplitude * (value_noise(x * frequency, z * frequency, octave) - 0.5);
    amplitude *= 0.5;
    frequency *= 2.0;
  }
  return kTerrainAmplitude * sum;
}

// `v` with at most `decimals` decimals, written without trailing zeros.
JsonValue tidy_number(double v, int decimals, const SourceLocation& where) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  std::string text = buf;
  if (text.find('.') != std::string::npos) {
    while (text.back() == '0') text.pop_back();
    if (text.back() == '.') text.pop_back();
  }
  if (text == "-0") text = "0";
  return JsonValue::make_number(std::strtod(text.c_str(), nullptr), where, text);
}

}  // namespace

namespace {

constexpr double kSphereRadius = 1.0, kSphereGap = 0.25;

// An n x n grid of UV spheres, each of about `budget` triangles, centres `spacing` apart and
// kSphereGap above a square floor of half-width floor_half at y = 0.
SphereFieldLayout sphere_grid_layout(int n, double budget, double spacing, double floor_half) {
  // Per sphere 2 S (T - 1) triangles; S about 2 T keeps the quads square-ish, then S absorbs the
  // rounding of T.
  SphereFieldLayout layout;
  layout.stacks =
      std::max(3, static_cast<int>(std::lround((1.0 + std::sqrt(1.0 + budget)) / 2.0)));
  layout.slices =
      std::max(3, static_cast<int>(std::lround(budget / (2.0 * (layout.stacks - 1)))));
  layout.radius = kSphereRadius;
  const double half = 0.5 * (n - 1) * spacing;
  for (int row = 0; row < n; ++row)
    for (int col = 0; col < n; ++col)
      layout.centres.push_back(
          {col * spacing - half, kSphereRadius + kSphereGap, row * spacing - half});
  layout.floor_corner = {-floor_half, 0, -floor_half};
  layout.floor_edge1 = {0, 0, 2 * floor_half};  // edge1 x edge2 = +y
  layout.floor_edge2 = {2 * floor_half, 0, 0};
  return layout;
}

// The layout's spheres and floor as one mesh (the floor's four vertices last).
TriangleMesh mesh_of(const SphereFieldLayout& layout, const char* name) {
  TriangleMesh field;
  field.name = name;
  const size_t per_sphere =
      2 * static_cast<size_t>(layout.slices) * static_cast<size_t>(layout.stacks - 1);
  field.indices.reserve(3 * (per_sphere * layout.centres.size() + 2));
  for (const Vec3& centre : layout.centres)
    append_mesh(field, make_uv_sphere(centre, layout.radius, layout.slices, layout.stacks));
  TriangleMesh floor;
  const Vec3 c = layout.floor_corner, e1 = layout.floor_edge1, e2 = layout.floor_edge2;
  for (const Vec3& p : {c, c + e1, c + e1 + e2, c + e2}) floor.add_vertex(p, {0, 1, 0});
  floor.indices = {0, 1, 2, 0, 2, 3};  // normal (+z) x (+x) = +y
  append_mesh(field, floor);
  return field;
}

constexpr int kCloseUpGrid = 4;
constexpr double kCloseUpSpacing = 2.2;
// The camera's distance as a fraction of frame_bounds()' for the spheres: the closest at which
// all 16 centres stay in a 16:9 frame, where the spheres cover about 65 % of it (the rest is the
// floor between them; tests/core/mesh_generator_test.cpp measures both).
constexpr double kCloseUpCameraPullIn = 0.44;

}  // namespace

SphereFieldLayout sphere_field_layout(size_t target_triangles) {
  check_target(target_triangles);
  const double target = static_cast<double>(target_triangles);
  const int n = std::max(1, static_cast<int>(std::lround(std::sqrt(target / 1000.0))));
  constexpr double kSpacing = 3.0;
  const double half = 0.5 * (n - 1) * kSpacing;
  return sphere_grid_layout(n, (target - 2.0) / (static_cast<double>(n) * n), kSpacing,
                            half + kSpacing);
}

TriangleMesh generate_sphere_field(size_t target_triangles) {
  return mesh_of(sphere_field_layout(target_triangles), "sphere_field");
}

TriangleMesh generate_closeup_spheres(size_t target_triangles) {
  check_target(target_triangles);
  const double target = static_cast<double>(target_triangles);
  // The floor reaches far past the spheres: seen from 25 degrees above the horizontal, the top of
  // the frame meets the ground tens of radii away, and background there would be a hole in it.
  return mesh_of(sphere_grid_layout(kCloseUpGrid, (target - 2.0) / (kCloseUpGrid * kCloseUpGrid),
                                    kCloseUpSpacing, 100.0),
                 "closeup_spheres");
}

TriangleMesh generate_terrain(size_t target_triangles) {
  check_target(target_triangles);
  const double cells = static_cast<double>(target_triangles) / 2.0;
  const size_t nx = std::max<size_t>(1, static_cast<size_t>(std::llround(std::sqrt(cells))));
  const size_t nz =
      std::max<size_t>(1, static_cast<size_t>(std::llround(cells / static_cast<double>(nx))));
  TriangleMesh mesh;
  mesh.name = "terrain";
  const size_t vertices = (nx + 1) * (nz + 1);
  mesh.reserve_vertices(vertices);
  mesh.normals.reserve(3 * vertices);
  const double dx = kTerrainSize / static_cast<double>(nx),
               dz = kTerrainSize / static_cast<double>(nz);
  const double eps = 0.5 * std::min(dx, dz);
  for (size_t j = 0; j <= nz; ++j) {
    for (size_t i = 0; i <= nx; ++i) {
      const double x = -0.5 * kTerrainSize + static_cast<double>(i) * dx;
      const double z = -0.5 * kTerrainSize + static_cast<double>(j) * dz;
      const double hx = (terrain_height(x + eps, z) - terrain_height(x - eps, z)) / (2.0 * eps);
      const double hz = (terrain_height(x, z + eps) - terrain_height(x, z - eps)) / (2.0 * eps);
      mesh.add_vertex({x, terrain_height(x, z), z}, normalize(Vec3{-hx, 1.0, -hz}));
    }
  }
  mesh.indices.reserve(6 * nx * nz);
  for (size_t j = 0; j < nz; ++j) {
    for (size_t i = 0; i < nx; ++i) {
      const auto v = [&](size_t a, size_t b) { return static_cast<uint32_t>(b * (nx + 1) + a); };
      const uint32_t a = v(i, j), b = v(i + 1, j), c = v(i, j + 1), d = v(i + 1, j + 1);
      mesh.indices.insert(mesh.indices.end(), {a, c, b, b, c, d});  // both face +y
    }
  }
  return mesh;
}

TriangleMesh generate_mesh(GeneratedKind kind, size_t target_triangles) {
  switch (kind) {
    case GeneratedKind::SphereField: return generate_sphere_field(target_triangles);
    case GeneratedKind::Terrain: return generate_terrain(target_triangles);
    case GeneratedKind::CloseUpSpheres: return generate_closeup_spheres(target_triangles);
  }
  return generate_sphere_field(target_triangles);
}

JsonValue mesh_scene_json(const MeshSceneSpec& spec) {
  if (spec.light_count < 1)
    throw UsageError("a generated scene needs at least one light, found " +
                     std::to_string(spec.light_count));
  const SourceLocation where{"<generated " + spec.name + ">", 0, 0};
  // People read these files: positions are rounded to a millionth of the scene's size rather than
  // written with 17 digits.
  const double extent = spec.bounds.extent() > 0.0 ? spec.bounds.extent() : 1.0;
  const int decimals = std::max(0, 6 - static_cast<int>(std::ceil(std::log10(extent))));
  auto number = [&](double v) { return tidy_number(v, decimals, where); };
  auto vec3 = [&](const Vec3& v) {
    JsonValue a = JsonValue::make_array(where);
    for (int i = 0; i < 3; ++i) a.append(number(v[i]));
    return a;
  };

  Camera camera = frame_bounds(spec.bounds);
  camera.eye = camera.look_at + (camera.eye - camera.look_at) * spec.camera_pull_in;
  const PointLight key = key_light(camera, spec.bounds, 1.0 / spec.light_count);
  const Vec3 centre = spec.bounds.centre();
  const Vec3 offset = key.position - centre;
  const double horizontal = std::hypot(offset.x, offset.z);

  JsonValue root = JsonValue::make_object(where);
  root.set("format", number(1), where);
  root.set("name", JsonValue::make_string(spec.name, where), where);
  root.set("camera", camera_json(camera, where, number), where);

  // The key light's position turned about the vertical axis through the centre, so every light
  // is as far from the scene as the key light and they share its intensity.
  JsonValue lights = JsonValue::make_array(where);
  const double start = std::atan2(offset.z, offset.x);
  for (int i = 0; i < spec.light_count; ++i) {
    const double angle = start + 2.0 * kPi * i / spec.light_count;
    const Vec3 p =
        centre + Vec3{horizontal * std::cos(angle), offset.y, horizontal * std::sin(angle)};
    JsonValue light = JsonValue::make_object(where);
    light.set("position", vec3(p), where);
    light.set("intensity", number(key.intensity.r), where);
    if (key.falloff == Falloff::None)
      light.set("falloff", JsonValue::make_string("none", where), where);
    lights.append(std::move(light));
  }
  root.set("lights", std::move(lights), where);

  const Material& m = spec.material;
  auto exact = [&](double v) { return JsonValue::make_number(v, where); };
  JsonValue material = JsonValue::make_object(where);
  material.set("colour", JsonValue::make_vec3({m.colour.r, m.colour.g, m.colour.b}, where), where);
  material.set("kd", exact(m.kd), where);
  material.set("ks", exact(m.ks), where);
  material.set("exponent", exact(m.exponent), where);
  material.set("kr", exact(m.kr), where);
  material.set("kt", exact(m.kt), where);
  material.set("eta", exact(m.eta), where);
  JsonValue materials = JsonValue::make_object(where);
  materials.set(m.name, std::move(material), where);
  root.set("materials", std::move(materials), where);

  JsonValue shapes = JsonValue::make_array(where);
  JsonValue shape = JsonValue::make_object(where);
  if (spec.placements.empty()) {
    shape.set("type", JsonValue::make_string("mesh", where), where);
  } else {
    JsonValue floor = JsonValue::make_object(where);
    floor.set("type", JsonValue::make_string("quad", where), where);
    floor.set("corner", vec3(spec.floor[0]), where);
    floor.set("edge1", vec3(spec.floor[1]), where);
    floor.set("edge2", vec3(spec.floor[2]), where);
    floor.set("material", JsonValue::make_string(m.name, where), where);
    shapes.append(std::move(floor));
    shape.set("type", JsonValue::make_string("instances", where), where);
  }
  shape.set("file", JsonValue::make_string(spec.mesh_file, where), where);
  shape.set("material", JsonValue::make_string(m.name, where), where);
  if (!spec.placements.empty()) {
    JsonValue transforms = JsonValue::make_array(where);
    for (const Vec3& t : spec.placements) {
      JsonValue step = JsonValue::make_object(where);
      step.set("translate", vec3(t), where);
      JsonValue steps = JsonValue::make_array(where);
      steps.append(std::move(step));
      transforms.append(std::move(steps));
    }
    shape.set("transforms", std::move(transforms), where);
  }
  shapes.append(std::move(shape));
  root.set("shapes", std::move(shapes), where);

  JsonValue light_mesh = JsonValue::make_object(where);
  const double step = spec.bounds.extent() / 100.0;
  light_mesh.set("step", number(step > 0.0 ? step : 0.15), where);
  light_mesh.set("radius_factor", JsonValue::make_number(1.5, where), where);
  JsonValue integrator = JsonValue::make_object(where);
  integrator.set("light_mesh", std::move(light_mesh), where);
  root.set("integrator", std::move(integrator), where);
  return root;
}

void write_json_file(const std::string& path, const JsonValue& root) {
  std::ofstream out(path, std::ios::binary);
  out << root.dump(2) << '\n';
  out.close();
  if (!out) throw IoError("cannot write '" + path + "'");
}

GeneratedScene write_generated_scene(const std::string& directory, GeneratedKind kind,
                                     size_t target_triangles, int light_count, std::string name,
                                     bool instanced) {
  if (instanced && kind != GeneratedKind::SphereField)
    throw UsageError("only sphere fields can be generated instanced, not " +
                     std::string(generated_kind_name(kind)));
  if (name.empty())
    name = std::string(generated_kind_name(kind)) + "_" + std::to_string(target_triangles) +
           (instanced ? "_instanced" : "");
  MeshSceneSpec spec;
  TriangleMesh mesh;
  size_t triangles = 0;
  if (instanced) {
    const SphereFieldLayout layout = sphere_field_layout(target_triangles);
    mesh = make_uv_sphere({0, 0, 0}, layout.radius, layout.slices, layout.stacks);
    spec.placements = layout.centres;
    spec.floor = {layout.floor_corner, layout.floor_edge1, layout.floor_edge2};
    triangles = mesh.triangle_count() * layout.centres.size() + 2;
    const Vec3 c = layout.floor_corner, e1 = layout.floor_edge1, e2 = layout.floor_edge2;
    for (const Vec3& p : {c, c + e1 + e2}) spec.bounds.extend(p);
    for (const Vec3& centre : layout.centres)
      spec.bounds.extend(centre + Vec3{layout.radius, layout.radius, layout.radius});
  } else {
    mesh = generate_mesh(kind, target_triangles);
    triangles = mesh.triangle_count();
    // The close-up frames its spheres alone; the floor (the last four vertices) reaches far past.
    const auto framed = static_cast<uint32_t>(
        kind == GeneratedKind::CloseUpSpheres ? mesh.vertex_count() - 4 : mesh.vertex_count());
    for (uint32_t i = 0; i < framed; ++i) spec.bounds.extend(mesh.vertex(i));
    if (kind == GeneratedKind::CloseUpSpheres) spec.camera_pull_in = kCloseUpCameraPullIn;
  }
  std::error_code ec;
  fs::create_directories(directory, ec);
  if (ec) throw IoError("cannot create directory '" + directory + "': " + ec.message());

  GeneratedScene out;
  out.mesh_path = (fs::path(directory) / (name + ".ply")).string();
  out.scene_path = (fs::path(directory) / (name + ".json")).string();
  out.triangles = triangles;
  write_ply_binary(out.mesh_path, mesh);

  spec.name = name;
  spec.mesh_file = name + ".ply";
  spec.light_count = light_count;
  spec.material.name = "white";
  write_json_file(out.scene_path, mesh_scene_json(spec));
  return out;
}

}  // namespace lmm
