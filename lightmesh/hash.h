#pragma once
// A fast non-cryptographic 64-bit hash (one lane of xxHash64's round, with its avalanche), for
// the cache key and the cache file's checksum. It reads 8-byte words, so a few hundred MB of
// geometry or values hash at several GB/s. Values are hashed in native byte order: cache files
// are not meant to move between machines of different endianness.

#include <bit>
#include <cstdint>
#include <cstring>
#include <string_view>
#include <type_traits>

namespace lmm {

class Hasher64 {
 public:
  void bytes(const void* data, size_t size) {
    const auto* p = static_cast<const unsigned char*>(data);
    total_ += size;
    while (size > 0 && pending_size_ > 0) {  // finish a partial word first
      pending_ |= uint64_t(*p++) << (8 * pending_size_);
      --size;
      if (++pending_size_ == 8) {
        round(pending_);
        pending_ = 0;
        pending_size_ = 0;
      }
    }
    for (; size >= 8; size -= 8, p += 8) {
      uint64_t w;
      std::memcpy(&w, p, 8);
      round(w);
    }
    for (; size > 0; --size) pending_ |= uint64_t(*p++) << (8 * pending_size_++);
  }

  template <class T>
  void value(const T& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    bytes(&v, sizeof(T));
  }

  // Length-prefixed, so "ab" + "c" and "a" + "bc" differ.
  void string(std::string_view s) {
    value(uint64_t(s.size()));
    bytes(s.data(), s.size());
  }

  uint64_t digest() const {
    uint64_t h = acc_;
    h ^= std::rotl(pending_ * kPrime2, 31) * kPrime1;
    h += total_ * kPrime5;
    h ^= h >> 33;
    h *= kPrime2;
    h ^= h >> 29;
    h *= kPrime3;
    h ^= h >> 32;
    return h;
  }

 private:
  static constexpr uint64_t kPrime1 = 0x9E3779B185EBCA87ull;
  static constexpr uint64_t kPrime2 = 0xC2B2AE3D27D4EB4Full;
  static constexpr uint64_t kPrime3 = 0x165667B19E3779F9ull;
  static constexpr uint64_t kPrime5 = 0x27D4EB2F165667C5ull;

  void round(uint64_t w) { acc_ = std::rotl(acc_ + w * kPrime2, 31) * kPrime1; }

  uint64_t acc_ = kPrime5;
  uint64_t pending_ = 0;
  unsigned pending_size_ = 0;
  uint64_t total_ = 0;
};

}  // namespace lmm
