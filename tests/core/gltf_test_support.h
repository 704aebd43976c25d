#pragma once
// glTF files for the tests, written from parts: one buffer (embedded as base64 or beside the file
// as a .bin) holding a unit quad's four float positions and six uint16 indices, and JSON members
// that a test replaces to build a hierarchy, materials, lights, cameras or a broken file.

#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

namespace lmm::test {

inline std::string base64(const std::string& bytes) {
  static const char* digits = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  for (size_t i = 0; i < bytes.size(); i += 3) {
    uint32_t v = uint32_t(uint8_t(bytes[i])) << 16;
    if (i + 1 < bytes.size()) v |= uint32_t(uint8_t(bytes[i + 1])) << 8;
    if (i + 2 < bytes.size()) v |= uint32_t(uint8_t(bytes[i + 2]));
    out += digits[(v >> 18) & 63];
    out += digits[(v >> 12) & 63];
    out += i + 1 < bytes.size() ? digits[(v >> 6) & 63] : '=';
    out += i + 2 < bytes.size() ? digits[v & 63] : '=';
  }
  return out;
}

struct GltfFile {
  // The quad (0,0,0), (1,0,0), (1,1,0), (0,1,0) in glTF's frame, facing +z.
  std::vector<float> positions = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0};
  std::vector<uint16_t> indices = {0, 1, 2, 0, 2, 3};
  // Empty: the two accessors (0: POSITION, 1: indices) and buffer views that fit the data.
  std::string accessors, buffer_views;
  std::string meshes =
      R"([{"name": "quad", "primitives": [{"attributes": {"POSITION": 0}, "indices": 1}]}])";
  std::string nodes = R"([{"mesh": 0}])";
  std::string scenes = R"([{"nodes": [0]}])";
  std::string more;     // further top-level members, each followed by a comma
  std::string bin_uri;  // non-empty: the buffer is this file, not a data URI

  std::string bin() const {
    std::string b(positions.size() * 4 + indices.size() * 2, '\0');
    std::memcpy(b.data(), positions.data(), positions.size() * 4);
    std::memcpy(b.data() + positions.size() * 4, indices.data(), indices.size() * 2);
    return b;
  }
  std::string json() const {
    const size_t pos_bytes = positions.size() * 4, index_bytes = indices.size() * 2;
    const std::string views =
        !buffer_views.empty()
            ? buffer_views
            : "[{\"buffer\": 0, \"byteOffset\": 0, \"byteLength\": " + std::to_string(pos_bytes) +
                  "}, {\"buffer\": 0, \"byteOffset\": " + std::to_string(pos_bytes) +
                  ", \"byteLength\": " + std::to_string(index_bytes) + "}]";
    const std::string acc =
        !accessors.empty()
            ? accessors
            : "[{\"bufferView\": 0, \"componentType\": 5126, \"count\": " +
                  std::to_string(positions.size() / 3) +
                  ", \"type\": \"VEC3\"}, {\"bufferView\": 1, \"componentType\": 5123, "
                  "\"count\": " +
                  std::to_string(indices.size()) + ", \"type\": \"SCALAR\"}]";
    const std::string uri =
        bin_uri.empty() ? "data:application/octet-stream;base64," + base64(bin()) : bin_uri;
    return "{\"asset\": {\"version\": \"2.0\"}, " + more + "\"scene\": 0, \"scenes\": " + scenes +
           ", \"nodes\": " + nodes + ", \"meshes\": " + meshes + ", \"accessors\": " + acc +
           ", \"bufferViews\": " + views +
           ", \"buffers\": [{\"byteLength\": " + std::to_string(bin().size()) +
           (bin_uri.empty() && uri.empty() ? "" : ", \"uri\": \"" + uri + "\"") + "}]}";
  }
  // The same as a GLB: the JSON (its buffer without a uri) and the buffer as chunks.
  std::string glb() const {
    GltfFile copy = *this;
    copy.bin_uri = "";
    std::string j = copy.json();
    const std::string marker =
        ", \"uri\": \"data:application/octet-stream;base64," + base64(bin()) + "\"";
    j.erase(j.find(marker), marker.size());
    while (j.size() % 4) j += ' ';
    std::string b = bin();
    while (b.size() % 4) b += '\0';
    auto u32 = [](uint32_t v) { return std::string(reinterpret_cast<const char*>(&v), 4); };
    return "glTF" + u32(2) + u32(uint32_t(12 + 8 + j.size() + 8 + b.size())) +
           u32(uint32_t(j.size())) + "JSON" + j + u32(uint32_t(b.size())) + "BIN" +
           std::string(1, '\0') + b;
  }
};

}  // namespace lmm::test
