// OBJ + MTL through tinyobjloader. tinyobjloader triangulates by reading vertex positions with
// indices it has not checked, so faces are kept as polygons here, checked, and fanned by us.

#include <tiny_obj_loader.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string_view>
#include <unordered_map>

#include "core/mesh_io.h"
#include "core/scene_loader.h"

namespace lmm {

namespace {

// Opens MTL files relative to the OBJ and remembers the ones that are missing, which
// tinyobjloader would only mention in a warning.
class MtlReader : public tinyobj::MaterialReader {
 public:
  explicit MtlReader(std::filesystem::path dir) : dir_(std::move(dir)) {}

  bool operator()(const std::string& name, std::vector<tinyobj::material_t>* materials,
                  std::map<std::string, int>* names, std::string* warn, std::string* err) override {
    std::ifstream in(dir_ / name);
    if (!in) {
      missing.push_back(name);
      return false;
    }
    tinyobj::MaterialStreamReader reader(in);
    return reader(name, materials, names, warn, err);
  }

  std::vector<std::string> missing;

 private:
  std::filesystem::path dir_;
};

// `path`: the OBJ file, for the error of a coefficient beyond the scene format's bounds (its
// MTL's lines are not known here).
Material to_material(const tinyobj::material_t& m, const std::string& path) {
  for (const auto& [name, rgb] : {std::pair{"Kd", m.diffuse}, std::pair{"Ks", m.specular}})
    for (int i = 0; i < 3; ++i)
      if (!(double(rgb[i]) <= kMaxReflectance))  // false for NaN
        throw SceneError({path, 0, 0}, "material " + json_quote(m.name) + " of its MTL has " +
                                           name + " component " + std::to_string(rgb[i]) +
                                           " beyond the bound 1000 on reflectances");
  Material out;
  out.name = m.name;
  const Rgb diffuse(std::max(0.0f, m.diffuse[0]), std::max(0.0f, m.diffuse[1]),
                    std::max(0.0f, m.diffuse[2]));
  out.kd = diffuse.max_component();
  out.colour = out.kd > 0.0 ? diffuse / out.kd : Rgb(1.0);
  out.ks = std::max({0.0f, m.specular[0], m.specular[1], m.specular[2]});
  if (m.shininess > 0.0f) out.exponent = m.shininess;
  if (m.ior > 0.0f) out.eta = m.ior;
  // Exporters write "Tf 1 1 1" on opaque materials, so Tf means transmission only under the
  // illumination models that enable transparency; dissolve is unambiguous.
  const bool transparent_model = m.illum == 4 || m.illum == 6 || m.illum == 7 || m.illum == 9;
  if (m.dissolve < 1.0f) {
    out.kt = 1.0 - std::max(0.0f, m.dissolve);
  } else if (transparent_model) {
    out.kt = std::max({0.0f, m.transmittance[0], m.transmittance[1], m.transmittance[2]});
  }
  out.kt = std::min(out.kt, 1.0);
  if (m.illum == 3 || m.illum == 5 || m.illum == 7) out.kr = std::min(out.ks, kMaxMirror);
  return out;
}

std::string trimmed(std::string s) {
  while (!s.empty() && (s.back() == '\n' || s.back() == '\r' || s.back() == ' ' || s.back() == '.'))
    s.pop_back();
  return s;
}

// tinyobjloader reports some errors as "... line 12.)" or "line: 12"; recover the line for the
// location.
int line_in_message(const std::string& message) {
  for (size_t at = message.find("line"); at != std::string::npos;
       at = message.find("line", at + 4)) {
    size_t i = at + 4;
    while (i < message.size() && (message[i] == ':' || message[i] == ' ')) ++i;
    int line = 0;
    const auto r = std::from_chars(message.data() + i, message.data() + message.size(), line);
    if (r.ec == std::errc() && line > 0) return line;
  }
  return 0;
}

// The first "f" line with a vertex index outside 1..count (or -count..-1), for error messages.
int find_bad_face_line(const std::string& text, size_t count) {
  std::istringstream in(text);
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    if (line.size() < 2 || line[0] != 'f' || (line[1] != ' ' && line[1] != '\t')) continue;
    const char* p = line.data() + 2;
    const char* end = line.data() + line.size();
    while (p < end) {
      while (p < end && (*p == ' ' || *p == '\t' || *p == '\r')) ++p;
      long index = 0;
      const auto r = std::from_chars(p, end, index);
      if (r.ec == std::errc()) {
        const long n = static_cast<long>(count);
        if (index == 0 || index > n || index < -n) return number;
      }
      while (p < end && *p != ' ' && *p != '\t') ++p;
    }
  }
  return 0;
}

// Builds one mesh from the faces of one material, sharing a vertex wherever the same position
// and normal indices meet.
class MeshBuilder {
 public:
  MeshBuilder(const tinyobj::attrib_t& attrib, bool with_normals)
      : attrib_(attrib), with_normals_(with_normals), slot_(attrib.vertices.size() / 3, kNone) {}

  uint32_t vertex(const tinyobj::index_t& idx) {
    const size_t v = static_cast<size_t>(idx.vertex_index);
    const int n = with_normals_ ? idx.normal_index : -1;
    uint32_t& slot = slot_[v];
    if (slot != kNone && normal_of_[slot] == n) return slot;
    if (slot != kNone) {
      // The same position with another normal: a crease. Look it up by the pair.
      const uint64_t key = (uint64_t(v) << 32) | uint32_t(n);
      const auto [it, inserted] = creases_.try_emplace(key, 0);
      if (!inserted) return it->second;
      it->second = add(v, n);
      return it->second;
    }
    slot = add(v, n);
    return slot;
  }

  TriangleMesh finish(std::string name, uint32_t material, const std::string& path) {
    mesh_.name = std::move(name);
    mesh_.material = material;
    mesh_.where = {path, 0, 0};
    return std::move(mesh_);
  }

  std::vector<uint32_t>& indices() { return mesh_.indices; }

 private:
  static constexpr uint32_t kNone = 0xFFFFFFFFu;

  uint32_t add(size_t v, int n) {
    const uint32_t index = static_cast<uint32_t>(normal_of_.size());
    normal_of_.push_back(n);
    const auto* p = &attrib_.vertices[3 * v];
    if (with_normals_) {
      const auto* normal = &attrib_.normals[3 * size_t(n)];
      mesh_.add_vertex({p[0], p[1], p[2]}, {normal[0], normal[1], normal[2]});
    } else {
      mesh_.add_vertex({p[0], p[1], p[2]});
    }
    return index;
  }

  const tinyobj::attrib_t& attrib_;
  bool with_normals_;
  std::vector<uint32_t> slot_;  // first new vertex made from each OBJ position
  std::vector<int> normal_of_;  // normal index of each new vertex
  std::unordered_map<uint64_t, uint32_t> creases_;
  TriangleMesh mesh_;
};

}  // namespace

Bounds3 MeshModel::bounds() const {
  Bounds3 b;
  if (placements.empty()) {
    for (const TriangleMesh& mesh : meshes)
      for (uint32_t i = 0; i < mesh.vertex_count(); ++i) b.extend(mesh.vertex(i));
    return b;
  }
  for (const Placement& p : placements) {
    const TriangleMesh& mesh = meshes[p.part];
    for (uint32_t i = 0; i < mesh.vertex_count(); ++i)
      b.extend(p.object_to_world.point(mesh.vertex(i)));
  }
  return b;
}

namespace {

// tinyobjloader reads "nan" and "inf" coordinates as 0 without a word: a vertex that is not a
// number must be an error at its place, as it is in PLY files.
void check_finite_coordinates(const std::string& text, const std::string& path) {
  int line = 1;
  for (size_t start = 0; start < text.size(); ++line) {
    size_t end = text.find('\n', start);
    if (end == std::string::npos) end = text.size();
    const std::string_view row(text.data() + start, end - start);
    const bool vertex_row = row.size() > 2 && row[0] == 'v' &&
                            (row[1] == ' ' || row[1] == '\t' || (row[1] == 'n' && row.size() > 3));
    if (vertex_row) {
      for (size_t i = row.find_first_of(" \t"); i < row.size();) {
        const size_t token = row.find_first_not_of(" \t\r", i);
        if (token == std::string_view::npos) break;
        const size_t token_end = std::min(row.find_first_of(" \t\r", token), row.size());
        const std::string word(row.substr(token, token_end - token));
        char* parsed_end = nullptr;
        const double v = std::strtod(word.c_str(), &parsed_end);
        if (parsed_end != word.c_str() && !std::isfinite(v))
          throw SceneError({path, line, int(token) + 1},
                           "vertex coordinate '" + word + "' is not a finite number");
        i = token_end;
      }
    }
    start = end + 1;
  }
}

}  // namespace

MeshModel load_obj(const std::string& path) {
  std::ifstream file(path, std::ios::binary);
  if (!file) throw SceneError({path, 0, 0}, "cannot open OBJ file");
  return parse_obj(
      std::string(std::istreambuf_iterator<char>(file), std::istreambuf_iterator<char>()), path);
}

MeshModel parse_obj(std::string text, const std::string& path) {
  check_finite_coordinates(text, path);
  // Copied, not moved: `text` is read again to locate a bad face index, which tinyobjloader
  // does not.
  std::istringstream in(text);
  MtlReader mtl(std::filesystem::path(path).parent_path());
  tinyobj::attrib_t attrib;
  std::vector<tinyobj::shape_t> shapes;
  std::vector<tinyobj::material_t> materials;
  std::string warn, err;
  const bool ok = tinyobj::LoadObj(&attrib, &shapes, &materials, &warn, &err, &in, &mtl,
                                   /*triangulate=*/false, /*default_vcols_fallback=*/false);
  if (!ok || !err.empty()) {
    const std::string message =
        trimmed(err.empty() ? "tinyobjloader could not read the file" : err);
    throw SceneError({path, line_in_message(message), line_in_message(message) ? 1 : 0},
                     "cannot parse OBJ: " + message);
  }

  MeshModel model;
  model.missing_material_libraries = mtl.missing;
  for (const tinyobj::material_t& m : materials) model.materials.push_back(to_material(m, path));
  const uint32_t default_material = static_cast<uint32_t>(model.materials.size());
  if (!warn.empty()) model.warnings.push_back(trimmed(warn));

  // Faces by material, checking every index once.
  const size_t vertex_count = attrib.vertices.size() / 3;
  const size_t normal_count = attrib.normals.size() / 3;
  struct Face {
    const tinyobj::index_t* corners;
    size_t n;
  };
  std::vector<std::vector<Face>> by_material(model.materials.size() + 1);
  std::vector<bool> all_normals(by_material.size(), true);
  for (const tinyobj::shape_t& shape : shapes) {
    size_t offset = 0;
    for (size_t f = 0; f < shape.mesh.num_face_vertices.size(); ++f) {
      const size_t n = shape.mesh.num_face_vertices[f];
      const tinyobj::index_t* corners = &shape.mesh.indices[offset];
      offset += n;
      const int id = shape.mesh.material_ids[f];
      const size_t m = id >= 0 && static_cast<size_t>(id) < model.materials.size()
                           ? size_t(id)
                           : default_material;
      for (size_t i = 0; i < n; ++i) {
        const tinyobj::index_t& c = corners[i];
        if (c.vertex_index < 0 || static_cast<size_t>(c.vertex_index) >= vertex_count) {
          const int line = find_bad_face_line(text, vertex_count);
          throw SceneError({path, line, line ? 1 : 0},
                           "face refers to a vertex that does not exist (the file has " +
                               std::to_string(vertex_count) + " vertices)");
        }
        if (c.normal_index < 0 || static_cast<size_t>(c.normal_index) >= normal_count)
          all_normals[m] = false;
      }
      if (n >= 3) by_material[m].push_back({corners, n});
    }
  }

  const std::string stem = std::filesystem::path(path).stem().string();
  if (!by_material[default_material].empty()) {
    Material fallback;
    fallback.name = "default";
    model.materials.push_back(fallback);
    model.uses_fallback_material = true;
  }
  for (size_t m = 0; m < by_material.size(); ++m) {
    if (by_material[m].empty()) continue;
    MeshBuilder builder(attrib, all_normals[m]);
    for (const Face& face : by_material[m]) {
      const uint32_t first = builder.vertex(face.corners[0]);
      uint32_t previous = builder.vertex(face.corners[1]);
      for (size_t i = 2; i < face.n; ++i) {
        const uint32_t current = builder.vertex(face.corners[i]);
        builder.indices().insert(builder.indices().end(), {first, previous, current});
        previous = current;
      }
    }
    model.meshes.push_back(
        builder.finish(stem + "/" + model.materials[m].name, static_cast<uint32_t>(m), path));
  }
  return model;
}

}  // namespace lmm
