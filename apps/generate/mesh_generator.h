#pragma once
// Procedural meshes for benchmark scenes, hitting a target triangle count (about 1e3 .. 1e7), and
// the scene files that render them (`lmm generate`). Output depends only on the arguments.

#include <array>
#include <string>
#include <vector>
#include <string_view>

#include "core/enum_names.h"
#include "core/json.h"
#include "core/mesh_io.h"
#include "core/scene.h"
#include "core/shapes.h"

namespace lmm {

inline constexpr size_t kMinGeneratedTriangles = 100;
inline constexpr size_t kMaxGeneratedTriangles = 100'000'000;

// An n x n grid of UV spheres (radius 1, centres 3 apart, 0.25 above the floor) standing on a
// floor quad at y = 0, all in one mesh with smooth normals (the floor's point up). n is chosen
// so that each sphere has about a thousand triangles. The triangle count is within a few percent
// of the target. Throws UsageError outside [kMinGeneratedTriangles, kMaxGeneratedTriangles].
TriangleMesh generate_sphere_field(size_t target_triangles);

// generate_sphere_field(target_triangles) taken apart: its spheres' tessellation, where they
// stand, and its floor, the parallelogram corner + s edge1 + t edge2.
struct SphereFieldLayout {
  int slices = 3, stacks = 2;
  double radius = 1.0;
  std::vector<Vec3> centres;
  Vec3 floor_corner, floor_edge1, floor_edge2;
};
SphereFieldLayout sphere_field_layout(size_t target_triangles);

// A 100 x 100 heightfield centred on the origin in the xz plane, heights from a deterministic
// smooth value noise (amplitude about 8), with smooth normals. Same limits as above.
TriangleMesh generate_terrain(size_t target_triangles);

// A close-up of few finely tessellated spheres: a 4 x 4 grid of UV spheres (radius 1, centres 2.2
// apart, 0.25 above the floor), each a sixteenth of the target, on a floor quad at y = 0 that
// reaches 100 radii out. Its scene (write_generated_scene) frames the spheres rather than the
// floor, close enough that they fill most of a 16:9 frame: the opposite of the sphere field's
// far view, with many pixels per lattice point. Above about 1e4 triangles the count is within a
// few percent of the target. Same limits as above.
TriangleMesh generate_closeup_spheres(size_t target_triangles);

enum class GeneratedKind { SphereField, Terrain, CloseUpSpheres };
inline constexpr EnumNames<GeneratedKind, 3> kGeneratedKindNames{
    "generated scene kind",
    {{{GeneratedKind::SphereField, "spheres"},
      {GeneratedKind::Terrain, "terrain"},
      {GeneratedKind::CloseUpSpheres, "closeup"}}}};

// "spheres", "terrain" or "closeup"; anything else is a UsageError listing them.
inline GeneratedKind parse_generated_kind(std::string_view name) {
  return kGeneratedKindNames.parse(name);
}
inline std::string_view generated_kind_name(GeneratedKind kind) {
  return kGeneratedKindNames.name(kind);
}
TriangleMesh generate_mesh(GeneratedKind kind, size_t target_triangles);

// A complete scene around one mesh file.
struct MeshSceneSpec {
  std::string name;
  std::string mesh_file;  // as written into the scene: relative to the scene file
  Bounds3 bounds;         // of the mesh: frames the camera and places the lights
  int light_count = 1;    // >= 1
  Material material;      // used by the mesh; material.name is its key
  // The camera's distance from the bounds' centre as a fraction of frame_bounds()': benchmark
  // scenes are flat (a floor or a terrain), so framing the whole bounding sphere would leave most
  // pixels on the background.
  double camera_pull_in = 0.6;
  // Non-empty: the mesh file is placed by one "instances" shape, translated to each of these,
  // and `floor` (corner, edge1, edge2) is a quad of the same material. `bounds` is then the
  // whole scene's.
  std::vector<Vec3> placements;
  std::array<Vec3, 3> floor{};
};

// The scene JSON for `spec`: the camera of frame_bounds() moved in by camera_pull_in,
// light_count lights on a circle above the scene (the first towards the camera) whose
// intensities sum to one key_light(), the material, the mesh, and a light-mesh step of 1/100 of
// the bounds' diagonal.
JsonValue mesh_scene_json(const MeshSceneSpec& spec);

// Writes a JSON tree, indented, with a final newline. Throws IoError.
void write_json_file(const std::string& path, const JsonValue& root);

struct GeneratedScene {
  std::string scene_path;
  std::string mesh_path;
  size_t triangles = 0;
};

// Generates a mesh and writes DIRECTORY/NAME.ply and DIRECTORY/NAME.json (creating the
// directory). An empty name becomes "<kind>_<target>", e.g. "terrain_1000000". `instanced`
// (sphere fields only, else UsageError): NAME.ply is one sphere and the scene places it by an
// "instances" shape, beside a floor quad; it renders as the scene written without `instanced`
// (triangles counts the rendered ones, NAME "<kind>_<target>_instanced" by default).
GeneratedScene write_generated_scene(const std::string& directory, GeneratedKind kind,
                                     size_t target_triangles, int light_count,
                                     std::string name = {}, bool instanced = false);

}  // namespace lmm
