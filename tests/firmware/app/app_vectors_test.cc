// Replays the protocol frame vectors the application decides
// (protocol/vectors, converted by app_vectors.py) against the whole
// application: the CiA 402 drive over SDO, capture-on-SYNC, the SDO aborts
// of the application's vetoes and the safe state on heartbeat loss.
#include <gtest/gtest.h>

#include <sstream>
#include <string>
#include <vector>

#include "app_harness.h"
#include "cdra/app/drive_state_machine.h"
#include "vector_steps.h"

namespace cdra::app {
namespace {

using testing::AppHarness;
using testing::ExpectStep;
using testing::HostStep;
using testing::Vector;

DriveState StateNamed(const std::string& s) {
  if (s == "switch_on_disabled") return DriveState::kSwitchOnDisabled;
  if (s == "ready_to_switch_on") return DriveState::kReadyToSwitchOn;
  if (s == "switched_on") return DriveState::kSwitchedOn;
  if (s == "operation_enabled") return DriveState::kOperationEnabled;
  if (s == "quick_stop_active") return DriveState::kQuickStopActive;
  if (s == "fault") return DriveState::kFault;
  ADD_FAILURE() << "unknown state " << s;
  return DriveState::kNotReadyToSwitchOn;
}

// Brings the drive to `state` the way a host would.
void Reach(AppHarness& h, const std::string& state) {
  const DriveState target = StateNamed(state);
  switch (target) {
    case DriveState::kSwitchOnDisabled:
      break;
    case DriveState::kReadyToSwitchOn:
      h.Controlword(0x06);
      break;
    case DriveState::kSwitchedOn:
      h.Controlword(0x06);
      h.Controlword(0x07);
      break;
    case DriveState::kOperationEnabled:
      h.Enable();
      break;
    case DriveState::kQuickStopActive:
      h.Enable();
      h.Controlword(0x02);
      break;
    case DriveState::kFault:  // a latched fault: a 40 ms stall (0x6100)
      h.Enable();
      h.Run(2);
      h.clock.Advance(40'000);
      h.Run(3);
      break;
    default:
      break;
  }
  h.Run(2);
  ASSERT_EQ(h.app->drive().state(), target);
}

class AppVectors : public ::testing::TestWithParam<Vector> {};

TEST_P(AppVectors, Replay) {
  const Vector& v = GetParam();
  AppHarness h(static_cast<uint8_t>(v.node));
  h.PowerOn();
  size_t frame = 0;  // frames already matched or passed
  uint64_t last_us = 0;
  bool started = false;
  auto start = [&] {
    if (started) return;
    started = true;
    frame = h.can.sent.size();
    last_us = h.clock.now_us;
  };
  for (const std::string& step : v.steps) {
    std::istringstream w(step);
    std::string op;
    w >> op;
    if (op == "nmt") {
      std::string s;
      w >> s;
      if (s == "operational") h.Nmt(0x01);
      if (s == "stopped") h.Nmt(0x02);
    } else if (op == "drive") {
      std::string s;
      w >> s;
      Reach(h, s);
    } else if (op == "unconfigured") {
      ASSERT_EQ(h.Set<uint8_t>(0x2000, 1, 0), 0u);
    } else if (op == "home") {
      int cable;
      float mm;
      w >> cable >> mm;
      ASSERT_EQ(h.Set<float>(0x2016, static_cast<uint8_t>(cable), mm), 0u);
      h.Run(2);
    } else if (op == "host") {
      start();
      const HostStep host = testing::ParseHost(w);
      h.Receive(host.id, host.data);
      last_us = h.clock.now_us;
      h.Run(1);
    } else if (op == "expect") {
      start();
      const ExpectStep e = testing::ParseExpect(w);
      const uint64_t deadline =
          last_us + 1000ull * static_cast<uint64_t>(
                                  e.within_ms >= 0 ? e.within_ms + 2 : 100);
      const testing::SentFrame* s = nullptr;
      while ((s = testing::NextWithId(h.can.sent, e.id, &frame)) == nullptr &&
             h.clock.now_us <= deadline) {
        h.Run(1);
      }
      ASSERT_NE(s, nullptr) << v.name << ": no frame (" << step << ")";
      EXPECT_TRUE(testing::Matches(e, s->frame))
          << v.name << ": " << step << " carried " << testing::Hex(s->frame);
      if (e.after_ms >= 0) {
        EXPECT_GE(s->at_us - last_us + 1000, 1000ull * e.after_ms)
            << v.name << ": " << step;
      }
      last_us = s->at_us;
    } else if (op == "state") {
      std::string s;
      w >> s;
      h.Run(2);
      EXPECT_EQ(h.app->drive().state(), StateNamed(s)) << v.name;
    } else {
      FAIL() << "unknown step " << step;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(
    Protocol, AppVectors,
    ::testing::ValuesIn(testing::LoadVectors(CDRA_APP_VECTOR_STEPS)),
    testing::VectorTestName);

// The conversion found what it should: the application's vectors exist.
TEST(AppVectorsFile, HasTheApplicationsVectors) {
  const std::vector<Vector> all = testing::LoadVectors(CDRA_APP_VECTOR_STEPS);
  int drive = 0;
  for (const Vector& v : all) drive += v.name.rfind("drive/", 0) == 0;
  EXPECT_GE(drive, 9);
  EXPECT_GE(all.size(), 12u);
}

}  // namespace
}  // namespace cdra::app
