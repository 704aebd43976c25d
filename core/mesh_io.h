#pragma once
// Triangle meshes from and to files: PLY (ascii and binary, read by our own loader so that a
// million-triangle binary file loads in a few block reads) and Wavefront OBJ with its MTL
// materials (tinyobjloader). Errors in a file are SceneErrors naming that file and, where the
// format has lines, the line.

#include <string>
#include <vector>

#include "core/scene.h"

namespace lmm {

// Reads a PLY file: element "vertex" with x, y, z and optionally nx, ny, nz (any numeric type);
// element "face" with a list property "vertex_indices" (or "vertex_index") of an integer type.
// Polygons are triangulated as fans; faces with fewer than three corners are skipped; other
// properties and elements are skipped. Normals are kept only if all of nx, ny, nz exist.
// The mesh's name is the file stem and material 0; zero-area triangles are kept.
TriangleMesh load_ply(const std::string& path);
// The same from the file's bytes already in memory; `path` names it in errors and gives the
// mesh its name.
TriangleMesh parse_ply(std::string data, const std::string& path);

// An OBJ file split by material.
struct ObjModel {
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
  // Things tinyobjloader and the loader noticed but could read past.
  std::vector<std::string> warnings;

  Bounds3 bounds() const;
};

// Reads an OBJ file and the MTL libraries it names (relative to the OBJ's directory). Polygons
// are triangulated as fans (convex polygons are assumed).
ObjModel load_obj(const std::string& path);
// The same from the OBJ text already in memory; `path` names it in errors and its directory is
// where the MTL libraries are looked for.
ObjModel parse_obj(std::string text, const std::string& path);

// Writes binary little-endian PLY: float x y z (and nx ny nz when the mesh has normals), faces as
// "list uchar uint vertex_indices". Throws IoError when the file cannot be written.
void write_ply_binary(const std::string& path, const TriangleMesh& mesh);

}  // namespace lmm
