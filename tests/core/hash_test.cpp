// The project's one mixer: splitmix64's published outputs (generated terrain depends on them)
// and a combiner that tells the order of its inputs apart.

#include "core/hash.h"

#include <gtest/gtest.h>

#include <set>

namespace lmm {
namespace {

TEST(Hash, Splitmix64MatchesTheReferenceSequence) {
  // The first three outputs of splitmix64 seeded with 0 (Vigna's reference implementation).
  EXPECT_EQ(splitmix64(0), 0xE220A8397B1DCDAFull);
  EXPECT_EQ(splitmix64(kGoldenGamma), 0x6E789E6AA1B965F4ull);
  EXPECT_EQ(splitmix64(2 * kGoldenGamma), 0x06C45D188009454Full);
  EXPECT_EQ(mix64(kGoldenGamma), splitmix64(0));
}

TEST(Hash, Mix64SpreadsKeysThatDifferInHighBitsOverLowBits) {
  // Packed lattice keys of one row differ only above bit 38; a table masks the low 10 bits.
  std::set<uint64_t> low_bits;
  for (uint64_t i = 0; i < 64; ++i) low_bits.insert(mix64(i << 38) & 1023u);
  EXPECT_GT(low_bits.size(), 55u);
}

TEST(Hash, CombineDependsOnOrder) {
  const uint64_t ab = hash_combine(hash_combine(0, 1), 2);
  const uint64_t ba = hash_combine(hash_combine(0, 2), 1);
  EXPECT_NE(ab, ba);
  EXPECT_EQ(ab, 0x35EAEB1C84D55087ull);
  EXPECT_NE(hash_combine(0, 0), 0u);
}

}  // namespace
}  // namespace lmm
