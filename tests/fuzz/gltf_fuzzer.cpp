// glTF models (core/gltf_loader.cpp over tinygltf): any .gltf or .glb bytes must either load or
// throw an lmm::Error. The file's directory is the glTF seed folder, for external buffers.

#include <cstddef>
#include <cstdint>
#include <string>

#include "core/error.h"
#include "core/gltf_loader.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  try {
    lmm::parse_gltf(std::string(reinterpret_cast<const char*>(data), size),
                    LMM_FUZZ_CORPUS_DIR "/gltf/fuzz.gltf");
  } catch (const lmm::Error&) {
  }
  return 0;
}
