// glTF geometry: the accessors, every range checked against its buffer view and buffer before a
// byte is read, the triangle primitives, and the node hierarchy that places them.

#include "core/gltf_loader.h"

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <map>

#include "core/gltf_reading.h"
#include "core/json.h"

namespace lmm {

using namespace gltf_reading;

namespace {

// Images are never decoded: lmm has no textures, and a missing or broken image must not stop a
// model from loading.
bool skip_image(tinygltf::Image*, const int, std::string*, std::string*, int, int,
                const unsigned char*, int, void*) {
  return true;
}

std::string trimmed(std::string s) {
  while (!s.empty() && (s.back() == '\n' || s.back() == ' ')) s.pop_back();
  return s;
}

// The elements of one accessor, validated.
struct AccessorView {
  const unsigned char* data = nullptr;
  size_t stride = 0;
  size_t count = 0;
  int component = 0;
};

class GltfReader {
 public:
  GltfReader(const tinygltf::Model& gltf, const std::string& path, GltfModel& out)
      : gltf_(gltf), path_(path), out_(out) {}

  void read() {
    for (size_t i = 0; i < gltf_.materials.size(); ++i)
      out_.model.materials.push_back(gltf_material(gltf_.materials[i], i, path_, notes_));
    walk_scene();
    if (out_.model.uses_fallback_material) out_.model.materials.push_back(gltf_default_material());
    note_unsupported();
  }

 private:
  [[noreturn]] void fail(const std::string& pointer, const std::string& message) const {
    gltf_reading::fail(path_, pointer, message);
  }

  AccessorView accessor(int index, const std::string& referrer, int type) const {
    if (index < 0 || size_t(index) >= gltf_.accessors.size())
      fail(referrer, "accessor " + std::to_string(index) + " out of range (the file has " +
                         std::to_string(gltf_.accessors.size()) + " accessors)");
    const tinygltf::Accessor& a = gltf_.accessors[size_t(index)];
    const std::string self = at("/accessors", size_t(index));
    if (a.sparse.isSparse) fail(self + "/sparse", "sparse accessors are not supported");
    if (a.type != type)
      fail(self + "/type", std::string("expected ") +
                               (type == TINYGLTF_TYPE_VEC3 ? "VEC3" : "SCALAR") + " for " +
                               referrer.substr(referrer.rfind('/') + 1));
    if (a.bufferView < 0 || size_t(a.bufferView) >= gltf_.bufferViews.size())
      fail(self + "/bufferView",
           a.bufferView < 0
               ? "an accessor without a buffer view (all zeros) is not supported"
               : "buffer view " + std::to_string(a.bufferView) + " out of range (the file has " +
                     std::to_string(gltf_.bufferViews.size()) + " buffer views)");
    const tinygltf::BufferView& view = gltf_.bufferViews[size_t(a.bufferView)];
    const std::string view_at = at("/bufferViews", size_t(a.bufferView));
    if (view.buffer < 0 || size_t(view.buffer) >= gltf_.buffers.size())
      fail(view_at + "/buffer", "buffer " + std::to_string(view.buffer) + " out of range");
    const std::vector<unsigned char>& buffer = gltf_.buffers[size_t(view.buffer)].data;
    if (view.byteOffset > buffer.size() || view.byteLength > buffer.size() - view.byteOffset)
      fail(view_at, "bytes [" + std::to_string(view.byteOffset) + ", " +
                        std::to_string(view.byteOffset + view.byteLength) + ") lie beyond buffer " +
                        std::to_string(view.buffer) + "'s " + std::to_string(buffer.size()) +
                        " bytes");
    const int component_size = tinygltf::GetComponentSizeInBytes(uint32_t(a.componentType));
    const int components = tinygltf::GetNumComponentsInType(uint32_t(a.type));
    if (component_size <= 0) fail(self + "/componentType", "unknown component type");
    const size_t element = size_t(component_size) * size_t(components);
    const size_t stride = view.byteStride ? view.byteStride : element;
    if (stride < element)
      fail(view_at + "/byteStride", "stride " + std::to_string(stride) + " is shorter than the " +
                                        std::to_string(element) + "-byte elements of " + self);
    AccessorView v;
    v.stride = stride;
    v.count = a.count;
    v.component = a.componentType;
    if (a.count > 0) {
      // Each term is checked before the sum, so nothing here overflows.
      // byteOffset + stride * (count - 1) + element <= byteLength, tested without overflow.
      if (element > view.byteLength || a.byteOffset > view.byteLength - element ||
          a.count - 1 > (view.byteLength - element - a.byteOffset) / stride)
        fail(self, std::to_string(a.count) + " elements of " + std::to_string(element) +
                       " bytes at offset " + std::to_string(a.byteOffset) + " (stride " +
                       std::to_string(stride) + ") overrun buffer view " +
                       std::to_string(a.bufferView) + "'s " + std::to_string(view.byteLength) +
                       " bytes");
      v.data = buffer.data() + view.byteOffset + a.byteOffset;
    }
    return v;
  }

  Vec3 vec3(const AccessorView& v, size_t i) const {
    float xyz[3];
    std::memcpy(xyz, v.data + i * v.stride, sizeof xyz);
    return {xyz[0], xyz[1], xyz[2]};
  }

  uint32_t index(const AccessorView& v, size_t i) const {
    const unsigned char* p = v.data + i * v.stride;
    switch (v.component) {
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
        return *p;
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
        uint16_t s;
        std::memcpy(&s, p, 2);
        return s;
      }
      default: {
        uint32_t u;
        std::memcpy(&u, p, 4);
        return u;
      }
    }
  }

  // A triangle primitive as a mesh in the mesh's coordinates; false for other modes (skipped).
  bool read_primitive(const tinygltf::Primitive& prim, const std::string& self,
                      TriangleMesh& mesh) {
    if (prim.mode != TINYGLTF_MODE_TRIANGLES) {
      ++skipped_primitives_;
      return false;
    }
    const auto position = prim.attributes.find("POSITION");
    if (position == prim.attributes.end())
      fail(self + "/attributes", "a primitive without POSITION");
    const std::string position_at = self + "/attributes/POSITION";
    const AccessorView positions = accessor(position->second, position_at, TINYGLTF_TYPE_VEC3);
    if (positions.component != TINYGLTF_COMPONENT_TYPE_FLOAT)
      fail(at("/accessors", size_t(position->second)) + "/componentType",
           "POSITION must be FLOAT (quantised positions are not supported)");
    if (positions.count > std::numeric_limits<uint32_t>::max())
      fail(position_at, "more than 2^32 vertices");
    mesh.reserve_vertices(positions.count);
    for (size_t i = 0; i < positions.count; ++i) {
      const Vec3 p = vec3(positions, i);
      if (!is_finite(p))
        fail(position_at, "vertex " + std::to_string(i) + " of accessor " +
                              std::to_string(position->second) + " is not finite");
      mesh.add_vertex(p);
    }
    if (const auto normal = prim.attributes.find("NORMAL"); normal != prim.attributes.end()) {
      const std::string normal_at = self + "/attributes/NORMAL";
      const AccessorView normals = accessor(normal->second, normal_at, TINYGLTF_TYPE_VEC3);
      if (normals.component != TINYGLTF_COMPONENT_TYPE_FLOAT)
        fail(at("/accessors", size_t(normal->second)) + "/componentType", "NORMAL must be FLOAT");
      if (normals.count != positions.count)
        fail(normal_at, std::to_string(normals.count) + " normals for " +
                            std::to_string(positions.count) + " positions");
      mesh.normals.reserve(3 * normals.count);
      for (size_t i = 0; i < normals.count; ++i) {
        // A normal that is not finite becomes zero: the renderer then uses the facet normal.
        const Vec3 n = vec3(normals, i);
        for (int k = 0; k < 3; ++k) mesh.normals.push_back(is_finite(n) ? float(n[k]) : 0.0f);
      }
    }
    if (prim.attributes.count("COLOR_0")) vertex_colours_ = true;
    if (!prim.targets.empty()) morph_targets_ = true;

    if (prim.indices < 0) {
      if (positions.count % 3 != 0)
        fail(position_at, std::to_string(positions.count) +
                              " vertices without indices are no whole number of triangles");
      for (size_t i = 0; i < positions.count; ++i) mesh.indices.push_back(uint32_t(i));
      return true;
    }
    const std::string indices_at = self + "/indices";
    const AccessorView indices = accessor(prim.indices, indices_at, TINYGLTF_TYPE_SCALAR);
    if (indices.component != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE &&
        indices.component != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT &&
        indices.component != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT)
      fail(at("/accessors", size_t(prim.indices)) + "/componentType",
           "indices must be unsigned integers");
    if (indices.count % 3 != 0)
      fail(indices_at, std::to_string(indices.count) + " indices are no whole number of triangles");
    mesh.indices.reserve(indices.count);
    for (size_t i = 0; i < indices.count; ++i) {
      const uint32_t k = index(indices, i);
      if (k >= positions.count)
        fail(indices_at, "index " + std::to_string(k) + " (element " + std::to_string(i) +
                             " of accessor " + std::to_string(prim.indices) +
                             ") out of range: " + std::to_string(positions.count) + " vertices");
      mesh.indices.push_back(k);
    }
    return true;
  }

  // The parts of glTF mesh `m`, read the first time a node uses it.
  const std::vector<uint32_t>& parts_of(int m, const std::string& referrer) {
    if (m < 0 || size_t(m) >= gltf_.meshes.size())
      fail(referrer, "mesh " + std::to_string(m) + " out of range (the file has " +
                         std::to_string(gltf_.meshes.size()) + " meshes)");
    if (const auto it = parts_.find(m); it != parts_.end()) return it->second;
    std::vector<uint32_t>& parts = parts_[m];
    const tinygltf::Mesh& source = gltf_.meshes[size_t(m)];
    const std::string self = at("/meshes", size_t(m));
    const std::string name = source.name.empty() ? "mesh " + std::to_string(m) : source.name;
    for (size_t p = 0; p < source.primitives.size(); ++p) {
      const tinygltf::Primitive& prim = source.primitives[p];
      const std::string prim_at = at(self + "/primitives", p);
      TriangleMesh mesh;
      mesh.name = source.primitives.size() > 1 ? name + "/" + std::to_string(p) : name;
      mesh.where = {path_, 0, 0};
      if (!read_primitive(prim, prim_at, mesh)) continue;
      if (prim.material >= 0) {
        if (size_t(prim.material) >= gltf_.materials.size())
          fail(prim_at + "/material", "material " + std::to_string(prim.material) +
                                          " out of range (the file has " +
                                          std::to_string(gltf_.materials.size()) + " materials)");
        mesh.material = uint32_t(prim.material);
      } else {
        out_.model.uses_fallback_material = true;
        ++materialless_primitives_;
        mesh.material = uint32_t(gltf_.materials.size());  // the default, appended last
      }
      parts.push_back(uint32_t(out_.model.meshes.size()));
      out_.model.meshes.push_back(std::move(mesh));
    }
    return parts;
  }

  Transform local_transform(const tinygltf::Node& node, const std::string& self) const {
    auto finite = [&](const std::vector<double>& v, const char* key, size_t size) {
      if (v.size() != size) fail(self + "/" + key, "expected " + std::to_string(size) + " numbers");
      for (size_t i = 0; i < v.size(); ++i)
        if (!std::isfinite(v[i])) fail(at(self + "/" + key, i), "not a finite number");
    };
    if (!node.matrix.empty()) {
      finite(node.matrix, "matrix", 16);
      const std::vector<double>& c = node.matrix;  // column-major
      if (c[3] != 0.0 || c[7] != 0.0 || c[11] != 0.0 || c[15] != 1.0)
        fail(self + "/matrix", "the last row must be [0, 0, 0, 1] (an affine transform)");
      const double rows[12] = {c[0], c[4],  c[8], c[12], c[1],  c[5],
                               c[9], c[13], c[2], c[6],  c[10], c[14]};
      return Transform::from_rows(rows);
    }
    Transform t;
    if (!node.translation.empty()) {
      finite(node.translation, "translation", 3);
      t = Transform::translate({node.translation[0], node.translation[1], node.translation[2]});
    }
    if (!node.rotation.empty()) {
      finite(node.rotation, "rotation", 4);
      double x = node.rotation[0], y = node.rotation[1], z = node.rotation[2], w = node.rotation[3];
      const double n = std::sqrt(x * x + y * y + z * z + w * w);
      if (!(n > 0.0)) fail(self + "/rotation", "a zero quaternion is no rotation");
      x /= n, y /= n, z /= n, w /= n;
      const double rows[12] = {
          1 - 2 * (y * y + z * z), 2 * (x * y - z * w),     2 * (x * z + y * w),     0,
          2 * (x * y + z * w),     1 - 2 * (x * x + z * z), 2 * (y * z - x * w),     0,
          2 * (x * z - y * w),     2 * (y * z + x * w),     1 - 2 * (x * x + y * y), 0};
      t = t * Transform::from_rows(rows);
    }
    if (!node.scale.empty()) {
      finite(node.scale, "scale", 3);
      t = t * Transform::scale({node.scale[0], node.scale[1], node.scale[2]});
    }
    return t;
  }

  // Depth first from `root`, children in order (the first camera is the first met), with an
  // explicit stack: a hostile chain of nodes must not overflow the call stack.
  void walk(int root, const std::string& root_referrer) {
    struct Visit {
      int index;
      Transform parent;
      std::string referrer;
      bool leave;  // the node's subtree is done: it is no longer an ancestor
    };
    std::vector<Visit> stack;
    stack.push_back({root, Transform(), root_referrer, false});
    while (!stack.empty()) {
      Visit v = std::move(stack.back());
      stack.pop_back();
      if (v.leave) {
        on_path_[size_t(v.index)] = false;
        continue;
      }
      if (v.index < 0 || size_t(v.index) >= gltf_.nodes.size())
        fail(v.referrer, "node " + std::to_string(v.index) + " out of range (the file has " +
                             std::to_string(gltf_.nodes.size()) + " nodes)");
      const size_t n = size_t(v.index);
      if (on_path_[n]) fail(v.referrer, "node " + std::to_string(n) + " is its own ancestor");
      // glTF's nodes form trees; a node under two parents could double the work per level.
      if (visited_[n])
        fail(v.referrer, "node " + std::to_string(n) + " has two parents (glTF nodes form trees)");
      on_path_[n] = visited_[n] = true;
      const Transform world = visit(n, v.parent);
      stack.push_back({v.index, {}, {}, true});
      const tinygltf::Node& node = gltf_.nodes[n];
      const std::string self = at("/nodes", n);
      for (size_t c = node.children.size(); c-- > 0;)
        stack.push_back({node.children[c], world, at(self + "/children", c), false});
    }
  }

  // One node's mesh, camera and light; returns its world transform (in glTF's frame).
  Transform visit(size_t n, const Transform& parent) {
    const std::string self = at("/nodes", n);
    const tinygltf::Node& node = gltf_.nodes[n];
    const Transform world = parent * local_transform(node, self);
    const Transform placed = gltf_to_lmm() * world;
    if (node.skin >= 0) skins_ = true;
    if (node.mesh >= 0) {
      const std::vector<uint32_t>& parts = parts_of(node.mesh, self + "/mesh");
      const double det = placed.determinant();
      // Embree applies instance transforms in single precision: one it cannot invert hides the
      // mesh (a zero scale is how glTF files hide nodes).
      if (!(std::abs(det) >= FLT_MIN && std::abs(det) <= FLT_MAX)) {
        ++singular_nodes_;
      } else {
        for (uint32_t part : parts) out_.model.placements.push_back({part, placed});
      }
    }
    if (node.camera >= 0 && !out_.camera) {
      Camera camera;
      if (gltf_camera(gltf_, node.camera, n, placed, path_, camera))
        out_.camera = camera;
      else
        orthographic_cameras_ = true;
    }
    gltf_light(gltf_, node, n, placed, path_, out_.lights, skipped_light_kinds_);
    return world;
  }

  void walk_scene() {
    on_path_.assign(gltf_.nodes.size(), false);
    visited_.assign(gltf_.nodes.size(), false);
    std::vector<int> roots;
    if (!gltf_.scenes.empty()) {
      const int s = gltf_.defaultScene >= 0 ? gltf_.defaultScene : 0;
      if (size_t(s) >= gltf_.scenes.size())
        fail("/scene", "scene " + std::to_string(s) + " out of range (the file has " +
                           std::to_string(gltf_.scenes.size()) + " scenes)");
      for (size_t i = 0; i < gltf_.scenes[size_t(s)].nodes.size(); ++i)
        walk(gltf_.scenes[size_t(s)].nodes[i], at(at("/scenes", size_t(s)) + "/nodes", i));
    } else {
      // No scene: every node that is no other node's child is a root.
      std::vector<bool> child(gltf_.nodes.size(), false);
      for (const tinygltf::Node& node : gltf_.nodes)
        for (int c : node.children)
          if (c >= 0 && size_t(c) < child.size()) child[size_t(c)] = true;
      for (size_t n = 0; n < gltf_.nodes.size(); ++n)
        if (!child[n]) walk(int(n), "/nodes");
    }
    if (out_.model.placements.empty())
      fail(gltf_.scenes.empty() ? "/nodes" : "/scenes",
           "the scene places no triangle mesh (no node with a mesh of triangles)");
  }

  void note_unsupported() {
    std::vector<std::string>& w = out_.model.warnings;
    if (notes_.textures || !gltf_.textures.empty())
      w.push_back("textures are not supported: the materials' factors are used without their " +
                  std::to_string(gltf_.textures.size()) + " textures");
    if (vertex_colours_) w.push_back("vertex colours (COLOR_0) are not supported: ignored");
    if (notes_.emission) w.push_back("emissive materials are not supported: emission ignored");
    if (skins_ || morph_targets_)
      w.push_back("skins and morph targets are not supported: the meshes' rest pose is rendered");
    if (skipped_primitives_)
      w.push_back(std::to_string(skipped_primitives_) +
                  " primitives of points or lines skipped (only mode 4, triangles, is rendered)");
    if (materialless_primitives_)
      w.push_back(std::to_string(materialless_primitives_) +
                  " primitives have no material: glTF's default (white, rough) is used");
    if (singular_nodes_)
      w.push_back(std::to_string(singular_nodes_) +
                  " nodes with a singular transform (a zero scale) hide their meshes");
    for (const std::string& kind : skipped_light_kinds_)
      w.push_back("KHR_lights_punctual " + kind + " lights are not supported: skipped");
    if (orthographic_cameras_ && !out_.camera)
      w.push_back("orthographic cameras are not supported: ignored");
  }

  const tinygltf::Model& gltf_;
  const std::string& path_;
  GltfModel& out_;
  MaterialNotes notes_;
  std::map<int, std::vector<uint32_t>> parts_;
  std::vector<bool> on_path_, visited_;
  std::vector<std::string> skipped_light_kinds_;
  size_t skipped_primitives_ = 0, materialless_primitives_ = 0, singular_nodes_ = 0;
  bool vertex_colours_ = false, morph_targets_ = false, skins_ = false;
  bool orthographic_cameras_ = false;
};

// tinygltf refuses a primitive whose "indices" names no accessor, or an accessor without a
// buffer view, itself and without saying where: those are looked for first, in lmm's JSON
// reader, to be reported at their pointers as the reader would. JSON this reader refuses is
// left to tinygltf's message.
void check_index_accessors(const std::string& json, const std::string& path) {
  JsonValue root;
  try {
    root = parse_json(json, path);
  } catch (const SceneError&) {
    return;
  }
  auto count = [&](const char* key) {
    const JsonValue* v = root.find(key);
    return v && v->is_array() ? v->size() : size_t(0);
  };
  const size_t accessors = count("accessors"), views = count("bufferViews");
  const JsonValue* meshes = root.find("meshes");
  if (!meshes || !meshes->is_array()) return;
  for (size_t m = 0; m < meshes->size(); ++m) {
    const JsonValue* prims = meshes->items()[m].find("primitives");
    if (!prims || !prims->is_array()) continue;
    for (size_t p = 0; p < prims->size(); ++p) {
      const JsonValue* indices = prims->items()[p].find("indices");
      if (!indices || !indices->is_number()) continue;
      const std::string pointer = at(at("/meshes", m) + "/primitives", p) + "/indices";
      const double k = indices->as_number();
      if (!(k >= 0.0 && k < double(accessors)))
        gltf_reading::fail(path, pointer,
                           "accessor " + indices->number_text() + " out of range (the file has " +
                               std::to_string(accessors) + " accessors)");
      const JsonValue& accessor = root.find("accessors")->items()[size_t(k)];
      const JsonValue* view = accessor.find("bufferView");
      const std::string accessor_at = at("/accessors", size_t(k)) + "/bufferView";
      if (!view)
        gltf_reading::fail(path, accessor_at,
                           "an accessor without a buffer view (all zeros) is not supported");
      if (view->is_number() && !(view->as_number() >= 0.0 && view->as_number() < double(views)))
        gltf_reading::fail(path, accessor_at,
                           "buffer view " + view->number_text() + " out of range (the file has " +
                               std::to_string(views) + " buffer views)");
    }
  }
}

// The JSON chunk of a GLB (empty when the header does not hold one).
std::string glb_json(const std::string& data) {
  if (data.size() < 20 || data.compare(16, 4, "JSON") != 0) return {};
  uint32_t length = 0;
  std::memcpy(&length, data.data() + 12, 4);
  return length <= data.size() - 20 ? data.substr(20, length) : std::string();
}

}  // namespace

Transform gltf_to_lmm() { return Transform::scale({1.0, 1.0, -1.0}); }

GltfModel parse_gltf(const std::string& data, const std::string& path) {
  if (data.size() > std::numeric_limits<unsigned int>::max())
    throw SceneError({path, 0, 0}, "glTF files over 4 GiB are not supported");
  tinygltf::TinyGLTF loader;
  loader.SetImageLoader(skip_image, nullptr);
  tinygltf::Model gltf;
  std::string err, warn;
  const std::string dir = std::filesystem::path(path).parent_path().string();
  const std::string base_dir = dir.empty() ? "." : dir;
  const bool binary = data.compare(0, 4, "glTF") == 0;
  check_index_accessors(binary ? glb_json(data) : data, path);
  const bool ok =
      binary ? loader.LoadBinaryFromMemory(&gltf, &err, &warn,
                                           reinterpret_cast<const unsigned char*>(data.data()),
                                           static_cast<unsigned int>(data.size()), base_dir)
             : loader.LoadASCIIFromString(&gltf, &err, &warn, data.data(),
                                          static_cast<unsigned int>(data.size()), base_dir);
  if (!ok || !err.empty())
    throw SceneError({path, 0, 0}, std::string("cannot read ") + (binary ? "GLB" : "glTF") + ": " +
                                       trimmed(err.empty() ? "tinygltf failed" : err));
  GltfModel out;
  if (!warn.empty()) out.model.warnings.push_back(trimmed(warn));
  GltfReader(gltf, path, out).read();
  return out;
}

GltfModel load_gltf(const std::string& path) {
  std::ifstream file(path, std::ios::binary);
  if (!file) throw SceneError({path, 0, 0}, "cannot open glTF file");
  const std::string data((std::istreambuf_iterator<char>(file)), std::istreambuf_iterator<char>());
  if (file.bad()) throw SceneError({path, 0, 0}, "cannot read glTF file");
  return parse_gltf(data, path);
}

}  // namespace lmm
