// The whole application on the shared in-memory HAL doubles
// (tests/firmware/testing/fake_hal.h), driven over its CAN port as a host
// would: SDO reads and writes, NMT, SYNC, RPDOs, heartbeats. The board is
// "ideal" (the encoders stay where the test puts them; each tension
// sensor reads what its motor holds), or a CablePlant closes the loop.
#ifndef CDRA_TESTS_FIRMWARE_APP_APP_HARNESS_H_
#define CDRA_TESTS_FIRMWARE_APP_APP_HARNESS_H_

#include <gtest/gtest.h>

#include <cstdint>
#include <cstdio>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "cable_plant.h"
#include "can_hex.h"
#include "cdra/app/app.h"
#include "fake_hal.h"

namespace cdra::testing {

class AppHarness {
 public:
  static constexpr uint8_t kHost = 0x7F;

  explicit AppHarness(uint8_t node_id = 1, size_t storage_bytes = 2048)
      : node_id_(node_id),
        clock(1'000'000),
        can(clock),
        storage(storage_bytes),
        board{can, clock, encoders, motors, sensors, storage, estop} {}

  // Power on (again): a fresh App over the same board and storage.
  void PowerOn() {
    app = std::make_unique<app::App>(board, app::AppConfig{node_id_});
    app->Start();
    Run(1);
  }
  void Boot(bool operational = true) {
    PowerOn();
    if (operational) Nmt(0x01);
    can.sent.clear();
  }

  // Moves time on in 100 us steps: the plant (if any) or the ideal board
  // follow the motors, then the main loop runs once.
  void Run(uint32_t ms) {
    for (uint32_t i = 0; i < ms * 10; ++i) {
      clock.Advance(100);
      if (plant) {
        plant->Step(1e-4, motors);
        plant->Write(&encoders, &sensors);
      } else if (echo_tensions) {
        EchoTensions();
      }
      app->Step();
    }
  }

  void Receive(uint32_t id, const std::string& hex) {
    can.inbox.push_back(HexFrame(id, hex));
  }
  void Nmt(uint8_t command) {
    char hex[8];
    std::snprintf(hex, sizeof(hex), "%02X%02X", command, node_id_);
    Receive(0x000, hex);
    Run(1);
  }
  void Sync() {
    Receive(0x080, "");
    Run(1);
  }
  void HostHeartbeat() {
    Receive(0x700 + kHost, "05");
    Run(1);
  }

  // An expedited SDO download; returns the abort code, 0 on success.
  uint32_t Write(uint16_t index, uint8_t sub, const void* value, size_t size) {
    uint8_t d[8] = {};
    d[0] = static_cast<uint8_t>(0x23 | ((4 - size) << 2));
    d[1] = static_cast<uint8_t>(index);
    d[2] = static_cast<uint8_t>(index >> 8);
    d[3] = sub;
    std::memcpy(d + 4, value, size);
    const hal::CanFrame r = Transfer(d);
    if (r.data[0] == 0x80) return Word(r);
    EXPECT_EQ(r.data[0], 0x60);
    return 0;
  }
  template <typename T>
  uint32_t Set(uint16_t index, uint8_t sub, T value) {
    return Write(index, sub, &value, sizeof(T));
  }
  // An expedited SDO upload of up to 4 bytes.
  uint32_t Read(uint16_t index, uint8_t sub) {
    uint8_t d[8] = {0x40,
                    static_cast<uint8_t>(index),
                    static_cast<uint8_t>(index >> 8),
                    sub,
                    0,
                    0,
                    0,
                    0};
    const hal::CanFrame r = Transfer(d);
    EXPECT_NE(r.data[0], 0x80) << "abort " << std::hex << Word(r);
    return Word(r);
  }
  float ReadFloat(uint16_t index, uint8_t sub) {
    const uint32_t u = Read(index, sub);
    float f;
    std::memcpy(&f, &u, sizeof(f));
    return f;
  }
  uint16_t Statusword() { return static_cast<uint16_t>(Read(0x6041, 0)); }
  void Controlword(uint16_t cw) { EXPECT_EQ(Set<uint16_t>(0x6040, 0, cw), 0u); }
  // The usual way up to Operation enabled.
  void Enable() {
    Controlword(0x06);
    Controlword(0x0F);
  }

  // Frames the node sent with this id since `from`.
  std::vector<SentFrame> SentWithId(uint32_t id, size_t from = 0) const {
    std::vector<SentFrame> out;
    for (size_t i = from; i < can.sent.size(); ++i) {
      if (can.sent[i].frame.id == id) out.push_back(can.sent[i]);
    }
    return out;
  }
  // EMCY codes sent since `from`.
  std::vector<uint16_t> EmcyCodes(size_t from = 0) const {
    std::vector<uint16_t> out;
    for (const SentFrame& s : SentWithId(0x80u + node_id_, from)) {
      out.push_back(
          static_cast<uint16_t>(s.frame.data[0] | s.frame.data[1] << 8));
    }
    return out;
  }

  uint8_t node_id() const { return node_id_; }

 private:
  uint8_t node_id_;

 public:
  FakeClock clock;
  FakeCanPort can;
  FakeEncoders encoders;
  FakeMotors motors;
  FakeTensionSensors sensors;
  FakeStorage storage;
  FakeEStop estop;
  hal::Board board;
  std::unique_ptr<app::App> app;
  std::unique_ptr<CablePlant> plant;
  bool echo_tensions = true;  // the ideal board; false: tests set the volts

 private:
  static uint32_t Word(const hal::CanFrame& r) {
    return static_cast<uint32_t>(r.data[4]) | r.data[5] << 8 | r.data[6] << 16 |
           static_cast<uint32_t>(r.data[7]) << 24;
  }
  hal::CanFrame Transfer(const uint8_t d[8]) {
    hal::CanFrame f;
    f.id = 0x600u + node_id_;
    f.dlc = 8;
    std::memcpy(f.data, d, 8);
    const size_t before = can.sent.size();
    can.inbox.push_back(f);
    Run(1);
    for (size_t i = before; i < can.sent.size(); ++i) {
      if (can.sent[i].frame.id == 0x580u + node_id_) return can.sent[i].frame;
    }
    ADD_FAILURE() << "no SDO response";
    return {};
  }
  // Each sensor reads the tension its motor's torque holds (25 N/V, the
  // EDS default gain).
  void EchoTensions() {
    if (!app) return;
    const app::CableUnits& units = app->controller().units();
    for (int i = 0; i < 8; ++i) {
      sensors.volts[i] =
          motors.enabled ? units.Tension(motors.torque[i]) / 25.0f : 0.0f;
    }
  }
};

}  // namespace cdra::testing

#endif  // CDRA_TESTS_FIRMWARE_APP_APP_HARNESS_H_
