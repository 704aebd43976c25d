// Light-mesh cache files (lightmesh/light_mesh_cache.cpp). A file whose key or checksum does not
// match is rejected before its payload is decoded, and random bytes never match, so the harness
// makes the input's header agree with its payload (key taken as expected, payload size and
// checksum recomputed): what is fuzzed is the decoder of a payload that passed those checks, as a
// damaged or hand-made file could. Any input must be accepted or rejected with a reason.

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <vector>

#include "lightmesh/hash.h"
#include "lightmesh/light_mesh_cache.h"

namespace {

// The header's layout (lightmesh/light_mesh_cache.h): magic[8], version, reserved, key,
// payload size, payload checksum.
constexpr size_t kKeyAt = 16, kSizeAt = 24, kChecksumAt = 32, kHeaderSize = 40;

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  std::vector<unsigned char> file(data, data + size);
  uint64_t key = 0;
  if (size >= kHeaderSize) {
    std::memcpy(&key, file.data() + kKeyAt, sizeof key);
    const uint64_t payload_size = size - kHeaderSize;
    std::memcpy(file.data() + kSizeAt, &payload_size, sizeof payload_size);
    lmm::Hasher64 h;
    h.bytes(file.data() + kHeaderSize, payload_size);
    const uint64_t checksum = h.digest();
    std::memcpy(file.data() + kChecksumAt, &checksum, sizeof checksum);
  }
  std::string reason;
  const auto mesh = lmm::parse_light_mesh_cache(file, "fuzz.lmc", key, &reason);
  // A rejection always says why; an accepted mesh says nothing.
  if (mesh.has_value() == reason.empty()) return 0;
  __builtin_trap();
}
