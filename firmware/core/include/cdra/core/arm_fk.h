// Forward kinematics of the arm (§3.4.1a): each module's rotation from its
// own cable lengths (module_fk.h), then the chain (3.35) to the tool pose.
// Joint angles follow from the rotations with ModuleJoints (module_joints.h).
#ifndef CDRA_CORE_ARM_FK_H_
#define CDRA_CORE_ARM_FK_H_

#include <cmath>

#include "cdra/core/arm_geometry.h"
#include "cdra/core/fk_result.h"
#include "cdra/core/module_fk.h"
#include "cdra/core/types.h"

namespace cdra::core {

template <typename T>
struct ArmFkResult {
  FkStatus status = FkStatus::kBadInput;  // the worst module's status
  RigidTransform<T> tool_pose;            // T_OF (3.35)
  Mat3<T> rotation[kModuleCount];         // R_OS, R_SE, R_EW
  T residual = T(0);            // max over the modules' length residuals, mm
  bool tension_closed = false;  // every module tension-closed
};

// kBadInput outranks kNoSolution (no pose), which outranks kNotConverged
// (a pose, perhaps imprecise), which outranks kOk.
inline int Severity(FkStatus s) {
  switch (s) {
    case FkStatus::kOk:
      return 0;
    case FkStatus::kNotConverged:
      return 1;
    case FkStatus::kNoSolution:
      return 2;
    case FkStatus::kBadInput:
      return 3;
  }
  return 3;
}

inline FkStatus WorseStatus(FkStatus a, FkStatus b) {
  return Severity(a) >= Severity(b) ? a : b;
}

// max(a, b), NaN if either is NaN (a module without a pose).
template <typename T>
inline T MaxOrNan(const T& a, const T& b) {
  if (std::isnan(Value(a))) return a;
  if (std::isnan(Value(b))) return b;
  return Value(b) > Value(a) ? b : a;
}

// With initial guesses for modules that need the numeric path (§3.1.1: the
// previous pose). The tool pose is computed unless some module has no pose
// (kBadInput, kNoSolution); then it, like that module's rotation, is NaN.
template <typename T>
inline ArmFkResult<T> SolveArmFk(const ArmGeometry<T>& arm,
                                 const CableVector<T> lengths[kModuleCount],
                                 const Mat3<T> initial_guess[kModuleCount]) {
  ArmFkResult<T> out;
  out.status = FkStatus::kOk;
  out.tension_closed = true;
  for (int k = 0; k < kModuleCount; ++k) {
    const ModuleFkResult<T> m =
        SolveModuleFk(arm.module[k], lengths[k], initial_guess[k]);
    out.status = WorseStatus(out.status, m.status);
    out.rotation[k] = m.rotation;
    out.residual = MaxOrNan(out.residual, m.residual);
    out.tension_closed = out.tension_closed && m.tension_closed;
  }
  out.tool_pose = ToolPose(arm, out.rotation[kShoulder], out.rotation[kElbow],
                           out.rotation[kWrist]);
  return out;
}

// The same from the home pose as initial guess; enough for the thesis
// prototype, whose modules all have closed forms.
template <typename T>
inline ArmFkResult<T> SolveArmFk(const ArmGeometry<T>& arm,
                                 const CableVector<T> lengths[kModuleCount]) {
  const Mat3<T> home[kModuleCount] = {Mat3<T>::Identity(), Mat3<T>::Identity(),
                                      Mat3<T>::Identity()};
  return SolveArmFk(arm, lengths, home);
}

}  // namespace cdra::core

#endif  // CDRA_CORE_ARM_FK_H_
