#pragma once
// Private to core/gltf_loader.cpp and core/gltf_materials.cpp: the pieces of glTF reading both
// use. The only place outside those files that sees tinygltf's types.

#include <tiny_gltf.h>

#include <string>
#include <vector>

#include "core/scene.h"

namespace lmm::gltf_reading {

// A SceneError at the file, its message starting with the JSON pointer of the value at fault.
[[noreturn]] inline void fail(const std::string& path, const std::string& pointer,
                              const std::string& message) {
  throw SceneError({path, 0, 0}, pointer + ": " + message);
}

inline std::string at(const std::string& pointer, size_t index) {
  return pointer + "/" + std::to_string(index);
}

// glTF's metallic-roughness material `m` (at /materials/index) as a Whitted material; textures
// and emission set the flags instead of failing.
struct MaterialNotes {
  bool textures = false;
  bool emission = false;
};
Material gltf_material(const tinygltf::Material& m, size_t index, const std::string& path,
                       MaterialNotes& notes);
// glTF's default material (no "material" in a primitive): white, fully metallic, fully rough.
Material gltf_default_material();

// The KHR_lights_punctual light of a node at `world` (lmm coordinates), if it is a point light;
// spot and directional lights set `skipped_kinds`' entries instead.
void gltf_light(const tinygltf::Model& gltf, const tinygltf::Node& node, size_t node_index,
                const Transform& world, const std::string& path, std::vector<PointLight>& lights,
                std::vector<std::string>& skipped_kinds);

// The camera of a node at `world`; false for an orthographic one (lmm has only the pinhole).
bool gltf_camera(const tinygltf::Model& gltf, int camera_index, size_t node_index,
                 const Transform& world, const std::string& path, Camera& camera);

}  // namespace lmm::gltf_reading
