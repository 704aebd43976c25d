// The shapes that name a mesh file: "mesh" (the file's triangles transformed into the scene) and
// "instances" (the file stored once as prototypes, placed by a list of transforms).

#include <algorithm>
#include <cctype>
#include <cfloat>
#include <cmath>
#include <filesystem>
#include <map>
#include <optional>

#include "core/gltf_loader.h"
#include "core/shape_reading.h"

namespace lmm::shape_reading {

namespace {

namespace fs = std::filesystem;

// The file a "mesh" or "instances" shape names, and how it asks for it to be read.
struct MeshFile {
  const JsonValue* file_value = nullptr;
  std::string file;  // as written in the scene
  std::string path;  // resolved against the scene's directory
  std::string ext;   // lower case, with the dot
  bool smooth = true;
  const JsonValue* material_value = nullptr;
};

MeshFile mesh_file_of(const JsonObjectReader& reader, const ShapeContext& context) {
  MeshFile f;
  f.file_value = &reader.require("file");
  f.file = json_string(*f.file_value, "file");
  f.path = resolve_scene_path(context.base_dir, f.file);
  f.ext = lowercase_extension(f.file);
  if (!is_mesh_file_extension(f.ext))
    fail(*f.file_value, "unsupported mesh file type '" + f.ext + "' in " + json_quote(f.file) +
                            " (expected .obj, .ply, .stl, .gltf or .glb)");
  f.material_value = reader.find("material");
  if ((f.ext == ".ply" || f.ext == ".stl") && !f.material_value)
    fail(reader.object(), "missing key 'material' in " + reader.context() +
                              " (only OBJ and glTF files carry their own materials)");
  if (const JsonValue* smooth = reader.find("smooth")) f.smooth = json_bool(*smooth, "smooth");
  return f;
}

// The file's parts, untransformed, each with material = its index into the model's materials,
// and without vertex normals unless the shape is smooth.
MeshModel load_model(const MeshFile& f, ShapeContext& context) {
  // A preloaded model is taken, not copied: a second shape naming the file reads it again.
  std::optional<MeshModel> preloaded;
  if (context.preloaded) {
    const auto it = context.preloaded->find(f.path);
    if (it != context.preloaded->end()) {
      preloaded = std::move(it->second);
      context.preloaded->erase(it);
    }
  }
  std::error_code ec;
  if (!preloaded && !fs::is_regular_file(f.path, ec))
    fail(*f.file_value,
         "mesh file " + json_quote(f.file) + " not found (looked for " + f.path + ")");

  MeshModel model;
  try {
    if (preloaded) {
      model = std::move(*preloaded);
    } else if (f.ext == ".ply") {
      model.meshes.push_back(load_ply(f.path));
    } else if (f.ext == ".stl") {
      model.meshes.push_back(load_stl(f.path));
    } else if (f.ext == ".gltf" || f.ext == ".glb") {
      model = load_gltf(f.path).model;
    } else {
      model = load_obj(f.path);
    }
  } catch (const SceneError& e) {
    throw SceneError(e.where(), e.message() + "\n" + f.file_value->where().to_string() +
                                    ": note: mesh file named here");
  }
  for (const std::string& w : model.warnings)
    if (context.warn) context.warn({f.path, 0, 0}, w);
  if (!f.smooth)
    for (TriangleMesh& mesh : model.meshes) mesh.normals.clear();
  return model;
}

// The scene material of each part: the shape's "material" for all, or else the file's own
// materials, which join the scene's list once per shape, in the order the parts use them.
std::vector<uint32_t> part_materials(const MeshFile& f, const ShapeContext& context,
                                     const std::vector<uint32_t>& file_material,
                                     const std::vector<Material>& file_materials,
                                     const std::vector<std::string>& missing_libraries,
                                     Scene& scene) {
  if (f.material_value)
    return std::vector<uint32_t>(file_material.size(), material_index(*f.material_value, context));
  if (!missing_libraries.empty())
    fail(*f.file_value, "material library " + json_quote(missing_libraries.front()) + " of " +
                            json_quote(f.file) + " not found; give the mesh a 'material'");
  std::map<uint32_t, uint32_t> scene_material_of;
  std::vector<uint32_t> out;
  for (uint32_t m : file_material) {
    const auto [it, inserted] = scene_material_of.try_emplace(m, 0);
    if (inserted) {
      it->second = static_cast<uint32_t>(scene.materials.size());
      scene.materials.push_back(file_materials[m]);
    }
    out.push_back(it->second);
  }
  return out;
}

// Drops zero-area triangles of every part (warning how many); no triangle left is an error.
void drop_degenerate(std::vector<TriangleMesh>& parts, const MeshFile& f,
                     const ShapeContext& context) {
  size_t triangles = 0, dropped = 0;
  for (TriangleMesh& mesh : parts) {
    triangles += mesh.triangle_count();
    dropped += remove_degenerate_triangles(mesh);
  }
  if (triangles == dropped)
    fail(*f.file_value,
         "mesh " + json_quote(f.file) + " has no triangles of non-zero area" +
             (dropped ? " (" + std::to_string(dropped) + " degenerate triangles dropped)"
                      : std::string(" (the file has no faces)")));
  if (dropped && context.warn)
    context.warn(f.file_value->where(), "dropped " + std::to_string(dropped) +
                                            " zero-area triangles of " + std::to_string(triangles) +
                                            " in mesh " + json_quote(f.file));
}

// The prototypes of the file, read (and stored in the scene) by the first shape naming it.
const LoadedPrototypes& prototypes_of(const MeshFile& f, ShapeContext& context, Scene& scene) {
  const std::string key = f.path + (f.smooth ? "\n1" : "\n0");
  if (const auto it = context.prototypes.find(key); it != context.prototypes.end())
    return it->second;
  MeshModel model = load_model(f, context);
  // Before the degenerate triangles go: a triangle with a NaN or infinite corner has no finite
  // area, so it was dropped as degenerate (and the file accepted) instead of reported. In object
  // space: a NaN here would also vanish from the bounds the placements are checked by.
  for (const TriangleMesh& mesh : model.meshes)
    check_finite(mesh, *f.file_value, "mesh " + json_quote(f.file));
  // Zero area is judged in object space: a transform that flattens a triangle of non-zero area
  // is singular, and singular transforms are refused.
  drop_degenerate(model.meshes, f, context);
  LoadedPrototypes loaded;
  loaded.first = static_cast<uint32_t>(scene.prototypes.size());
  loaded.materials = std::move(model.materials);
  loaded.missing_material_libraries = std::move(model.missing_material_libraries);
  std::vector<int64_t> kept(model.meshes.size(), -1);  // part -> offset from `first`
  for (size_t i = 0; i < model.meshes.size(); ++i) {
    TriangleMesh& mesh = model.meshes[i];
    if (mesh.triangle_count() == 0) continue;
    kept[i] = int64_t(loaded.file_material.size());
    loaded.file_material.push_back(mesh.material);
    mesh.material = 0;  // unused: each instance has its own
    scene.prototypes.push_back(std::move(mesh));
  }
  for (const MeshModel::Placement& p : model.placements)
    if (kept[p.part] >= 0) loaded.placements.push_back({uint32_t(kept[p.part]), p.object_to_world});
  return context.prototypes.emplace(key, std::move(loaded)).first->second;
}

// An instance's transform, errors at `steps`. Embree applies it in single precision, so it must
// be finite and invertible there, and must keep the prototype's bounds finite.
const Transform& check_placement(const Transform& t, const JsonValue& steps,
                                 const Bounds3& object_bounds) {
  auto in_float_range = [](double x) { return std::abs(x) <= FLT_MAX; };  // false for NaN
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 4; ++c)
      if (!in_float_range(t.m(r, c)))
        fail(steps, "the transform is not finite in single precision (row " + std::to_string(r) +
                        ", column " + std::to_string(c) + ")");
  const double det = t.determinant();
  if (!(std::abs(det) >= FLT_MIN) || !in_float_range(det))
    fail(steps, "the transform is singular or not finite in single precision (determinant " +
                    std::to_string(det) + ")");
  for (int corner = 0; corner < 8; ++corner) {
    const Vec3 p{corner & 1 ? object_bounds.hi.x : object_bounds.lo.x,
                 corner & 2 ? object_bounds.hi.y : object_bounds.lo.y,
                 corner & 4 ? object_bounds.hi.z : object_bounds.lo.z};
    const Vec3 q = t.point(p);
    if (!in_scene_range(q))
      fail(steps, "the transform moves the mesh beyond the tracer's range |x| <= 1e15");
  }
  return t;
}

// The placement of one "transforms" entry after the shape's "transform".
Transform read_placement(const JsonValue& steps, const Transform& outer,
                         const Bounds3& object_bounds) {
  return check_placement(outer * parse_transform(steps), steps, object_bounds);
}

Bounds3 mesh_bounds(const TriangleMesh& mesh) {
  Bounds3 b;
  for (uint32_t v = 0; v < mesh.vertex_count(); ++v) b.extend(mesh.vertex(v));
  return b;
}

// A glTF's placed parts for a "mesh" shape: a part placed once is transformed into the scene's
// meshes, a part placed by several nodes is stored once and instanced.
void read_placed_mesh(const JsonObjectReader& reader, const MeshFile& f, MeshModel& model,
                      const std::vector<uint32_t>& materials, const Transform& transform,
                      ShapeContext& context, Scene& scene) {
  std::vector<size_t> uses(model.meshes.size(), 0);
  for (const MeshModel::Placement& p : model.placements) ++uses[p.part];
  // Singles first (world space), then the shared parts (object space), so that the degenerate
  // triangles of both are counted in one report.
  std::vector<TriangleMesh> parts;
  std::vector<size_t> shared_part;  // part index of each shared mesh
  for (const MeshModel::Placement& p : model.placements) {
    if (uses[p.part] != 1) continue;
    TriangleMesh mesh = std::move(model.meshes[p.part]);
    mesh.material = materials[p.part];
    transform_mesh(mesh, transform * p.object_to_world);
    check_finite(mesh, *f.file_value, "mesh " + json_quote(f.file));
    mesh.where = reader.object().where();
    parts.push_back(std::move(mesh));
  }
  const size_t singles = parts.size();
  for (size_t part = 0; part < model.meshes.size(); ++part) {
    if (uses[part] < 2) continue;
    check_finite(model.meshes[part], *f.file_value, "mesh " + json_quote(f.file));
    parts.push_back(std::move(model.meshes[part]));
    shared_part.push_back(part);
  }
  drop_degenerate(parts, f, context);
  for (size_t i = 0; i < singles; ++i)
    if (parts[i].triangle_count() > 0) scene.meshes.push_back(std::move(parts[i]));
  std::vector<int64_t> prototype_of(model.meshes.size(), -1);
  for (size_t i = singles; i < parts.size(); ++i) {
    if (parts[i].triangle_count() == 0) continue;
    prototype_of[shared_part[i - singles]] = int64_t(scene.prototypes.size());
    parts[i].material = 0;  // unused: each instance has its own
    scene.prototypes.push_back(std::move(parts[i]));
  }
  for (const MeshModel::Placement& p : model.placements) {
    if (prototype_of[p.part] < 0) continue;
    MeshInstance instance;
    instance.prototype = uint32_t(prototype_of[p.part]);
    instance.name = scene.prototypes[instance.prototype].name;
    instance.material = materials[p.part];
    instance.object_to_world = check_placement(transform * p.object_to_world, reader.object(),
                                               mesh_bounds(scene.prototypes[instance.prototype]));
    instance.where = reader.object().where();
    scene.instances.push_back(std::move(instance));
  }
}

}  // namespace

void read_mesh(const JsonObjectReader& reader, ShapeContext& context, Scene& scene) {
  const MeshFile f = mesh_file_of(reader, context);
  const Transform transform = optional_transform(reader);
  // The material is checked before the file is read: a misspelt name fails fast.
  if (f.material_value) material_index(*f.material_value, context);
  MeshModel model = load_model(f, context);
  std::vector<uint32_t> file_material;
  for (const TriangleMesh& mesh : model.meshes) file_material.push_back(mesh.material);
  const std::vector<uint32_t> materials = part_materials(f, context, file_material, model.materials,
                                                         model.missing_material_libraries, scene);
  if (!model.placements.empty()) {
    read_placed_mesh(reader, f, model, materials, transform, context, scene);
    return;
  }
  for (size_t i = 0; i < model.meshes.size(); ++i) {
    TriangleMesh& mesh = model.meshes[i];
    mesh.material = materials[i];
    transform_mesh(mesh, transform);
    check_finite(mesh, *f.file_value, "mesh " + json_quote(f.file));
    mesh.where = reader.object().where();
  }
  drop_degenerate(model.meshes, f, context);
  for (TriangleMesh& mesh : model.meshes)
    if (mesh.triangle_count() > 0) scene.meshes.push_back(std::move(mesh));
}

void read_instances(const JsonObjectReader& reader, ShapeContext& context, Scene& scene) {
  const MeshFile f = mesh_file_of(reader, context);
  const Transform outer = optional_transform(reader);
  const JsonValue& transforms = reader.require("transforms");
  json_array(transforms, "transforms");
  if (transforms.items().empty())
    fail(transforms,
         "'transforms' must list at least one placement (a list of transform "
         "steps each), found []");
  if (f.material_value) material_index(*f.material_value, context);
  const LoadedPrototypes& loaded = prototypes_of(f, context, scene);
  const std::vector<uint32_t> materials = part_materials(
      f, context, loaded.file_material, loaded.materials, loaded.missing_material_libraries, scene);
  // Each part once, untransformed, unless the file places its parts itself (glTF nodes).
  std::vector<MeshModel::Placement> file_placements = loaded.placements;
  if (file_placements.empty())
    for (uint32_t p = 0; p < loaded.file_material.size(); ++p) file_placements.push_back({p, {}});
  Bounds3 object_bounds;
  for (const MeshModel::Placement& p : file_placements) {
    const TriangleMesh& mesh = scene.prototypes[loaded.first + p.part];
    for (uint32_t v = 0; v < mesh.vertex_count(); ++v)
      object_bounds.extend(p.object_to_world.point(mesh.vertex(v)));
  }
  for (const JsonValue& steps : transforms.items()) {
    const Transform placement = read_placement(steps, outer, object_bounds);
    for (const MeshModel::Placement& p : file_placements) {
      MeshInstance instance;
      instance.prototype = loaded.first + p.part;
      instance.name = scene.prototypes[instance.prototype].name;
      instance.material = materials[p.part];
      instance.object_to_world =
          p.object_to_world.is_identity()
              ? placement
              : check_placement(placement * p.object_to_world, steps,
                                mesh_bounds(scene.prototypes[instance.prototype]));
      instance.where = steps.where();
      scene.instances.push_back(std::move(instance));
    }
  }
}

}  // namespace lmm::shape_reading
