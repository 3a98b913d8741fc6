#include "cdra/app/crc32.h"

#include <gtest/gtest.h>

#include <cstring>

namespace cdra::app {
namespace {

TEST(Crc32, CheckValueOfTheStandard) {
  // The "check" value of CRC-32/ISO-HDLC (zlib.crc32(b"123456789")).
  const char* s = "123456789";
  EXPECT_EQ(Crc32(s, std::strlen(s)), 0xCBF43926u);
}

TEST(Crc32, EmptyAndSingleBytes) {
  EXPECT_EQ(Crc32(nullptr, 0), 0u);
  const uint8_t zero = 0;
  EXPECT_EQ(Crc32(&zero, 1), 0xD202EF8Du);  // zlib.crc32(b"\0")
  const char* a = "a";
  EXPECT_EQ(Crc32(a, 1), 0xE8B7BE43u);  // zlib.crc32(b"a")
}

TEST(Crc32, ChainingEqualsOnePass) {
  const char* s = "The quick brown fox jumps over the lazy dog";
  const size_t n = std::strlen(s);
  EXPECT_EQ(Crc32(s, n), 0x414FA339u);  // zlib.crc32 of the pangram
  for (size_t cut = 0; cut <= n; ++cut) {
    EXPECT_EQ(Crc32(s + cut, n - cut, Crc32(s, cut)), Crc32(s, n)) << cut;
  }
}

TEST(Crc32, DetectsEverySingleBitFlip) {
  uint8_t data[32];
  for (int i = 0; i < 32; ++i) data[i] = static_cast<uint8_t>(i * 37 + 1);
  const uint32_t good = Crc32(data, sizeof(data));
  for (int bit = 0; bit < 32 * 8; ++bit) {
    data[bit / 8] ^= static_cast<uint8_t>(1u << (bit % 8));
    EXPECT_NE(Crc32(data, sizeof(data)), good) << bit;
    data[bit / 8] ^= static_cast<uint8_t>(1u << (bit % 8));
  }
}

}  // namespace
}  // namespace cdra::app
