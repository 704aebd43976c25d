// OBJ models (core/obj_loader.cpp over tinyobjloader): any input must either load or throw an
// lmm::Error. The model's directory is the OBJ seed folder, so "mtllib" can name its MTL seeds.

#include <cstddef>
#include <cstdint>
#include <string>

#include "core/error.h"
#include "core/mesh_io.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  try {
    lmm::parse_obj(std::string(reinterpret_cast<const char*>(data), size),
                   LMM_FUZZ_CORPUS_DIR "/obj/fuzz.obj");
  } catch (const lmm::Error&) {
  }
  return 0;
}
