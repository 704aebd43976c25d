#pragma once
// glTF 2.0 models (.gltf with embedded or external buffers, .glb) read with tinygltf into lmm's
// terms: triangle meshes placed by the nodes, Whitted materials mapped from the metallic-roughness
// ones, KHR_lights_punctual point lights and the first camera (docs/scene-format.md, glTF).
// Every problem is a SceneError naming the file and the JSON pointer of the offending value
// ("x.gltf: error: /meshes/0/primitives/1/indices: accessor 7 out of range ..."); what can be
// read past (textures, vertex colours, spot lights) becomes one warning per kind.

#include <optional>
#include <string>
#include <vector>

#include "core/mesh_io.h"
#include "core/scene.h"

namespace lmm {

struct GltfModel {
  // One part per triangle primitive of every mesh a node of the scene uses, in the mesh's own
  // coordinates (material = index into model.materials); one placement per node using the mesh,
  // in lmm's world (see gltf_to_lmm).
  MeshModel model;
  std::vector<PointLight> lights;  // KHR_lights_punctual point lights, at their nodes
  std::optional<Camera> camera;    // the first perspective camera met walking the scene's nodes
};

// glTF is right-handed (+y up, cameras looking along -z); lmm's camera is left-handed like
// POV-Ray's and pbrt's. The loader mirrors world z, (x, y, z) -> (x, y, -z), so that a model
// appears as glTF viewers show it rather than mirrored; faces keep facing out (a mirroring
// placement reverses the winding, core/shapes.h).
Transform gltf_to_lmm();

// Reads a .gltf or .glb file (told apart by content: a GLB starts with "glTF"); external buffers
// are found relative to the file.
GltfModel load_gltf(const std::string& path);
// The same from the file's bytes already in memory; `path` names it in errors and its directory
// is where external buffers are looked for.
GltfModel parse_gltf(const std::string& data, const std::string& path);

}  // namespace lmm
