// glTF materials, lights and cameras in lmm's terms (the mapping table is in
// docs/scene-format.md, section glTF).

#include <algorithm>
#include <cmath>

#include "core/gltf_reading.h"
#include "core/scene_loader.h"

namespace lmm::gltf_reading {

namespace {

// A factor glTF defines on [0, 1]; anything else is an error at its pointer.
double unit_factor(double v, const std::string& path, const std::string& pointer) {
  if (!(v >= 0.0 && v <= 1.0)) fail(path, pointer, "must be in [0, 1], found " + std::to_string(v));
  return v;
}

// A number of an extension object, or `fallback` when the extension or the key is absent.
double extension_number(const tinygltf::ExtensionMap& extensions, const char* extension,
                        const char* key, double fallback, const std::string& path,
                        const std::string& pointer) {
  const auto it = extensions.find(extension);
  if (it == extensions.end() || !it->second.IsObject() || !it->second.Has(key)) return fallback;
  const tinygltf::Value& v = it->second.Get(key);
  if (!v.IsNumber())
    fail(path, pointer + "/extensions/" + extension + "/" + key, "expected a number");
  return v.GetNumberAsDouble();
}

// An unnormalised Phong lobe of peak 0.04 (glTF's dielectric reflectance at normal incidence)
// is invisible under one point light; a quarter shows a polished plastic's highlight.
constexpr double kDielectricSpecular = 0.25;
constexpr double kMaxExponent = 10000.0;

Material from_factors(const double base[4], double metallic, double roughness) {
  Material m;
  const double b = std::max({base[0], base[1], base[2]});
  m.colour = b > 0.0 ? Rgb(base[0] / b, base[1] / b, base[2] / b) : Rgb(1.0);
  const double smooth = 1.0 - roughness;
  // A Whitted scene has no environment for a polished metal to reflect: it keeps half its
  // diffuse term instead of turning black, and its highlight takes the rest.
  m.kd = b * (1.0 - 0.5 * metallic * smooth);
  m.ks = smooth * (kDielectricSpecular + metallic * (b - kDielectricSpecular));
  // The Blinn-Phong exponent of the same lobe width as GGX with alpha = roughness^2 (Walter et
  // al. 2007), 2 / alpha^2 - 2, within [1, 10000].
  const double alpha = std::max(roughness * roughness, 1e-2);
  m.exponent = std::clamp(2.0 / (alpha * alpha) - 2.0, 1.0, kMaxExponent);
  return m;
}

}  // namespace

Material gltf_default_material() {
  const double white[4] = {1.0, 1.0, 1.0, 1.0};
  Material m = from_factors(white, 1.0, 1.0);
  m.name = "default";
  return m;
}

Material gltf_material(const tinygltf::Material& source, size_t index, const std::string& path,
                       MaterialNotes& notes) {
  const std::string self = at("/materials", index);
  const tinygltf::PbrMetallicRoughness& pbr = source.pbrMetallicRoughness;
  const std::string pbr_at = self + "/pbrMetallicRoughness";
  if (pbr.baseColorFactor.size() != 4)
    fail(path, pbr_at + "/baseColorFactor",
         "expected 4 numbers [r, g, b, a], found " + std::to_string(pbr.baseColorFactor.size()));
  double base[4];
  for (size_t i = 0; i < 4; ++i)
    base[i] = unit_factor(pbr.baseColorFactor[i], path, at(pbr_at + "/baseColorFactor", i));
  const double metallic = unit_factor(pbr.metallicFactor, path, pbr_at + "/metallicFactor");
  const double roughness = unit_factor(pbr.roughnessFactor, path, pbr_at + "/roughnessFactor");
  Material m = from_factors(base, metallic, roughness);
  m.name = source.name.empty() ? "material " + std::to_string(index) : source.name;

  const double transmission =
      unit_factor(extension_number(source.extensions, "KHR_materials_transmission",
                                   "transmissionFactor", 0.0, path, self),
                  path, self + "/extensions/KHR_materials_transmission/transmissionFactor");
  const double ior =
      extension_number(source.extensions, "KHR_materials_ior", "ior", 1.5, path, self);
  if (!(ior >= std::max(1.0, kMinEta) && ior <= kMaxEta))
    fail(path, self + "/extensions/KHR_materials_ior/ior",
         "must be in [1, 1000], found " + std::to_string(ior));
  const double alpha = base[3];
  double kt = transmission;
  if (source.alphaMode == "BLEND") {
    kt = 1.0 - alpha * (1.0 - transmission);  // what the coverage lets through, then the rest
  } else if (source.alphaMode == "MASK") {
    // Without textures the cutoff applies to the whole primitive: shown or gone.
    if (alpha < source.alphaCutoff) kt = 1.0;
  } else if (source.alphaMode != "OPAQUE") {
    fail(path, self + "/alphaMode",
         "expected OPAQUE, MASK or BLEND, found '" + source.alphaMode + "'");
  }
  m.kt = std::clamp(kt, 0.0, 1.0);
  // Only transmission refracts: a blended surface is a coverage, not a refracting interface.
  m.eta = transmission > 0.0 ? ior : 1.0;

  notes.textures = notes.textures || pbr.baseColorTexture.index >= 0 ||
                   pbr.metallicRoughnessTexture.index >= 0 || source.normalTexture.index >= 0 ||
                   source.occlusionTexture.index >= 0 || source.emissiveTexture.index >= 0;
  for (double e : source.emissiveFactor) notes.emission = notes.emission || e > 0.0;
  return m;
}

void gltf_light(const tinygltf::Model& gltf, const tinygltf::Node& node, size_t node_index,
                const Transform& world, const std::string& path, std::vector<PointLight>& lights,
                std::vector<std::string>& skipped_kinds) {
  const auto ext = node.extensions.find("KHR_lights_punctual");
  if (ext == node.extensions.end()) return;
  const std::string where = at("/nodes", node_index) + "/extensions/KHR_lights_punctual/light";
  if (!ext->second.IsObject() || !ext->second.Has("light") || !ext->second.Get("light").IsNumber())
    fail(path, where, "expected the index of a light");
  const double index = ext->second.Get("light").GetNumberAsDouble();
  if (!(index >= 0.0 && index < double(gltf.lights.size())) || index != std::floor(index))
    fail(path, where,
         "light " + std::to_string(index) + " out of range (the file has " +
             std::to_string(gltf.lights.size()) + " KHR_lights_punctual lights)");
  const tinygltf::Light& light = gltf.lights[size_t(index)];
  const std::string self = at("/extensions/KHR_lights_punctual/lights", size_t(index));
  if (light.type != "point") {
    if (std::find(skipped_kinds.begin(), skipped_kinds.end(), light.type) == skipped_kinds.end())
      skipped_kinds.push_back(light.type);
    return;
  }
  Rgb colour(1.0);
  if (!light.color.empty()) {
    if (light.color.size() != 3) fail(path, self + "/color", "expected 3 numbers [r, g, b]");
    for (size_t i = 0; i < 3; ++i)
      if (!(light.color[i] >= 0.0 && light.color[i] <= 1.0))
        fail(path, at(self + "/color", i), "must be in [0, 1]");
    colour = Rgb(light.color[0], light.color[1], light.color[2]);
  }
  if (!(light.intensity >= 0.0 && light.intensity <= kMaxRadiant))
    fail(path, self + "/intensity",
         "must be in [0, 1e15], found " + std::to_string(light.intensity));
  PointLight p;
  p.position = world.point({0.0, 0.0, 0.0});
  if (!in_scene_range(p.position))
    fail(path, at("/nodes", node_index), "the light's position is beyond |x| <= 1e15");
  // Candela taken as lmm's intensity: a surface facing the light at distance 1 receives
  // irradiance equal to the intensity (inverse square, as glTF's punctual lights fall off).
  p.intensity = colour * light.intensity;
  lights.push_back(p);
}

bool gltf_camera(const tinygltf::Model& gltf, int camera_index, size_t node_index,
                 const Transform& world, const std::string& path, Camera& camera) {
  const std::string where = at("/nodes", node_index) + "/camera";
  if (camera_index < 0 || size_t(camera_index) >= gltf.cameras.size())
    fail(path, where,
         "camera " + std::to_string(camera_index) + " out of range (the file has " +
             std::to_string(gltf.cameras.size()) + " cameras)");
  const tinygltf::Camera& c = gltf.cameras[size_t(camera_index)];
  if (c.type != "perspective") return false;
  const std::string self = at("/cameras", size_t(camera_index)) + "/perspective";
  const double fov = c.perspective.yfov * 180.0 / kPi;
  if (!(fov > 0.0 && fov < 180.0))
    fail(path, self + "/yfov",
         "must be in (0, pi) radians, found " + std::to_string(c.perspective.yfov));
  // A glTF camera looks along its node's -z with +y up.
  camera.eye = world.point({0.0, 0.0, 0.0});
  const Vec3 forward = world.vector({0.0, 0.0, -1.0});
  camera.up = world.vector({0.0, 1.0, 0.0});
  if (!in_scene_range(camera.eye) || !(length(forward) > 0.0) || !is_finite(forward) ||
      !(length(cross(forward, camera.up)) > 0.0))
    fail(path, at("/nodes", node_index), "the camera's node transform is singular");
  camera.look_at = camera.eye + normalize(forward);
  camera.up = normalize(camera.up);
  camera.vertical_fov_degrees = fov;
  const double aspect = c.perspective.aspectRatio;
  if (aspect > 0.0 && std::isfinite(aspect))
    camera.width = std::clamp(int(std::lround(camera.height * aspect)), 1, 65536);
  return true;
}

}  // namespace lmm::gltf_reading
