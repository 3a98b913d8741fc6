// In-memory test doubles of the HAL (cdra/hal/hal.h), shared by the
// CANopen, application and boards/sim tests: a settable clock, a CAN port
// that records what the device sends, storage that can lose power midway,
// and the drum, drive, sensor and e-stop devices as plain fields.
#ifndef CDRA_TESTS_FIRMWARE_TESTING_FAKE_HAL_H_
#define CDRA_TESTS_FIRMWARE_TESTING_FAKE_HAL_H_

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <deque>
#include <vector>

#include "cdra/hal/hal.h"

namespace cdra::testing {

class FakeClock : public hal::Clock {
 public:
  explicit FakeClock(uint64_t start_us = 0) : now_us(start_us) {}
  uint64_t NowMicros() const override { return now_us; }
  void Advance(uint64_t us) { now_us += us; }
  uint64_t now_us;
};

// A frame the device sent, and when (0 for a port without a clock).
struct SentFrame {
  hal::CanFrame frame;
  uint64_t at_us = 0;
};

// The host's side of the bus: the test queues frames in `inbox`, every
// frame the device sends lands in `sent`, stamped with the clock's time
// when the port has one (the vectors' timing windows need it).
class FakeCanPort : public hal::CanPort {
 public:
  FakeCanPort() = default;
  explicit FakeCanPort(const hal::Clock& clock) : clock_(&clock) {}

  bool Send(const hal::CanFrame& frame) override {
    sent.push_back({frame, clock_ != nullptr ? clock_->NowMicros() : 0});
    return true;
  }
  bool Receive(hal::CanFrame* frame) override {
    if (inbox.empty()) return false;
    *frame = inbox.front();
    inbox.pop_front();
    return true;
  }

  std::deque<hal::CanFrame> inbox;  // host -> device, not yet received
  std::vector<SentFrame> sent;      // device -> host

 private:
  const hal::Clock* clock_ = nullptr;
};

// Byte storage that can be made to "lose power" after a number of bytes:
// a write then stores only its first bytes up to the budget, as a reset
// midway through programming would. `erase_first` models flash, where the
// bytes a write covers are erased (0xFF) before they are programmed.
class FakeStorage : public hal::Storage {
 public:
  explicit FakeStorage(size_t size, uint8_t fill = 0xFF) : bytes(size, fill) {}

  size_t Size() const override { return bytes.size(); }
  bool Read(size_t offset, void* data, size_t size) const override {
    if (offset + size > bytes.size()) return false;
    std::memcpy(data, bytes.data() + offset, size);
    return true;
  }
  bool Write(size_t offset, const void* data, size_t size) override {
    if (offset + size > bytes.size()) return false;
    if (erase_first) std::memset(bytes.data() + offset, 0xFF, size);
    const auto* src = static_cast<const uint8_t*>(data);
    for (size_t i = 0; i < size; ++i) {
      if (budget == 0) return false;  // power lost: nothing more lands
      if (budget > 0) --budget;
      bytes[offset + i] = src[i];
    }
    return true;
  }

  std::vector<uint8_t> bytes;
  long budget = -1;  // bytes still written before the "reset"; -1: no limit
  bool erase_first = false;
};

class FakeEncoders : public hal::Encoders {
 public:
  int32_t Counts(int cable) const override { return counts[cable]; }
  int32_t counts[8] = {};
};

class FakeMotors : public hal::Motors {
 public:
  void SetTorque(int cable, float newton_metres) override {
    torque[cable] = newton_metres;
    enabled = true;
    ++commands;
  }
  void DisableAll() override {
    for (float& t : torque) t = 0.0f;
    enabled = false;
  }
  float torque[8] = {};
  bool enabled = false;
  int commands = 0;
};

class FakeTensionSensors : public hal::TensionSensors {
 public:
  float Raw(int cable) const override { return volts[cable]; }
  float volts[8] = {};
};

class FakeEStop : public hal::EStop {
 public:
  bool Asserted() const override { return asserted; }
  bool asserted = false;
};

}  // namespace cdra::testing

#endif  // CDRA_TESTS_FIRMWARE_TESTING_FAKE_HAL_H_
