// CAN data written as on the wire, two hex digits a byte ("2B40600006000000"),
// the way the tests and the protocol vectors (protocol/vectors) spell it.
#ifndef CDRA_TESTS_FIRMWARE_TESTING_CAN_HEX_H_
#define CDRA_TESTS_FIRMWARE_TESTING_CAN_HEX_H_

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "cdra/hal/hal.h"

namespace cdra::testing {

inline std::vector<uint8_t> Bytes(const std::string& hex) {
  std::vector<uint8_t> out;
  for (size_t i = 0; i + 1 < hex.size(); i += 2) {
    out.push_back(
        static_cast<uint8_t>(std::stoul(hex.substr(i, 2), nullptr, 16)));
  }
  return out;
}

inline std::string Hex(const uint8_t* data, size_t n) {
  std::string out;
  char buf[3];
  for (size_t i = 0; i < n; ++i) {
    std::snprintf(buf, sizeof(buf), "%02X", data[i]);
    out += buf;
  }
  return out;
}

inline std::string Hex(const hal::CanFrame& f) { return Hex(f.data, f.dlc); }

// A frame with this id and data ("" for none).
inline hal::CanFrame HexFrame(uint32_t id, const std::string& hex) {
  hal::CanFrame f;
  f.id = id;
  const std::vector<uint8_t> b = Bytes(hex);
  f.dlc = static_cast<uint8_t>(b.size());
  std::memcpy(f.data, b.data(), b.size());
  return f;
}

}  // namespace cdra::testing

#endif  // CDRA_TESTS_FIRMWARE_TESTING_CAN_HEX_H_
