// The module state machine, with the semantics of the CiA 402 drive profile
// (device control, controlword 0x6040 and statusword 0x6041), so that a
// CiA 402-aware master can drive a module like any servo axis.
//
// States and transitions (CiA 402 numbering):
//   Not ready to switch on --1--> Switch on disabled    (initialisation done)
//   Switch on disabled --2 shutdown--> Ready to switch on
//   Ready to switch on --3 switch on--> Switched on
//                      --3+4 switch on + enable operation--> Operation enabled
//   Switched on --4 enable operation--> Operation enabled
//   Operation enabled --5 disable operation--> Switched on
//   Switched on --6 shutdown--> Ready to switch on
//   Ready to switch on --7 disable voltage or quick stop--> Switch on disabled
//   Operation enabled --8 shutdown--> Ready to switch on
//   Operation enabled --9 disable voltage--> Switch on disabled
//   Switched on --10 disable voltage or quick stop--> Switch on disabled
//   Operation enabled --11 quick stop--> Quick stop active
//   Quick stop active --12 disable voltage--> Switch on disabled
//   any --13 fault--> Fault reaction active --14--> Fault
//   Fault --15 fault reset (rising edge of bit 7)--> Switch on disabled
//   Quick stop active --16 enable operation--> Operation enabled
//
// Quick stop behaves as quick stop option code 6 ("stop on the quick stop
// ramp and stay in quick stop active"): the module holds its cables at the
// lengths where the stop began, drives on, because a cable arm whose motors
// let go falls. Only disable voltage (12) removes power from there. The
// drives are powered in Operation enabled and Quick stop active only.
//
// Abort connection (CiA 402 0x6007): when the host's heartbeat (CiA 301
// 0x1016) is lost, the drive reacts as the abort connection option code
// says: 0 nothing; 1 the fault signal (13, kFaultHeartbeat); 2 the disable
// voltage command (7, 9, 10 or 12: motors off, so a cable arm under gravity
// falls); 3 the quick stop command (11 from Operation enabled: the module
// holds; 7 or 10 from Ready to switch on or Switched on, where the drives
// are off anyway; nothing from Switch on disabled). The default is 3,
// because with 1 or 2 an arm would drop whenever a host program exits.
// The commands take the transitions a controlword would, and leave the
// controlword's history (the fault-reset edge) alone. A drive a command
// took somewhere stays there, with 0x603F naming the loss, until the host
// moves it on: from Quick stop active, enable operation (16) resumes from
// the held pose.
//
// Quick stop from the application (RequestQuickStop): the e-stop input, a
// lost cable without tension closure on the rest, a collision (safety.md)
// stop the module the way a lost host does by default: the quick stop
// command (11 from Operation enabled; 7 or 10 where the drives are off),
// with the cause's EMCY code kept for 0x603F until the host moves the
// drive on. While an input inhibits enabling (the e-stop pressed,
// set_enable_inhibited), an enable command is ignored: the drive stays
// where it is.
//
// Faults are latched: each fault bit stays set until a fault reset finds
// its cause gone. A reset while some cause persists clears the others and
// stays in Fault. A command that would enter Operation enabled while the
// application has no usable configuration (set_enable_allowed(false)) is
// refused with the fault kFaultParameters (EMCY 0x6320); as the drives were
// never powered, there is nothing to react to and it goes straight to
// Fault (13 and 14 at once).
#ifndef CDRA_APP_DRIVE_STATE_MACHINE_H_
#define CDRA_APP_DRIVE_STATE_MACHINE_H_

#include <cstdint>

#include "cdra/app/faults.h"

namespace cdra::app {

enum class DriveState : uint8_t {
  kNotReadyToSwitchOn,
  kSwitchOnDisabled,
  kReadyToSwitchOn,
  kSwitchedOn,
  kOperationEnabled,
  kQuickStopActive,
  kFaultReactionActive,
  kFault,
};

const char* ToString(DriveState s);

// The abort connection option codes of 0x6007 (CiA 402; the negative,
// manufacturer-specific ones are not used).
enum class AbortConnectionOption : int16_t {
  kNoAction = 0,
  kFault = 1,           // fault signal
  kDisableVoltage = 2,  // disable voltage command
  kQuickStop = 3,       // quick stop command
};

// The device-control commands of a controlword (CiA 402 table "command
// coding"). kSwitchOn is also "disable operation" (same bits, 0xxx 0111).
enum class DriveCommand : uint8_t {
  kNone,             // a bit pattern that is no command
  kShutdown,         // 0xxx x110
  kSwitchOn,         // 0xxx 0111
  kEnableOperation,  // 0xxx 1111 (switch on + enable operation)
  kDisableVoltage,   // 0xxx xx0x
  kQuickStop,        // 0xxx x01x
  kFaultReset,       // bit 7 rising
};

// Controlword bits.
inline constexpr uint16_t kCwSwitchOn = 1u << 0;
inline constexpr uint16_t kCwEnableVoltage = 1u << 1;
inline constexpr uint16_t kCwQuickStop = 1u << 2;  // 0 = quick stop
inline constexpr uint16_t kCwEnableOperation = 1u << 3;
// Bit 4 in homing mode: 0 -> 1 starts a homing, 1 -> 0 while one runs
// interrupts it (CiA 402 "homing operation start").
inline constexpr uint16_t kCwHomingStart = 1u << 4;
inline constexpr uint16_t kCwFaultReset = 1u << 7;
inline constexpr uint16_t kCwHalt = 1u << 8;

// Statusword bits.
inline constexpr uint16_t kSwReadyToSwitchOn = 1u << 0;
inline constexpr uint16_t kSwSwitchedOn = 1u << 1;
inline constexpr uint16_t kSwOperationEnabled = 1u << 2;
inline constexpr uint16_t kSwFault = 1u << 3;
inline constexpr uint16_t kSwVoltageEnabled = 1u << 4;
inline constexpr uint16_t kSwQuickStop = 1u << 5;  // 0 = quick stop active
inline constexpr uint16_t kSwSwitchOnDisabled = 1u << 6;
inline constexpr uint16_t kSwWarning = 1u << 7;
inline constexpr uint16_t kSwRemote = 1u << 9;
inline constexpr uint16_t kSwTargetReached = 1u << 10;
inline constexpr uint16_t kSwInternalLimit = 1u << 11;
// Homing mode's bits 12 and 13 (CiA 402; no meaning in cdra's other modes).
inline constexpr uint16_t kSwHomingAttained = 1u << 12;
inline constexpr uint16_t kSwHomingError = 1u << 13;

// The command of controlword `cw`, given the previous controlword (for the
// fault-reset edge). With bit 7 set the low bits are not a command.
DriveCommand DecodeControlword(uint16_t cw, uint16_t previous);

// Status flags the application adds to the statusword.
struct StatusFlags {
  bool target_reached = false;   // bit 10: cables within the target window
  bool internal_limit = false;   // bit 11: a tension or speed limit clipped
  bool warning = false;          // bit 7
  bool homing_attained = false;  // bit 12 (homing mode)
  bool homing_error = false;     // bit 13 (homing mode)
};

class DriveStateMachine {
 public:
  DriveState state() const { return state_; }

  // Transition 1: the application is initialised.
  void InitialisationDone();

  // Whether Operation enabled may be entered (the configuration is valid).
  void set_enable_allowed(bool allowed) { enable_allowed_ = allowed; }

  // A controlword written by the master (0x6040): decodes it against the
  // previous one and applies the transition it asks for, if any is allowed
  // from the current state. Returns the command seen.
  DriveCommand WriteControlword(uint16_t cw);

  // Once per control step, with the fault conditions present now. Newly
  // present conditions are latched and start the fault reaction (13); a
  // fault reaction begun in the previous step is complete, since the
  // application removes drive power whenever DrivesEnabled() is false, so
  // it moves on to Fault (14). Returns the faults latched by this call (for
  // EMCY).
  FaultSet Update(FaultSet present);

  // The connection to the host was lost: reacts as `option` says (0x6007,
  // see the top of this file). The fault signal latches kFaultHeartbeat now
  // (13); the application passes it to Update as present for as long as
  // the connection stays lost, so that a fault reset clears it only once
  // the host is back. Returns the faults latched by this call (for EMCY).
  FaultSet AbortConnection(AbortConnectionOption option);

  // The application stops the module by the quick stop command (11, or 7
  // or 10 with the drives off) for the cause `code` (an EMCY code, kept for
  // 0x603F while the drive stays there). Returns whether the state changed.
  bool RequestQuickStop(uint16_t code);
  // The cause of the last RequestQuickStop while the drive is still where
  // it took it (no controlword or fault moved it since), else 0.
  uint16_t stop_code() const { return stop_code_; }
  // While inhibited, enable commands are ignored (the e-stop is pressed).
  void set_enable_inhibited(bool inhibited) { enable_inhibited_ = inhibited; }

  // Whether the drive is where the last abort connection's command took
  // it, no controlword or fault having moved it since (0x603F then names
  // the loss).
  bool connection_aborted() const { return connection_aborted_; }

  // The faults latched by refused enable commands since the last call.
  FaultSet TakeRefused();

  FaultSet latched() const { return latched_; }

  uint16_t Statusword(const StatusFlags& flags) const;

  // Drive power is allowed only in Operation enabled and Quick stop active.
  bool DrivesEnabled() const {
    return state_ == DriveState::kOperationEnabled ||
           state_ == DriveState::kQuickStopActive;
  }
  bool QuickStopActive() const {
    return state_ == DriveState::kQuickStopActive;
  }
  // Number of entries into Operation enabled (for the app to start its
  // references on each enable).
  uint32_t enable_count() const { return enable_count_; }
  // Whether the latest entry into Operation enabled was transition 16, from
  // Quick stop active: the application goes on from the quick stop's hold
  // instead of starting afresh.
  bool resumed_from_quick_stop() const { return resumed_; }

 private:
  void Apply(DriveCommand c);
  void EnterOperationEnabled();
  FaultSet Latch(FaultSet faults);

  DriveState state_ = DriveState::kNotReadyToSwitchOn;
  uint16_t controlword_ = 0;
  FaultSet latched_ = 0;
  FaultSet present_ = 0;
  FaultSet refused_ = 0;  // latched by a refused enable, not yet reported
  bool enable_allowed_ = true;
  bool connection_aborted_ = false;
  uint16_t stop_code_ = 0;
  bool enable_inhibited_ = false;
  bool resumed_ = false;
  uint32_t enable_count_ = 0;
};

}  // namespace cdra::app

#endif  // CDRA_APP_DRIVE_STATE_MACHINE_H_
