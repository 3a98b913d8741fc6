#include "cdra/app/safety_monitor.h"

#include <cmath>
#include <cstdint>

namespace cdra::app {

SafetyMonitor::SafetyMonitor(const Parameters& p)
    : low_n_(p.faults.low_tension_fraction * p.limits.min_tension_n),
      high_n_((1.0f + p.faults.high_tension_margin) * p.limits.max_tension_n),
      following_mm_(p.limits.following_error_mm),
      residual_mm_(p.limits.fk_residual_mm),
      persist_s_(p.faults.tension_persist_s),
      residual_settle_s_(p.faults.residual_settle_s),
      take_up_timeout_s_(p.take_up.timeout_s),
      overrun_limit_(p.timing.overrun_limit),
      overrun_drain_steps_(p.timing.overrun_drain_steps) {
  for (int k = 0; k < 3; ++k) {
    lower_[k] = p.geometry.lower_rad[k] - p.faults.joint_margin_rad;
    upper_[k] = p.geometry.upper_rad[k] + p.faults.joint_margin_rad;
  }
}

void SafetyMonitor::Record(Fault f, uint8_t item, float value) {
  for (int k = 0; k < kFaultCount; ++k) {
    if (FaultBit(k) == f) detail_[k] = {item, value};
  }
}

FaultDetail SafetyMonitor::Detail(Fault f) const {
  for (int k = 0; k < kFaultCount; ++k) {
    if (FaultBit(k) == f) return detail_[k];
  }
  return {};
}

void SafetyMonitor::CheckTension(const core::CableVector<float>& t,
                                 bool low_armed, core::CableMask lost, float dt,
                                 FaultSet* present) {
  for (int i = 0; i < t.size() && i < kMaxCables; ++i) {
    const bool checked = !((lost >> i) & 1u);
    // NaN (a dead ADC) counts as out of bounds on both sides.
    const bool low = checked && low_armed && !(t(i) >= low_n_);
    const bool high = checked && !(t(i) <= high_n_);
    low_time_[i] = low ? low_time_[i] + dt : 0.0f;
    high_time_[i] = high ? high_time_[i] + dt : 0.0f;
    const auto item = static_cast<uint8_t>(i + 1);
    // Within half a step: the sum of float steps rounds.
    const float due = persist_s_ - 0.5f * dt;
    if (low && low_time_[i] >= due) {
      *present |= kFaultTensionLow;
      Record(kFaultTensionLow, item, t(i));
    }
    if (high && high_time_[i] >= due) {
      *present |= kFaultTensionHigh;
      Record(kFaultTensionHigh, item, t(i));
    }
  }
}

void SafetyMonitor::CheckJoints(const core::JointVector<float>& q,
                                FaultSet* present) {
  for (int k = 0; k < q.size(); ++k) {
    if (!(q(k) >= lower_[k] && q(k) <= upper_[k])) {
      *present |= kFaultJointLimit;
      Record(kFaultJointLimit, static_cast<uint8_t>(k + 1), q(k));
      return;
    }
  }
}

void SafetyMonitor::CheckTakeUp(const core::CableVector<float>& t,
                                bool taking_up, float dt, FaultSet* present) {
  take_up_s_ = taking_up ? take_up_s_ + dt : 0.0f;
  if (take_up_s_ < take_up_timeout_s_ - 0.5f * dt || t.size() == 0) return;
  int slackest = 0;
  for (int i = 1; i < t.size(); ++i) {
    // A NaN reading is the one to name.
    if (!(t(i) >= t(slackest))) slackest = i;
  }
  *present |= kFaultTensionLow;
  Record(kFaultTensionLow, static_cast<uint8_t>(slackest + 1), t(slackest));
}

void SafetyMonitor::CheckOverrun(uint32_t missed, bool drives_on,
                                 FaultSet* present) {
  if (!drives_on) {
    overrun_level_ = 0;
    overrun_steps_ = 0;
    return;
  }
  // Saturating: a stall of days must not wrap the count to a small one.
  overrun_level_ = missed > UINT32_MAX - overrun_level_
                       ? UINT32_MAX
                       : overrun_level_ + missed;
  if (overrun_level_ > overrun_limit_) {
    *present |= kFaultLoopOverrun;
    Record(kFaultLoopOverrun, 0, static_cast<float>(overrun_level_));
    overrun_level_ = 0;
    overrun_steps_ = 0;
    return;
  }
  if (++overrun_steps_ >= overrun_drain_steps_) {
    overrun_steps_ = 0;
    if (overrun_level_ > 0) --overrun_level_;
  }
}

FaultSet SafetyMonitor::Check(const SafetyInputs& in, float dt) {
  FaultSet present = 0;
  if (in.heartbeat_fault) present |= kFaultHeartbeat;
  CheckOverrun(in.missed_periods, in.drives_on, &present);
  if (in.tension != nullptr) {
    CheckTension(*in.tension, in.operation_enabled && !in.taking_up, in.lost,
                 dt, &present);
    CheckTakeUp(*in.tension, in.drives_on && in.taking_up, dt, &present);
  }
  if (in.drives_on && in.position_control && !in.taking_up && in.closed &&
      in.following != nullptr) {
    const core::CableVector<float>& e = *in.following;
    const auto skip = static_cast<unsigned>(in.lost | in.winding);
    for (int i = 0; i < e.size(); ++i) {
      if ((skip >> i) & 1u) continue;
      if (!(std::fabs(e(i)) <= following_mm_)) {
        present |= kFaultFollowing;
        Record(kFaultFollowing, static_cast<uint8_t>(i + 1), e(i));
        break;
      }
    }
  }
  const bool taut = in.drives_on && !in.taking_up;
  driven_s_ = taut ? driven_s_ + dt : 0.0f;
  if (in.pose_known) {
    // Only a taut module's residual says its sensors disagree: with the drives
    // off, or still taking up, the cables may be slack and fit no rigid pose
    // (a latched fault could then never be reset).
    if (driven_s_ >= residual_settle_s_ && in.closed && in.winding == 0 &&
        !(in.fk_residual <= residual_mm_)) {
      present |= kFaultFkResidual;
      Record(kFaultFkResidual, 0, in.fk_residual);
    }
    if (taut && in.joints != nullptr) CheckJoints(*in.joints, &present);
  }
  return present;
}

}  // namespace cdra::app
