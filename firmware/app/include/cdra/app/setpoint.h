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
//
// A joint target that comes with joint rates (0x2120, RPDO4: a host
// streaming a trajectory) is approached instead by a cubic Hermite segment
// over one interpolation period, from the reference's present angles and
// rates to the target's: position and velocity are continuous across
// SYNCs. The cable loops get rates and accelerations fed forward: the rates
// L_dot = J_// omega and the accelerations L_ddot = J_// omega_dot +
// J_//_dot omega from the module's velocity and acceleration maps
// (§3.2.2-3.3.3, core/joint_rates.h) at the reference, with the host's
// joint rates interpolated linearly over the segment and their slope (not
// the cubic's derivatives, which a SYNC early or late bends), not from
// differences of the reference. An untilted spherical reference takes the
// target's phi (AdoptTiltDirection). The same two limits apply, by slowing
// the segment's time (the path is kept). A segment that runs out before the
// next target (a late SYNC) goes on at the target's rates for at most one
// more period, then returns to the target as a plain setpoint would. A
// target without rates is today's linear approach (rates by difference, no
// acceleration), so a host that sends no velocity sees no change.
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
  // The same with the joint rates q_dot (rad/s) at the target: a Hermite
  // segment. Rates are clamped to the joint-rate limit.
  SetpointResult SetJointTarget(const core::JointVector<float>& q,
                                const core::JointVector<float>& q_dot,
                                int* joint);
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
  // The reference's cable accelerations (mm/s^2): 0 but on Hermite segments.
  const core::CableVector<float>& accelerations() const { return l_accel_; }
  // The reference's joint rates (rad/s).
  const core::JointVector<float>& joint_rates() const { return q_dot_; }
  // Whether the reference has reached the target.
  bool at_target() const { return at_target_; }
  // Whether the last step was shortened by a rate limit.
  bool limited() const { return limited_; }

 private:
  core::CableVector<float> Lengths(const core::JointVector<float>& q) const;
  // Whether phi's range is the whole circle (then it goes the short way).
  bool PhiWraps() const;
  // An untilted spherical reference (theta ~ 0: R = Rz(sigma), 3.23) has
  // no phi of its own (the FK reports any): it takes the target's, so that
  // it does not crawl round at the joint-rate limit to a phi that changes
  // nothing. The rotation moves by at most kUntilted |delta phi|.
  void AdoptTiltDirection(const core::JointVector<float>& q);
  static constexpr float kUntilted = 1e-3f;  // rad
  // The joint difference to go.
  core::JointVector<float> JointError() const;
  void StepJoints(float dt);
  void StepHermite(float dt);
  void StepLengths(float dt);
  // The Hermite segment at time tau (s) from its start: angles, rates,
  // accelerations (d/dtau).
  void Segment(float tau, core::JointVector<float>* q,
               core::JointVector<float>* q_dot,
               core::JointVector<float>* q_ddot) const;
  // Ends the Hermite segment: the rest is a linear approach to the target.
  void LeaveSegment();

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
  core::CableVector<float> l_accel_;
  core::JointVector<float> q_dot_;  // the reference's joint rates
  // The Hermite segment: start angles and rates, the way to the target
  // (phi wrapped), end rates; tau_ the time into it.
  bool hermite_ = false;
  core::JointVector<float> seg_q0_;
  core::JointVector<float> seg_v0_;
  core::JointVector<float> seg_dq_;
  core::JointVector<float> seg_v1_;
  core::JointVector<float> seg_host_v0_;  // the host's rates at the start
  float seg_t_ = 0.0f;
  float tau_ = 0.0f;
  float scale_ = 1.0f;  // the last step's segment time per real time
  bool at_target_ = true;
  bool limited_ = false;
  core::CableMask lost_ = 0;
};

}  // namespace cdra::app

#endif  // CDRA_APP_SETPOINT_H_
