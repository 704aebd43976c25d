#pragma once
// The one 64-bit mixer of the project: splitmix64's finaliser (Stafford's variant 13), and a
// combiner built on it. Generated terrain (mesh_generator.cpp) stores its output in files, so
// mix64 must keep these exact constants and shifts; hash tables and path keys only compare or
// look up its values.
//
// The light-mesh cache key and checksum use lightmesh/hash.h's streaming Hasher64 instead: it
// hashes bytes, not words, and the cache files on disk hold its digests.

#include <cstdint>

namespace lmm {

// 2^64 / golden ratio, the increment of splitmix64's sequence.
inline constexpr uint64_t kGoldenGamma = 0x9E3779B97F4A7C15ull;

// Every input bit reaches every output bit, so keys that differ only in high bits (packed
// lattice coordinates) still spread over a power-of-two table masked to its low bits.
constexpr uint64_t mix64(uint64_t x) {
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

// The first output of a splitmix64 generator seeded with x: a counter-based random number.
constexpr uint64_t splitmix64(uint64_t x) { return mix64(x + kGoldenGamma); }

// A hash of the sequence (..., seed's inputs, value): order matters, so (a, b) and (b, a) differ.
constexpr uint64_t hash_combine(uint64_t seed, uint64_t value) {
  return mix64(seed ^ (value + kGoldenGamma + (seed << 6) + (seed >> 2)));
}

}  // namespace lmm
