// The reference the position loops follow: joint-angle setpoints (mode -1)
// turned into cable lengths by the core's inverse kinematics (3.13), or
// cable-length setpoints (mode -2), each interpolated and rate-limited.
//
// Setpoints arrive at the host's SYNC rate (0x1006, 4 ms), far slower than
// the 1 kHz loops, so each new target is approached linearly over one
// interpolation period: the reference then reaches it just as the next one
// arrives, and a stream of setpoints becomes a smooth path. Two limits cap
// that velocity: a joint-rate limit, and the actuation unit's spooling
// speed (§5.2.1) on every cable, enforced by shortening the whole step so
// that the reference stays on the path (the same pose, only later).
#ifndef CDRA_APP_SETPOINT_H_
#define CDRA_APP_SETPOINT_H_

#include "cdra/core/module.h"
#include "cdra/core/position_cables.h"
#include "cdra/core/types.h"

namespace cdra::app {

enum class SetpointResult : uint8_t {
  kAccepted,
  kOutOfLimits,
  kNotTensionClosed,
  kIgnored,  // not in the setpoint's mode, or holding (quick stop)
};

class SetpointGenerator {
 public:
  struct Limits {
    float max_cable_speed_mm_s = 300.0f;  // 0x2030 sub 4
    float max_joint_rate_rad_s = 1.0f;
    float interpolation_s = 0.004f;  // 0x1006
  };

  SetpointGenerator() = default;
  SetpointGenerator(const core::ModuleGeometry<float>& g, const Limits& l)
      : geometry_(g), limits_(l) {}

  void set_interpolation(float seconds) { limits_.interpolation_s = seconds; }
  // Lost cables (lost_cable.h): the closure check of a joint target is on
  // the remaining ones.
  void set_lost(core::CableMask lost) { lost_ = lost; }

  // Starts following joint setpoints from the measured pose q (on enable,
  // or on switching to mode -1): the target is q, so nothing moves.
  void ResetJoints(const core::JointVector<float>& q);
  // Starts following cable-length setpoints from the measured lengths.
  void ResetLengths(const core::CableVector<float>& l);

  // A new joint target. Refused, keeping the previous one, if a coordinate
  // is NaN or outside the joint limits (*joint says which: the EMCY 0xFF05
  // item), or if the module is not tension-closed there (§4.3.3): cables
  // cannot hold that pose, and the platform would collapse into another.
  SetpointResult SetJointTarget(const core::JointVector<float>& q, int* joint);
  // SetJointTarget's checks alone, changing nothing.
  SetpointResult CheckJointTarget(const core::JointVector<float>& q,
                                  int* joint) const;
  // A new cable-length target (mode -2); false if a length is not positive
  // and finite.
  bool SetLengthTarget(const core::CableVector<float>& l);
  // SetLengthTarget's check alone.
  bool CheckLengthTarget(const core::CableVector<float>& l) const;

  // Quick stop: the current reference becomes the target.
  void Hold();

  // Advances the reference by dt seconds.
  void Step(float dt);

  bool joint_mode() const { return joint_mode_; }
  const core::JointVector<float>& joints() const { return q_; }
  const core::JointVector<float>& joint_target() const { return q_target_; }
  const core::CableVector<float>& lengths() const { return l_; }
  const core::CableVector<float>& rates() const { return l_rate_; }
  // Whether the reference has reached the target.
  bool at_target() const { return at_target_; }
  // Whether the last step was shortened by a rate limit.
  bool limited() const { return limited_; }

 private:
  core::CableVector<float> Lengths(const core::JointVector<float>& q) const;
  // Whether phi's range is the whole circle (then it goes the short way).
  bool PhiWraps() const;
  // The joint difference to go.
  core::JointVector<float> JointError() const;
  void StepJoints(float dt);
  void StepLengths(float dt);

  core::ModuleGeometry<float> geometry_;
  Limits limits_;
  bool joint_mode_ = true;
  core::JointVector<float> q_;
  core::JointVector<float> q_target_;
  core::JointVector<float> q_rate_;  // interpolation velocity
  core::CableVector<float> l_;
  core::CableVector<float> l_target_;
  core::CableVector<float> l_speed_;  // interpolation velocity, mode -2
  core::CableVector<float> l_rate_;
  bool at_target_ = true;
  bool limited_ = false;
  core::CableMask lost_ = 0;
};

}  // namespace cdra::app

#endif  // CDRA_APP_SETPOINT_H_
