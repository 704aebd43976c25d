// PLY meshes (core/ply_loader.cpp), ascii and binary: any input must either load or throw an
// lmm::Error.

#include <cstddef>
#include <cstdint>
#include <string>

#include "core/error.h"
#include "core/mesh_io.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  try {
    lmm::parse_ply(std::string(reinterpret_cast<const char*>(data), size), "fuzz.ply");
  } catch (const lmm::Error&) {
  }
  return 0;
}
