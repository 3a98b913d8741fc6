#include "cdra/app/drive_state_machine.h"

namespace cdra::app {

const char* ToString(DriveState s) {
  switch (s) {
    case DriveState::kNotReadyToSwitchOn:
      return "not ready to switch on";
    case DriveState::kSwitchOnDisabled:
      return "switch on disabled";
    case DriveState::kReadyToSwitchOn:
      return "ready to switch on";
    case DriveState::kSwitchedOn:
      return "switched on";
    case DriveState::kOperationEnabled:
      return "operation enabled";
    case DriveState::kQuickStopActive:
      return "quick stop active";
    case DriveState::kFaultReactionActive:
      return "fault reaction active";
    case DriveState::kFault:
      return "fault";
  }
  return "unknown";
}

DriveCommand DecodeControlword(uint16_t cw, uint16_t previous) {
  if (cw & kCwFaultReset) {
    return (previous & kCwFaultReset) ? DriveCommand::kNone
                                      : DriveCommand::kFaultReset;
  }
  if ((cw & kCwEnableVoltage) == 0) return DriveCommand::kDisableVoltage;
  if ((cw & kCwQuickStop) == 0) return DriveCommand::kQuickStop;
  if ((cw & kCwSwitchOn) == 0) return DriveCommand::kShutdown;
  return (cw & kCwEnableOperation) ? DriveCommand::kEnableOperation
                                   : DriveCommand::kSwitchOn;
}

void DriveStateMachine::InitialisationDone() {
  if (state_ == DriveState::kNotReadyToSwitchOn) {
    state_ = DriveState::kSwitchOnDisabled;
  }
}

DriveCommand DriveStateMachine::WriteControlword(uint16_t cw) {
  const DriveCommand c = DecodeControlword(cw, controlword_);
  controlword_ = cw;
  const DriveState before = state_;
  Apply(c);
  // The host moved the drive on: whatever the loss did is behind it.
  if (state_ != before) {
    connection_aborted_ = false;
    stop_code_ = 0;
  }
  return c;
}

bool DriveStateMachine::RequestQuickStop(uint16_t code) {
  const DriveState before = state_;
  Apply(DriveCommand::kQuickStop);
  if (state_ == before) return false;
  stop_code_ = code;
  connection_aborted_ = false;
  return true;
}

FaultSet DriveStateMachine::AbortConnection(AbortConnectionOption option) {
  DriveCommand c = DriveCommand::kQuickStop;
  switch (option) {
    case AbortConnectionOption::kNoAction:
      return 0;
    case AbortConnectionOption::kFault:
      // The condition is present from now on, not only from the next
      // Update: a fault reset before it must not clear the fault.
      present_ = static_cast<FaultSet>(present_ | kFaultHeartbeat);
      return Latch(kFaultHeartbeat);
    case AbortConnectionOption::kDisableVoltage:
      c = DriveCommand::kDisableVoltage;
      break;
    case AbortConnectionOption::kQuickStop:
      break;
  }
  // A value outside 0..3 (the EDS limits refuse one) gets the default's
  // reaction.
  const DriveState before = state_;
  Apply(c);
  if (state_ != before) {
    connection_aborted_ = true;
    stop_code_ = 0;
  }
  return 0;
}

void DriveStateMachine::EnterOperationEnabled() {
  if (enable_inhibited_) return;  // the drive stays where it is
  if (!enable_allowed_) {
    latched_ |= kFaultParameters;
    refused_ |= kFaultParameters;
    state_ = DriveState::kFault;  // 13 + 14: nothing was powered
    return;
  }
  resumed_ = state_ == DriveState::kQuickStopActive;  // 16
  state_ = DriveState::kOperationEnabled;
  ++enable_count_;
}

void DriveStateMachine::Apply(DriveCommand c) {
  using S = DriveState;
  using C = DriveCommand;
  switch (state_) {
    case S::kNotReadyToSwitchOn:
    case S::kFaultReactionActive:
      return;  // no command is accepted here
    case S::kSwitchOnDisabled:
      if (c == C::kShutdown) state_ = S::kReadyToSwitchOn;  // 2
      return;
    case S::kReadyToSwitchOn:
      if (c == C::kSwitchOn) state_ = S::kSwitchedOn;         // 3
      if (c == C::kEnableOperation) EnterOperationEnabled();  // 3 + 4
      if (c == C::kDisableVoltage || c == C::kQuickStop) {
        state_ = S::kSwitchOnDisabled;  // 7
      }
      return;
    case S::kSwitchedOn:
      if (c == C::kEnableOperation) EnterOperationEnabled();  // 4
      if (c == C::kShutdown) state_ = S::kReadyToSwitchOn;    // 6
      if (c == C::kDisableVoltage || c == C::kQuickStop) {
        state_ = S::kSwitchOnDisabled;  // 10
      }
      return;
    case S::kOperationEnabled:
      if (c == C::kSwitchOn) state_ = S::kSwitchedOn;              // 5
      if (c == C::kShutdown) state_ = S::kReadyToSwitchOn;         // 8
      if (c == C::kDisableVoltage) state_ = S::kSwitchOnDisabled;  // 9
      if (c == C::kQuickStop) state_ = S::kQuickStopActive;        // 11
      return;
    case S::kQuickStopActive:
      if (c == C::kDisableVoltage) state_ = S::kSwitchOnDisabled;  // 12
      if (c == C::kEnableOperation) EnterOperationEnabled();       // 16
      return;
    case S::kFault:
      if (c == C::kFaultReset) {
        latched_ &= present_;  // causes still present stay latched
        if (latched_ == 0) state_ = S::kSwitchOnDisabled;  // 15
      }
      return;
  }
}

FaultSet DriveStateMachine::Update(FaultSet present) {
  present_ = present;
  if (state_ == DriveState::kFaultReactionActive) {
    state_ = DriveState::kFault;  // 14
  }
  return Latch(present);
}

FaultSet DriveStateMachine::Latch(FaultSet faults) {
  const FaultSet fresh = static_cast<FaultSet>(faults & ~latched_);
  if (fresh == 0) return 0;
  latched_ = static_cast<FaultSet>(latched_ | fresh);
  connection_aborted_ = false;  // 0x603F names the fault now
  stop_code_ = 0;
  if (state_ != DriveState::kFault) {
    state_ = DriveState::kFaultReactionActive;  // 13
  }
  return fresh;
}

FaultSet DriveStateMachine::TakeRefused() {
  const FaultSet refused = refused_;
  refused_ = 0;
  return refused;
}

uint16_t DriveStateMachine::Statusword(const StatusFlags& flags) const {
  using S = DriveState;
  uint16_t sw = 0;
  switch (state_) {
    case S::kNotReadyToSwitchOn:
      sw = 0;  // xxxx xxxx x0xx 0000
      break;
    case S::kSwitchOnDisabled:
      sw = kSwSwitchOnDisabled;  // x1xx 0000
      break;
    case S::kReadyToSwitchOn:
      sw = kSwQuickStop | kSwReadyToSwitchOn;  // x01x 0001
      break;
    case S::kSwitchedOn:
      sw = kSwQuickStop | kSwReadyToSwitchOn | kSwSwitchedOn;  // x01x 0011
      break;
    case S::kOperationEnabled:
      sw = kSwQuickStop | kSwReadyToSwitchOn | kSwSwitchedOn |
           kSwOperationEnabled;  // x01x 0111
      break;
    case S::kQuickStopActive:
      sw = kSwReadyToSwitchOn | kSwSwitchedOn |
           kSwOperationEnabled;  // x00x 0111
      break;
    case S::kFaultReactionActive:
      sw = kSwReadyToSwitchOn | kSwSwitchedOn | kSwOperationEnabled |
           kSwFault;  // x0xx 1111
      break;
    case S::kFault:
      sw = kSwFault;  // x0xx 1000
      break;
  }
  // Voltage enabled: the power stage is up, from Switched on (ready to
  // drive at once) to Operation enabled and Quick stop active.
  if (state_ == S::kSwitchedOn || DrivesEnabled()) sw |= kSwVoltageEnabled;
  if (state_ != S::kNotReadyToSwitchOn) sw |= kSwRemote;
  if (flags.warning) sw |= kSwWarning;
  if (flags.target_reached) sw |= kSwTargetReached;
  if (flags.internal_limit) sw |= kSwInternalLimit;
  if (flags.homing_attained) sw |= kSwHomingAttained;
  if (flags.homing_error) sw |= kSwHomingError;
  return static_cast<uint16_t>(sw);
}

}  // namespace cdra::app
