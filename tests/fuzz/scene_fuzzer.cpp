// Scene files: the located JSON reader (core/json_reader.cpp) and the scene interpreter behind
// it. Any input must either load or throw an lmm::Error; anything else (a crash, a sanitizer
// report, another exception) is a bug. Relative mesh paths resolve as for the scene seed
// corpus/scene/meshes.json, so that seeds can name the small committed meshes
// ("../ply/tetrahedron_ascii.ply").

#include <cstddef>
#include <cstdint>
#include <string>

#include "core/error.h"
#include "core/scene_loader.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  lmm::SceneLoadOptions options;
  options.on_warning = [](const lmm::SourceLocation&, const std::string&) {};
  try {
    lmm::parse_scene(text, "fuzz.json", LMM_FUZZ_CORPUS_DIR "/scene", options);
  } catch (const lmm::Error&) {
  }
  return 0;
}
