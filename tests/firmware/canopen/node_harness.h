// A harness that drives one Node over the shared in-memory HAL
// (tests/firmware/testing/fake_hal.h) with frames written as hex, as on the
// wire, and the doubles of the Node's own interfaces: an in-memory
// parameter store and a listener that records every hook.
#ifndef CDRA_TESTS_FIRMWARE_CANOPEN_NODE_HARNESS_H_
#define CDRA_TESTS_FIRMWARE_CANOPEN_NODE_HARNESS_H_

#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <string>
#include <utility>
#include <vector>

#include "can_hex.h"
#include "cdra/canopen/node.h"
#include "cdra/hal/hal.h"
#include "fake_hal.h"

namespace cdra::testing {

class MemoryPersistence : public canopen::ParameterPersistence {
 public:
  bool Save(const uint8_t* image, size_t size) override {
    ++saves;
    if (fail) return false;
    saved.assign(image, image + size);
    return true;
  }
  bool Load(uint8_t* image, size_t size) override {
    if (saved.size() != size) return false;
    std::memcpy(image, saved.data(), size);
    return true;
  }
  std::vector<uint8_t> saved;
  int saves = 0;
  bool fail = false;
};

// Records every hook; can refuse downloads to one object.
class RecordingListener : public canopen::NodeListener {
 public:
  using NmtState = canopen::NmtState;
  using ResetKind = canopen::ResetKind;
  using SdoAbort = canopen::SdoAbort;

  void OnStateChange(NmtState from, NmtState to) override {
    states.emplace_back(from, to);
  }
  void OnReset(ResetKind kind) override { resets.push_back(kind); }
  void OnSync(uint8_t counter) override { syncs.push_back(counter); }
  void OnRpdoWritten(size_t pdo) override { rpdos.push_back(pdo); }
  void OnHeartbeatLost(uint8_t node_id) override { lost.push_back(node_id); }
  void OnHeartbeatResumed(uint8_t node_id) override {
    resumed.push_back(node_id);
  }
  SdoAbort OnSdoWrite(const canopen::OdEntry& entry, const uint8_t*,
                      size_t) override {
    return entry.index == veto_index ? veto : SdoAbort::kNone;
  }
  void OnObjectWritten(const canopen::OdEntry& entry) override {
    written.emplace_back(entry.index, entry.subindex);
  }

  std::vector<std::pair<NmtState, NmtState>> states;
  std::vector<ResetKind> resets;
  std::vector<uint8_t> syncs;
  std::vector<size_t> rpdos;
  std::vector<uint8_t> lost;
  std::vector<uint8_t> resumed;
  std::vector<std::pair<uint16_t, uint8_t>> written;
  uint16_t veto_index = 0;
  SdoAbort veto = SdoAbort::kNone;
};

// Where the harness's clock starts (1 s, not 0).
constexpr uint64_t kNodeStartMicros = 1'000'000;

// One Node over a dictionary of type D (a generated Dictionary class).
template <typename D>
class NodeHarness {
 public:
  explicit NodeHarness(uint8_t node_id = 1)
      : clock(kNodeStartMicros),
        port(clock),
        node(port, clock, node_id, dict.od(), &listener, &store) {}

  // Start, then clear the boot-up traffic.
  void Boot() {
    node.Start();
    port.sent.clear();
  }
  void BootInto(canopen::NmtState state) {
    Boot();
    if (state == canopen::NmtState::kOperational) Nmt(0x01);
    if (state == canopen::NmtState::kStopped) Nmt(0x02);
    port.sent.clear();
  }
  void Nmt(uint8_t command, uint8_t target = 0) {
    Receive(0x000, Hex(&command, 1) + Hex(&target, 1));
  }

  // A host frame, handled at once.
  void Receive(uint32_t id, const std::string& hex) {
    port.inbox.push_back(HexFrame(id, hex));
    node.Poll();
  }
  // Moves time on in 1 ms steps, polling at each.
  void Advance(uint32_t ms) {
    for (uint32_t i = 0; i < ms; ++i) {
      clock.Advance(1000);
      node.Poll();
    }
  }

  // An SDO request (8 bytes, or fewer to test DLC handling) and the
  // single response it gets, as hex ("" if none).
  std::string Sdo(const std::string& request) {
    const size_t before = port.sent.size();
    Receive(0x600u + node.node_id(), request);
    std::string response;
    for (size_t i = before; i < port.sent.size(); ++i) {
      if (port.sent[i].frame.id == 0x580u + node.node_id()) {
        EXPECT_TRUE(response.empty()) << "two SDO responses";
        response = Hex(port.sent[i].frame);
      }
    }
    return response;
  }

  // Frames sent with this CAN id, as hex.
  std::vector<std::string> SentWithId(uint32_t id) const {
    std::vector<std::string> out;
    for (const SentFrame& s : port.sent) {
      if (s.frame.id == id) out.push_back(Hex(s.frame));
    }
    return out;
  }

  D dict;
  FakeClock clock;
  FakeCanPort port;
  MemoryPersistence store;
  RecordingListener listener;
  canopen::Node node;
};

// Expedited SDO requests, as hex, for the common cases.
inline std::string UploadRequest(uint16_t index, uint8_t sub) {
  uint8_t r[8] = {0x40,
                  static_cast<uint8_t>(index),
                  static_cast<uint8_t>(index >> 8),
                  sub,
                  0,
                  0,
                  0,
                  0};
  return Hex(r, 8);
}

inline std::string DownloadRequest(uint16_t index, uint8_t sub,
                                   const std::string& data_hex) {
  const std::vector<uint8_t> d = Bytes(data_hex);
  uint8_t r[8] = {static_cast<uint8_t>(0x23 | (4 - d.size()) << 2),
                  static_cast<uint8_t>(index),
                  static_cast<uint8_t>(index >> 8),
                  sub,
                  0,
                  0,
                  0,
                  0};
  std::memcpy(r + 4, d.data(), d.size());
  return Hex(r, 8);
}

inline std::string AbortResponse(uint16_t index, uint8_t sub, uint32_t code) {
  uint8_t r[8] = {0x80,
                  static_cast<uint8_t>(index),
                  static_cast<uint8_t>(index >> 8),
                  sub,
                  static_cast<uint8_t>(code),
                  static_cast<uint8_t>(code >> 8),
                  static_cast<uint8_t>(code >> 16),
                  static_cast<uint8_t>(code >> 24)};
  return Hex(r, 8);
}

inline std::string DownloadResponse(uint16_t index, uint8_t sub) {
  uint8_t r[8] = {0x60,
                  static_cast<uint8_t>(index),
                  static_cast<uint8_t>(index >> 8),
                  sub,
                  0,
                  0,
                  0,
                  0};
  return Hex(r, 8);
}

}  // namespace cdra::testing

#endif  // CDRA_TESTS_FIRMWARE_CANOPEN_NODE_HARNESS_H_
