// Taking up the slack when a position mode is engaged: the pre-tensioning
// that comes before position feedback (thesis §5.2.5, "a position-feedback
// based control scheme with pre-tensioning").
//
// Unpowered, a module's drums turn freely: the cables' stretch unwinds them
// and the platform drifts, so on the next enable the encoders measure cable
// paid out, not cable taut between base and platform. Slack cables fit no
// rigid pose (the FK assumes every cable straight, §3.2), so a length
// reference taken from them is inconsistent, and a position loop started
// there reads the slack as a following error. So the module first holds
// the pose the FK fits best while the pre-tension winds the slack in (the
// loop pushes on the motion part of the length error only, cable_loop.h),
// and once every cable is taut and at rest, it measures its pose again and
// starts position control from there.
//
// Taut: every cable at taut_fraction of T_min (0x2060 sub 1) or more and
// winding slower than rest_mm_s, for hold_s (0x2083, TakeUpParams). The
// loops never command less than T_min, so a cable under that is slack or
// still coming up; the bound stays clear of the low-tension fault's
// fraction of T_min (0x2082 sub 1; Validate checks it).
//
// Until then the checks that assume taut cables (following error, FK
// residual, joint limits, low tension) wait; a module that cannot take its
// slack up within timeout_s (a broken cable, a dead sensor) faults
// with a low tension (safety_monitor.h).
#ifndef CDRA_APP_TAKE_UP_H_
#define CDRA_APP_TAKE_UP_H_

#include "cdra/app/parameters.h"
#include "cdra/core/types.h"

namespace cdra::app {

class TakeUp {
 public:
  TakeUp() = default;
  explicit TakeUp(const TakeUpParams& p) : params_(p) {}

  void Start() {
    active_ = true;
    taut_s_ = 0.0f;
  }
  void Stop() { active_ = false; }
  bool active() const { return active_; }

  // One control step of dt with the measured tensions (N) and cable rates
  // (mm/s): true once the cables have been taut for hold_s (the
  // take-up is then over).
  bool Step(const core::CableVector<float>& tension,
            const core::CableVector<float>& rate, float min_tension, float dt);

 private:
  TakeUpParams params_{};
  bool active_ = false;
  float taut_s_ = 0.0f;
};

}  // namespace cdra::app

#endif  // CDRA_APP_TAKE_UP_H_
