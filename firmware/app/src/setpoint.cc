#include "cdra/app/setpoint.h"

#include <cmath>
#include <limits>

#include "cdra/core/cable_kinematics.h"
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
  l_ = Lengths(q);
  l_rate_ = core::CableVector<float>::Zero(l_.size());
  at_target_ = true;
  limited_ = false;
}

void SetpointGenerator::ResetLengths(const core::CableVector<float>& l) {
  joint_mode_ = false;
  l_ = l;
  l_target_ = l;
  l_speed_ = core::CableVector<float>::Zero(l.size());
  l_rate_ = core::CableVector<float>::Zero(l.size());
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

SetpointResult SetpointGenerator::SetJointTarget(
    const core::JointVector<float>& q, int* joint) {
  const SetpointResult checked = CheckJointTarget(q, joint);
  if (checked != SetpointResult::kAccepted) return checked;
  const int n = geometry_.dof();
  q_target_ = q;
  const float rate = limits_.max_joint_rate_rad_s;
  const core::JointVector<float> d = JointError();
  q_rate_.resize(n);
  for (int k = 0; k < n; ++k) {
    q_rate_(k) = core::Clamp(d(k) / limits_.interpolation_s, -rate, rate);
  }
  at_target_ = false;
  return SetpointResult::kAccepted;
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
  l_speed_.setZero();
  l_rate_.setZero();
  at_target_ = true;
}

void SetpointGenerator::Step(float dt) {
  limited_ = false;
  if (joint_mode_) {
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
  q_ = q;
  l_ = l;
  at_target_ = JointError().cwiseAbs().maxCoeff() == 0.0f;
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
