// The fault conditions of a module (protocol/errors.yaml, "fault: true"),
// evaluated every control step from what the module measures. The state
// machine latches them (drive_state_machine.h); this class only says which
// are present now, and for the EMCY which cable or joint and what value.
//
// Thresholds (0x2082, FaultThresholdParams; the take-up's timeout 0x2083):
// - tension: the loops command [T_min, T_max] (0x2060 sub 1, 2), so a
//   measurement sitting on a bound is normal. A fault is a cable held below
//   low_tension_fraction * T_min while operation is enabled past the take-up
//   (slack or broken cable, dead sensor), a take-up not done within its
//   timeout (the item: the slackest cable), or a
//   cable above (1 + high_tension_margin) * T_max at any time (overload,
//   collision), held tension_persist_s: one noisy sample is no fault.
// - following error: |l - l_ref| above 0x2060 sub 3 on any position-
//   controlled cable while the drives are on.
// - lost cables (lost_cable.h) are checked no more; a cable being wound in
//   without load (`winding` : low tension, shorter than its reference) is
//   no following error and its lengths no FK residual while the tension
//   persistence decides whether it is lost or a tension_low fault; and a
//   module whose remaining cables cannot hold it (`closed` false, quick-
//   stopped, lost_cable.h) holds no pose, so its following error and FK
//   residual are not judged.
// - FK residual (fk_result.h): the redundant cables disagree with every
//   rigid pose by more than 0x2060 sub 4, or no pose fits at all; judged
//   once the drives have been on past any take-up for residual_settle_s
//   (in mode -3 the tension loop itself takes the slack up).
// - joint limit: a measured angle beyond 0x2020/0x2021 by more than
//   joint_margin_rad while the drives are on past the take-up (the elbow
//   rests on its lower limit, alpha = 0, so the margin absorbs sensor noise).
// - loop overrun: the control step is a 1 kHz loop whose outputs (motor
//   torques) stay as last written while it does not run, so a step that
//   misses its deadline leaves the cables uncommanded. One late step is
//   common and harmless (a flash write, an interrupt burst); lateness that
//   is long or keeps coming is not. So the missed control periods go into a
//   leaky bucket (0x2080): each missed period adds one, each
//   `overrun_drain_steps` steps take one off, and more than `overrun_limit`
//   in it while the drives are on is the fault. With the defaults (10, 100):
//   a single step more than 10 periods late, or more than 1 % of the periods
//   missed for long enough to use up the 10 of slack. The fault is an event:
//   the bucket empties when it trips, so a fault reset clears it at once.
//   With the drives off nothing is driven, and the bucket stays empty (a
//   parameter save stalls the loop harmlessly there).
#ifndef CDRA_APP_SAFETY_MONITOR_H_
#define CDRA_APP_SAFETY_MONITOR_H_

#include <cstdint>

#include "cdra/app/faults.h"
#include "cdra/app/parameters.h"
#include "cdra/app/take_up.h"
#include "cdra/core/position_cables.h"
#include "cdra/core/types.h"

namespace cdra::app {

// The e-stop is no fault: it quick-stops the module (app.h).
struct SafetyInputs {
  // The host heartbeat is lost and 0x6007 made that a fault (option 1);
  // its other options are no fault (drive_state_machine.h).
  bool heartbeat_fault = false;
  bool drives_on = false;  // operation enabled or quick stop
  bool operation_enabled = false;
  bool position_control = false;  // modes -1 and -2, past the take-up
  bool taking_up = false;         // take_up.h: the cables may be slack
  const core::CableVector<float>* tension = nullptr;    // measured, N
  const core::CableVector<float>* following = nullptr;  // l - l_ref, mm
  bool pose_known = false;                              // the FK below ran
  float fk_residual = 0.0f;                          // mm; +inf if no pose fits
  const core::JointVector<float>* joints = nullptr;  // measured
  // Control periods that went by without a control step since the previous
  // step (the scheduler's overruns, scheduler.h).
  uint32_t missed_periods = 0;
  core::CableMask lost = 0;     // not checked at all
  core::CableMask winding = 0;  // no following error, no FK residual
  bool closed = true;           // the remaining cables hold (lost_cable.h)
};

// What an EMCY carries besides its code (errors.yaml emcy_frame): the cable
// (1..6) or joint (1..3) it names, 0 for none, and a REAL32 value.
struct FaultDetail {
  uint8_t item = 0;
  float value = 0.0f;
};

class SafetyMonitor {
 public:
  SafetyMonitor() = default;
  explicit SafetyMonitor(const Parameters& p);

  // The faults present in this step of dt seconds.
  FaultSet Check(const SafetyInputs& in, float dt);

  // The cable, joint and value behind fault f's latest detection.
  FaultDetail Detail(Fault f) const;

 private:
  void CheckTension(const core::CableVector<float>& t, bool low_armed,
                    core::CableMask lost, float dt, FaultSet* present);
  void CheckJoints(const core::JointVector<float>& q, FaultSet* present);
  void CheckTakeUp(const core::CableVector<float>& t, bool taking_up, float dt,
                   FaultSet* present);
  void CheckOverrun(uint32_t missed, bool drives_on, FaultSet* present);
  void Record(Fault f, uint8_t item, float value);

  float low_n_ = 0.0f;
  float high_n_ = 0.0f;
  float following_mm_ = 0.0f;
  float residual_mm_ = 0.0f;
  float persist_s_ = 0.0f;
  float residual_settle_s_ = 0.0f;
  float take_up_timeout_s_ = 0.0f;
  float lower_[3] = {};
  float upper_[3] = {};
  float low_time_[kMaxCables] = {};   // s below the low threshold
  float high_time_[kMaxCables] = {};  // s above the high threshold
  float driven_s_ = 0.0f;             // s since the drives came on
  float take_up_s_ = 0.0f;            // s of the current take-up
  uint32_t overrun_limit_ = 0;
  uint32_t overrun_drain_steps_ = 1;
  uint32_t overrun_level_ = 0;  // missed periods in the bucket
  uint32_t overrun_steps_ = 0;  // steps since the bucket last drained
  FaultDetail detail_[kFaultCount];
};

}  // namespace cdra::app

#endif  // CDRA_APP_SAFETY_MONITOR_H_
