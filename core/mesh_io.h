#pragma once
// Triangle meshes from and to files: PLY (ascii and binary, read by our own loader so that a
// million-triangle binary file loads in a few block reads), STL (ascii and binary, our own),
// Wavefront OBJ with its MTL materials (tinyobjloader) and glTF 2.0 (tinygltf, core/gltf_loader.h).
// Errors in a file are SceneErrors naming that file and, where the format has lines, the line
// (glTF: the JSON pointer of the offending value).

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <string>
#include <vector>

#include "core/scene.h"
#include "core/transform.h"

namespace lmm {

// A file's extension in lower case, with its dot ("" without one).
inline std::string lowercase_extension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return char(std::tolower(c)); });
  return ext;
}

// The mesh files scenes name and `lmm render` reads directly: .obj, .ply, .stl, .gltf, .glb.
inline bool is_mesh_file_extension(const std::string& ext) {
  return ext == ".obj" || ext == ".ply" || ext == ".stl" || ext == ".gltf" || ext == ".glb";
}

// Reads a PLY file: element "vertex" with x, y, z and optionally nx, ny, nz (any numeric type);
// element "face" with a list property "vertex_indices" (or "vertex_index") of an integer type.
// Polygons are triangulated as fans; faces with fewer than three corners are skipped; other
// properties and elements are skipped. Normals are kept only if all of nx, ny, nz exist.
// The mesh's name is the file stem and material 0; zero-area triangles are kept.
TriangleMesh load_ply(const std::string& path);
// The same from the file's bytes already in memory; `path` names it in errors and gives the
// mesh its name.
TriangleMesh parse_ply(std::string data, const std::string& path);

// A mesh file as parts: an OBJ split by material, a glTF's mesh primitives, a PLY's or STL's one
// mesh.
struct MeshModel {
  // Where a file's part goes in the scene (glTF nodes): the part's triangles transformed.
  struct Placement {
    uint32_t part = 0;  // index into `meshes`
    Transform object_to_world;
  };
  // One mesh per material used, in the order of `materials`; mesh.material indexes `materials`.
  // A mesh has vertex normals only when every face corner in it names one.
  std::vector<TriangleMesh> meshes;
  // The MTL materials in file order, then "default" (lmm's default Material) if faces use no
  // material or a name no library defines. Mapping from MTL:
  //   Kd -> kd = max(Kd), colour = Kd / max(Kd) (black Kd: kd = 0, colour white)
  //   Ks -> ks = max(Ks);  Ns -> exponent (when > 0);  Ni -> eta (when > 0)
  //   d < 1 -> kt = 1 - d; otherwise, with illum 4, 6, 7 or 9 (the transparent models),
  //   Tf -> kt = max(Tf);  illum 3, 5, 7 -> kr = ks.  Values are clamped to the scene ranges.
  std::vector<Material> materials;
  // mtllib files that could not be opened; their materials read as "default".
  std::vector<std::string> missing_material_libraries;
  // Things the file's reader noticed but could read past.
  std::vector<std::string> warnings;
  // Empty: every part once, untransformed (OBJ, PLY, STL). Otherwise each part as often as it is
  // listed (a glTF mesh used by several nodes), and a part listed nowhere is not rendered.
  std::vector<Placement> placements;
  // True when some part uses "default" because the file gave it no material (OBJ faces without
  // usemtl or with an unknown name, glTF primitives without "material").
  bool uses_fallback_material = false;

  // Of the parts as placed.
  Bounds3 bounds() const;
};

// Reads an OBJ file and the MTL libraries it names (relative to the OBJ's directory). Polygons
// are triangulated as fans (convex polygons are assumed).
MeshModel load_obj(const std::string& path);
// The same from the OBJ text already in memory; `path` names it in errors and its directory is
// where the MTL libraries are looked for.
MeshModel parse_obj(std::string text, const std::string& path);

// Reads an STL file, binary (80-byte header, triangle count, 50 bytes per triangle; recognised by
// its size) or ascii ("solid ... facet normal ... outer loop vertex x y z ... endloop endfacet
// ... endsolid"). The facet normals are ignored (the winding gives the facet normal, as for every
// mesh); corners are not shared between facets. The mesh's name is the file stem and material 0.
TriangleMesh load_stl(const std::string& path);
TriangleMesh parse_stl(const std::string& data, const std::string& path);

// Writes binary little-endian PLY: float x y z (and nx ny nz when the mesh has normals), faces as
// "list uchar uint vertex_indices". Throws IoError when the file cannot be written.
void write_ply_binary(const std::string& path, const TriangleMesh& mesh);

}  // namespace lmm
