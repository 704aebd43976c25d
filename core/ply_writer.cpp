// Binary PLY writer: the header, then the body assembled in memory and written in one call.

#include <bit>
#include <cstring>
#include <fstream>

#include "core/mesh_io.h"

namespace lmm {

static_assert(std::endian::native == std::endian::little,
              "write_ply_binary writes native floats as binary_little_endian");

void write_ply_binary(const std::string& path, const TriangleMesh& mesh) {
  const bool normals = mesh.has_normals();
  std::string header = "ply\nformat binary_little_endian 1.0\ncomment written by lmm\n";
  header += "element vertex " + std::to_string(mesh.vertex_count()) + "\n";
  header += "property float x\nproperty float y\nproperty float z\n";
  if (normals) header += "property float nx\nproperty float ny\nproperty float nz\n";
  header += "element face " + std::to_string(mesh.triangle_count()) + "\n";
  header += "property list uchar uint vertex_indices\nend_header\n";

  const size_t vertex_size = (normals ? 6 : 3) * sizeof(float);
  constexpr size_t kFaceSize = 1 + 3 * sizeof(uint32_t);
  std::string body(mesh.vertex_count() * vertex_size + mesh.triangle_count() * kFaceSize, '\0');
  char* p = body.data();
  for (size_t i = 0; i < mesh.vertex_count(); ++i) {
    std::memcpy(p, mesh.positions().data() + 3 * i, 3 * sizeof(float));
    p += 3 * sizeof(float);
    if (normals) {
      std::memcpy(p, &mesh.normals[3 * i], 3 * sizeof(float));
      p += 3 * sizeof(float);
    }
  }
  for (size_t t = 0; t < mesh.triangle_count(); ++t) {
    *p++ = 3;
    std::memcpy(p, &mesh.indices[3 * t], 3 * sizeof(uint32_t));
    p += 3 * sizeof(uint32_t);
  }

  std::ofstream out(path, std::ios::binary);
  out.write(header.data(), static_cast<std::streamsize>(header.size()));
  out.write(body.data(), static_cast<std::streamsize>(body.size()));
  out.close();
  if (!out) throw IoError("cannot write PLY file '" + path + "'");
}

}  // namespace lmm
