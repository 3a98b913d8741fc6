// The application's EMCY codes against their one declaration,
// protocol/errors.yaml: every fault the state machine latches is a
// "fault: true" code with the same name and error-register bits, and every
// "fault: true" code is one of them.
#include "cdra/app/faults.h"

#include <gtest/gtest.h>

#include <fstream>
#include <map>
#include <sstream>
#include <string>

namespace cdra::app {
namespace {

struct Declared {
  std::string name;
  uint8_t bits = 0;
  bool fault = false;
};

std::string Trim(std::string s) {
  const size_t a = s.find_first_not_of(" \t");
  const size_t b = s.find_last_not_of(" \t\r");
  return a == std::string::npos ? "" : s.substr(a, b - a + 1);
}

// The emcy: list of errors.yaml, read line by line (its format is flat:
// "- code:" starts an entry, then "name:", "register: [...]", "fault:").
std::map<uint16_t, Declared> ReadErrorsYaml() {
  const std::map<std::string, uint8_t> bit = {
      {"generic", canopen::kErrorGeneric},
      {"current", canopen::kErrorCurrent},
      {"voltage", canopen::kErrorVoltage},
      {"temperature", canopen::kErrorTemperature},
      {"communication", canopen::kErrorCommunication},
      {"device_profile", canopen::kErrorDeviceProfile},
      {"manufacturer", canopen::kErrorManufacturer}};
  std::ifstream in(std::string(CDRA_SOURCE_DIR) + "/protocol/errors.yaml");
  EXPECT_TRUE(in.good());
  std::map<uint16_t, Declared> out;
  std::string line;
  bool in_emcy = false;
  uint16_t code = 0;
  while (std::getline(in, line)) {
    if (!line.empty() && line[0] != ' ' && line[0] != '#') {
      in_emcy = line.rfind("emcy:", 0) == 0;
      continue;
    }
    if (!in_emcy) continue;
    const std::string t = Trim(line);
    if (t.rfind("- code:", 0) == 0) {
      code = static_cast<uint16_t>(std::stoul(Trim(t.substr(7)), nullptr, 16));
      out[code] = {};
    } else if (t.rfind("name:", 0) == 0) {
      out[code].name = Trim(t.substr(5));
    } else if (t.rfind("fault:", 0) == 0) {
      out[code].fault = Trim(t.substr(6)) == "true";
    } else if (t.rfind("register:", 0) == 0) {
      std::string list = t.substr(t.find('[') + 1);
      list = list.substr(0, list.find(']'));
      std::istringstream items(list);
      std::string item;
      while (std::getline(items, item, ',')) {
        if (!Trim(item).empty()) out[code].bits |= bit.at(Trim(item));
      }
    }
  }
  return out;
}

TEST(Faults, MatchTheirDeclarationInErrorsYaml) {
  const std::map<uint16_t, Declared> yaml = ReadErrorsYaml();
  ASSERT_GT(yaml.size(), 10u);
  int declared_faults = 0;
  for (const auto& [code, d] : yaml) declared_faults += d.fault;
  EXPECT_EQ(declared_faults, kFaultCount);
  for (int k = 0; k < kFaultCount; ++k) {
    const FaultInfo info = Describe(FaultBit(k));
    const auto it = yaml.find(info.emcy_code);
    ASSERT_NE(it, yaml.end()) << info.name;
    EXPECT_EQ(it->second.name, info.name);
    EXPECT_TRUE(it->second.fault) << info.name;
    EXPECT_EQ(it->second.bits, info.register_bits) << info.name;
  }
  const Declared& storage = yaml.at(kEmcyStorageInvalid);
  EXPECT_EQ(storage.name, "storage_invalid");
  EXPECT_FALSE(storage.fault);
  EXPECT_EQ(storage.bits, kEmcyStorageInvalidRegister);
  const Declared& rejected = yaml.at(kEmcySetpointRejected);
  EXPECT_EQ(rejected.name, "setpoint_rejected");
  EXPECT_FALSE(rejected.fault);
  EXPECT_EQ(rejected.bits, kEmcySetpointRejectedRegister);
}

TEST(Faults, TheFirstLatchedFaultIsTheErrorCode) {
  EXPECT_EQ(FirstFaultCode(0), 0);
  EXPECT_EQ(FirstFaultCode(kFaultFollowing), 0x8611);
  EXPECT_EQ(FirstFaultCode(kFaultFollowing | kFaultTensionHigh), 0xFF01);
}

}  // namespace
}  // namespace cdra::app
