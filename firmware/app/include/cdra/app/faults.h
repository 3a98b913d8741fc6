// The faults that stop a module, with the EMCY codes and error-register
// bits protocol/errors.yaml declares for them (the "fault: true" codes,
// generated into cdra_errors.h); faults_test checks that every fault there
// has its bit here.
#ifndef CDRA_APP_FAULTS_H_
#define CDRA_APP_FAULTS_H_

#include <cstdint>

#include "cdra/canopen/generated/cdra_errors.h"

namespace cdra::app {

// One bit per fault, so several can be latched at once.
enum Fault : uint16_t {
  kFaultHeartbeat = 1u << 0,    // the host's heartbeat timed out
  kFaultTensionHigh = 1u << 1,  // a measured tension above the maximum
  kFaultTensionLow = 1u << 2,   // a measured tension below the minimum
  kFaultFkResidual = 1u << 3,   // cable lengths that fit no rigid pose
  kFaultJointLimit = 1u << 4,   // a measured joint angle out of its limits
  kFaultFollowing = 1u << 5,    // a cable's length error too large
  kFaultParameters = 1u << 6,   // enable asked with an unusable config
  kFaultLoopOverrun = 1u << 7,  // the control step missed its deadlines
};

using FaultSet = uint16_t;

inline constexpr int kFaultCount = 8;

inline constexpr Fault FaultBit(int k) { return static_cast<Fault>(1u << k); }

struct FaultInfo {
  uint16_t emcy_code;
  uint8_t register_bits;
  const char* name;  // errors.yaml name
};

constexpr FaultInfo Describe(Fault f) {
  switch (f) {
    case kFaultHeartbeat:
      return {canopen::kEmcyHeartbeatLost, canopen::kEmcyHeartbeatLostRegister,
              "heartbeat_lost"};
    case kFaultTensionHigh:
      return {canopen::kEmcyTensionHigh, canopen::kEmcyTensionHighRegister,
              "tension_high"};
    case kFaultTensionLow:
      return {canopen::kEmcyTensionLow, canopen::kEmcyTensionLowRegister,
              "tension_low"};
    case kFaultFkResidual:
      return {canopen::kEmcyFkResidual, canopen::kEmcyFkResidualRegister,
              "fk_residual"};
    case kFaultJointLimit:
      return {canopen::kEmcyJointLimit, canopen::kEmcyJointLimitRegister,
              "joint_limit"};
    case kFaultFollowing:
      return {canopen::kEmcyFollowingError,
              canopen::kEmcyFollowingErrorRegister, "following_error"};
    case kFaultParameters:
      return {canopen::kEmcyParameterError,
              canopen::kEmcyParameterErrorRegister, "parameter_error"};
    case kFaultLoopOverrun:
      return {canopen::kEmcyLoopOverrun, canopen::kEmcyLoopOverrunRegister,
              "loop_overrun"};
  }
  return {0x1000, canopen::kErrorGeneric, "generic"};
}

// Non-fault EMCY codes the application raises (errors.yaml, fault: false).
// The e-stop, a lost cable and a collision stop the module by a quick stop
// (its cables held), not by a fault.
using canopen::kEmcyCableLost;
using canopen::kEmcyCableLostNoClosure;
using canopen::kEmcyCableLostNoClosureRegister;
using canopen::kEmcyCableLostRegister;
using canopen::kEmcyCollision;
using canopen::kEmcyCollisionRegister;
using canopen::kEmcyEstop;
using canopen::kEmcyEstopRegister;
using canopen::kEmcySetpointRejected;
using canopen::kEmcySetpointRejectedRegister;
using canopen::kEmcyStorageInvalid;
using canopen::kEmcyStorageInvalidRegister;

// The first (lowest) fault of a set, for 0x603F "error code"; 0 if none.
inline constexpr uint16_t FirstFaultCode(FaultSet faults) {
  for (int k = 0; k < kFaultCount; ++k) {
    if (faults & FaultBit(k)) return Describe(FaultBit(k)).emcy_code;
  }
  return 0;
}

}  // namespace cdra::app

#endif  // CDRA_APP_FAULTS_H_
