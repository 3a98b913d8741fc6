// The application as a whole, over its CAN port (app_harness.h).
#include "cdra/app/app.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>

#include "app_harness.h"
#include "cdra/core/cable_kinematics.h"
#include "cdra/core/module_joints.h"
#include "cdra/generated/prototype_arm.h"
#include "test_parameters.h"

namespace cdra::app {
namespace {

using testing::AppHarness;

constexpr uint32_t kSave = 0x65766173;  // "save"
constexpr uint32_t kLoad = 0x64616F6C;  // "load"
constexpr uint32_t kAbortDeviceState = 0x08000022;
constexpr uint32_t kAbortInvalidValue = 0x06090030;
constexpr uint32_t kAbortGeneral = 0x08000000;

uint16_t Masked(uint16_t sw) { return sw & 0x027F; }

TEST(App, BootsWithTheFactoryGeometryOfItsNodeId) {
  const auto arm = generated::PrototypeArm<float>();
  for (uint8_t id = 1; id <= 3; ++id) {
    AppHarness h(id);
    h.PowerOn();
    // Boot-up, then pre-operational.
    ASSERT_FALSE(h.SentWithId(0x700u + id).empty());
    EXPECT_EQ(testing::Hex(h.SentWithId(0x700u + id)[0].frame), "00");
    const auto& module = arm.module[id - 1];
    EXPECT_EQ(h.Read(0x2000, 1), id == 2 ? 1u : 3u);  // joint type
    EXPECT_EQ(h.Read(0x2000, 2), static_cast<uint32_t>(module.cables()));
    EXPECT_EQ(h.Read(0x2000, 3), id);  // role
    EXPECT_FLOAT_EQ(h.ReadFloat(0x2013, 1), module.platform(0, 0));
    const float home =
        core::CableLengths(module, core::Mat3<float>::Identity().eval())(0);
    EXPECT_FLOAT_EQ(h.ReadFloat(0x2016, 1), home);
    EXPECT_EQ(h.app->parameter_error(), ParamError::kOk);
    EXPECT_EQ(h.Statusword(), 0x0240);  // switch on disabled, remote
    // At home: cable lengths in 0.01 mm, the FK pose at zero.
    h.Run(20);
    EXPECT_EQ(h.Read(0x2200, 1),
              static_cast<uint32_t>(std::lround(home / 0.01f)));
    EXPECT_EQ(h.Read(0x2203, 0), 0u);  // FK residual
    // 0x2085: the tasks' periods, as the board runs them.
    EXPECT_EQ(h.Read(0x2085, 1), AppConfig{}.control_period_us);  // 1000
    EXPECT_EQ(h.Read(0x2085, 2), AppConfig{}.housekeeping_period_us);
  }
}

TEST(App, AnUnconfiguredModuleFaultsWhenEnabled) {
  AppHarness h(9);  // no factory geometry for node 9
  h.Boot();
  EXPECT_EQ(h.Read(0x2000, 1), 0u);
  EXPECT_NE(h.app->parameter_error(), ParamError::kOk);
  EXPECT_TRUE(h.Statusword() & kSwWarning);
  h.Controlword(0x06);
  h.Controlword(0x07);
  const size_t before = h.can.sent.size();
  h.Controlword(0x0F);
  h.Run(2);
  EXPECT_EQ(Masked(h.Statusword()), 0x0208);  // protocol/vectors
  EXPECT_EQ(h.EmcyCodes(before), std::vector<uint16_t>{0x6320});
  EXPECT_EQ(h.Read(0x603F, 0), 0x6320u);
  EXPECT_FALSE(h.motors.enabled);
}

TEST(App, EnablingPowersTheDrivesAndHoldsTheCables) {
  AppHarness h(1);
  h.Boot();
  h.Enable();
  h.Run(100);
  EXPECT_EQ(Masked(h.Statusword()), 0x0237);
  EXPECT_TRUE(h.motors.enabled);
  const Parameters p = testing::FactoryParameters(1);
  const CableUnits units(p);
  for (int i = 0; i < 6; ++i) {
    EXPECT_GE(units.Tension(h.motors.torque[i]),
              p.limits.min_tension_n - 1e-3f);
  }
  EXPECT_GT(h.app->driven_steps(), 90u);
  EXPECT_EQ(h.app->drive().latched(), 0);
  h.Controlword(0x07);  // disable operation
  h.Run(2);
  EXPECT_EQ(Masked(h.Statusword()), 0x0233);
  EXPECT_FALSE(h.motors.enabled);
}

TEST(App, QuickStopHoldsThenDisableVoltageLetsGo) {
  AppHarness h(2);
  h.Boot();
  h.Enable();
  h.Run(10);
  h.Controlword(0x02);
  h.Run(10);
  EXPECT_EQ(Masked(h.Statusword()), 0x0217);
  EXPECT_TRUE(h.motors.enabled);
  h.Controlword(0x00);
  h.Run(2);
  EXPECT_EQ(Masked(h.Statusword()), 0x0240);
  EXPECT_FALSE(h.motors.enabled);
}

// NMT reset node: the drive starts afresh (drives off), and a later enable
// starts the references from the measured state again.
TEST(App, AResetNodeTurnsTheDrivesOffAndReEnablingWorks) {
  AppHarness h(2);
  h.Boot();
  h.Enable();
  h.Run(5);
  ASSERT_TRUE(h.motors.enabled);
  h.Nmt(0x81);  // reset node
  h.Run(2);
  EXPECT_FALSE(h.motors.enabled);
  EXPECT_EQ(Masked(h.Statusword()), 0x0240);
  h.Nmt(0x01);
  h.Enable();
  h.Run(20);
  EXPECT_TRUE(h.motors.enabled);
  EXPECT_EQ(Masked(h.Statusword()), 0x0237);
  EXPECT_EQ(h.app->drive().latched(), 0);
}

TEST(App, ParametersSurviveSaveAndPowerCycle) {
  AppHarness h(1);
  h.Boot();
  EXPECT_EQ(h.Set<float>(0x2050, 1, 7.5f), 0u);
  EXPECT_EQ(h.Set<uint32_t>(0x1010, 1, kSave), 0u);
  h.PowerOn();
  EXPECT_FLOAT_EQ(h.ReadFloat(0x2050, 1), 7.5f);
  EXPECT_EQ(h.app->controller().parameters().loop.position_kp, 7.5f);
  // Restore defaults: effective after the next reset.
  EXPECT_EQ(h.Set<uint32_t>(0x1011, 1, kLoad), 0u);
  EXPECT_FLOAT_EQ(h.ReadFloat(0x2050, 1), 7.5f);
  h.PowerOn();
  EXPECT_FLOAT_EQ(h.ReadFloat(0x2050, 1),
                  od::kDefaults.loop_gains.position_kp);  // the EDS default
  EXPECT_EQ(h.Read(0x2000, 1), 3u);  // and the factory geometry again
}

// A save cut short by a reset: the previous parameters come back.
TEST(App, ATornSaveKeepsThePreviousParameters) {
  AppHarness h(1);
  h.Boot();
  EXPECT_EQ(h.Set<float>(0x2050, 1, 7.5f), 0u);
  EXPECT_EQ(h.Set<uint32_t>(0x1010, 1, kSave), 0u);
  EXPECT_EQ(h.Set<float>(0x2050, 1, 9.0f), 0u);
  h.storage.budget = 100;  // power fails 100 bytes into the next save
  EXPECT_EQ(h.Set<uint32_t>(0x1010, 1, kSave), kAbortGeneral);
  h.storage.budget = -1;
  const size_t before = h.can.sent.size();
  h.PowerOn();
  EXPECT_FLOAT_EQ(h.ReadFloat(0x2050, 1), 7.5f);
  for (uint16_t code : h.EmcyCodes(before)) EXPECT_NE(code, 0x5530);
}

TEST(App, CorruptStorageIsReportedAndDefaultsLoad) {
  AppHarness h(1);
  h.Boot();
  EXPECT_EQ(h.Set<float>(0x2050, 1, 7.5f), 0u);
  EXPECT_EQ(h.Set<uint32_t>(0x1010, 1, kSave), 0u);
  h.storage.bytes[ParameterStore(h.storage).SlotOffset(0) + 40] ^= 0x5A;
  h.PowerOn();
  h.Run(2);
  const std::vector<uint16_t> codes = h.EmcyCodes();
  EXPECT_NE(std::find(codes.begin(), codes.end(), 0x5530), codes.end());
  EXPECT_FLOAT_EQ(h.ReadFloat(0x2050, 1), od::kDefaults.loop_gains.position_kp);
  EXPECT_EQ(h.app->parameter_error(), ParamError::kOk);
}

// The e-stop is a quick stop that holds the cables (docs/safety.md): EMCY
// 0xFF06 once, Quick stop active with the drives on, 0x603F = 0xFF06; an
// enable is refused while it is pressed; released, the EMCY ends and an
// enable resumes (16).
TEST(App, TheEStopQuickStopsHoldingTheCablesUntilReleased) {
  AppHarness h(1);
  h.Boot();
  h.Enable();
  h.Run(5);
  const size_t before = h.can.sent.size();
  h.estop.asserted = true;
  h.Run(2);
  EXPECT_TRUE(h.motors.enabled);
  EXPECT_EQ(Masked(h.Statusword()), 0x0217);  // quick stop active
  EXPECT_EQ(h.Read(0x603F, 0), 0xFF06u);
  const std::vector<testing::SentFrame> emcy = h.SentWithId(0x81, before);
  ASSERT_EQ(emcy.size(), 1u);
  EXPECT_EQ(testing::Hex(emcy[0].frame), "06FF810000000000");  // errors.yaml
  h.Controlword(0x0F);  // pressed: no enable
  h.Run(2);
  EXPECT_EQ(Masked(h.Statusword()), 0x0217);
  EXPECT_TRUE(h.motors.enabled);
  h.estop.asserted = false;
  h.Run(2);
  h.Controlword(0x07);
  h.Controlword(0x0F);
  h.Run(2);
  EXPECT_EQ(Masked(h.Statusword()), 0x0237);  // operation enabled
  h.Run(60);  // the EMCY inhibit time (0x1015: 50 ms) spaces the frames
  const std::vector<uint16_t> codes = h.EmcyCodes(before);
  ASSERT_EQ(codes.size(), 2u);
  EXPECT_EQ(codes[1], 0x0000);  // error reset
  EXPECT_EQ(h.Read(0x1001, 0), 0u);
}

// With the drives off the e-stop takes Switched on to Switch on disabled
// (10), and nothing enables while it is pressed.
TEST(App, TheEStopKeepsTheDrivesOffWhilePressed) {
  AppHarness h(1);
  h.Boot();
  h.Controlword(0x06);
  h.Controlword(0x07);
  h.estop.asserted = true;
  h.Run(2);
  EXPECT_EQ(Masked(h.Statusword()), 0x0240);
  h.Controlword(0x06);
  h.Controlword(0x0F);
  h.Run(2);
  EXPECT_FALSE(h.motors.enabled);
}

TEST(App, AStalledControlStepIsALoopOverrunFault) {
  AppHarness h(1);
  h.Boot();
  h.Enable();
  h.Run(5);
  const size_t before = h.can.sent.size();
  h.clock.Advance(10'000);  // 10 periods missed: the default limit
  h.Run(2);
  EXPECT_TRUE(h.motors.enabled);
  EXPECT_TRUE(h.EmcyCodes(before).empty());
  h.clock.Advance(30'000);  // 30 more, before any drained
  h.Run(2);
  EXPECT_FALSE(h.motors.enabled);
  EXPECT_EQ(Masked(h.Statusword()), 0x0208);
  EXPECT_EQ(h.Read(0x603F, 0), 0x6100u);
  const std::vector<testing::SentFrame> emcy = h.SentWithId(0x81, before);
  ASSERT_EQ(emcy.size(), 1u);
  float missed = 0.0f;
  std::memcpy(&missed, emcy[0].frame.data + 4, sizeof(missed));
  EXPECT_EQ(testing::Hex(emcy[0].frame).substr(0, 8), "00610100");
  EXPECT_GT(missed, 30.0f);  // 30 and what was left of the first 10
  EXPECT_LE(missed, 40.0f);
  h.Controlword(0x00);
  h.Controlword(0x80);
  EXPECT_EQ(Masked(h.Statusword()), 0x0240);
}

// Lets the host heartbeat (0x77F) lapse after one last beat; returns the
// time of that beat.
uint64_t LastHostHeartbeat(AppHarness& h) {
  h.Receive(0x77F, "05");
  return h.clock.now_us;  // read at the next step
}

// Issue 3: loss of the host heartbeat puts the module in its safe state
// within twice the consumer time (300 ms), with an EMCY. By default (0x6007
// = 3, quick stop) that is holding its cables, drives on: a cable arm whose
// motors let go falls (issue 8).
TEST(App, LosingTheHostHeartbeatQuickStopsWithinTwiceTheConsumerTime) {
  AppHarness h(3);
  h.Boot();
  EXPECT_EQ(h.Read(0x6007, 0), 3u);  // the EDS default
  h.Enable();
  h.Run(5);
  ASSERT_TRUE(h.motors.enabled);
  const size_t before = h.can.sent.size();
  const uint64_t last_heartbeat = LastHostHeartbeat(h);
  uint64_t held_at = 0;
  for (int ms = 0; ms < 600 && held_at == 0; ++ms) {
    h.Run(1);
    if (h.app->drive().QuickStopActive()) held_at = h.clock.now_us;
  }
  ASSERT_NE(held_at, 0u);
  EXPECT_GE(held_at - last_heartbeat, 300000u);
  EXPECT_LE(held_at - last_heartbeat, 600000u);
  EXPECT_EQ(h.EmcyCodes(before), std::vector<uint16_t>{0x8130});
  h.Run(100);
  EXPECT_EQ(Masked(h.Statusword()), 0x0217);  // quick stop active
  EXPECT_TRUE(h.motors.enabled);
  EXPECT_EQ(h.app->drive().latched(), 0);
  EXPECT_EQ(h.Read(0x603F, 0), 0x8130u);  // why it holds
  EXPECT_EQ(h.Read(0x1001, 0), 0x11u);    // generic + communication
  EXPECT_EQ(h.Read(0x1003, 1) & 0xFFFF, 0x8130u);
  EXPECT_EQ(h.app->node().state(), canopen::NmtState::kPreOperational);
  // The host is back: the communication error ends (CiA 301), the drive
  // holds on until the host moves it, and enable operation (16) does so
  // without a fault reset.
  h.HostHeartbeat();
  h.Run(60);  // the EMCY inhibit time
  EXPECT_EQ(h.Read(0x1001, 0), 0u);
  EXPECT_EQ(Masked(h.Statusword()), 0x0217);
  EXPECT_EQ(h.Read(0x603F, 0), 0x8130u);
  h.Controlword(0x0F);
  h.Run(2);
  EXPECT_EQ(Masked(h.Statusword()), 0x0237);
  EXPECT_EQ(h.Read(0x603F, 0), 0u);
}

// 0x6007 = 1: the fault signal. Every drive state faults (as the module
// did before issue 8), and the fault resets only once the host is back.
TEST(App, AbortConnectionOptionFaultFaultsUntilTheHostIsBack) {
  AppHarness h(3);
  h.Boot();
  EXPECT_EQ(h.Set<int16_t>(0x6007, 0, 1), 0u);
  h.Enable();
  h.Run(5);
  const size_t before = h.can.sent.size();
  const uint64_t last_heartbeat = LastHostHeartbeat(h);
  uint64_t off_at = 0;
  for (int ms = 0; ms < 600 && off_at == 0; ++ms) {
    h.Run(1);
    if (!h.motors.enabled) off_at = h.clock.now_us;
  }
  ASSERT_NE(off_at, 0u);
  EXPECT_GE(off_at - last_heartbeat, 300000u);
  EXPECT_LE(off_at - last_heartbeat, 600000u);
  EXPECT_EQ(h.EmcyCodes(before), std::vector<uint16_t>{0x8130});
  h.Run(2);  // fault reaction, then Fault
  EXPECT_EQ(Masked(h.Statusword()), 0x0208);
  EXPECT_TRUE(h.app->drive().latched() & kFaultHeartbeat);
  EXPECT_EQ(h.Read(0x603F, 0), 0x8130u);
  // A reset while the host is still gone (this host sends no heartbeat).
  h.Controlword(0x00);
  h.Controlword(0x80);
  h.Run(2);
  EXPECT_EQ(Masked(h.Statusword()), 0x0208);
  h.HostHeartbeat();
  h.Controlword(0x00);
  h.Controlword(0x80);
  h.Run(2);
  EXPECT_EQ(Masked(h.Statusword()), 0x0240);
  EXPECT_EQ(h.Read(0x603F, 0), 0u);
}

// A module that was never enabled faults too with option 1 (the fault
// signal acts in every state); with the default it stays where it is.
TEST(App, AnIdleModuleFaultsOnlyWithOptionFault) {
  for (int16_t option : {1, 3}) {
    AppHarness h(2);
    h.Boot();
    EXPECT_EQ(h.Set<int16_t>(0x6007, 0, option), 0u);
    LastHostHeartbeat(h);
    h.Run(700);
    EXPECT_EQ(Masked(h.Statusword()), option == 1 ? 0x0208 : 0x0240);
    EXPECT_EQ(h.Read(0x603F, 0), option == 1 ? 0x8130u : 0u);
    EXPECT_FALSE(h.motors.enabled);
  }
}

// 0x6007 = 2: the disable voltage command (9): motors off, switch on
// disabled, no fault; the next enable needs no reset.
TEST(App, AbortConnectionOptionDisableVoltageTurnsTheDrivesOff) {
  AppHarness h(2);
  h.Boot();
  EXPECT_EQ(h.Set<int16_t>(0x6007, 0, 2), 0u);
  h.Enable();
  h.Run(5);
  ASSERT_TRUE(h.motors.enabled);
  LastHostHeartbeat(h);
  h.Run(700);
  EXPECT_FALSE(h.motors.enabled);
  EXPECT_EQ(Masked(h.Statusword()), 0x0240);
  EXPECT_EQ(h.app->drive().latched(), 0);
  EXPECT_EQ(h.Read(0x603F, 0), 0x8130u);
  h.HostHeartbeat();
  h.Enable();
  h.Run(2);
  EXPECT_EQ(Masked(h.Statusword()), 0x0237);
  EXPECT_EQ(h.Read(0x603F, 0), 0u);
}

// 0x6007 = 0: no action. The module stays enabled on its last setpoint;
// only the EMCY and the NMT reaction (0x1029 sub 1) happen.
TEST(App, AbortConnectionOptionNoActionKeepsOperationEnabled) {
  AppHarness h(2);
  h.Boot();
  EXPECT_EQ(h.Set<int16_t>(0x6007, 0, 0), 0u);
  h.Enable();
  h.Run(5);
  const size_t before = h.can.sent.size();
  LastHostHeartbeat(h);
  h.Run(700);
  EXPECT_EQ(h.EmcyCodes(before), std::vector<uint16_t>{0x8130});
  EXPECT_EQ(Masked(h.Statusword()), 0x0237);
  EXPECT_TRUE(h.motors.enabled);
  EXPECT_EQ(h.Read(0x603F, 0), 0u);
  EXPECT_EQ(h.app->node().state(), canopen::NmtState::kPreOperational);
}

// 0x6007 takes only CiA 402's values 0..3 (EDS limits); it can change
// while the drives are on (it is read when the host is lost) and it is an
// application parameter (0x1010 sub 3).
TEST(App, TheAbortConnectionOptionCodeIsAStoredParameter) {
  AppHarness h(1);
  h.Boot();
  EXPECT_EQ(h.Set<int16_t>(0x6007, 0, 4), 0x06090031u);   // value too high
  EXPECT_EQ(h.Set<int16_t>(0x6007, 0, -1), 0x06090032u);  // value too low
  h.Enable();
  h.Run(2);
  EXPECT_EQ(h.Set<int16_t>(0x6007, 0, 2), 0u);
  h.Controlword(0x00);
  EXPECT_EQ(h.Set<uint32_t>(0x1010, 3, kSave), 0u);
  h.PowerOn();
  EXPECT_EQ(h.Read(0x6007, 0), 2u);
  EXPECT_EQ(h.Set<uint32_t>(0x1011, 3, kLoad), 0u);
  h.PowerOn();
  EXPECT_EQ(h.Read(0x6007, 0), 3u);
}

TEST(App, ConfigurationIsRefusedWhileTheDrivesAreOn) {
  AppHarness h(1);
  h.Boot();
  h.Enable();
  h.Run(2);
  EXPECT_EQ(h.Set<float>(0x2010, 1, 1.0f), kAbortDeviceState);
  EXPECT_EQ(h.Set<float>(0x2060, 3, 9.0f), kAbortDeviceState);
  EXPECT_EQ(h.Set<int16_t>(0x2102, 1, 2000), 0u);  // a process value is fine
  h.Controlword(0x00);
  EXPECT_EQ(h.Set<float>(0x2060, 3, 9.0f), 0u);
  EXPECT_FLOAT_EQ(h.app->controller().parameters().limits.following_error_mm,
                  9.0f);
}

TEST(App, EnumerationsOutsideTheirValuesAreRefused) {
  AppHarness h(1);
  h.Boot();
  EXPECT_EQ(h.Set<uint8_t>(0x2000, 1, 2), kAbortInvalidValue);  // joint type
  EXPECT_EQ(h.Set<uint8_t>(0x2210, 0, 2), kAbortInvalidValue);  // capture
  EXPECT_EQ(h.Set<uint8_t>(0x2210, 0, 1), 0u);
  EXPECT_EQ(h.Set<uint8_t>(0x2210, 0, 0), 0u);
}

// A bad configuration written over SDO is not run: enabling faults with
// 0x6320 until it is fixed.
TEST(App, AnInvalidConfigurationCannotBeEnabled) {
  AppHarness h(1);
  h.Boot();
  EXPECT_EQ(h.Set<float>(0x2030, 3, 0.0f), 0u);  // drum radius 0
  EXPECT_EQ(h.app->parameter_error(), ParamError::kActuation);
  h.Enable();
  EXPECT_EQ(Masked(h.Statusword()), 0x0208);
  EXPECT_EQ(h.Set<float>(0x2030, 3, 10.0f), 0u);
  EXPECT_EQ(h.app->parameter_error(), ParamError::kOk);
  h.Controlword(0x80);
  h.Controlword(0x00);
  h.Enable();
  EXPECT_EQ(Masked(h.Statusword()), 0x0237);
}

TEST(App, TelemetryIsInTheEdsUnits) {
  AppHarness h(2);
  h.Boot();
  const Parameters p = testing::FactoryParameters(2);
  const core::ModuleGeometry<float> g = ModuleGeometryOf(p);
  const CableUnits units(p);
  // The encoders where the elbow at alpha = 0.3 rad puts them: the free
  // cable that is l long under the cable's tension (cable_units.h).
  core::JointVector<float> q(1);
  q(0) = 0.3f;
  const core::CableVector<float> l =
      core::CableLengths(g, core::ModuleRotation(g, q));
  const float tension[2] = {0.0f, 37.5f};
  h.echo_tensions = false;
  h.sensors.volts[0] = 0.0f;
  h.sensors.volts[1] = 1.5f;  // 37.5 N at 25 N/V
  for (int i = 0; i < 2; ++i) {
    h.encoders.counts[i] = units.Counts(units.FreeMm(l(i), tension[i]), 0,
                                        p.geometry.home_length_mm[i]);
  }
  h.Run(20);
  const float length1 = units.StretchedMm(
      units.LengthMm(h.encoders.counts[1], 0, p.geometry.home_length_mm[1]),
      tension[1]);
  EXPECT_NEAR(length1, l(1), 0.005f);
  EXPECT_EQ(h.Read(0x2200, 2),
            static_cast<uint32_t>(std::lround(length1 / 0.01f)));
  EXPECT_EQ(static_cast<int16_t>(h.Read(0x2201, 2)), 3750);
  EXPECT_NEAR(static_cast<int16_t>(h.Read(0x2202, 1)), 3000, 3);  // 1e-4 rad
  EXPECT_LT(h.Read(0x2203, 0), 2u);  // FK residual under 0.02 mm
  // Unused cables and joints read 0.
  EXPECT_EQ(h.Read(0x2200, 3), 0u);
  EXPECT_EQ(h.Read(0x2202, 2), 0u);
}

TEST(App, CaptureOnSyncLatchesTheCableLengths) {
  AppHarness h(1);
  h.Boot();
  h.encoders.counts[2] = -1000;
  h.Run(2);
  EXPECT_EQ(h.Set<uint8_t>(0x2210, 0, 1), 0u);
  EXPECT_EQ(h.Read(0x2210, 0), 1u);
  h.Sync();
  EXPECT_EQ(h.Read(0x2210, 0), 2u);
  const Parameters p = testing::FactoryParameters(1);
  EXPECT_FLOAT_EQ(
      h.ReadFloat(0x2211, 3),
      p.geometry.home_length_mm[2] + 1000.0f * CableUnits(p).mm_per_count());
  EXPECT_FLOAT_EQ(h.ReadFloat(0x2211, 1), p.geometry.home_length_mm[0]);
}

TEST(App, OutOfLimitSetpointsAreRejectedWithAnEmcy) {
  AppHarness h(2);  // elbow: alpha in [0, 140 deg]
  h.Boot();
  h.Enable();
  h.Run(5);
  const size_t before = h.can.sent.size();
  EXPECT_EQ(h.Set<int16_t>(0x2100, 1, 25000), 0u);  // 2.5 rad > 2.443
  h.Run(2);
  const std::vector<testing::SentFrame> emcy = h.SentWithId(0x82, before);
  ASSERT_EQ(emcy.size(), 1u);
  float value;
  std::memcpy(&value, emcy[0].frame.data + 4, 4);
  EXPECT_EQ(emcy[0].frame.data[0] | emcy[0].frame.data[1] << 8, 0xFF05);
  EXPECT_EQ(emcy[0].frame.data[3], 1);  // joint 1
  EXPECT_FLOAT_EQ(value, 2.5f);
  // Not a fault: still enabled, and the next good setpoint clears it.
  EXPECT_EQ(Masked(h.Statusword()), 0x0237);
  EXPECT_EQ(h.Set<int16_t>(0x2100, 1, 1000), 0u);
  h.Run(60);  // after the EMCY inhibit time
  EXPECT_EQ(h.EmcyCodes(before).back(), 0x0000);
}

TEST(App, TheModeOfOperationIsShownAndSwitchable) {
  AppHarness h(2);
  h.Boot();
  EXPECT_EQ(static_cast<int8_t>(h.Read(0x6061, 0)), -1);
  h.Enable();
  EXPECT_EQ(h.Set<int8_t>(0x6060, 0, -3), 0u);
  h.Run(2);
  EXPECT_EQ(static_cast<int8_t>(h.Read(0x6061, 0)), -3);
  EXPECT_EQ(h.app->controller().mode(), Mode::kCableTensions);
  EXPECT_EQ(h.Set<int8_t>(0x6060, 0, -2), 0u);
  EXPECT_EQ(h.app->controller().mode(), Mode::kCableLengths);
}

// Closed loop over the bus: the elbow on the minimal plant, driven as the
// host drives it: SYNC every 4 ms, RPDO1 (controlword and joint setpoints)
// each cycle, host heartbeats every 100 ms; TPDO1 reports the statusword
// and the joint angle.
TEST(App, JointSetpointsOverThePdosMoveTheModule) {
  AppHarness h(2);
  const Parameters p = testing::FactoryParameters(2);
  h.plant =
      std::make_unique<testing::CablePlant>(p, testing::CablePlant::Config{});
  h.plant->Write(&h.encoders, &h.sensors);
  h.Boot();
  h.HostHeartbeat();
  h.Controlword(0x06);
  auto rpdo = [&](uint16_t cw, int16_t alpha) {
    char hex[32];
    std::snprintf(hex, sizeof(hex), "%02X%02X%02X%02X00000000", cw & 0xFF,
                  cw >> 8, static_cast<uint16_t>(alpha) & 0xFF,
                  static_cast<uint16_t>(alpha) >> 8);
    h.Receive(0x202, hex);
  };
  // Ramp alpha from 0 to 0.8 rad over 1.6 s (0.5 rad/s), then hold.
  for (int cycle = 0; cycle < 750; ++cycle) {
    const float t = static_cast<float>(cycle) * 0.004f;
    const float alpha = std::fmin(0.8f, 0.5f * t);
    rpdo(0x0F, static_cast<int16_t>(std::lround(alpha / 1e-4f)));
    h.Receive(0x080, "");
    if (cycle % 25 == 0) h.Receive(0x77F, "05");
    h.Run(4);
  }
  EXPECT_EQ(h.app->drive().latched(), 0)
      << FirstFaultCode(h.app->drive().latched());
  const std::vector<testing::SentFrame> tpdo = h.SentWithId(0x182);
  ASSERT_GT(tpdo.size(), 700u);  // one per SYNC
  const hal::CanFrame& last = tpdo.back().frame;
  EXPECT_EQ((last.data[0] | last.data[1] << 8) & 0x027F, 0x0237);
  const int16_t alpha = static_cast<int16_t>(last.data[2] | last.data[3] << 8);
  EXPECT_NEAR(alpha * 1e-4, 0.8, 0.03);
  const core::JointVector<double> plant_q = core::ModuleJoints(
      ModuleGeometryOf(p).Cast<double>(), h.plant->rotation());
  EXPECT_NEAR(plant_q(0), 0.8, 0.03);
}

// Issue 8: the host goes after a move (a one-shot `cdra move` exits). The
// elbow, loaded as by gravity (2 N m: 1 kg at 200 mm), quick-stops and
// holds the target; the next host enables it again from quick stop active
// the way cdra.bus does (from the setpoint the module holds, 0x2100:
// controlword 0x0F, then RPDO1) and it goes on from the held pose without
// a jump: the loops resume as they were (ModuleController::Resume).
TEST(App, AfterTheHostIsLostTheLoadedElbowHoldsAndTheNextHostGoesOn) {
  AppHarness h(2);
  const Parameters p = testing::FactoryParameters(2);
  testing::CablePlant::Config loaded;
  loaded.load_nm = core::Vec3<double>(0.0, 2.0, 0.0);
  h.plant = std::make_unique<testing::CablePlant>(p, loaded);
  h.plant->Write(&h.encoders, &h.sensors);
  h.Boot();
  const auto plant_alpha = [&] {
    return core::ModuleJoints(ModuleGeometryOf(p).Cast<double>(),
                              h.plant->rotation())(0);
  };
  const auto rpdo = [&](float alpha) {
    char hex[32];
    const auto a = static_cast<uint16_t>(std::lround(alpha / 1e-4f));
    std::snprintf(hex, sizeof(hex), "0F00%02X%02X00000000", a & 0xFF, a >> 8);
    h.Receive(0x202, hex);
  };
  // A host streams a move: SYNC and RPDO1 every 4 ms, heartbeats every
  // 100 ms; `from` the angle the ramp starts at (0.5 rad/s).
  const auto move = [&](float from, float to, int cycles) {
    for (int cycle = 0; cycle < cycles; ++cycle) {
      const float t = static_cast<float>(cycle) * 0.004f;
      const float step = std::fmin(std::fabs(to - from), 0.5f * t);
      rpdo(from + std::copysign(step, to - from));
      h.Receive(0x080, "");
      if (cycle % 25 == 0) h.Receive(0x77F, "05");
      h.Run(4);
    }
  };
  h.HostHeartbeat();
  // The integral term carries the load without creep (a pure P loop would
  // hold it with a static error).
  EXPECT_EQ(h.Set<float>(0x2050, 2, 20.0f), 0u);
  h.Controlword(0x06);
  move(0.0f, 0.5f, 750);
  ASSERT_EQ(h.app->drive().state(), DriveState::kOperationEnabled)
      << std::hex << FirstFaultCode(h.app->drive().latched());
  const double arrived = plant_alpha();
  EXPECT_NEAR(arrived, 0.5, 0.01);

  // The host is gone: within 0.6 s the module quick-stops; it holds.
  h.Run(600);
  ASSERT_EQ(Masked(h.Statusword()), 0x0217);
  double worst = 0.0;
  for (int ms = 0; ms < 3000; ms += 10) {
    h.Run(10);
    worst = std::fmax(worst, std::fabs(plant_alpha() - 0.5));
  }
  EXPECT_LT(worst, 0.01) << "the held pose drifted";
  const double held = plant_alpha();
  const core::CableVector<double> t = h.plant->Tensions();
  EXPECT_GE(t.minCoeff(), p.limits.min_tension_n * 0.9) << "tension held";

  // The next host: the setpoint it finds, enable operation (16).
  h.Nmt(0x01);
  h.HostHeartbeat();
  const auto setpoint = static_cast<int16_t>(h.Read(0x2100, 1));
  EXPECT_EQ(setpoint, 5000);
  h.Controlword(0x0F);
  EXPECT_EQ(Masked(h.Statusword()), 0x0237);
  double jump = 0.0;
  for (int cycle = 0; cycle < 250; ++cycle) {  // 1 s holding on RPDO1
    rpdo(static_cast<float>(setpoint) * 1e-4f);
    h.Receive(0x080, "");
    if (cycle % 25 == 0) h.Receive(0x77F, "05");
    h.Run(4);
    jump = std::fmax(jump, std::fabs(plant_alpha() - held));
  }
  EXPECT_LT(jump, 0.5e-3) << "re-enabling moved the elbow";
  move(static_cast<float>(setpoint) * 1e-4f, 0.8f, 500);
  EXPECT_EQ(h.app->drive().latched(), 0)
      << FirstFaultCode(h.app->drive().latched());
  EXPECT_NEAR(plant_alpha(), 0.8, 0.01);
}

}  // namespace
}  // namespace cdra::app
