#pragma once
// Counter-based random numbers: a pure function of a key and a counter, so that what a pixel,
// a sample or a light array draws does not depend on threads, order or machine (the standard
// library's distributions differ between implementations).

#include <cstdint>

namespace lmm {

// splitmix64's finaliser: consecutive inputs give unrelated outputs.
inline uint64_t mix64(uint64_t x) {
  x += 0x9e3779b97f4a7c15ull;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
  return x ^ (x >> 31);
}

// Number `counter` of the stream `key`, uniform in [0, 1) with 53 random bits.
inline double uniform01(uint64_t key, uint64_t counter) {
  return double(mix64(mix64(key) ^ counter) >> 11) * 0x1.0p-53;
}

}  // namespace lmm
