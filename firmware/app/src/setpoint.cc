#include "cdra/app/setpoint.h"

#include <cmath>
#include <limits>

#include "cdra/core/cable_kinematics.h"
#include "cdra/core/joint_rates.h"
#include "cdra/core/scalar.h"
#include "cdra/core/tension_closure.h"

namespace cdra::app {
namespace {

// One step of an interpolation velocity towards the rest of the way:
// never past the target, never away from it. A step that covers the rest
// but for rounding (the sum of the steps so far carries the rounding of
// a value of size `scale`) arrives, so that a target one interpolation
// period away is reached in exactly that many steps.
float StepToward(float rest, float rate, float dt, float scale) {
  if (rest == 0.0f || rate == 0.0f) return 0.0f;
  const float slack =
      64.0f * std::numeric_limits<float>::epsilon() * (1.0f + std::fabs(scale));
  if (std::fabs(rate * dt) + slack >= std::fabs(rest)) return rest;
  return (rate > 0.0f) == (rest > 0.0f) ? rate * dt : 0.0f;
}

float MaxAbs(const core::CableVector<float>& v) {
  return v.size() == 0 ? 0.0f : v.cwiseAbs().maxCoeff();
}

}  // namespace

core::CableVector<float> SetpointGenerator::Lengths(
    const core::JointVector<float>& q) const {
  return core::CableLengths(geometry_, core::ModuleRotation(geometry_, q));
}

bool SetpointGenerator::PhiWraps() const {
  return geometry_.type == core::JointType::kSpherical &&
         geometry_.limits.upper(0) - geometry_.limits.lower(0) >=
             2.0f * core::Pi<float>() - 1e-3f;
}

core::JointVector<float> SetpointGenerator::JointError() const {
  core::JointVector<float> d = q_target_ - q_;
  if (PhiWraps()) d(0) = core::WrapAngle(d(0));
  return d;
}

void SetpointGenerator::ResetJoints(const core::JointVector<float>& q) {
  joint_mode_ = true;
  q_ = q;
  q_target_ = q;
  q_rate_ = core::JointVector<float>::Zero(q.size());
  q_dot_ = core::JointVector<float>::Zero(q.size());
  hermite_ = false;
  l_ = Lengths(q);
  l_rate_ = core::CableVector<float>::Zero(l_.size());
  l_accel_ = core::CableVector<float>::Zero(l_.size());
  at_target_ = true;
  limited_ = false;
}

void SetpointGenerator::ResetLengths(const core::CableVector<float>& l) {
  joint_mode_ = false;
  l_ = l;
  l_target_ = l;
  l_speed_ = core::CableVector<float>::Zero(l.size());
  l_rate_ = core::CableVector<float>::Zero(l.size());
  l_accel_ = core::CableVector<float>::Zero(l.size());
  q_dot_ = core::JointVector<float>::Zero(geometry_.dof());
  hermite_ = false;
  at_target_ = true;
  limited_ = false;
}

SetpointResult SetpointGenerator::CheckJointTarget(
    const core::JointVector<float>& q, int* joint) const {
  const int n = geometry_.dof();
  *joint = -1;
  if (q.size() != n) return SetpointResult::kOutOfLimits;
  for (int k = 0; k < n; ++k) {
    if (!std::isfinite(q(k)) || q(k) < geometry_.limits.lower(k) ||
        q(k) > geometry_.limits.upper(k)) {
      *joint = k;
      return SetpointResult::kOutOfLimits;
    }
  }
  const core::CableState<float> cables =
      core::ComputeCables(geometry_, core::ModuleRotation(geometry_, q));
  core::StructureMatrix<float> A = core::Structure(geometry_, cables);
  for (int i = 0; i < A.cols(); ++i) {
    if ((lost_ >> i) & 1u) A.col(i).setZero();
  }
  if (!core::IsTensionClosed(A)) {
    return SetpointResult::kNotTensionClosed;
  }
  return SetpointResult::kAccepted;
}

bool SetpointGenerator::CheckLengthTarget(
    const core::CableVector<float>& l) const {
  if (l.size() != geometry_.cables()) return false;
  for (int i = 0; i < l.size(); ++i) {
    if (!std::isfinite(l(i)) || !(l(i) > 0.0f)) return false;
  }
  return true;
}

void SetpointGenerator::AdoptTiltDirection(const core::JointVector<float>& q) {
  if (geometry_.type == core::JointType::kSpherical &&
      std::fabs(q_(1)) < kUntilted) {
    q_(0) = q(0);
  }
}

SetpointResult SetpointGenerator::SetJointTarget(
    const core::JointVector<float>& q, int* joint) {
  const SetpointResult checked = CheckJointTarget(q, joint);
  if (checked != SetpointResult::kAccepted) return checked;
  AdoptTiltDirection(q);
  q_target_ = q;
  LeaveSegment();
  at_target_ = false;
  return SetpointResult::kAccepted;
}

SetpointResult SetpointGenerator::SetJointTarget(
    const core::JointVector<float>& q, const core::JointVector<float>& q_dot,
    int* joint) {
  const SetpointResult checked = CheckJointTarget(q, joint);
  if (checked != SetpointResult::kAccepted) return checked;
  const int n = geometry_.dof();
  if (q_dot.size() != n) return SetJointTarget(q, joint);
  AdoptTiltDirection(q);
  q_target_ = q;
  const float rate = limits_.max_joint_rate_rad_s;
  seg_q0_ = q_;
  // The segment starts at the host's previous rates (the last segment's end
  // rates), not at the reference's own: after a SYNC early or late, or a
  // step the limits slowed, the reference's rates carry that bend or that
  // slowing into every following segment (a reference once behind would
  // start each segment slower, overshoot more to catch up, be slowed
  // again). From rest, or after a linear approach, its own.
  const bool chained = hermite_ && seg_v1_.size() == n;
  seg_v0_ = chained ? seg_v1_
                    : (q_dot_.size() == n ? q_dot_
                                          : core::JointVector<float>::Zero(n));
  seg_host_v0_ = seg_v0_;
  seg_dq_ = JointError();
  seg_v1_.resize(n);
  for (int k = 0; k < n; ++k) {
    seg_v1_(k) =
        std::isfinite(q_dot(k)) ? core::Clamp(q_dot(k), -rate, rate) : 0.0f;
  }
  seg_t_ = limits_.interpolation_s;
  tau_ = 0.0f;
  scale_ = 1.0f;
  hermite_ = true;
  at_target_ = false;
  return SetpointResult::kAccepted;
}

void SetpointGenerator::LeaveSegment() {
  hermite_ = false;
  const int n = geometry_.dof();
  const float rate = limits_.max_joint_rate_rad_s;
  const core::JointVector<float> d = JointError();
  q_rate_.resize(n);
  for (int k = 0; k < n; ++k) {
    q_rate_(k) = core::Clamp(d(k) / limits_.interpolation_s, -rate, rate);
  }
}

// Cubic Hermite basis on u = tau / T in [0, 1]; past the end, the segment
// goes on at its end rates (no acceleration).
void SetpointGenerator::Segment(float tau, core::JointVector<float>* q,
                                core::JointVector<float>* q_dot,
                                core::JointVector<float>* q_ddot) const {
  const float t = seg_t_;
  if (tau >= t) {
    *q = seg_q0_ + seg_dq_ + seg_v1_ * (tau - t);
    *q_dot = seg_v1_;
    *q_ddot = core::JointVector<float>::Zero(seg_v1_.size());
    return;
  }
  const float u = tau / t, u2 = u * u, u3 = u2 * u;
  const float h01 = -2.0f * u3 + 3.0f * u2;
  const float h10 = u3 - 2.0f * u2 + u, h11 = u3 - u2;
  const float d01 = 6.0f * (u - u2);
  const float d10 = 3.0f * u2 - 4.0f * u + 1.0f, d11 = 3.0f * u2 - 2.0f * u;
  const float dd01 = 6.0f - 12.0f * u;
  const float dd10 = 6.0f * u - 4.0f, dd11 = 6.0f * u - 2.0f;
  *q = seg_q0_ + h01 * seg_dq_ + t * (h10 * seg_v0_ + h11 * seg_v1_);
  *q_dot = (d01 / t) * seg_dq_ + d10 * seg_v0_ + d11 * seg_v1_;
  *q_ddot =
      (dd01 / (t * t)) * seg_dq_ + (dd10 / t) * seg_v0_ + (dd11 / t) * seg_v1_;
}

bool SetpointGenerator::SetLengthTarget(const core::CableVector<float>& l) {
  if (!CheckLengthTarget(l)) return false;
  l_target_ = l;
  l_speed_ = (l_target_ - l_) / limits_.interpolation_s;
  at_target_ = false;
  return true;
}

void SetpointGenerator::Hold() {
  q_target_ = q_;
  l_target_ = l_;
  q_rate_.setZero();
  q_dot_.setZero();
  hermite_ = false;
  l_speed_.setZero();
  l_rate_.setZero();
  l_accel_.setZero();
  at_target_ = true;
}

void SetpointGenerator::Step(float dt) {
  limited_ = false;
  if (joint_mode_ && hermite_) {
    StepHermite(dt);
  } else if (joint_mode_) {
    StepJoints(dt);
  } else {
    StepLengths(dt);
  }
}

void SetpointGenerator::StepJoints(float dt) {
  const core::JointVector<float> rest = JointError();
  const int n = static_cast<int>(rest.size());
  core::JointVector<float> step(n);
  for (int k = 0; k < n; ++k) {
    step(k) = StepToward(rest(k), q_rate_(k), dt, q_target_(k));
  }
  const float vmax = limits_.max_cable_speed_mm_s;
  core::JointVector<float> q = q_ + step;
  core::CableVector<float> l = Lengths(q);
  // Shorten the step until no cable exceeds the spooling speed; the map is
  // nearly linear over one step, so this settles in one or two passes.
  for (int pass = 0; pass < 3; ++pass) {
    const float speed = MaxAbs(l - l_) / dt;
    if (!(speed > vmax)) break;
    step *= 0.999f * vmax / speed;
    q = q_ + step;
    l = Lengths(q);
    limited_ = true;
  }
  // Coordinates that arrived take the target's exact value (phi may then
  // jump by 2 pi: the same direction).
  for (int k = 0; k < n; ++k) {
    if (!limited_ && step(k) == rest(k)) q(k) = q_target_(k);
  }
  if (PhiWraps() && std::fabs(q(0)) > core::Pi<float>()) {
    q(0) = core::WrapAngle(q(0));
  }
  l_rate_ = (l - l_) / dt;
  l_accel_.setZero();
  q_dot_ = step / dt;
  q_ = q;
  l_ = l;
  at_target_ = JointError().cwiseAbs().maxCoeff() == 0.0f;
}

void SetpointGenerator::StepHermite(float dt) {
  // A whole period past the segment's end and no new target: the host
  // stopped streaming; the rest is a plain approach to the last target.
  if (tau_ >= 2.0f * seg_t_) {
    LeaveSegment();
    StepJoints(dt);
    return;
  }
  const int n = static_cast<int>(q_.size());
  const float vmax = limits_.max_cable_speed_mm_s;
  const float rate = limits_.max_joint_rate_rad_s;
  core::JointVector<float> q(n), q_dot(n), q_ddot(n), step(n);
  // The segment's time per real time: slowed until no joint exceeds its
  // rate and no cable the spooling speed. It starts from the last step's
  // (at most doubled), where the path is nearly linear over one step, so
  // that one or two passes settle it.
  float scale = std::fmin(1.0f, 2.0f * scale_);
  Segment(tau_ + scale * dt, &q, &q_dot, &q_ddot);
  for (int pass = 0; pass < 3; ++pass) {
    step = q - q_;
    if (PhiWraps()) step(0) = core::WrapAngle(step(0));
    const float joint = step.cwiseAbs().maxCoeff() / (rate * dt);
    const float cable = MaxAbs(Lengths(q) - l_) / (vmax * dt);
    const float over = std::fmax(joint, cable);
    if (!(over > 1.0f)) break;
    scale *= 0.999f / over;
    limited_ = true;
    Segment(tau_ + scale * dt, &q, &q_dot, &q_ddot);
  }
  tau_ += scale * dt;
  scale_ = scale;
  q_dot *= scale;
  q_ddot *= scale * scale;
  const bool arrived = tau_ >= seg_t_ && seg_v1_.cwiseAbs().maxCoeff() == 0.0f;
  if (arrived) {
    q = q_target_;
    q_dot.setZero();
    q_ddot.setZero();
    hermite_ = false;
    q_rate_.setZero();
  }
  if (PhiWraps() && std::fabs(q(0)) > core::Pi<float>()) {
    q(0) = core::WrapAngle(q(0));
  }
  // Fed forward: the host's rates, linear over the segment, and their
  // slope; not the cubic's own derivatives, which a SYNC that comes early
  // or late bends (the segment's time counts the node's 0x1006, the host's
  // setpoints the SYNCs), and whose acceleration would carry that bend,
  // amplified by 1 / T^2, through the drive's inertia.
  core::JointVector<float> v_ff = seg_v1_, a_ff = q_ddot;
  a_ff.setZero();
  if (!arrived && tau_ < seg_t_) {
    const float u = tau_ / seg_t_;
    v_ff = seg_host_v0_ + u * (seg_v1_ - seg_host_v0_);
    a_ff = (seg_v1_ - seg_host_v0_) * (scale * scale / seg_t_);
  }
  v_ff *= scale;
  if (arrived) v_ff.setZero();
  const core::CableState<float> cables =
      core::ComputeCables(geometry_, core::ModuleRotation(geometry_, q));
  l_rate_ = core::JointCableRates(geometry_, cables, q, v_ff);
  l_accel_ = core::JointCableAccelerations(geometry_, cables, q, v_ff, a_ff);
  q_dot_ = q_dot;
  q_ = q;
  l_ = cables.length;
  at_target_ = arrived;
}

void SetpointGenerator::StepLengths(float dt) {
  const core::CableVector<float> rest = l_target_ - l_;
  core::CableVector<float> step(rest.size());
  for (int i = 0; i < rest.size(); ++i) {
    step(i) = StepToward(rest(i), l_speed_(i), dt, l_target_(i));
  }
  const float vmax = limits_.max_cable_speed_mm_s;
  const float speed = MaxAbs(step) / dt;
  if (speed > vmax) {
    step *= vmax / speed;
    limited_ = true;
  }
  l_rate_ = step / dt;
  for (int i = 0; i < step.size(); ++i) {
    l_(i) = !limited_ && step(i) == rest(i) ? l_target_(i) : l_(i) + step(i);
  }
  at_target_ = MaxAbs(l_target_ - l_) == 0.0f;
}

}  // namespace cdra::app
