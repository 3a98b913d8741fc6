#include "cdra/app/drive_state_machine.h"

#include <gtest/gtest.h>

namespace cdra::app {
namespace {

using S = DriveState;
using C = DriveCommand;

// Controlwords as a CiA 402 master sends them.
constexpr uint16_t kShutdown = 0x06;
constexpr uint16_t kSwitchOn = 0x07;  // also "disable operation"
constexpr uint16_t kEnable = 0x0F;    // switch on + enable operation
constexpr uint16_t kDisableVoltage = 0x00;
constexpr uint16_t kQuickStop = 0x02;
constexpr uint16_t kFaultReset = 0x80;

// The state-coding bits of the statusword (CiA 402): mask and value.
struct Coding {
  uint16_t mask, value;
};
Coding CodingOf(S s) {
  switch (s) {
    case S::kNotReadyToSwitchOn:
      return {0x4F, 0x00};
    case S::kSwitchOnDisabled:
      return {0x4F, 0x40};
    case S::kReadyToSwitchOn:
      return {0x6F, 0x21};
    case S::kSwitchedOn:
      return {0x6F, 0x23};
    case S::kOperationEnabled:
      return {0x6F, 0x27};
    case S::kQuickStopActive:
      return {0x6F, 0x07};
    case S::kFaultReactionActive:
      return {0x4F, 0x0F};
    case S::kFault:
      return {0x4F, 0x08};
  }
  return {0, 0};
}

// A machine brought to `target` by the usual commands.
DriveStateMachine In(S target) {
  DriveStateMachine m;
  if (target == S::kNotReadyToSwitchOn) return m;
  m.InitialisationDone();
  switch (target) {
    case S::kSwitchOnDisabled:
      break;
    case S::kReadyToSwitchOn:
      m.WriteControlword(kShutdown);
      break;
    case S::kSwitchedOn:
      m.WriteControlword(kShutdown);
      m.WriteControlword(kSwitchOn);
      break;
    case S::kOperationEnabled:
      m.WriteControlword(kShutdown);
      m.WriteControlword(kEnable);
      break;
    case S::kQuickStopActive:
      m.WriteControlword(kShutdown);
      m.WriteControlword(kEnable);
      m.WriteControlword(kQuickStop);
      break;
    case S::kFaultReactionActive:
      m.Update(kFaultTensionHigh);
      break;
    case S::kFault:
      m.Update(kFaultTensionHigh);
      m.Update(kFaultTensionHigh);
      break;
    default:
      break;
  }
  EXPECT_EQ(m.state(), target);
  return m;
}

TEST(DecodeControlword, CommandCoding) {
  EXPECT_EQ(DecodeControlword(0x06, 0), C::kShutdown);
  EXPECT_EQ(DecodeControlword(0x0E, 0), C::kShutdown);  // bit 3 don't care
  EXPECT_EQ(DecodeControlword(0x07, 0), C::kSwitchOn);
  EXPECT_EQ(DecodeControlword(0x0F, 0), C::kEnableOperation);
  for (uint16_t cw : {0x00, 0x01, 0x04, 0x05, 0x08, 0x0D}) {
    EXPECT_EQ(DecodeControlword(cw, 0), C::kDisableVoltage) << cw;
  }
  for (uint16_t cw : {0x02, 0x03, 0x0A, 0x0B}) {
    EXPECT_EQ(DecodeControlword(cw, 0), C::kQuickStop) << cw;
  }
  // Fault reset is the rising edge of bit 7, whatever the low bits.
  EXPECT_EQ(DecodeControlword(0x80, 0x00), C::kFaultReset);
  EXPECT_EQ(DecodeControlword(0x8F, 0x0F), C::kFaultReset);
  EXPECT_EQ(DecodeControlword(0x80, 0x80), C::kNone);
  EXPECT_EQ(DecodeControlword(0x86, 0x80), C::kNone);
  // Manufacturer and halt bits do not change the command.
  EXPECT_EQ(DecodeControlword(0x010F, 0), C::kEnableOperation);
  EXPECT_EQ(DecodeControlword(0xF806, 0), C::kShutdown);
}

TEST(DriveStateMachine, PowerOnIsNotReadyThenSwitchOnDisabled) {
  DriveStateMachine m;
  EXPECT_EQ(m.state(), S::kNotReadyToSwitchOn);
  EXPECT_EQ(m.Statusword({}), 0x0000);
  m.WriteControlword(kShutdown);  // no command is taken before init
  EXPECT_EQ(m.state(), S::kNotReadyToSwitchOn);
  m.InitialisationDone();  // 1
  EXPECT_EQ(m.state(), S::kSwitchOnDisabled);
  EXPECT_EQ(m.Statusword({}), 0x0240);  // switch on disabled + remote
  EXPECT_FALSE(m.DrivesEnabled());
}

// Every transition of the CiA 402 device control state machine.
TEST(DriveStateMachine, EveryTransition) {
  struct Row {
    int number;
    S from;
    uint16_t cw;
    S to;
  };
  const Row rows[] = {
      {2, S::kSwitchOnDisabled, kShutdown, S::kReadyToSwitchOn},
      {3, S::kReadyToSwitchOn, kSwitchOn, S::kSwitchedOn},
      {34, S::kReadyToSwitchOn, kEnable, S::kOperationEnabled},
      {4, S::kSwitchedOn, kEnable, S::kOperationEnabled},
      {5, S::kOperationEnabled, kSwitchOn, S::kSwitchedOn},
      {6, S::kSwitchedOn, kShutdown, S::kReadyToSwitchOn},
      {7, S::kReadyToSwitchOn, kDisableVoltage, S::kSwitchOnDisabled},
      {7, S::kReadyToSwitchOn, kQuickStop, S::kSwitchOnDisabled},
      {8, S::kOperationEnabled, kShutdown, S::kReadyToSwitchOn},
      {9, S::kOperationEnabled, kDisableVoltage, S::kSwitchOnDisabled},
      {10, S::kSwitchedOn, kDisableVoltage, S::kSwitchOnDisabled},
      {10, S::kSwitchedOn, kQuickStop, S::kSwitchOnDisabled},
      {11, S::kOperationEnabled, kQuickStop, S::kQuickStopActive},
      {12, S::kQuickStopActive, kDisableVoltage, S::kSwitchOnDisabled},
      {16, S::kQuickStopActive, kEnable, S::kOperationEnabled},
  };
  for (const Row& r : rows) {
    DriveStateMachine m = In(r.from);
    m.WriteControlword(r.cw);
    EXPECT_EQ(m.state(), r.to) << "transition " << r.number;
    const Coding c = CodingOf(r.to);
    EXPECT_EQ(m.Statusword({}) & c.mask, c.value) << "transition " << r.number;
    EXPECT_TRUE(m.Statusword({}) & kSwRemote);
    const bool powered =
        r.to == S::kOperationEnabled || r.to == S::kQuickStopActive;
    EXPECT_EQ(m.DrivesEnabled(), powered) << "transition " << r.number;
    EXPECT_EQ(bool(m.Statusword({}) & kSwVoltageEnabled),
              powered || r.to == S::kSwitchedOn);
  }
}

// Commands a state does not accept change nothing.
TEST(DriveStateMachine, CommandsOutOfTurnAreIgnored) {
  struct Row {
    S state;
    uint16_t cw;
  };
  const Row rows[] = {
      {S::kSwitchOnDisabled, kSwitchOn},
      {S::kSwitchOnDisabled, kEnable},
      {S::kSwitchOnDisabled, kQuickStop},
      {S::kSwitchOnDisabled, kDisableVoltage},
      {S::kQuickStopActive, kShutdown},
      {S::kQuickStopActive, kSwitchOn},
      {S::kQuickStopActive, kQuickStop},
      {S::kFault, kShutdown},
      {S::kFault, kEnable},
      {S::kFaultReactionActive, kFaultReset},
      {S::kFaultReactionActive, kShutdown},
  };
  for (const Row& r : rows) {
    DriveStateMachine m = In(r.state);
    m.WriteControlword(r.cw);
    EXPECT_EQ(m.state(), r.state) << ToString(r.state) << " cw " << r.cw;
  }
}

// A fault from any state: fault reaction (drives off at once), then Fault,
// latched until a reset finds its cause gone.
TEST(DriveStateMachine, FaultsLatchUntilResetWithTheCauseGone) {
  for (S from : {S::kSwitchOnDisabled, S::kReadyToSwitchOn, S::kSwitchedOn,
                 S::kOperationEnabled, S::kQuickStopActive}) {
    DriveStateMachine m = In(from);
    EXPECT_EQ(m.Update(kFaultTensionHigh), kFaultTensionHigh);  // 13
    EXPECT_EQ(m.state(), S::kFaultReactionActive);
    EXPECT_FALSE(m.DrivesEnabled());
    EXPECT_EQ(m.Update(kFaultTensionHigh), 0);  // reported once
    EXPECT_EQ(m.state(), S::kFault);            // 14
    EXPECT_EQ(m.latched(), kFaultTensionHigh);
    // The cause is still there: a reset does not clear it.
    m.WriteControlword(kFaultReset);
    EXPECT_EQ(m.state(), S::kFault);
    m.WriteControlword(kDisableVoltage);
    // Gone now, but latched: Fault stays until the reset.
    m.Update(0);
    EXPECT_EQ(m.state(), S::kFault);
    EXPECT_EQ(m.latched(), kFaultTensionHigh);
    m.WriteControlword(kFaultReset);  // 15
    EXPECT_EQ(m.state(), S::kSwitchOnDisabled) << ToString(from);
    EXPECT_EQ(m.latched(), 0);
    EXPECT_EQ(m.Statusword({}) & 0x4F, 0x40);
  }
}

TEST(DriveStateMachine, ResetNeedsARisingEdge) {
  DriveStateMachine m = In(S::kFault);
  m.WriteControlword(kFaultReset);  // cause present: stays
  m.Update(0);
  m.WriteControlword(kFaultReset);  // bit 7 still high: no edge
  EXPECT_EQ(m.state(), S::kFault);
  m.WriteControlword(0);
  m.WriteControlword(kFaultReset);
  EXPECT_EQ(m.state(), S::kSwitchOnDisabled);
}

TEST(DriveStateMachine, AResetClearsOnlyTheFaultsThatAreGone) {
  DriveStateMachine m = In(S::kOperationEnabled);
  m.Update(kFaultFollowing | kFaultTensionHigh);
  // The following error is gone, the overload is not.
  m.Update(kFaultTensionHigh);
  m.WriteControlword(kFaultReset);
  EXPECT_EQ(m.state(), S::kFault);
  EXPECT_EQ(m.latched(), kFaultTensionHigh);
  // A new fault while in Fault is latched and reported, no new reaction.
  EXPECT_EQ(m.Update(kFaultTensionHigh | kFaultHeartbeat), kFaultHeartbeat);
  EXPECT_EQ(m.state(), S::kFault);
  m.Update(0);
  m.WriteControlword(0);
  m.WriteControlword(kFaultReset);
  EXPECT_EQ(m.state(), S::kSwitchOnDisabled);
}

TEST(DriveStateMachine, EnablingWithoutAUsableConfigurationFaults) {
  DriveStateMachine m = In(S::kSwitchedOn);
  m.set_enable_allowed(false);
  m.WriteControlword(kEnable);
  EXPECT_EQ(m.state(), S::kFault);  // nothing was powered: no reaction
  EXPECT_EQ(m.Statusword({}) & 0x027F, 0x0208);  // protocol/vectors
  EXPECT_FALSE(m.DrivesEnabled());
  EXPECT_EQ(m.enable_count(), 0u);
  EXPECT_EQ(m.TakeRefused(), kFaultParameters);  // reported for the EMCY
  EXPECT_EQ(m.TakeRefused(), 0);
  EXPECT_EQ(m.Update(0), 0);
  EXPECT_EQ(m.latched(), kFaultParameters);
  // The reset clears it (the request is over); enabling again faults again
  // until the configuration is fixed.
  m.WriteControlword(kFaultReset);
  EXPECT_EQ(m.state(), S::kSwitchOnDisabled);
  m.WriteControlword(kShutdown);
  m.WriteControlword(kEnable);
  EXPECT_EQ(m.state(), S::kFault);
  m.Update(0);
  m.WriteControlword(0);
  m.WriteControlword(kFaultReset);
  m.set_enable_allowed(true);
  m.WriteControlword(kShutdown);
  m.WriteControlword(kEnable);
  EXPECT_EQ(m.state(), S::kOperationEnabled);
  EXPECT_EQ(m.enable_count(), 1u);
}

TEST(DriveStateMachine, QuickStopKeepsTheDrivesOnUntilDisableVoltage) {
  DriveStateMachine m = In(S::kOperationEnabled);
  EXPECT_EQ(m.enable_count(), 1u);
  m.WriteControlword(kQuickStop);  // 11
  EXPECT_TRUE(m.QuickStopActive());
  EXPECT_TRUE(m.DrivesEnabled());
  EXPECT_FALSE(m.Statusword({}) & kSwQuickStop);  // bit 5 low: active
  m.WriteControlword(kEnable);                    // 16: a fresh enable
  EXPECT_EQ(m.state(), S::kOperationEnabled);
  EXPECT_EQ(m.enable_count(), 2u);
  EXPECT_TRUE(m.Statusword({}) & kSwQuickStop);
  m.WriteControlword(kQuickStop);
  m.WriteControlword(kDisableVoltage);  // 12
  EXPECT_EQ(m.state(), S::kSwitchOnDisabled);
  EXPECT_FALSE(m.DrivesEnabled());
}

// Abort connection (0x6007, CiA 402): each option from every state the
// drive can be in when the host goes. The commands take the transitions a
// controlword would (CommandsOutOfTurnAreIgnored: none where there is none).
TEST(DriveStateMachine, AbortConnectionReactsAsTheOptionCodeSays) {
  using O = AbortConnectionOption;
  struct Row {
    O option;
    S from;
    S to;
    bool aborted;  // connection_aborted(): the command moved the drive
  };
  const Row rows[] = {
      {O::kNoAction, S::kOperationEnabled, S::kOperationEnabled, false},
      {O::kNoAction, S::kQuickStopActive, S::kQuickStopActive, false},
      {O::kNoAction, S::kSwitchOnDisabled, S::kSwitchOnDisabled, false},
      // Disable voltage: 9, 12, 7, 10; nothing from switch on disabled.
      {O::kDisableVoltage, S::kOperationEnabled, S::kSwitchOnDisabled, true},
      {O::kDisableVoltage, S::kQuickStopActive, S::kSwitchOnDisabled, true},
      {O::kDisableVoltage, S::kReadyToSwitchOn, S::kSwitchOnDisabled, true},
      {O::kDisableVoltage, S::kSwitchedOn, S::kSwitchOnDisabled, true},
      {O::kDisableVoltage, S::kSwitchOnDisabled, S::kSwitchOnDisabled, false},
      {O::kDisableVoltage, S::kFault, S::kFault, false},
      // Quick stop: 11, 7, 10; nothing where the drive holds or is off.
      {O::kQuickStop, S::kOperationEnabled, S::kQuickStopActive, true},
      {O::kQuickStop, S::kReadyToSwitchOn, S::kSwitchOnDisabled, true},
      {O::kQuickStop, S::kSwitchedOn, S::kSwitchOnDisabled, true},
      {O::kQuickStop, S::kQuickStopActive, S::kQuickStopActive, false},
      {O::kQuickStop, S::kSwitchOnDisabled, S::kSwitchOnDisabled, false},
      {O::kQuickStop, S::kFault, S::kFault, false},
  };
  for (const Row& r : rows) {
    DriveStateMachine m = In(r.from);
    EXPECT_EQ(m.AbortConnection(r.option), 0);  // no fault latched
    EXPECT_EQ(m.state(), r.to)
        << ToString(r.from) << " option " << static_cast<int>(r.option);
    EXPECT_EQ(m.connection_aborted(), r.aborted) << ToString(r.from);
    EXPECT_EQ(m.latched(), r.from == S::kFault ? kFaultTensionHigh : 0);
  }
}

// Option 3, the default: the module holds with its drives on, and enable
// operation (16) resumes without any fault reset.
TEST(DriveStateMachine, AfterAnAbortQuickStopEnableOperationResumes) {
  DriveStateMachine m = In(S::kOperationEnabled);
  m.AbortConnection(AbortConnectionOption::kQuickStop);  // 11
  EXPECT_TRUE(m.QuickStopActive());
  EXPECT_TRUE(m.DrivesEnabled());
  EXPECT_EQ(m.Statusword({}) & 0x027F, 0x0217);
  EXPECT_EQ(m.Update(0), 0);  // no fault: the state stays
  EXPECT_TRUE(m.connection_aborted());
  EXPECT_FALSE(m.resumed_from_quick_stop());  // the first enable was 3 + 4
  m.WriteControlword(kEnable);                // 16
  EXPECT_EQ(m.state(), S::kOperationEnabled);
  EXPECT_EQ(m.enable_count(), 2u);  // a new entry: the app resumes the hold
  EXPECT_TRUE(m.resumed_from_quick_stop());
  EXPECT_FALSE(m.connection_aborted());
  // Any other way into Operation enabled starts afresh.
  m.WriteControlword(kSwitchOn);  // 5
  m.WriteControlword(kEnable);    // 4
  EXPECT_FALSE(m.resumed_from_quick_stop());
}

// The abort's command is no controlword: it leaves the controlword history
// (the fault-reset edge) alone.
TEST(DriveStateMachine, AnAbortCommandIsNoControlword) {
  DriveStateMachine m = In(S::kOperationEnabled);
  m.WriteControlword(kFaultReset | kEnable);  // bit 7 high, no fault yet
  m.Update(kFaultTensionHigh);
  m.Update(0);  // Fault, its cause gone
  ASSERT_EQ(m.state(), S::kFault);
  m.AbortConnection(AbortConnectionOption::kDisableVoltage);
  m.AbortConnection(AbortConnectionOption::kQuickStop);
  m.WriteControlword(kFaultReset);  // bit 7 was high before: no edge
  EXPECT_EQ(m.state(), S::kFault);
  m.WriteControlword(0);
  m.WriteControlword(kFaultReset);
  EXPECT_EQ(m.state(), S::kSwitchOnDisabled);
}

// A controlword that moves the drive on ends the abort; one that does not
// (no transition) leaves 0x603F naming the loss.
TEST(DriveStateMachine, TheHostMovingTheDriveOnEndsTheAbort) {
  DriveStateMachine m = In(S::kOperationEnabled);
  m.AbortConnection(AbortConnectionOption::kQuickStop);
  m.WriteControlword(kShutdown);  // no transition from quick stop active
  EXPECT_TRUE(m.connection_aborted());
  m.WriteControlword(kDisableVoltage);  // 12
  EXPECT_EQ(m.state(), S::kSwitchOnDisabled);
  EXPECT_FALSE(m.connection_aborted());
}

// Option 1: the fault signal latches the heartbeat fault at once from any
// state (13, then 14), and a fault reset clears it only once the cause is
// gone (the application's Update stops passing it when the host is back).
TEST(DriveStateMachine, AbortConnectionFaultLatchesUntilTheHostIsBack) {
  for (S from : {S::kSwitchOnDisabled, S::kReadyToSwitchOn, S::kSwitchedOn,
                 S::kOperationEnabled, S::kQuickStopActive}) {
    DriveStateMachine m = In(from);
    EXPECT_EQ(m.AbortConnection(AbortConnectionOption::kFault),
              kFaultHeartbeat);
    EXPECT_EQ(m.state(), S::kFaultReactionActive) << ToString(from);
    EXPECT_FALSE(m.DrivesEnabled());
    EXPECT_FALSE(m.connection_aborted());  // a fault: 0x603F names it
    // A reset before the next Update: the cause is present already.
    m.WriteControlword(kFaultReset);
    EXPECT_NE(m.state(), S::kSwitchOnDisabled);
    EXPECT_EQ(m.Update(kFaultHeartbeat), 0);  // reported once
    EXPECT_EQ(m.state(), S::kFault);
    m.WriteControlword(0);
    m.WriteControlword(kFaultReset);
    EXPECT_EQ(m.state(), S::kFault);
    m.Update(0);  // the host is back
    m.WriteControlword(0);
    m.WriteControlword(kFaultReset);  // 15
    EXPECT_EQ(m.state(), S::kSwitchOnDisabled) << ToString(from);
    EXPECT_EQ(m.latched(), 0);
  }
}

// A fault after the abort's quick stop takes over: 0x603F names the fault.
TEST(DriveStateMachine, AFaultAfterTheAbortEndsIt) {
  DriveStateMachine m = In(S::kOperationEnabled);
  m.AbortConnection(AbortConnectionOption::kQuickStop);
  ASSERT_TRUE(m.connection_aborted());
  m.Update(kFaultTensionHigh);
  EXPECT_EQ(m.state(), S::kFaultReactionActive);
  EXPECT_FALSE(m.connection_aborted());
}

// The statuswords of protocol/vectors/drive.jsonl (mask 0x027F).
// The application's quick stop (the e-stop, a lost cable without closure,
// a collision): 11 from Operation enabled, the cause kept for 0x603F until
// the host moves the drive on; while inhibited, no enable.
TEST(DriveStateMachine, TheApplicationsQuickStopKeepsItsCause) {
  DriveStateMachine m = In(S::kOperationEnabled);
  EXPECT_TRUE(m.RequestQuickStop(0xFF06));
  EXPECT_EQ(m.state(), S::kQuickStopActive);
  EXPECT_TRUE(m.DrivesEnabled());
  EXPECT_EQ(m.stop_code(), 0xFF06);
  EXPECT_FALSE(m.RequestQuickStop(0xFF12));  // already there
  EXPECT_EQ(m.stop_code(), 0xFF06);
  m.set_enable_inhibited(true);
  m.WriteControlword(kEnable);
  EXPECT_EQ(m.state(), S::kQuickStopActive);
  EXPECT_EQ(m.stop_code(), 0xFF06);
  m.set_enable_inhibited(false);
  m.WriteControlword(kSwitchOn);
  m.WriteControlword(kEnable);  // 16
  EXPECT_EQ(m.state(), S::kOperationEnabled);
  EXPECT_TRUE(m.resumed_from_quick_stop());
  EXPECT_EQ(m.stop_code(), 0);
}

TEST(DriveStateMachine, TheApplicationsQuickStopWithTheDrivesOff) {
  DriveStateMachine m = In(S::kSwitchedOn);
  EXPECT_TRUE(m.RequestQuickStop(0xFF06));  // 10
  EXPECT_EQ(m.state(), S::kSwitchOnDisabled);
  EXPECT_FALSE(m.RequestQuickStop(0xFF06));
  DriveStateMachine f = In(S::kFault);
  EXPECT_FALSE(f.RequestQuickStop(0xFF06));
  EXPECT_EQ(f.state(), S::kFault);
}

TEST(DriveStateMachine, StatuswordsOfTheProtocolVectors) {
  EXPECT_EQ(In(S::kSwitchOnDisabled).Statusword({}) & 0x027F, 0x0240);
  EXPECT_EQ(In(S::kReadyToSwitchOn).Statusword({}) & 0x027F, 0x0221);
  EXPECT_EQ(In(S::kSwitchedOn).Statusword({}) & 0x027F, 0x0233);
  EXPECT_EQ(In(S::kOperationEnabled).Statusword({}) & 0x027F, 0x0237);
  EXPECT_EQ(In(S::kQuickStopActive).Statusword({}) & 0x027F, 0x0217);
  EXPECT_EQ(In(S::kFault).Statusword({}) & 0x027F, 0x0208);
}

TEST(DriveStateMachine, StatusFlagsSetTheirBits) {
  DriveStateMachine m = In(S::kOperationEnabled);
  StatusFlags f;
  f.target_reached = true;
  EXPECT_EQ(m.Statusword(f), 0x0637);
  f.internal_limit = true;
  f.warning = true;
  EXPECT_EQ(m.Statusword(f), 0x0EB7);
}

}  // namespace
}  // namespace cdra::app
