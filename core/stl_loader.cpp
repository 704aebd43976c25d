// STL meshes, binary and ascii. The format has no materials and no shared vertices: three new
// corners per facet, and the facet normals (often zero or stale in files) are not read.

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string_view>

#include "core/mesh_io.h"

namespace lmm {

namespace {

constexpr size_t kBinaryHeader = 84;  // 80 bytes of text, then the uint32 triangle count
constexpr size_t kBinaryFacet = 50;   // normal, three corners (12 floats), uint16 attributes

bool is_binary_stl(const std::string& data) {
  if (data.size() < kBinaryHeader) return false;
  uint32_t count = 0;
  std::memcpy(&count, data.data() + 80, 4);  // little-endian on every target lmm builds for
  return data.size() == kBinaryHeader + size_t(count) * kBinaryFacet;
}

TriangleMesh parse_binary(const std::string& data, const std::string& path) {
  uint32_t count = 0;
  std::memcpy(&count, data.data() + 80, 4);
  TriangleMesh mesh;
  mesh.name = std::filesystem::path(path).stem().string();
  mesh.where = {path, 0, 0};
  mesh.reserve_vertices(size_t(count) * 3);
  mesh.indices.reserve(size_t(count) * 3);
  for (uint32_t f = 0; f < count; ++f) {
    const char* facet = data.data() + kBinaryHeader + size_t(f) * kBinaryFacet;
    for (int corner = 0; corner < 3; ++corner) {
      float xyz[3];
      std::memcpy(xyz, facet + 12 + 12 * corner, 12);
      for (float c : xyz)
        if (!std::isfinite(c))
          throw SceneError({path, 0, 0}, "binary STL: facet " + std::to_string(f) +
                                             " has a corner that is not a finite number");
      mesh.indices.push_back(mesh.add_vertex({xyz[0], xyz[1], xyz[2]}));
    }
  }
  return mesh;
}

// Ascii STL read word by word, each word's line and column kept for messages.
class AsciiReader {
 public:
  AsciiReader(const std::string& data, const std::string& path) : data_(data), path_(path) {}

  // The next word, or "" at the end of the file.
  std::string_view next() {
    while (pos_ < data_.size() && std::isspace(static_cast<unsigned char>(data_[pos_]))) {
      if (data_[pos_] == '\n') ++line_, line_start_ = pos_ + 1;
      ++pos_;
    }
    word_line_ = line_;
    word_column_ = int(pos_ - line_start_) + 1;
    const size_t start = pos_;
    while (pos_ < data_.size() && !std::isspace(static_cast<unsigned char>(data_[pos_]))) ++pos_;
    return std::string_view(data_).substr(start, pos_ - start);
  }
  // Skips to the end of the current line (the name after "solid").
  void skip_line() {
    while (pos_ < data_.size() && data_[pos_] != '\n') ++pos_;
  }
  void expect(std::string_view keyword) {
    const std::string_view w = next();
    if (w != keyword) fail("expected '" + std::string(keyword) + "', found " + found(w));
  }
  double number() {
    const std::string_view w = next();
    const std::string text(w);
    char* end = nullptr;
    const double v = std::strtod(text.c_str(), &end);
    if (text.empty() || end != text.c_str() + text.size())
      fail("expected a number, found " + found(w));
    if (!std::isfinite(v)) fail("vertex coordinate '" + text + "' is not a finite number");
    return v;
  }
  [[noreturn]] void fail(const std::string& message) const {
    throw SceneError({path_, word_line_, word_column_}, "ascii STL: " + message);
  }

 private:
  static std::string found(std::string_view w) {
    return w.empty() ? "the end of the file" : "'" + std::string(w.substr(0, 40)) + "'";
  }
  const std::string& data_;
  const std::string& path_;
  size_t pos_ = 0, line_start_ = 0;
  int line_ = 1, word_line_ = 1, word_column_ = 1;
};

TriangleMesh parse_ascii(const std::string& data, const std::string& path) {
  AsciiReader in(data, path);
  in.expect("solid");
  in.skip_line();
  TriangleMesh mesh;
  mesh.name = std::filesystem::path(path).stem().string();
  mesh.where = {path, 0, 0};
  for (;;) {
    const std::string_view w = in.next();
    if (w == "endsolid") break;
    if (w != "facet")
      in.fail("expected 'facet' or 'endsolid', found " +
              (w.empty() ? std::string("the end of the file") : "'" + std::string(w) + "'"));
    in.expect("normal");
    for (int i = 0; i < 3; ++i) in.number();
    in.expect("outer");
    in.expect("loop");
    for (int corner = 0; corner < 3; ++corner) {
      in.expect("vertex");
      const double x = in.number(), y = in.number(), z = in.number();
      mesh.indices.push_back(mesh.add_vertex({x, y, z}));
    }
    in.expect("endloop");
    in.expect("endfacet");
  }
  return mesh;
}

}  // namespace

TriangleMesh parse_stl(const std::string& data, const std::string& path) {
  // Binary files may begin with "solid" too (many exporters write it into the header): the
  // size, which binary STL determines exactly, decides.
  if (is_binary_stl(data)) return parse_binary(data, path);
  if (data.compare(0, 5, "solid") == 0) return parse_ascii(data, path);
  throw SceneError({path, 0, 0},
                   "not an STL file: neither ascii (\"solid ...\") nor binary (" +
                       std::to_string(data.size()) +
                       " bytes is not 84 + 50 times the triangle count in the header)");
}

TriangleMesh load_stl(const std::string& path) {
  std::ifstream file(path, std::ios::binary);
  if (!file) throw SceneError({path, 0, 0}, "cannot open STL file");
  const std::string data((std::istreambuf_iterator<char>(file)), std::istreambuf_iterator<char>());
  if (file.bad()) throw SceneError({path, 0, 0}, "cannot read STL file");
  return parse_stl(data, path);
}

}  // namespace lmm
