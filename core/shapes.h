#pragma once
// Scene shapes as triangle meshes (boxes and quads become triangles here), mesh transforms, and
// the reading of the scene format's "shapes" entries.

#include <functional>
#include <map>
#include <string>
#include <vector>

#include "core/json.h"
#include "core/mesh_io.h"
#include "core/scene.h"
#include "core/transform.h"

namespace lmm {

// An axis-aligned box as 8 vertices and 12 triangles, counter-clockwise seen from outside (so
// (v1-v0)x(v2-v0) points out of the box). No vertex normals: the faces are flat.
// Requires lo < hi on every axis.
TriangleMesh make_box(const Vec3& lo, const Vec3& hi);

// The parallelogram corner + s*edge1 + t*edge2, s,t in [0,1], as the triangles (0,1,2), (0,2,3)
// of corner, corner+edge1, corner+edge1+edge2, corner+edge2: both have normal edge1 x edge2.
TriangleMesh make_quad(const Vec3& corner, const Vec3& edge1, const Vec3& edge2);

// A UV sphere of `slices` (>= 3) around the y axis and `stacks` (>= 2) from pole to pole:
// 2 * slices * (stacks - 1) triangles, counter-clockwise from outside, with smooth unit normals.
TriangleMesh make_uv_sphere(const Vec3& centre, double radius, int slices, int stacks);

// Applies an invertible transform to positions and (inverse-transposed, renormalised) vertex
// normals. A mirroring transform also reverses each triangle's winding, so a surface that faced
// out still faces out.
void transform_mesh(TriangleMesh& mesh, const Transform& transform);

// Removes triangles of zero area (as computed from the stored float positions, which is what the
// ray tracer sees) and returns how many were removed. Vertices are left as they are.
size_t remove_degenerate_triangles(TriangleMesh& mesh);

// Replaces every instance by a transformed copy of its prototype, appended to Scene::meshes
// (with the instance's name, material and location; zero-area triangles dropped, as the loader
// drops a transformed mesh's), and removes the prototypes: the scene as it would be without
// instancing, for comparisons of memory, time and images.
void flatten_instances(Scene& scene);

// A path from a scene file made absolute against the scene's directory, lexically normalised.
std::string resolve_scene_path(const std::string& base_dir, const std::string& file);

using WarningHandler = std::function<void(const SourceLocation& where, const std::string& message)>;

// The prototypes an "instances" shape read from a file, for later shapes naming the same file.
struct LoadedPrototypes {
  uint32_t first = 0;                  // the file's first part in Scene::prototypes
  std::vector<uint32_t> file_material;  // per part: index into `materials`
  std::vector<Material> materials;      // the file's own (MTL) materials
  std::vector<std::string> missing_material_libraries;
  // A glTF's node placements of its parts (part = offset from `first`); empty: each part once,
  // untransformed.
  std::vector<MeshModel::Placement> placements;
};

// What reading shapes needs from the rest of the scene.
struct ShapeContext {
  std::string base_dir;
  std::vector<std::string> material_names;  // the scene's materials; index = Scene::materials index
  std::map<std::string, MeshModel>* preloaded =
      nullptr;  // OBJ models read already, by resolved path
  WarningHandler warn;
  // By resolved path and "smooth": a file placed by several "instances" shapes (in other
  // materials, say) is stored once.
  std::map<std::string, LoadedPrototypes> prototypes;
};

// Reads one entry of "shapes" into the scene: spheres into Scene::spheres, "instances" into
// Scene::prototypes (each file once) and Scene::instances, everything else into Scene::meshes.
// MTL materials of OBJ meshes without "material" are appended to Scene::materials.
void read_shape(const JsonValue& shape, ShapeContext& context, Scene& scene);

}  // namespace lmm
